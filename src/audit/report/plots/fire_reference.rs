//! FIRE against the reference (`isojam fire-reference`): the share of FIRE's relaxations that
//! end in the inherent state against FIRE's CPU seconds per relaxation, one point per cap on
//! its largest step, labelled with its `dt_max` and α's gap to the flow on the same relaxations.

use super::chart::{axes, err, svg, Axis, PlotError, Scale};
use crate::experiments::fire_reference::CapRow;
use plotters::prelude::*;

/// The figure (`fire_reference.svg`); an error without a point of positive cost.
pub fn fire_reference(rows: &[CapRow]) -> Result<String, PlotError> {
    let shown: Vec<&CapRow> = rows
        .iter()
        .filter(|r| r.cpu_seconds > 0.0 && r.cpu_seconds.is_finite())
        .collect();
    if shown.is_empty() {
        return Err("no cap with a measured cost".into());
    }
    let (lo, hi) = shown.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        (lo.min(r.cpu_seconds), hi.max(r.cpu_seconds))
    });
    // room on the right for the last point's label
    let (x0, x1) = (Scale::Log.padded(lo, hi, 0.6).0, hi * 4.0);
    svg((760, 480), |root| {
        let mut chart = axes(
            root,
            "FIRE against the overdamped flow: cost and the flow's minimum",
            (
                &Axis::log("FIRE CPU seconds per relaxation"),
                (x0..x1).log_scale(),
            ),
            (
                &Axis::linear("share of relaxations in the flow's minimum"),
                0.0..1.05,
            ),
        )?;
        chart
            .draw_series(shown.iter().map(|r| {
                let gap = match (r.alpha_fire, r.alpha_flow) {
                    (Some(a), Some(b)) => format!(", α − α_flow = {:+.0}", a - b),
                    _ => String::new(),
                };
                let frozen = r.edge == "frozen";
                let label = if frozen {
                    format!("dt_max {}{gap}", r.dt_max)
                } else {
                    format!("{}{gap}", r.edge)
                };
                let marker: DynElement<_, _> = if frozen {
                    Circle::new((0, 0), 5, BLUE.filled()).into_dyn()
                } else {
                    TriangleMarker::new((0, 0), 7, RED.filled()).into_dyn()
                };
                EmptyElement::at((r.cpu_seconds, r.share_inherent))
                    + marker
                    + Text::new(label, (8, -14), ("sans-serif", 11).into_font())
            }))
            .map_err(err)?
            .label("● a FIRE cap (dt_max = tmax × dt), ring frozen at the start as the flow's; ▲ the default cap, ring frozen later (another energy); the flow relaxes each start state once")
            .legend(|(x, y)| Circle::new((x + 9, y), 5, BLUE.filled()));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)
    })
}
