//! SVG plots of the audit (plotters), each titled with the figure it reproduces.

use crate::audit::run::data::{AuditData, ChainSegment, SceneId};
use crate::experiments::run::{Estimate, GroupFit, Kind, Row, SceneResult};
use crate::theory::continuum::{alpha, log_space, PoissonMode, PowerLaw};
use plotters::prelude::*;

mod chart;
mod crosscheck;
mod fire_reference;
mod methods;
mod range;
pub use chart::PlotError;
use chart::{axes, draw_series, err, loglog, plot, svg, Axis, Chart, Scale, Series};
pub use crosscheck::{crosscheck_differences, differences as crosscheck_pair_differences};
pub use fire_reference::fire_reference;
pub use methods::{anneal_schedule, fig_s10a, fig_s10d, hl_flow, packing_cost, speed_accuracy};
pub use range::{fig3b_range_alpha, fig3b_range_b};

/// Appendix A: initial pressure against Δφ with the paper's 0.27 Δφ^{3/2}.
pub fn pressure_scaling(d: &AuditData) -> Result<String, PlotError> {
    let pts = d.scaling.iter().map(|p| (p.dphi, p.pressure)).collect();
    let paper: (&str, fn(f64) -> f64) = ("paper: 0.27 Δφ^1.5", |x| 0.27 * x.powf(1.5));
    let title = "Appendix A: P_init against Δφ (paper: 0.27 Δφ^1.5)";
    appendix_a_scaling(d, title, "P_init / k", pts, paper)
}

/// Appendix A: Z − 4 against Δφ with the paper's 3.3 √Δφ.
pub fn contact_scaling(d: &AuditData) -> Result<String, PlotError> {
    let pts = d
        .scaling
        .iter()
        .filter(|p| p.z_nonrattler > 4.0)
        .map(|p| (p.dphi, p.z_nonrattler - 4.0))
        .collect();
    let paper: (&str, fn(f64) -> f64) = ("paper: 3.3 Δφ^0.5", |x| 3.3 * x.sqrt());
    let title = "Appendix A: Z_init − 4 against Δφ (paper: 3.3 √Δφ)";
    appendix_a_scaling(d, title, "Z − 4 (non-rattlers)", pts, paper)
}

/// A log-log plot of an Appendix A scaling against Δφ: isojam's packings as points, the
/// paper's power law (`paper`: its label and curve) as a line over 2e-3 ≤ Δφ ≤ 0.15.
fn appendix_a_scaling(
    d: &AuditData,
    title: &str,
    y_label: &str,
    pts: Vec<(f64, f64)>,
    paper: (&str, fn(f64) -> f64),
) -> Result<String, PlotError> {
    let (label, curve) = paper;
    let line = log_space(2e-3, 0.15, 20)
        .into_iter()
        .map(|x| (x, curve(x)))
        .collect();
    loglog(
        title,
        "Δφ",
        y_label,
        &[
            Series::points(format!("isojam, N = {}", d.scaling_n), BLUE, pts),
            Series::line(label, RED, line),
        ],
        SeriesLabelPosition::UpperLeft,
    )
}

/// Fig. 5: α of Eq. 4 against Δφ for several r_out/r_in (Hertz, exact ν).
pub fn fig5() -> Result<String, PlotError> {
    let colours = [RED, BLUE, GREEN, MAGENTA, BLACK];
    let mut series = Vec::new();
    for (k, ratio) in [1.3f64, 2.0, 4.0, 8.0, 10.0].iter().enumerate() {
        let pts: Vec<(f64, f64)> = log_space(1e-3, 1e-1, 40)
            .into_iter()
            .filter_map(|x| {
                alpha(&PowerLaw::HERTZ, x, ratio * ratio, PoissonMode::Exact)
                    .ok()
                    .map(|a| (x, a.alpha))
            })
            .collect();
        series.push(Series::line(
            format!("r_out/r_in = {ratio}"),
            colours[k],
            pts,
        ));
    }
    loglog(
        "Fig. 5: theoretical α against Δφ (Eq. 4, Hertz)",
        "Δφ",
        "α",
        &series,
        SeriesLabelPosition::UpperRight,
    )
}

