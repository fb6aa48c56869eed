//! The disks: positions, radii and masses (structure of arrays).

use crate::units::disk_mass;
use crate::{IsojamError, Result};

/// A 2D vector (positions, forces, velocities).
pub type Vec2 = nalgebra::Vector2<f64>;

/// Frictionless disks, stored as parallel arrays indexed by disk id.
#[derive(Debug, Clone, PartialEq)]
pub struct Disks {
    /// Centre positions (units of D).
    pub pos: Vec<Vec2>,
    /// Radii (units of D).
    pub radius: Vec<f64>,
    /// Masses `m = π r²` (areal density 1, see [`crate::units`]).
    pub mass: Vec<f64>,
}

impl Disks {
    /// Builds disks from positions and radii; masses follow from the radii.
    ///
    /// Errors on length mismatch, non-finite values or non-positive radii.
    pub fn new(pos: Vec<Vec2>, radius: Vec<f64>) -> Result<Self> {
        if pos.len() != radius.len() {
            return Err(IsojamError::invalid(
                "radius",
                format!("{} radii for {} positions", radius.len(), pos.len()),
                "one radius per disk",
            ));
        }
        if let Some(i) = pos
            .iter()
            .position(|p| !p.x.is_finite() || !p.y.is_finite())
        {
            return Err(IsojamError::NonFinite {
                what: format!("position of disk {i}"),
            });
        }
        if let Some(i) = radius.iter().position(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(IsojamError::invalid(
                "radius",
                format!("{} (disk {i})", radius[i]),
                "finite and > 0",
            ));
        }
        let mass = radius.iter().map(|&r| disk_mass(r)).collect();
        Ok(Disks { pos, radius, mass })
    }

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no disks.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Total disk area `Σ π r²`.
    pub fn total_area(&self) -> f64 {
        self.radius
            .iter()
            .map(|r| std::f64::consts::PI * r * r)
            .sum()
    }

    /// Largest radius.
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().cloned().fold(0.0, f64::max)
    }

    /// Mean diameter `2 <r>`.
    pub fn mean_diameter(&self) -> f64 {
        2.0 * self.radius.iter().sum::<f64>() / self.len() as f64
    }
}
