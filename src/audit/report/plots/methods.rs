//! The figures of the method studies and of the Hébraud–Lequeux model: Fig. S10 and the
//! flow curves, speed against accuracy, packing cost and the annealing schedules.

use super::chart::{axes, err, loglog, plot, svg, Axis, PlotError, Scale, Series};
use crate::audit::run::data::AuditData;
use crate::theory::continuum::log_space;
use crate::theory::hebraud_lequeux::closed_form::{
    a_c, chi, chi_tilde, self_consistency_a, sigma_y,
};
use crate::theory::hebraud_lequeux::flow::flow_curve;
use plotters::prelude::*;

/// b values of the Hébraud–Lequeux curves.
const HL_B: [f64; 4] = [0.0, 0.5, 1.0, 2.0];

/// Colours of the Hébraud–Lequeux curves, one per entry of [`HL_B`].
const HL_COLOURS: [RGBColor; 4] = [BLACK, BLUE, GREEN, RED];

/// Fig. S10a: the no-flow self-consistency a(x) at μγ̇ = 0 (y = −b) of the supplement, for
/// several b; the fluid state x = √(aΓ) > 0 exists above a(0) = a_c(b) = tanh(b/2)/b.
pub fn fig_s10a() -> Result<String, PlotError> {
    let series: Vec<Series> = HL_B
        .iter()
        .zip(HL_COLOURS)
        .map(|(&b, c)| {
            let pts = (0..=60)
                .filter_map(|k| {
                    let x = 2.0 * k as f64 / 60.0;
                    self_consistency_a(x, -b).ok().map(|a| (x, a))
                })
                .collect();
            let ac = a_c(b).map_or("n/a".into(), |v| format!("{v:.3}"));
            Series::line(format!("b = {b} (a_c = {ac})"), c, pts)
        })
        .collect();
    plot(
        "Fig. S10a: no-flow self-consistency a(x), y = −b",
        Axis::linear("x = √(aΓ)"),
        Axis::linear("a"),
        &series,
        SeriesLabelPosition::UpperLeft,
    )
}

/// Fig. S10d: yield stress σ_Y(ψ) and susceptibility χ(ψ) of the jammed branch, and
/// χ̃(b) = χ(b)/√(2b) of the rheology at unjamming (supplement Eqs. yield_stress_susceptibility,
/// critical_rheology), on log–log axes since χ and χ̃ diverge at 0.
pub fn fig_s10d() -> Result<String, PlotError> {
    let grid = log_space(1e-2, 10.0, 60);
    let curve = |f: fn(f64) -> crate::theory::Result<f64>| -> Vec<(f64, f64)> {
        grid.iter()
            .filter_map(|&p| f(p).ok().map(|v| (p, v)))
            .collect()
    };
    loglog(
        "Fig. S10d: σ_Y(ψ), χ(ψ) and χ̃(b)",
        "ψ (χ̃: b)",
        "σ_Y, χ, χ̃",
        &[
            Series::line("σ_Y(ψ)", BLUE, curve(sigma_y)),
            Series::line("χ(ψ)", RED, curve(chi)),
            Series::line("χ̃(b)", GREEN, curve(chi_tilde)),
        ],
        SeriesLabelPosition::LowerRight,
    )
}

