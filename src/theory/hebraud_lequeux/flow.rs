//! Flow curves ⟨σ⟩(γ̇) of the closed form and their Herschel–Bulkley exponents
//! ⟨σ⟩ − σ_ref ∝ (μγ̇)ⁿ (supplement Eqs. critical_rheology; main text Eq. 7).
//!
//! σ_ref is the γ̇ → 0⁺ limit on the chosen branch: σ_Y(ψ(a)) on the jammed branch (σ_Y(b) at
//! a = a_c(b); 0 at the b = 0 critical point a = 1/2), the γ̇ = 0 fluid stress on the fluid
//! branch.

use super::closed_form::{self, Branch, HlState};
use crate::theory::continuum::log_space;
use crate::theory::fit::{fit_power_law, local_exponents, PowerFit};
use crate::theory::{Result, TheoryError};
use serde::Serialize;

/// One point of a flow curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlowPoint {
    /// μγ̇.
    pub gdot: f64,
    pub gamma: f64,
    pub mean_stress: f64,
    /// ⟨σ⟩ − σ_ref.
    pub excess_stress: f64,
    pub x: f64,
    pub y: f64,
    /// Local exponent d ln(⟨σ⟩ − σ_ref)/d ln γ̇ (central difference on the log grid, one-sided
    /// at the ends).
    pub local_exponent: f64,
}

/// A flow curve and its power-law fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlowCurve {
    pub a: f64,
    pub b: f64,
    pub branch: Branch,
    /// γ̇ → 0⁺ stress subtracted before fitting.
    pub sigma_ref: f64,
    pub points: Vec<FlowPoint>,
    /// Least-squares fit of ln(⟨σ⟩ − σ_ref) against ln γ̇ over the fit window.
    pub fit: PowerFit,
}

/// γ̇ → 0⁺ reference stress on `branch`.
pub fn reference_stress(a: f64, b: f64, branch: Branch) -> Result<f64> {
    Ok(closed_form::solve(a, b, 0.0, branch)?.mean_stress)
}

/// Flow curve on `points` log-spaced μγ̇ in [gdot_min, gdot_max] (0 < gdot_min < gdot_max ≤
/// 10⁴, 3 ≤ points ≤ 10⁵) on `branch` (default: [`Branch::physical`]); the power law is fitted
/// on the points with γ̇ in [fit_min, fit_max] (default: the whole curve).
pub fn flow_curve(
    a: f64,
    b: f64,
    gdot_min: f64,
    gdot_max: f64,
    points: usize,
    branch: Option<Branch>,
    fit_window: Option<(f64, f64)>,
) -> Result<FlowCurve> {
    if !(gdot_min.is_finite() && gdot_min > 0.0) {
        return Err(TheoryError::invalid("gdot_min", gdot_min, "finite and > 0"));
    }
    if !(gdot_max.is_finite() && gdot_max > gdot_min && gdot_max <= super::GDOT_MAX) {
        return Err(TheoryError::invalid(
            "gdot_max",
            gdot_max,
            format!("finite, > gdot_min = {gdot_min} and <= {}", super::GDOT_MAX),
        ));
    }
    if !(3..=100_000).contains(&points) {
        return Err(TheoryError::invalid(
            "points",
            points as f64,
            "an integer in [3, 100000]",
        ));
    }
    let branch = match branch {
        Some(br) => br,
        None => Branch::physical(a, b)?,
    };
    let sigma_ref = reference_stress(a, b, branch)?;
    let gd = log_space(gdot_min, gdot_max, points);
    let states: Vec<HlState> = gd
        .iter()
        .map(|&g| closed_form::solve(a, b, g, branch))
        .collect::<Result<_>>()?;
    let excess: Vec<f64> = states.iter().map(|s| s.mean_stress - sigma_ref).collect();
    if let Some((i, e)) = excess.iter().enumerate().find(|(_, e)| **e <= 0.0) {
        return Err(TheoryError::NoSolution {
            detail: format!(
                "<sigma> - sigma_ref = {e:e} <= 0 at gdot = {:e}: no power law",
                gd[i]
            ),
        });
    }
    let le = local_exponents(&gd, &excess)?;
    let n = gd.len();
    let local = |i: usize| -> f64 {
        if i == 0 {
            le[0].1
        } else if i == n - 1 {
            le[n - 2].1
        } else {
            // Central difference over the two neighbours on the log grid.
            (excess[i + 1] / excess[i - 1]).ln() / (gd[i + 1] / gd[i - 1]).ln()
        }
    };
    let pts: Vec<FlowPoint> = states
        .iter()
        .enumerate()
        .map(|(i, s)| FlowPoint {
            gdot: s.gdot,
            gamma: s.gamma,
            mean_stress: s.mean_stress,
            excess_stress: excess[i],
            x: s.x,
            y: s.y,
            local_exponent: local(i),
        })
        .collect();
    let (lo, hi) = fit_window.unwrap_or((gdot_min, gdot_max));
    let (fx, fy): (Vec<f64>, Vec<f64>) = pts
        .iter()
        .filter(|p| p.gdot >= lo * (1.0 - 1e-12) && p.gdot <= hi * (1.0 + 1e-12))
        .map(|p| (p.gdot, p.excess_stress))
        .unzip();
    let fit = fit_power_law(&fx, &fy).map_err(|_| TheoryError::InvalidParameter {
        name: "fit window",
        value: format!("[{lo}, {hi}]"),
        allowed: "a window containing at least 2 curve points".into(),
    })?;
    Ok(FlowCurve {
        a,
        b,
        branch,
        sigma_ref,
        points: pts,
        fit,
    })
}

