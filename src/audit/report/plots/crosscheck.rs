//! The figure of `isojam crosscheck`: how far the second engine's end state (LAMMPS's or the
//! overdamped flow's) lies from isojam's, by forcing amplitude and class.

use super::chart::{plot, Axis, PlotError, Series};
use crate::experiments::crosscheck::{Against, Class, Crosscheck, PairRecord, SAME_RELATIVE};
use plotters::prelude::*;

/// Differences below this are drawn at it (a log axis has no zero): far below the engines'
/// agreement in a shared minimum (≤ 4e-6 relative on reference set (c)).
const FLOOR: f64 = 1e-12;

/// The relative difference `|P_b^other − P_b^isojam| / max(|P_b|)` of every pair both engines
/// measured, against |f| ([`crate::experiments::crosscheck::Pair::amplitude`]), one colour per
/// class, with the same-minimum tolerance [`SAME_RELATIVE`].
pub fn crosscheck_differences(c: &Crosscheck) -> Result<String, PlotError> {
    differences(&c.scene, c.against, &c.records())
}

/// [`crosscheck_differences`] of the pairs `pairs` of scene `scene` against `against` (a run's
/// or a committed `crosscheck.csv`'s).
pub fn differences(
    scene: &str,
    against: Against,
    pairs: &[PairRecord],
) -> Result<String, PlotError> {
    let colour = |class: Class| match class {
        Class::SameMinimum => GREEN,
        Class::DifferentMinimum => RED,
        Class::CountedByIsojamOnly => BLUE,
        Class::CountedByOtherOnly => MAGENTA,
        Class::CountedByNeither => BLACK,
    };
    let mut series = Vec::new();
    let mut amplitudes: Vec<f64> = Vec::new();
    for class in Class::ALL {
        let pts: Vec<(f64, f64)> = pairs
            .iter()
            .filter(|p| p.class == class)
            .filter_map(|p| {
                let (x, y) = (p.isojam?[2], p.other?[2]);
                let scale = x.abs().max(y.abs());
                let d = if scale > 0.0 {
                    (x - y).abs() / scale
                } else {
                    0.0
                };
                Some((p.amplitude, d.max(FLOOR)))
            })
            .collect();
        amplitudes.extend(pts.iter().map(|p| p.0));
        if !pts.is_empty() {
            series.push(Series::points(class.name(against), colour(class), pts));
        }
    }
    let (lo, hi) = amplitudes
        .iter()
        .fold((f64::MAX, f64::MIN), |a, &v| (a.0.min(v), a.1.max(v)));
    if lo <= hi {
        series.push(Series::line(
            format!("same minimum within {SAME_RELATIVE:e}"),
            RGBColor(128, 128, 128),
            vec![(lo, SAME_RELATIVE), (hi, SAME_RELATIVE)],
        ));
    }
    plot(
        &format!(
            "{scene}: {} against isojam from the same start states",
            against.label()
        ),
        Axis::log("|f2| (dipolar, combined) or |f0| (isotropic)"),
        Axis::log("|ΔP_b| / |P_b| (below 1e-12 drawn at 1e-12)"),
        &series,
        SeriesLabelPosition::UpperLeft,
    )
}
