//! SVG plots of the audit (plotters), each titled with the figure it reproduces.

use super::data::{AuditData, ChainSegment, SceneId};
use crate::experiments::run::{Estimate, GroupFit, Kind, Row, SceneResult};
use crate::theory::continuum::{alpha, log_space, PoissonMode, PowerLaw};
use crate::theory::hebraud_lequeux::closed_form::{
    a_c, chi, chi_tilde, self_consistency_a, sigma_y,
};
use crate::theory::hebraud_lequeux::flow::flow_curve;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

mod range;
pub use range::{fig3b_range_alpha, fig3b_range_b};

/// Why a figure was not drawn (the report shows it in the figure's place).
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A scene the figure draws is not there.
    #[error(transparent)]
    Scene(#[from] super::data::SceneFailure),
    /// The data the figure needs is not there (no fits, no converged relaxation, …).
    #[error("{0}")]
    NoData(String),
    /// No point can be placed on the axes (non-finite, or ≤ 0 on a log axis).
    #[error("nothing to plot")]
    Empty,
    /// The SVG backend failed.
    #[error("drawing failed: {0}")]
    Backend(String),
}

impl From<&str> for PlotError {
    fn from(why: &str) -> Self {
        PlotError::NoData(why.into())
    }
}

impl From<super::measure::Unmeasured> for PlotError {
    fn from(why: super::measure::Unmeasured) -> Self {
        PlotError::NoData(why.to_string())
    }
}

impl From<String> for PlotError {
    fn from(why: String) -> Self {
        PlotError::NoData(why)
    }
}

fn err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mark {
    /// Filled dots, with a legend entry.
    Points,
    /// A thick line, with a legend entry.
    Line,
    /// A thin line without a legend entry (one error bar).
    ErrorBar,
}

/// One plotted series.
#[derive(Debug, Clone)]
struct Series {
    label: String,
    colour: RGBColor,
    points: Vec<(f64, f64)>,
    mark: Mark,
}

impl Series {
    fn points(label: impl Into<String>, colour: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            colour,
            points,
            mark: Mark::Points,
        }
    }

    fn line(label: impl Into<String>, colour: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            colour,
            points,
            mark: Mark::Line,
        }
    }

    fn error_bar(colour: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: String::new(),
            colour,
            points,
            mark: Mark::ErrorBar,
        }
    }
}

/// How an axis maps values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scale {
    Linear,
    Log,
}

impl Scale {
    /// Whether `v` can be placed on this axis.
    fn shows(self, v: f64) -> bool {
        v.is_finite() && (self == Scale::Linear || v > 0.0)
    }

    /// `[lo, hi]` widened by `pad` (a factor on log axes, a fraction of the span on linear ones).
    fn padded(self, lo: f64, hi: f64, pad: f64) -> (f64, f64) {
        match self {
            Scale::Log => (lo / (1.0 + pad), hi * (1.0 + pad)),
            Scale::Linear => {
                let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
                (lo - 0.1 * pad * span, hi + 0.1 * pad * span)
            }
        }
    }

    /// Tick-label format.
    fn label(self, v: &f64) -> String {
        match self {
            Scale::Log => format!("{v:.0e}"),
            Scale::Linear => {
                let t = format!("{v:.3}");
                t.trim_end_matches('0').trim_end_matches('.').to_string()
            }
        }
    }
}

/// One axis: label, scale, and a fixed range (else fitted to the data).
struct Axis<'a> {
    label: &'a str,
    scale: Scale,
    range: Option<(f64, f64)>,
}

impl<'a> Axis<'a> {
    fn log(label: &'a str) -> Self {
        Axis {
            label,
            scale: Scale::Log,
            range: None,
        }
    }

    fn linear(label: &'a str) -> Self {
        Axis {
            label,
            scale: Scale::Linear,
            range: None,
        }
    }

    fn range(self, lo: f64, hi: f64) -> Self {
        Axis {
            range: Some((lo, hi)),
            ..self
        }
    }
}

type Area<'b> = DrawingArea<SVGBackend<'b>, plotters::coord::Shift>;

