//! Eq. 2 against the range of forcing it is fitted on.
//!
//! Eq. 2 is a weakly nonlinear expansion, `P_b − P_l = α S_l² + O(S_l³)`: if α is a property of
//! the packing, the paper's fit must not depend on how far the forcing goes. A ladder of ranges
//! fits the paper's reading (every converged dipolar relaxation, `P_b − P_l = α S_l²` and
//! `S_b = (1 + B) S_l`, pooled with the scatter between packings) on the relaxations with
//! `|f2| ≤ a`, for each amplitude `a` of the scene's grid from its second up; the top rung is the
//! paper's fit itself. `S_max` of a rung is the largest `|S_l|` it holds.

use super::run::{paper_fits, Estimate, Fits, GroupFit, Kind, Row, SceneResult};
use serde::Serialize;
use std::collections::BTreeSet;

/// One rung of the ladder: the fit on the converged dipolar relaxations with `|f2| ≤ amplitude`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rung {
    /// The largest forcing amplitude `|f2|` fitted.
    pub amplitude: f64,
    /// The largest `|S_l|` fitted.
    pub s_max: f64,
    pub fits: Fits,
}

impl Rung {
    /// The pooled α with its uncertainty (scatter between packings included).
    pub fn alpha(&self) -> Option<Estimate> {
        self.fits.coefficients.alpha
    }

    /// The pooled B.
    pub fn b(&self) -> Option<Estimate> {
        self.fits.coefficients.b
    }

    /// Whether α is resolved: `α ≥ 2σ`.
    pub fn resolves_alpha(&self) -> bool {
        self.alpha().is_some_and(|a| a.value >= 2.0 * a.stderr)
    }
}

/// The ladder of the group `g` of `scene` (its converged dipolar relaxations), smallest range
/// first; empty when the group has fewer than two dipolar amplitudes.
pub fn ladder(scene: &SceneResult, g: &GroupFit) -> Vec<Rung> {
    let rows: Vec<&Row> = scene
        .rows
        .iter()
        .filter(|r| {
            r.kind == Kind::Dipolar
                && r.converged
                && r.n == g.key.n
                && r.ring == g.key.ring
                && (r.dphi - g.dphi).abs() <= 0.5 * g.key.dphi_target
        })
        .collect();
    let seeds: BTreeSet<u64> = scene
        .rows
        .iter()
        .filter(|r| r.n == g.key.n && r.ring == g.key.ring)
        .map(|r| r.seed)
        .collect();
    let mut amplitudes: Vec<f64> = rows.iter().map(|r| r.f2.abs()).collect();
    amplitudes.sort_by(f64::total_cmp);
    amplitudes.dedup();
    amplitudes
        .iter()
        .skip(1)
        .map(|&a| {
            let within: Vec<&Row> = rows.iter().copied().filter(|r| r.f2.abs() <= a).collect();
            Rung {
                amplitude: a,
                s_max: within
                    .iter()
                    .map(|r| r.response.stress.s_l.abs())
                    .fold(0.0, f64::max),
                fits: paper_fits(&within, &seeds),
            }
        })
        .collect()
}

/// α at the largest range over α at the smallest range that resolves it (`α ≥ 2σ`), with
/// first-order error propagation and the same ratio for each packing alone (where both of its
/// fits exist): `(ratio, per-packing ratios, smallest rung, largest rung)`.
pub fn range_ratio(rungs: &[Rung]) -> Option<(Estimate, Vec<f64>, &Rung, &Rung)> {
    let top = rungs.last()?;
    let low = rungs.iter().find(|r| r.resolves_alpha())?;
    if std::ptr::eq(low, top) {
        return None;
    }
    let (a, b) = (top.alpha()?, low.alpha()?);
    let value = a.value / b.value;
    let stderr = value.abs() * ((a.stderr / a.value).powi(2) + (b.stderr / b.value).powi(2)).sqrt();
    let each = top
        .fits
        .per_packing
        .iter()
        .filter_map(|p| {
            let q = low.fits.per_packing.iter().find(|q| q.seed == p.seed)?;
            Some(p.coefficients.alpha?.value / q.coefficients.alpha?.value)
        })
        .collect();
    Some((Estimate { value, stderr }, each, low, top))
}