/// The converged rows of `kind` of the group of `scene` nearest `ratio`, with that group.
fn converged(
    scene: &SceneResult,
    ratio: f64,
    kind: Kind,
) -> Result<(&GroupFit, Vec<&Row>), String> {
    let f = scene
        .fits
        .iter()
        .min_by(|a, b| (a.ratio - ratio).abs().total_cmp(&(b.ratio - ratio).abs()))
        .ok_or("no fits")?;
    let rows = scene
        .rows
        .iter()
        .filter(|r| r.kind == kind && r.converged && r.ring == f.key.ring)
        .collect();
    Ok((f, rows))
}

/// |P_b| and |S_b| against |S_l| (log–log) of the converged dipolar relaxations at `ratio`,
/// with the paper's-reading fits, the paper's α line and the A = 1/2 marker.
fn dipolar_response(
    scene: &SceneResult,
    ratio: f64,
    paper_alpha: f64,
    title: &str,
) -> Result<String, PlotError> {
    let (f, rows) = converged(scene, ratio, Kind::Dipolar)?;
    let pb: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.response.stress.s_l.abs(), r.response.stress.p_b.abs()))
        .collect();
    let sb: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.response.stress.s_l.abs(), r.response.stress.s_b.abs()))
        .collect();
    let mut series = vec![
        Series::points("|P_b|", RED, pb),
        Series::points("|S_b|", BLUE, sb),
    ];
    let s_l = rows.iter().map(|r| r.response.stress.s_l.abs());
    let (lo, hi) = s_l.fold((f64::MAX, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    let xs = log_space(lo.max(1e-9), hi.max(2e-9), 20);
    let c = &f.paper.coefficients;
    if let Some(a) = c.alpha {
        series.push(Series::line(
            format!("α S_l², α = {:.0}", a.value),
            RED,
            xs.iter().map(|&x| (x, a.value.abs() * x * x)).collect(),
        ));
    }
    if let Some(b) = c.b {
        series.push(Series::line(
            format!("(1 + B) S_l, B = {:.2}", b.value),
            BLUE,
            xs.iter().map(|&x| (x, (1.0 + b.value) * x)).collect(),
        ));
    }
    series.push(Series::line(
        format!("paper: {paper_alpha:.0} S_l²"),
        BLACK,
        xs.iter().map(|&x| (x, paper_alpha * x * x)).collect(),
    ));
    if let Some(h) = f.s_l_half {
        let ys: Vec<f64> = series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|v| *v > 0.0)
            .collect();
        let (y0, y1) = ys
            .iter()
            .fold((f64::MAX, 0.0f64), |(l, u), &v| (l.min(v), u.max(v)));
        series.push(Series::line(
            format!("A = 1/2 at S_l = {h:.1e}"),
            RGBColor(120, 120, 120),
            vec![(h, y0), (h, y1)],
        ));
    }
    loglog(
        title,
        "|S_l|",
        "|P_b|, |S_b|",
        &series,
        SeriesLabelPosition::UpperLeft,
    )
}

/// Fig. 3b: P_b and S_b against S_l (absolute values, log–log), with the fits, as the paper
/// draws it.
pub fn fig3b(d: &AuditData) -> Result<String, PlotError> {
    dipolar_response(
        d.scene(SceneId::Fig3b)?,
        8.0,
        4400.0,
        "Fig. 3b: boundary response to dipolar forcing (r_out/r_in = 8)",
    )
}

/// Fig. S4: the same at r_out/r_in = 2.
pub fn fig_s4(d: &AuditData) -> Result<String, PlotError> {
    dipolar_response(
        d.scene(SceneId::S4S6)?,
        2.0,
        910.0,
        "Fig. S4: boundary response to dipolar forcing (r_out/r_in = 2)",
    )
}

/// Pixel width of a contact segment carrying the mean force of the unforced packing.
const MEAN_FORCE_WIDTH: f64 = 2.0;

