//! Seeded random initial states: 50:50 bidisperse disks with diameter ratio 1.4 and mean
//! diameter exactly 1, uniformly placed (overlaps allowed) inside a circular arena.

use crate::geometry::{Arena, Disks, Vec2, WallCurvature};
use crate::units::{large_radius, small_radius};
use crate::{IsojamError, Result};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Radii of `n` disks: `n/2` (rounded down) small then the rest large, rescaled so that the
/// mean diameter is exactly 1 also for odd `n`.
pub fn bidisperse_radii(n: usize) -> Vec<f64> {
    let n_small = n / 2;
    let mut r: Vec<f64> = (0..n)
        .map(|i| {
            if i < n_small {
                small_radius()
            } else {
                large_radius()
            }
        })
        .collect();
    let mean_d = 2.0 * r.iter().sum::<f64>() / n as f64;
    r.iter_mut().for_each(|x| *x /= mean_d);
    r
}

/// Random disks at area fraction `phi` in an arena sized to it: `r_a = sqrt(Σ r²/φ)`; each
/// centre uniform in the disk of radius `r_a − r_i`.
pub fn random_state(
    n: usize,
    phi: f64,
    wall: WallCurvature,
    rng: &mut ChaCha8Rng,
) -> Result<(Disks, Arena)> {
    if n < 2 {
        return Err(IsojamError::invalid("n", n, ">= 2"));
    }
    if !(phi > 0.0 && phi < 1.0) {
        return Err(IsojamError::invalid("phi", phi, "in (0, 1)"));
    }
    let radius = bidisperse_radii(n);
    let r2: f64 = radius.iter().map(|r| r * r).sum();
    let arena = Arena::new((r2 / phi).sqrt(), wall)?;
    let pos = radius
        .iter()
        .map(|&r| {
            let rho = (arena.radius - r) * rng.random::<f64>().sqrt();
            let th = std::f64::consts::TAU * rng.random::<f64>();
            Vec2::new(rho * th.cos(), rho * th.sin())
        })
        .collect();
    Ok((Disks::new(pos, radius)?, arena))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn odd_n_keeps_mean_diameter_one() {
        for n in [2, 3, 7, 700, 701] {
            let r = bidisperse_radii(n);
            let mean_d = 2.0 * r.iter().sum::<f64>() / n as f64;
            assert!((mean_d - 1.0).abs() < 1e-14, "n = {n}");
        }
    }

    #[test]
    fn random_state_lies_inside_the_arena() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let (d, a) = random_state(500, 0.8, WallCurvature::Lammps, &mut rng).unwrap();
        for (p, r) in d.pos.iter().zip(&d.radius) {
            assert!(p.norm() + r <= a.radius + 1e-12);
        }
    }
}
