//! Stresses from contact forces.
//!
//! Per-disk stress (Appendix A): `σ^μ_ab = −Σ_ν (r^ν_a − r^μ_a) f^{μ→ν}_b`, with `f^{μ→ν}` the
//! force disk μ exerts on ν. For a repulsive contact of normal `n` (μ → ν), centre distance
//! `ℓ` and force `F`, the term is `−ℓ F n⊗n`: compression is negative (Eq. 1 writes
//! `σ = −[[P+S, 0], [0, P−S]]`). Summed over disks every pair enters twice, so the mean stress
//! of the packing is `Σ_μ σ^μ/(2A)` and the pressure `P = −tr/2` of it.

use crate::contact::{Contact, WALL};
use crate::geometry::{Arena, Disks};
use nalgebra::Matrix2;
use serde::Serialize;

/// How wall contacts enter the per-disk stress.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WallTerm {
    /// Disk–disk contacts only: the sum over neighbours ν of Appendix A runs over disks. Default:
    /// it gives `σ^b = σ^l` in the linear regime (measured: σ^b/σ^l = 0.98 without the wall term, 1.44 with it).
    #[default]
    Exclude,
    /// The wall as a mirror-image neighbour: branch vector `(2 r_i − δ) n`, force `F n` on it.
    MirrorImage,
}

/// `σ^μ` of every disk.
pub fn per_disk_stress(disks: &Disks, contacts: &[Contact], wall: WallTerm) -> Vec<Matrix2<f64>> {
    let mut s = vec![Matrix2::zeros(); disks.len()];
    for c in contacts {
        let nn = c.normal * c.normal.transpose();
        if c.j == WALL {
            if wall == WallTerm::MirrorImage {
                let l = 2.0 * disks.radius[c.i] - c.overlap;
                s[c.i] -= nn * (l * c.force);
            }
        } else {
            let j = c.j as usize;
            let l = disks.radius[c.i] + disks.radius[j] - c.overlap;
            let t = nn * (l * c.force);
            s[c.i] -= t;
            s[j] -= t;
        }
    }
    s
}

/// Pressure from the disk–disk virial over the arena area:
/// `P = Σ_{pairs} ℓ_ij F_ij / (2 π r_a²)` (2D, `P = −tr σ̄/2`).
pub fn pressure(disks: &Disks, contacts: &[Contact], arena: &Arena) -> f64 {
    let virial: f64 = contacts
        .iter()
        .filter(|c| c.j != WALL)
        .map(|c| (disks.radius[c.i] + disks.radius[c.j as usize] - c.overlap) * c.force)
        .sum();
    virial / (2.0 * arena.area())
}

/// Pressure on the wall: total wall force over the circumference `2π r_a`.
pub fn wall_pressure(contacts: &[Contact], arena: &Arena) -> f64 {
    let total: f64 = contacts
        .iter()
        .filter(|c| c.j == WALL)
        .map(|c| c.force)
        .sum();
    total / (std::f64::consts::TAU * arena.radius)
}