/// Fig. 3a: force chains of the first Fig. 3b packing before (left) and after (right) its
/// largest dipolar forcing under the default edge rule. Every disk–disk contact is the segment
/// between the two centres, its width ∝ the contact force (2 px at the unforced mean force,
/// rounded to whole pixels, at least 1 px, at most 12 px) and its green darker with the force;
/// the arena wall and the forcing ring r_in are drawn as circles.
pub fn fig3a(d: &AuditData) -> Result<String, PlotError> {
    let fc = d
        .force_chains
        .as_ref()
        .ok_or("no force chains (no Fig. 3b packing or no dipolar forcing)")?;
    let forces = || fc.before.iter().map(|s| s.force);
    let mean = forces().sum::<f64>() / fc.before.len() as f64;
    if !(mean.is_finite() && mean > 0.0) || fc.after.is_empty() {
        return Err("no contact forces".into());
    }
    let r = fc.arena_radius;
    let circle = |radius: f64| -> Vec<(f64, f64)> {
        (0..=180)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 180.0;
                (radius * t.cos(), radius * t.sin())
            })
            .collect()
    };
    let panels = [
        (
            format!(
                "Fig. 3a: force chains before forcing ({} contacts)",
                fc.before.len()
            ),
            &fc.before,
        ),
        (
            format!(
                "after dipolar f2 = {:.0e} ({} contacts)",
                fc.f2,
                fc.after.len()
            ),
            &fc.after,
        ),
    ];
    svg((1080, 560), |root| {
        for (area, (title, segs)) in root.split_evenly((1, 2)).iter().zip(&panels) {
            let x = Axis::linear("x / D");
            let y = Axis::linear("y / D");
            let lim = 1.05 * r;
            let mut chart = axes(area, title, (&x, -lim..lim), (&y, -lim..lim))?;
            draw_chains(&mut chart, segs, mean)?;
            draw_series(
                &mut chart,
                &[
                    Series::line(format!("wall r_a = {r:.1}"), BLACK, circle(r)),
                    Series::line(
                        format!("ring r_in = {:.2}", fc.r_in),
                        RGBColor(150, 150, 150),
                        circle(fc.r_in),
                    ),
                ],
                SeriesLabelPosition::UpperLeft,
            )?;
        }
        Ok(())
    })
}

/// The contact segments of one Fig. 3a panel (width ∝ force / `mean`), with a legend entry.
fn draw_chains<'a, 'b: 'a, X, Y>(
    chart: &mut Chart<'a, 'b, X, Y>,
    segs: &[ChainSegment],
    mean: f64,
) -> Result<(), PlotError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let style = move |f: f64| {
        let w = (MEAN_FORCE_WIDTH * f / mean).clamp(1.0, 12.0);
        let shade = (w / 12.0).sqrt();
        let c = RGBColor(
            (190.0 * (1.0 - shade)) as u8,
            (220.0 - 100.0 * shade) as u8,
            (190.0 * (1.0 - shade)) as u8,
        );
        c.stroke_width(w.round() as u32)
    };
    chart
        .draw_series(segs.iter().filter(|s| s.force.is_finite()).map(|s| {
            PathElement::new(vec![(s.from.x, s.from.y), (s.to.x, s.to.y)], style(s.force))
        }))
        .map_err(err)?
        .label(format!("contact, width ∝ F (⟨F⟩₀ = {mean:.1e})"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style(mean)));
    Ok(())
}