/// Cartesian axes with coordinates `X`, `Y` on an SVG area.
type Chart<'a, 'b, X, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>;

/// An SVG of `size` pixels on a white background, painted by `draw`.
fn svg(
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        draw(&root)?;
        root.present().map_err(err)?;
    }
    Ok(out)
}

/// Titled axes with labelled ticks on `area`.
fn axes<'a, 'b, X, Y>(
    area: &'a Area<'b>,
    title: &str,
    x: (&Axis<'_>, X),
    y: (&Axis<'_>, Y),
) -> Result<Chart<'a, 'b, X::CoordDescType, Y::CoordDescType>, PlotError>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x.1, y.1)
        .map_err(err)?;
    let (xs, ys) = (x.0.scale, y.0.scale);
    chart
        .configure_mesh()
        .x_desc(x.0.label)
        .y_desc(y.0.label)
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| xs.label(v))
        .y_label_formatter(&|v| ys.label(v))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// Draws `series` (points off the axes already removed) and the legend at `legend`.
fn draw_series<'a, 'b: 'a, X, Y>(
    chart: &mut Chart<'a, 'b, X, Y>,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<(), PlotError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for s in series {
        let (c, pts) = (s.colour, &s.points);
        match s.mark {
            Mark::ErrorBar => {
                chart
                    .draw_series(LineSeries::new(pts.iter().cloned(), c.stroke_width(1)))
                    .map_err(err)?;
            }
            Mark::Line => {
                chart
                    .draw_series(LineSeries::new(pts.iter().cloned(), c.stroke_width(2)))
                    .map_err(err)?
                    .label(s.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
            }
            Mark::Points => {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                    .map_err(err)?
                    .label(s.label.clone())
                    .legend(move |(x, y)| Circle::new((x + 9, y), 4, c.filled()));
            }
        }
    }
    chart
        .configure_series_labels()
        .position(legend)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(err)
}

