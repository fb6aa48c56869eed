//! Normal contact laws of one overlap, kept apart from the loop over pairs.
//!
//! Frictionless, undamped: the static problem of Appendix A. `δ > 0` is the overlap, `R_eff`
//! the effective radius (`r1 r2/(r1 + r2)` between disks, see [`crate::geometry::WallCurvature`]
//! for the wall). Stiffness `k = 1` ([`crate::units`]).
//!
//! Mapping to the other engines (one place): Hertz ↔ LAMMPS `pair_style granular` with
//! `hertz 1 0` (LAMMPS's Hertz force is `k_n sqrt(R_eff) δ^{3/2}` as here), or
//! `gran/hertz/history` with `Kn = k`, `γ = 0`, no friction; harmonic ↔ `granular hooke k 0`.
//! LIGGGHTS `model hertz` computes `k_n = (4/3) Y* sqrt(R_eff δ)` ⇒ `Y* = (3/4) k`, i.e.
//! `Y = 1.5 (1 − ν²) k` per particle with two identical materials.

use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// A normal force law of one overlap.
pub trait ContactLaw {
    /// Repulsive force magnitude `F(δ)` for `δ > 0`.
    fn force(&self, delta: f64, reff: f64) -> f64;
    /// Elastic energy `U(δ)` with `F = dU/dδ`.
    fn energy(&self, delta: f64, reff: f64) -> f64;
    /// Contact stiffness `dF/dδ`.
    fn stiffness(&self, delta: f64, reff: f64) -> f64;
    /// `U` from the force already computed at the same overlap: `U = F δ/(a + 1)` for
    /// `F ∝ δ^a` (saves the force evaluation a second square root).
    fn energy_from_force(&self, force: f64, delta: f64) -> f64;
}

/// Hertz: `F = k sqrt(R_eff) δ^{3/2}`, `U = (2/5) k sqrt(R_eff) δ^{5/2}` (Appendix A).
#[derive(Debug, Clone, Copy, Default)]
pub struct Hertz;

impl ContactLaw for Hertz {
    #[inline(always)]
    fn force(&self, delta: f64, reff: f64) -> f64 {
        (reff * delta).sqrt() * delta
    }
    #[inline(always)]
    fn energy(&self, delta: f64, reff: f64) -> f64 {
        0.4 * (reff * delta).sqrt() * delta * delta
    }
    #[inline(always)]
    fn stiffness(&self, delta: f64, reff: f64) -> f64 {
        1.5 * (reff * delta).sqrt()
    }
    #[inline(always)]
    fn energy_from_force(&self, force: f64, delta: f64) -> f64 {
        0.4 * force * delta
    }
}

/// Harmonic: `F = k δ`, `U = k δ²/2` (End Matter, "harmonic potential ∝ δ²").
#[derive(Debug, Clone, Copy, Default)]
pub struct Harmonic;

impl ContactLaw for Harmonic {
    #[inline(always)]
    fn force(&self, delta: f64, _reff: f64) -> f64 {
        delta
    }
    #[inline(always)]
    fn energy(&self, delta: f64, _reff: f64) -> f64 {
        0.5 * delta * delta
    }
    #[inline(always)]
    fn stiffness(&self, _delta: f64, _reff: f64) -> f64 {
        1.0
    }
    #[inline(always)]
    fn energy_from_force(&self, force: f64, delta: f64) -> f64 {
        0.5 * force * delta
    }
}

/// The selectable law, dispatched once per force evaluation (not per pair).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Law {
    /// [`Hertz`], the paper's law.
    #[default]
    Hertz,
    /// [`Harmonic`].
    Harmonic,
}

impl Law {
    /// Name as written in outputs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Law::Hertz => "hertz",
            Law::Harmonic => "harmonic",
        }
    }

    /// Parses `hertz` or `harmonic`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "hertz" => Ok(Law::Hertz),
            "harmonic" => Ok(Law::Harmonic),
            _ => Err(IsojamError::invalid("law", s, "hertz or harmonic")),
        }
    }

    /// Exponent `a` of the force law `F ∝ δ^a` (3/2 Hertz, 1 harmonic).
    pub fn force_exponent(self) -> f64 {
        match self {
            Law::Hertz => 1.5,
            Law::Harmonic => 1.0,
        }
    }

    /// `F(δ)` of this law.
    pub fn force(self, delta: f64, reff: f64) -> f64 {
        match self {
            Law::Hertz => Hertz.force(delta, reff),
            Law::Harmonic => Harmonic.force(delta, reff),
        }
    }

    /// `U(δ)` of this law.
    pub fn energy(self, delta: f64, reff: f64) -> f64 {
        match self {
            Law::Hertz => Hertz.energy(delta, reff),
            Law::Harmonic => Harmonic.energy(delta, reff),
        }
    }

    /// Contact stiffness `dF/dδ` of this law.
    pub fn stiffness(self, delta: f64, reff: f64) -> f64 {
        match self {
            Law::Hertz => Hertz.stiffness(delta, reff),
            Law::Harmonic => Harmonic.stiffness(delta, reff),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rstest::rstest;

    /// F = dU/dδ and k = dF/dδ by central differences.
    #[rstest]
    #[case(Law::Hertz, 0.01, 0.25)]
    #[case(Law::Hertz, 0.2, 0.3)]
    #[case(Law::Harmonic, 0.01, 0.25)]
    #[case(Law::Harmonic, 0.2, 0.3)]
    fn force_is_energy_derivative(#[case] law: Law, #[case] d: f64, #[case] reff: f64) {
        let h = 1e-6 * d;
        let fd = (law.energy(d + h, reff) - law.energy(d - h, reff)) / (2.0 * h);
        assert!((fd - law.force(d, reff)).abs() <= 1e-8 * law.force(d, reff));
        let kd = (law.force(d + h, reff) - law.force(d - h, reff)) / (2.0 * h);
        let k = match law {
            Law::Hertz => Hertz.stiffness(d, reff),
            Law::Harmonic => Harmonic.stiffness(d, reff),
        };
        assert!((kd - k).abs() <= 1e-7 * k);
    }

    #[test]
    fn hertz_matches_appendix_a_formula() {
        let (r1, r2, d): (f64, f64, f64) = (0.4, 0.6, 0.02);
        let reff = r1 * r2 / (r1 + r2);
        assert!((Hertz.force(d, reff) - reff.sqrt() * d.powf(1.5)).abs() < 1e-16);
    }

    #[test]
    fn unknown_law_is_an_error_naming_law() {
        let e = Law::parse("lj").unwrap_err().to_string();
        assert!(
            e.contains("`law`") && e.contains("hertz or harmonic"),
            "{e}"
        );
    }
}