/// Fig. 3c: anisotropy A = |S_b| / (|S_b| + |P_b|) of each converged dipolar relaxation of
/// the Fig. 3b scene against |S_l|, the fitted A(S_l) = |(1+B) S_l| / (|(1+B) S_l| +
/// |P_l + α S_l²|) of the paper's reading with the mean P_l of the relaxations, and the fitted
/// S_l where A falls to 1/2 as a vertical line.
pub fn fig3c(d: &AuditData) -> Result<String, PlotError> {
    let (f, dip) = converged(d.scene(SceneId::Fig3b)?, 8.0, Kind::Dipolar)?;
    let point = |r: &&Row| {
        let (s, p) = (r.response.stress.s_b.abs(), r.response.stress.p_b.abs());
        (r.response.stress.s_l.abs(), s / (s + p))
    };
    let mut series: Vec<Series> = vec![Series::points(
        "converged relaxation",
        BLUE,
        dip.iter().map(point).collect(),
    )];
    let s_l: Vec<f64> = dip
        .iter()
        .map(|r| r.response.stress.s_l.abs())
        .filter(|v| Scale::Log.shows(*v))
        .collect();
    let (lo, hi) = s_l
        .iter()
        .fold((f64::MAX, f64::MIN), |a, &v| (a.0.min(v), a.1.max(v)));
    let c = &f.paper.coefficients;
    if let (Some(a), Some(b), false) = (c.alpha, c.b, s_l.is_empty()) {
        let p_l = dip.iter().map(|r| r.response.stress.p_l).sum::<f64>() / dip.len() as f64;
        let top = f.s_l_half.map_or(hi, |h| hi.max(3.0 * h));
        let curve = log_space(lo / 1.3, top, 40)
            .into_iter()
            .map(|x| {
                let s = ((1.0 + b.value) * x).abs();
                (x, s / (s + (p_l + a.value * x * x).abs()))
            })
            .collect();
        series.push(Series::line(
            format!("fit: α = {:.0}, B = {:.2}", a.value, b.value),
            RED,
            curve,
        ));
    }
    if let Some(s) = f.s_l_half {
        series.push(Series::line(
            format!("A = 1/2 at S_l = (1+B)/α = {s:.1e}"),
            BLACK,
            vec![(s, 0.0), (s, 1.0)],
        ));
    }
    plot(
        "Fig. 3c: anisotropy A = |S_b|/(|S_b|+|P_b|) against S_l",
        Axis::log("|S_l|"),
        Axis::linear("A").range(0.0, 1.05),
        &series,
        SeriesLabelPosition::LowerLeft,
    )
}

/// Vertical error bars `value ± stderr` at `x`, as unlabelled line series; on a log axis the
/// lower end is clipped at value/20 so that a bar reaching below zero stays visible.
fn error_bars(points: &[(f64, Estimate)], colour: RGBColor, log_y: bool) -> Vec<Series> {
    points
        .iter()
        .map(|&(x, e)| {
            let lo = e.value - e.stderr;
            let lo = if log_y { lo.max(e.value / 20.0) } else { lo };
            Series::error_bar(colour, vec![(x, lo), (x, e.value + e.stderr)])
        })
        .collect()
}

/// Smallest and largest `key` over the fits.
fn span(fits: &[&GroupFit], key: fn(&GroupFit) -> f64) -> (f64, f64) {
    fits.iter()
        .map(|f| key(f))
        .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(v), h.max(v)))
}

/// Fitted values as dots, the label counting those a log axis cannot show (values ≤ 0).
fn estimates(label: &str, colour: RGBColor, values: &[(f64, Estimate)]) -> Series {
    let hidden = values.iter().filter(|(_, e)| e.value <= 0.0).count();
    let label = if hidden == 0 {
        label.to_string()
    } else {
        format!("{label} ({hidden} ≤ 0 not shown)")
    };
    let pts = values.iter().map(|&(x, e)| (x, e.value)).collect();
    Series::points(label, colour, pts)
}

/// Fig. 4a: fitted α and β (± standard error) against Δφ, log–log (the series of
/// [`AuditData::fig4a_series`]), with Eq. 4 (O'Hern prefactors, exact ν) at the scene's ratio and, for β, the paper's β ≃ α/9 on that line.
pub fn fig4a(d: &AuditData) -> Result<String, PlotError> {
    let fits = d.fig4a_series()?;
    let ratio = fits.first().map(|f| f.ratio).ok_or("no Fig. 4a fits")?;
    let pick = |g: fn(&GroupFit) -> Option<Estimate>| {
        fits.iter()
            .filter_map(|f| g(f).map(|e| (f.dphi, e)))
            .collect::<Vec<_>>()
    };
    let (a, b) = (
        pick(|f| f.paper.coefficients.alpha),
        pick(|f| f.paper.coefficients.beta),
    );
    let (lo, hi) = span(&fits, |f| f.dphi);
    let theory: Vec<(f64, f64)> = log_space(lo / 1.5, hi * 1.5, 30)
        .into_iter()
        .filter_map(|x| {
            alpha(&PowerLaw::HERTZ, x, ratio * ratio, PoissonMode::Exact)
                .ok()
                .map(|t| (x, t.alpha))
        })
        .collect();
    let fit = match d.fig4a_shared() {
        Some(f) => format!(" (fit; Δφ = {:.3} from Fig. S4)", f.dphi),
        None => " (fit)".to_string(),
    };
    let mut series: Vec<Series> = vec![
        estimates(&format!("α{fit}"), RED, &a),
        estimates(&format!("β{fit}"), BLUE, &b),
        Series::line("Eq. 4 (O'Hern prefactors)", BLACK, theory.clone()),
        Series::line(
            "Eq. 4 / 9 (paper: β ≃ α/9)",
            RGBColor(150, 150, 150),
            theory.iter().map(|&(x, t)| (x, t / 9.0)).collect(),
        ),
    ];
    series.extend(error_bars(&a, RED, true));
    series.extend(error_bars(&b, BLUE, true));
    loglog(
        &format!("Fig. 4a: α and β against Δφ (r_out/r_in = {ratio:.0})"),
        "Δφ",
        "α, β",
        &series,
        SeriesLabelPosition::UpperRight,
    )
}