/// Flow curves of the Hébraud–Lequeux model with drift b at unjamming, a = a_c(b): the excess
/// ⟨σ⟩ − σ_Y(b) against μγ̇ (closed form, jammed branch; σ_Y(0) = 0), with the supplement's
/// asymptote χ̃(b)√(μγ̇) of Eq. critical_rheology for b > 0 (Herschel–Bulkley exponent 1/2;
/// 1/5 at b = 0, main text Eq. 7).
pub fn hl_flow() -> Result<String, PlotError> {
    let mut series: Vec<Series> = Vec::new();
    for (&b, c) in HL_B.iter().zip(HL_COLOURS) {
        let Ok(curve) =
            a_c(b).and_then(|a| flow_curve(a, b, 1e-8, 1e-1, 29, None, Some((1e-8, 1e-5))))
        else {
            continue;
        };
        let pts = curve
            .points
            .iter()
            .map(|p| (p.gdot, p.excess_stress))
            .collect();
        series.push(Series::points(
            format!("b = {b}: slope {:.2} below μγ̇ = 1e-5", curve.fit.exponent),
            c,
            pts,
        ));
        if let Ok(ct) = chi_tilde(b) {
            let asym = [1e-8f64, 1e-1]
                .iter()
                .map(|&g| (g, ct * g.sqrt()))
                .collect();
            series.push(Series::line(format!("χ̃({b}) √(μγ̇)"), c, asym));
        }
    }
    loglog(
        "Fig. S10 (Eq. 7): ⟨σ⟩ − σ_Y at a = a_c(b) against μγ̇",
        "μγ̇ (units σ_c/τ)",
        "⟨σ⟩ − σ_Y(b)",
        &series,
        SeriesLabelPosition::UpperLeft,
    )
}

/// "Speed against accuracy (α of Fig. 3b)": log–log error |α − α_ref| against CPU seconds,
/// colour by N, circles for FIRE and triangles for damped dynamics, each point labelled with
/// its tolerance and packing count; the Pareto front as a black line and the reference's own
/// standard error as a dashed red line (errors below it are noise). The reference point
/// (error 0) cannot sit on a log axis and is named in the legend instead; settings that differ
/// only in tolerance give the same α and cost, so their labels overlap.
pub fn speed_accuracy(
    points: &[crate::experiments::speed_accuracy::Point],
) -> Result<String, PlotError> {
    use crate::experiments::response::Method;
    use crate::experiments::speed_accuracy::reference;
    use crate::experiments::speed_accuracy::{Design, Engine};
    let r = reference(points).ok_or("no fitted point")?;
    let shown: Vec<_> = points
        .iter()
        .filter(|p| p.error > 0.0 && p.error.is_finite() && p.seconds > 0.0)
        .collect();
    if shown.is_empty() {
        return Err("no point with a non-zero error".into());
    }
    let noise = points[r].alpha_stderr;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in &shown {
        x0 = x0.min(p.seconds);
        x1 = x1.max(p.seconds);
        y0 = y0.min(p.error);
        y1 = y1.max(p.error);
    }
    if noise > 0.0 {
        y0 = y0.min(noise);
        y1 = y1.max(noise);
    }
    let (x0, x1) = Scale::Log.padded(x0, x1, 0.5);
    let (y0, y1) = Scale::Log.padded(y0, y1, 0.8);
    let mut ns: Vec<usize> = points.iter().map(|p| p.setting.n).collect();
    ns.sort_unstable();
    ns.dedup();
    let palette = [BLUE, GREEN, MAGENTA, CYAN, RGBColor(230, 120, 0)];
    let colour = |n: usize| palette[ns.iter().position(|&m| m == n).unwrap_or(0) % palette.len()];
    let mut front: Vec<(f64, f64)> = shown
        .iter()
        .filter(|p| p.pareto)
        .map(|p| (p.seconds, p.error))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    let title = "Speed against accuracy (α of Fig. 3b)";
    svg((760, 520), |root| {
        let mut chart = axes(
            root,
            title,
            (
                &Axis::log("CPU seconds (relaxations + packing generation)"),
                (x0..x1).log_scale(),
            ),
            (&Axis::log("|α − α_ref|"), (y0..y1).log_scale()),
        )?;
        for &n in &ns {
            let c = colour(n);
            let of_n: Vec<_> = shown.iter().filter(|p| p.setting.n == n).collect();
            chart
                .draw_series(of_n.iter().map(|p| {
                    let at = (p.seconds, p.error);
                    let grid = match p.setting.design {
                        Design::Dipolar => "",
                        Design::PaperGrid => "·grid",
                    };
                    let label = format!("{:.0e}·{}p{grid}", p.setting.ftol, p.setting.packings);
                    let text = Text::new(label, (6, -12), ("sans-serif", 10).into_font());
                    let marker: DynElement<_, _> = match (p.setting.engine, p.setting.method) {
                        (Engine::Lammps, _) => {
                            Rectangle::new([(-4, -4), (4, 4)], c.filled()).into_dyn()
                        }
                        (_, Method::Fire) => Circle::new((0, 0), 4, c.filled()).into_dyn(),
                        (_, Method::Damped(_) | Method::Overdamped(_)) => {
                            TriangleMarker::new((0, 0), 6, c.filled()).into_dyn()
                        }
                    };
                    EmptyElement::at(at) + marker + text
                }))
                .map_err(err)?
                .label(format!("N = {n}"))
                .legend(move |(x, y)| Circle::new((x + 9, y), 4, c.filled()));
        }
        chart
            .draw_series(std::iter::once(TriangleMarker::new((x0, y0), 0, BLACK)))
            .map_err(err)?
            .label("▲ damped dynamics, ● FIRE, ■ LAMMPS FIRE; label: ftol·packings(·grid: the paper's whole grid, else dipolar only)")
            .legend(|(x, y)| TriangleMarker::new((x + 9, y), 5, BLACK.filled()));
        chart
            .draw_series(LineSeries::new(front.clone(), BLACK.stroke_width(2)))
            .map_err(err)?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK));
        if noise > 0.0 {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, noise), (x1, noise)],
                    6,
                    4,
                    RED.stroke_width(2),
                ))
                .map_err(err)?
                .label(format!(
                    "reference stderr {noise:.0} (ref: {}, α = {:.0})",
                    crate::experiments::speed_accuracy::describe(&points[r].setting),
                    points[r].alpha
                ))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RED));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)
    })
}