/// Local exponent d ln(⟨σ⟩ − σ_ref)/d ln γ̇ at μγ̇ = `gdot`, by a central difference with
/// ln-step 10⁻³ (truncation ~10⁻⁶·|curvature|; the closed form is accurate to ~10⁻¹³, so the
/// rounding contribution is ~10⁻¹⁰ unless ⟨σ⟩ − σ_ref ≲ 10⁻⁶).
pub fn local_exponent_at(a: f64, b: f64, gdot: f64, branch: Branch) -> Result<f64> {
    let sref = reference_stress(a, b, branch)?;
    let h: f64 = 1e-3;
    let sp = closed_form::solve(a, b, gdot * h.exp(), branch)?.mean_stress - sref;
    let sm = closed_form::solve(a, b, gdot * (-h).exp(), branch)?.mean_stress - sref;
    if sp <= 0.0 || sm <= 0.0 {
        return Err(TheoryError::NoSolution {
            detail: format!("<sigma> - sigma_ref not positive near gdot = {gdot:e}"),
        });
    }
    Ok((sp / sm).ln() / (2.0 * h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flow_curve_is_monotone_with_positive_excess() {
        let c = flow_curve(0.3, 1.0, 1e-6, 1e-1, 30, None, None).unwrap();
        assert_eq!(c.branch, Branch::Jammed);
        assert!(c
            .points
            .windows(2)
            .all(|w| w[1].mean_stress > w[0].mean_stress));
        assert!(c.points.iter().all(|p| p.excess_stress > 0.0));
        assert!(c.fit.exponent > 0.0 && c.fit.exponent < 1.0);
    }

    #[test]
    fn bad_ranges_are_errors() {
        assert!(flow_curve(0.3, 1.0, 0.0, 1.0, 10, None, None).is_err());
        assert!(flow_curve(0.3, 1.0, 1.0, 0.5, 10, None, None).is_err());
        assert!(flow_curve(0.3, 1.0, 1e-3, 1.0, 2, None, None).is_err());
        assert!(flow_curve(0.3, 1.0, 1e-3, 1.0, 10, None, Some((5.0, 6.0))).is_err());
    }
}