/// Fig. 4b: fitted α (± standard error) against r_in at fixed r_out, with Eq. 4 (O'Hern
/// prefactors, exact ν) at the scene's mean Δφ and r_out.
pub fn fig4b(d: &AuditData) -> Result<String, PlotError> {
    let fits: Vec<&GroupFit> = d.fig4b_rings().into_iter().map(|(_, f)| f).collect();
    let fits = &fits;
    let first = fits.first().ok_or("no Fig. 4b fits")?;
    let r_out = first.r_in * first.ratio;
    let dphi = fits.iter().map(|f| f.dphi).sum::<f64>() / fits.len() as f64;
    let a: Vec<(f64, Estimate)> = fits
        .iter()
        .filter_map(|f| f.paper.coefficients.alpha.map(|e| (f.r_in, e)))
        .collect();
    let (lo, hi) = span(fits, |f| f.r_in);
    let theory: Vec<(f64, f64)> = (0..40)
        .map(|i| 0.8 * lo + (hi * 1.1 - 0.8 * lo) * i as f64 / 39.0)
        .filter(|&r| r < r_out)
        .filter_map(|r| {
            let q = r_out / r;
            alpha(&PowerLaw::HERTZ, dphi, q * q, PoissonMode::Exact)
                .ok()
                .map(|t| (r, t.alpha))
        })
        .collect();
    let mut series: Vec<Series> = vec![
        estimates("α (fit)", RED, &a),
        Series::line("Eq. 4 (O'Hern prefactors)", BLACK, theory),
    ];
    series.extend(error_bars(&a, RED, false));
    plot(
        &format!("Fig. 4b: α against r_in (r_out = {r_out:.1}, Δφ = {dphi:.3})"),
        Axis::linear("r_in"),
        Axis::linear("α"),
        &series,
        SeriesLabelPosition::UpperRight,
    )
}

/// Fig. S9a: the quasistatic ramp — Z_cons and 4 × the fraction of initial contacts kept
/// against |f2| (log x) for every packing, converged steps apart.
pub fn fig_s9(d: &AuditData) -> Result<String, PlotError> {
    let s9 = d.scene(SceneId::S9)?;
    let pts = |converged: bool, v: fn(&Row) -> f64| {
        s9.rows
            .iter()
            .filter(|r| r.converged == converged)
            .map(|r| (r.f2.abs(), v(r)))
            .collect::<Vec<_>>()
    };
    plot(
        "Fig. S9a: contacts conserved along the quasistatic ramp",
        Axis::log("|f2|"),
        Axis::linear("Z_cons, 4 × kept fraction"),
        &[
            Series::points(
                "Z_cons (converged step)",
                BLUE,
                pts(true, |r| r.response.displacement.z_cons),
            ),
            Series::points(
                "Z_cons (not converged)",
                RED,
                pts(false, |r| r.response.displacement.z_cons),
            ),
            Series::points(
                "4 × kept fraction (converged)",
                GREEN,
                pts(true, |r| 4.0 * r.response.displacement.kept_fraction),
            ),
        ],
        SeriesLabelPosition::LowerLeft,
    )
}