/// Packing cost: seconds of one annealed packing at the paper's P_init against N (log–log, at
/// Δφ = 0.03, with its fitted slope) from the committed `reference/packing_cost.csv`.
pub fn packing_cost(d: &AuditData) -> Result<String, PlotError> {
    use crate::experiments::packing_cost::n_slope;
    let pts: Vec<(f64, f64)> = d
        .packing_cost
        .iter()
        .filter(|r| r.dphi == 0.03)
        .map(|r| (r.n as f64, r.seconds))
        .collect();
    let slope = n_slope(&d.packing_cost).ok_or("fewer than two points at Δφ = 0.03")?;
    let (x0, y0) = pts[0];
    let line: Vec<(f64, f64)> = pts
        .iter()
        .map(|&(x, _)| (x, y0 * (x / x0).powf(slope)))
        .collect();
    loglog(
        "Packing cost: annealed, at P_init of Δφ = 0.03, one core",
        "N",
        "seconds",
        &[
            Series::points("measured", BLUE, pts),
            Series::line(format!("∝ N^{slope:.2}"), BLACK, line),
        ],
        SeriesLabelPosition::UpperLeft,
    )
}

/// Annealing schedules: the share of elastic relaxations against the seconds per packing, one
/// point per schedule, from the committed `reference/anneal_schedule.csv`.
pub fn anneal_schedule(d: &AuditData) -> Result<String, PlotError> {
    let series: Vec<Series> = d
        .anneal_schedule
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let colours = [BLACK, RED, BLUE, GREEN, MAGENTA, CYAN];
            Series::points(
                format!(
                    "{} cycles, hold {}, cool {}",
                    r.cycles, r.hold_steps, r.cool_steps
                ),
                colours[k % colours.len()],
                vec![(r.seconds, r.elastic_fraction)],
            )
        })
        .collect();
    plot(
        "Annealing schedule: cost against stability (N = 1700, 3 packings each)",
        Axis::linear("seconds per packing"),
        Axis::linear("elastic share of converged relaxations").range(0.0, 1.05),
        &series,
        SeriesLabelPosition::LowerRight,
    )
}
