//! α and B against the range of forcing fitted (Eq. 2's ladder on Fig. 3b's relaxations).

use super::{error_bars, estimates, plot, Axis, PlotError, Series, BLACK, BLUE, RED};
use crate::audit::run::data::{AuditData, SceneId};
use crate::experiments::forcing_range::{ladder, Rung};
use crate::experiments::run::{Estimate, GroupFit};
use crate::forcing::Ring;
use plotters::prelude::SeriesLabelPosition;

/// The ladder of Fig. 3b's ratio-8 group.
fn fig3b_ladder(d: &AuditData) -> Result<(Vec<Rung>, GroupFit), PlotError> {
    let s = d.scene(SceneId::Fig3b)?;
    let g = s
        .fits
        .iter()
        .find(|f| f.key.ring == Ring::Ratio(8.0))
        .ok_or("no Fig. 3b group at r_out/r_in = 8")?;
    Ok((ladder(s, g), g.clone()))
}

/// One coefficient against `S_max` with its bars, beside `lines`.
fn against_s_max(
    title: &str,
    ylabel: &str,
    points: &[(f64, Estimate)],
    lines: Vec<Series>,
) -> Result<String, PlotError> {
    let mut series = vec![estimates("pooled fit up to S_max (± σ)", RED, points)];
    series.extend(lines);
    series.extend(error_bars(points, RED, false));
    plot(
        title,
        Axis::log("S_max: largest |S_l| fitted"),
        Axis::linear(ylabel),
        &series,
        SeriesLabelPosition::UpperLeft,
    )
}

/// α(S_max): the paper's fit of `P_b − P_l = α S_l²` on the converged dipolar relaxations up
/// to each amplitude, with Eq. 4's small-forcing α (O'Hern prefactors) as a line.
pub fn fig3b_range_alpha(d: &AuditData) -> Result<String, PlotError> {
    let (rungs, g) = fig3b_ladder(d)?;
    let pts: Vec<(f64, Estimate)> = rungs
        .iter()
        .filter_map(|r| r.alpha().map(|a| (r.s_max, a)))
        .collect();
    let span = (
        pts.first().map_or(1e-5, |p| p.0),
        pts.last().map_or(1e-3, |p| p.0),
    );
    let lines = g
        .alpha_theory
        .map(|t| {
            vec![Series::line(
                "Eq. 4 (small-forcing limit)",
                BLACK,
                vec![(span.0, t), (span.1, t)],
            )]
        })
        .unwrap_or_default();
    against_s_max(
        "Fig. 3b: α against the forcing range fitted (r_out/r_in = 8)",
        "α",
        &pts,
        lines,
    )
}

/// B(S_max), as [`fig3b_range_alpha`].
pub fn fig3b_range_b(d: &AuditData) -> Result<String, PlotError> {
    let (rungs, _) = fig3b_ladder(d)?;
    let pts: Vec<(f64, Estimate)> = rungs
        .iter()
        .filter_map(|r| r.b().map(|b| (r.s_max, b)))
        .collect();
    let zero = vec![Series::line(
        "B = 0",
        BLUE,
        vec![
            (pts.first().map_or(1e-5, |p| p.0), 0.0),
            (pts.last().map_or(1e-3, |p| p.0), 0.0),
        ],
    )];
    against_s_max(
        "Fig. 3b: B against the forcing range fitted (r_out/r_in = 8)",
        "B",
        &pts,
        zero,
    )
}
