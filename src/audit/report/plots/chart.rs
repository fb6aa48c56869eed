//! The plotting frame every audit figure is drawn with: series, axes, scales and the SVG
//! backend (plotters), and why a figure was not drawn.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Why a figure was not drawn (the report shows it in the figure's place).
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A scene the figure draws is not there.
    #[error(transparent)]
    Scene(#[from] crate::audit::run::data::SceneFailure),
    /// The data the figure needs is not there (no fits, no converged relaxation, …).
    #[error("{0}")]
    NoData(String),
    /// No point can be placed on the axes (non-finite, or ≤ 0 on a log axis).
    #[error("nothing to plot")]
    Empty,
    /// The SVG backend failed.
    #[error("drawing failed: {0}")]
    Backend(String),
    /// `report --from`: the run left no `NAME.svg` for it.
    #[error("not drawn by the run")]
    NotDrawnByTheRun,
}

impl From<&str> for PlotError {
    fn from(why: &str) -> Self {
        PlotError::NoData(why.into())
    }
}

impl From<crate::audit::claims::Unmeasured> for PlotError {
    fn from(why: crate::audit::claims::Unmeasured) -> Self {
        PlotError::NoData(why.to_string())
    }
}

impl From<String> for PlotError {
    fn from(why: String) -> Self {
        PlotError::NoData(why)
    }
}

pub(super) fn err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Mark {
    /// Filled dots, with a legend entry.
    Points,
    /// A thick line, with a legend entry.
    Line,
    /// A thin line without a legend entry (one error bar).
    ErrorBar,
}

/// One plotted series.
#[derive(Debug, Clone)]
pub(super) struct Series {
    label: String,
    colour: RGBColor,
    pub(super) points: Vec<(f64, f64)>,
    mark: Mark,
}

impl Series {
    fn new(
        label: impl Into<String>,
        colour: RGBColor,
        points: Vec<(f64, f64)>,
        mark: Mark,
    ) -> Self {
        Series {
            label: label.into(),
            colour,
            points,
            mark,
        }
    }

    pub(super) fn points(
        label: impl Into<String>,
        colour: RGBColor,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Series::new(label, colour, points, Mark::Points)
    }

    pub(super) fn line(
        label: impl Into<String>,
        colour: RGBColor,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Series::new(label, colour, points, Mark::Line)
    }

    pub(super) fn error_bar(colour: RGBColor, points: Vec<(f64, f64)>) -> Self {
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
pub(super) enum Scale {
    Linear,
    Log,
}

impl Scale {
    /// Whether `v` can be placed on this axis.
    pub(super) fn shows(self, v: f64) -> bool {
        v.is_finite() && (self == Scale::Linear || v > 0.0)
    }

    /// `[lo, hi]` widened by `pad` (a factor on log axes, a fraction of the span on linear ones).
    pub(super) fn padded(self, lo: f64, hi: f64, pad: f64) -> (f64, f64) {
        match self {
            Scale::Log => (lo / (1.0 + pad), hi * (1.0 + pad)),
            Scale::Linear => {
                let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
                (lo - 0.1 * pad * span, hi + 0.1 * pad * span)
            }
        }
    }

    /// Tick-label format.
    pub(super) fn label(self, v: &f64) -> String {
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
pub(super) struct Axis<'a> {
    label: &'a str,
    scale: Scale,
    range: Option<(f64, f64)>,
}

impl<'a> Axis<'a> {
    pub(super) fn log(label: &'a str) -> Self {
        Axis {
            label,
            scale: Scale::Log,
            range: None,
        }
    }

    pub(super) fn linear(label: &'a str) -> Self {
        Axis {
            label,
            scale: Scale::Linear,
            range: None,
        }
    }

    pub(super) fn range(self, lo: f64, hi: f64) -> Self {
        Axis {
            range: Some((lo, hi)),
            ..self
        }
    }
}

pub(super) type Area<'b> = DrawingArea<SVGBackend<'b>, plotters::coord::Shift>;

/// Cartesian axes with coordinates `X`, `Y` on an SVG area.
pub(super) type Chart<'a, 'b, X, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>;

/// An SVG of `size` pixels on a white background, painted by `draw`.
pub(super) fn svg(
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
pub(super) fn axes<'a, 'b, X, Y>(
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
pub(super) fn draw_series<'a, 'b: 'a, X, Y>(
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
pub(super) fn plot(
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
pub(super) fn loglog(
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<String, PlotError> {
    plot(title, Axis::log(xlabel), Axis::log(ylabel), series, legend)
}
