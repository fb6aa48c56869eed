//! The circular arena: a rigid wall of radius `r_a = r_out + D/2` centred on the origin.

use super::Vec2;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// Convention for the effective radius `R_eff` of a disk–wall Hertz contact.
///
/// The wall is the inside of a circle of radius `r_a`; the exact contact of a disk of radius
/// `r_i` with that concave circle has `R_eff = r_i r_a/(r_a − r_i)`. LAMMPS's granular walls
/// (`fix wall/gran/region`, Hertz) treat the inside of a cylinder of radius `r_a` as a sphere of
/// radius `−2 r_a`, hence `R_eff = r_i·2r_a/(2r_a − r_i)`; a flat wall gives `R_eff = r_i`
/// (LIGGGHTS treats its `zcylinder` so). The harmonic law ignores `R_eff`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum WallCurvature {
    /// `R_eff = r_i·2r_a/(2r_a − r_i)`: LAMMPS's convention, the default for parity with the
    /// engine the paper used (Appendix A: LAMMPS stable_3Mar2020).
    #[default]
    Lammps,
    /// `R_eff = r_i r_a/(r_a − r_i)`: the exact concave circle.
    Concave,
    /// `R_eff = r_i`: a flat wall.
    Flat,
}

impl WallCurvature {
    /// Name as written in outputs and accepted on the command line.
    pub fn name(self) -> &'static str {
        match self {
            WallCurvature::Lammps => "lammps",
            WallCurvature::Concave => "concave",
            WallCurvature::Flat => "flat",
        }
    }

    /// Parses `lammps`, `concave` or `flat`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "lammps" => Ok(WallCurvature::Lammps),
            "concave" => Ok(WallCurvature::Concave),
            "flat" => Ok(WallCurvature::Flat),
            _ => Err(IsojamError::invalid("wall", s, "lammps, concave or flat")),
        }
    }
}

/// A rigid circular wall centred on the origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Arena {
    /// Wall radius `r_a` (units of D).
    pub radius: f64,
    /// Disk–wall `R_eff` convention.
    pub wall: WallCurvature,
}

impl Arena {
    /// An arena of radius `r_a > 0`.
    pub fn new(radius: f64, wall: WallCurvature) -> Result<Self> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(IsojamError::invalid(
                "arena_radius",
                radius,
                "finite and > 0",
            ));
        }
        Ok(Arena { radius, wall })
    }

    /// `r_out = r_a − D/2` (Appendix A).
    pub fn r_out(&self) -> f64 {
        self.radius - 0.5 * crate::units::MEAN_DIAMETER
    }

    /// Arena area `π r_a²`, the area used for φ and the pressure.
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }

    /// Overlap of a disk with the wall, `δ = ρ + r_i − r_a`, and the outward unit normal
    /// `x/ρ`, when `δ > 0`.
    #[inline]
    pub fn wall_overlap(&self, pos: Vec2, radius: f64) -> Option<(f64, Vec2)> {
        let rho = pos.norm();
        let delta = rho + radius - self.radius;
        if delta > 0.0 && rho > 0.0 {
            Some((delta, pos / rho))
        } else {
            None
        }
    }

    /// `R_eff` of a disk–wall contact under this arena's convention.
    #[inline]
    pub fn wall_reff(&self, radius: f64) -> f64 {
        match self.wall {
            WallCurvature::Lammps => {
                let w = 2.0 * self.radius;
                radius * w / (w - radius)
            }
            WallCurvature::Concave => radius * self.radius / (self.radius - radius),
            WallCurvature::Flat => radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_reff_conventions_order() {
        let a = Arena::new(10.0, WallCurvature::Lammps).unwrap();
        let lam = a.wall_reff(0.5);
        let con = Arena {
            wall: WallCurvature::Concave,
            ..a
        }
        .wall_reff(0.5);
        let flat = Arena {
            wall: WallCurvature::Flat,
            ..a
        }
        .wall_reff(0.5);
        // A concave wall hugs the disk: R_eff above r_i; LAMMPS's −2r_a sphere lies between.
        assert!(flat < lam && lam < con);
        assert!((lam - 0.5 * 20.0 / 19.5).abs() < 1e-15);
    }

    #[test]
    fn overlap_is_rho_plus_r_minus_ra() {
        let a = Arena::new(5.0, WallCurvature::Flat).unwrap();
        let (d, n) = a.wall_overlap(Vec2::new(3.0, 4.0 - 0.1), 0.5).unwrap();
        let rho = (9.0f64 + 3.9 * 3.9).sqrt();
        assert!((d - (rho + 0.5 - 5.0)).abs() < 1e-14);
        assert!((n.norm() - 1.0).abs() < 1e-15);
        assert!(a.wall_overlap(Vec2::new(0.0, 1.0), 0.5).is_none());
    }
}