/// Points and lines on axes `x`, `y`, legend at `legend`; points that cannot be placed
/// (non-finite, or ≤ 0 on a log axis) are dropped, and nothing left is an error.
fn plot(
    title: &str,
    x: Axis<'_>,
    y: Axis<'_>,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<String, PlotError> {
    let series: Vec<Series> = series
        .iter()
        .map(|s| Series {
            points: s
                .points
                .iter()
                .cloned()
                .filter(|&(a, b)| x.scale.shows(a) && y.scale.shows(b))
                .collect(),
            ..s.clone()
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().cloned())
        .collect();
    if all.is_empty() {
        return Err(PlotError::Empty);
    }
    let bounds = |f: fn(&(f64, f64)) -> f64| {
        all.iter()
            .map(f)
            .fold((f64::MAX, f64::MIN), |a, v| (a.0.min(v), a.1.max(v)))
    };
    let (x0, x1) = x.range.unwrap_or_else(|| {
        let (lo, hi) = bounds(|p| p.0);
        x.scale.padded(lo, hi, 0.3)
    });
    let (y0, y1) = y.range.unwrap_or_else(|| {
        let (lo, hi) = bounds(|p| p.1);
        y.scale.padded(lo, hi, 0.5)
    });
    svg((640, 440), |root| match (x.scale, y.scale) {
        (Scale::Log, Scale::Log) => draw_series(
            &mut axes(
                root,
                title,
                (&x, (x0..x1).log_scale()),
                (&y, (y0..y1).log_scale()),
            )?,
            &series,
            legend,
        ),
        (Scale::Log, Scale::Linear) => draw_series(
            &mut axes(root, title, (&x, (x0..x1).log_scale()), (&y, y0..y1))?,
            &series,
            legend,
        ),
        (Scale::Linear, Scale::Log) => draw_series(
            &mut axes(root, title, (&x, x0..x1), (&y, (y0..y1).log_scale()))?,
            &series,
            legend,
        ),
        (Scale::Linear, Scale::Linear) => draw_series(
            &mut axes(root, title, (&x, x0..x1), (&y, y0..y1))?,
            &series,
            legend,
        ),
    })
}

/// Log–log axes with points and lines, legend at `legend`.
fn loglog(
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<String, PlotError> {
    plot(title, Axis::log(xlabel), Axis::log(ylabel), series, legend)
}

/// Appendix A: initial pressure against Δφ with the paper's 0.27 Δφ^{3/2}.
pub fn pressure_scaling(d: &AuditData) -> Result<String, PlotError> {
    let pts: Vec<(f64, f64)> = d.scaling.iter().map(|p| (p.dphi, p.pressure)).collect();
    let line: Vec<(f64, f64)> = log_space(2e-3, 0.15, 20)
        .into_iter()
        .map(|x| (x, 0.27 * x.powf(1.5)))
        .collect();
    loglog(
        "Appendix A: P_init against Δφ (paper: 0.27 Δφ^1.5)",
        "Δφ",
        "P_init / k",
        &[
            Series::points(format!("isojam, N = {}", d.scaling_n), BLUE, pts),
            Series::line("paper: 0.27 Δφ^1.5", RED, line),
        ],
        SeriesLabelPosition::UpperLeft,
    )
}

/// Appendix A: Z − 4 against Δφ with the paper's 3.3 √Δφ.
pub fn contact_scaling(d: &AuditData) -> Result<String, PlotError> {
    let pts: Vec<(f64, f64)> = d
        .scaling
        .iter()
        .filter(|p| p.z_nonrattler > 4.0)
        .map(|p| (p.dphi, p.z_nonrattler - 4.0))
        .collect();
    let line: Vec<(f64, f64)> = log_space(2e-3, 0.15, 20)
        .into_iter()
        .map(|x| (x, 3.3 * x.sqrt()))
        .collect();
    loglog(
        "Appendix A: Z_init − 4 against Δφ (paper: 3.3 √Δφ)",
        "Δφ",
        "Z − 4 (non-rattlers)",
        &[
            Series::points(format!("isojam, N = {}", d.scaling_n), BLUE, pts),
            Series::line("paper: 3.3 Δφ^0.5", RED, line),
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
        .filter(|r| r.kind == kind && r.converged && (r.ratio - f.ratio).abs() < 1e-6 * f.ratio)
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
    use crate::experiments::speed_accuracy::Engine;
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
                    let label = format!("{:.0e}·{}p", p.setting.ftol, p.setting.packings);
                    let text = Text::new(label, (6, -12), ("sans-serif", 10).into_font());
                    let marker: DynElement<_, _> = match (p.setting.engine, p.setting.method) {
                        (Engine::Lammps, _) => {
                            Rectangle::new([(-4, -4), (4, 4)], c.filled()).into_dyn()
                        }
                        (_, Method::Fire) => Circle::new((0, 0), 4, c.filled()).into_dyn(),
                        (_, Method::Damped(_)) => {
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
            .label("▲ damped dynamics, ● FIRE, ■ LAMMPS FIRE; label: ftol·packings")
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
fn span(fits: &[GroupFit], key: fn(&GroupFit) -> f64) -> (f64, f64) {
    fits.iter()
        .map(key)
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

/// Fig. 4a: fitted α and β (± standard error) against Δφ, log–log, with Eq. 4 (O'Hern
/// prefactors, exact ν) at the scene's ratio and, for β, the paper's β ≃ α/9 on that line.
pub fn fig4a(d: &AuditData) -> Result<String, PlotError> {
    let fits = &d.scene(SceneId::Fig4a)?.fits;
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
    let (lo, hi) = span(fits, |f| f.dphi);
    let theory: Vec<(f64, f64)> = log_space(lo / 1.5, hi * 1.5, 30)
        .into_iter()
        .filter_map(|x| {
            alpha(&PowerLaw::HERTZ, x, ratio * ratio, PoissonMode::Exact)
                .ok()
                .map(|t| (x, t.alpha))
        })
        .collect();
    let mut series: Vec<Series> = vec![
        estimates("α (fit)", RED, &a),
        estimates("β (fit)", BLUE, &b),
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
    let fits: Vec<GroupFit> = d
        .fig4b_rings()
        .into_iter()
        .map(|(_, f)| f.clone())
        .collect();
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
