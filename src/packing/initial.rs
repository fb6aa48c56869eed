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
/// centre uniform in the disk of radius `r_a − r_i`. The disks are then numbered along a
/// serpentine through cells of side 1.5 D ([`spatial_order`]), so that disks near in space
/// are near in memory: the force loop reads and writes neighbours' slots together, and
/// threads summing different cell rows do not share cache lines.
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
    let pos: Vec<Vec2> = radius
        .iter()
        .map(|&r| {
            let rho = (arena.radius - r) * rng.random::<f64>().sqrt();
            let th = std::f64::consts::TAU * rng.random::<f64>();
            Vec2::new(rho * th.cos(), rho * th.sin())
        })
        .collect();
    let order = spatial_order(&pos, arena.radius, 1.5);
    Ok((
        Disks::new(
            order.iter().map(|&i| pos[i]).collect(),
            order.iter().map(|&i| radius[i]).collect(),
        )?,
        arena,
    ))
}

/// The disks' indices along a serpentine through square cells of side `cell` covering the
/// arena of radius `r_a`: row by row in y, alternately left to right and right to left, in
/// index order within a cell.
pub fn spatial_order(pos: &[Vec2], r_a: f64, cell: f64) -> Vec<usize> {
    let side = ((2.0 * r_a / cell).ceil() as usize).max(1);
    let key = |p: &Vec2| {
        let c = |v: f64| (((v + r_a) / cell).floor().max(0.0) as usize).min(side - 1);
        let (cx, cy) = (c(p.x), c(p.y));
        cy * side + if cy % 2 == 0 { cx } else { side - 1 - cx }
    };
    let mut order: Vec<usize> = (0..pos.len()).collect();
    order.sort_by_key(|&i| key(&pos[i]));
    order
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
