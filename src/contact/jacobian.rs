//! The Jacobian `∂F/∂x` of the contact and wall forces (the negative Hessian of the elastic
//! energy), in 2×2 blocks: one per candidate pair and one per disk.
//!
//! Disk–disk contact (i, j), `d = x_j − x_i`, `r = |d|`, `n = d/r`, `δ = r_i + r_j − r`, force on
//! j `F(δ) n` (on i `−F(δ) n`, [`super::assembly`]):
//!
//! `K_ij = ∂F_j/∂x_j = −F'(δ) n nᵀ + (F(δ)/r)(I − n nᵀ)`,
//!
//! so `∂F_j/∂x_i = ∂F_i/∂x_j = −K_ij` and `∂F_i/∂x_i = Σ_j K_ij` (`F' = 1.5 sqrt(R_eff δ)` for
//! Hertz, `1` harmonic: [`super::ContactLaw::stiffness`]). A pair out of contact has `K = 0`.
//! Wall contact, `ρ = |x_i|`, `ρ̂ = x_i/ρ`, `δ = ρ + r_i − r_a`, force `−F(δ) ρ̂`:
//!
//! `∂F_i/∂x_i += −F'(δ) ρ̂ ρ̂ᵀ − (F(δ)/ρ)(I − ρ̂ ρ̂ᵀ)`.

use super::assembly::ForceField;
use crate::geometry::{Candidates, Disks, Vec2};

/// A 2×2 block of a Jacobian.
pub type Mat2 = nalgebra::Matrix2<f64>;

/// The contact and wall Jacobian of one state in blocks.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BlockJacobian {
    /// `∂F_i/∂x_i` by disk.
    pub diag: Vec<Mat2>,
    /// `K_ij` of each candidate pair, in candidate order (the off-diagonal blocks are `−K_ij`).
    pub pair: Vec<Mat2>,
}

impl ForceField {
    /// Overwrites `out` with the Jacobian of [`ForceField::compute`]'s forces at the current
    /// positions over the candidates `near` (every touching pair and wall contact among them).
    pub fn jacobian(&self, disks: &Disks, near: &Candidates, out: &mut BlockJacobian) {
        let n = disks.len();
        out.diag.clear();
        out.diag.resize(n, Mat2::zeros());
        out.pair.clear();
        out.pair.reserve(near.pairs.len());
        let (pos, radius) = (&disks.pos, &disks.radius);
        for &(i, j) in &near.pairs {
            let (i, j) = (i as usize, j as usize);
            let d = pos[j] - pos[i];
            let sum_r = radius[i] + radius[j];
            let r = d.norm();
            let k = if r < sum_r && r > 0.0 {
                let delta = sum_r - r;
                let reff = radius[i] * radius[j] / sum_r;
                block(
                    d / r,
                    -self.law.stiffness(delta, reff),
                    self.law.force(delta, reff) / r,
                )
            } else {
                Mat2::zeros()
            };
            out.diag[i] += k;
            out.diag[j] += k;
            out.pair.push(k);
        }
        for &i in &near.wall {
            let i = i as usize;
            if let Some((delta, rho_hat)) = self.arena.wall_overlap(pos[i], radius[i]) {
                let reff = self.arena.wall_reff(radius[i]);
                let rho = pos[i].norm();
                out.diag[i] += block(
                    rho_hat,
                    -self.law.stiffness(delta, reff),
                    -self.law.force(delta, reff) / rho,
                );
            }
        }
    }
}

/// `a n nᵀ + b (I − n nᵀ)` for a unit vector `n`.
#[inline]
fn block(n: Vec2, a: f64, b: f64) -> Mat2 {
    let nn = n * n.transpose();
    nn * a + (Mat2::identity() - nn) * b
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Law;
    use crate::geometry::{brute_force_candidates, Arena, WallCurvature};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rstest::rstest;

    /// A dense random state of 60 bidisperse disks in an arena whose wall they press on.
    fn state(seed: u64) -> (Disks, ForceField) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let ra = 4.0;
        let mut pos = Vec::new();
        while pos.len() < 60 {
            let p = Vec2::new(
                rng.random::<f64>() * 2.0 - 1.0,
                rng.random::<f64>() * 2.0 - 1.0,
            );
            if p.norm() < 1.0 {
                pos.push(p * (ra - 0.3));
            }
        }
        let radius = (0..60)
            .map(|i| if i % 2 == 0 { 5.0 / 12.0 } else { 7.0 / 12.0 })
            .collect();
        let disks = Disks::new(pos, radius).unwrap();
        let field = |law| ForceField {
            law,
            arena: Arena::new(ra, WallCurvature::Lammps).unwrap(),
        };
        (
            disks,
            field(if seed.is_multiple_of(2) {
                Law::Hertz
            } else {
                Law::Harmonic
            }),
        )
    }

    /// Every entry of the block Jacobian against central differences of the forces, step
    /// h = 1e-6 D: the truncation error is O(h² F''') ≈ 1e-12 and the rounding error
    /// O(ε F/h) ≈ 1e-10 at forces of order 1, so 1e-7 × max(1, |entry|) (the random state has
    /// near-coincident disks with entries up to ≈ 100) is far above both and far below any
    /// wrong term (a missing tangential term F/r is ≥ 1e-3 at these overlaps).
    #[rstest]
    fn jacobian_is_the_derivative_of_the_forces(#[values(1, 2, 3, 4)] seed: u64) {
        let (disks, field) = state(seed);
        let near = brute_force_candidates(&disks, 0.1);
        let mut jac = BlockJacobian::default();
        field.jacobian(&disks, &near, &mut jac);
        let n = disks.len();
        let forces = |d: &Disks| {
            let mut f = vec![Vec2::zeros(); n];
            field.compute(d, &near, &mut f);
            f
        };
        // the dense Jacobian from the blocks
        let mut dense = nalgebra::DMatrix::<f64>::zeros(2 * n, 2 * n);
        let mut put = |bi: usize, bj: usize, m: Mat2| {
            for a in 0..2 {
                for c in 0..2 {
                    dense[(2 * bi + a, 2 * bj + c)] += m[(a, c)];
                }
            }
        };
        for (i, m) in jac.diag.iter().enumerate() {
            put(i, i, *m);
        }
        for (&(i, j), k) in near.pairs.iter().zip(&jac.pair) {
            put(i as usize, j as usize, -k);
            put(j as usize, i as usize, -k);
        }
        let h = 1e-6;
        let (mut contacts, mut largest) = (0, 0.0f64);
        for col in 0..2 * n {
            let mut plus = disks.clone();
            plus.pos[col / 2][col % 2] += h;
            let mut minus = disks.clone();
            minus.pos[col / 2][col % 2] -= h;
            let (fp, fm) = (forces(&plus), forces(&minus));
            for row in 0..2 * n {
                let fd = (fp[row / 2][row % 2] - fm[row / 2][row % 2]) / (2.0 * h);
                let err = (fd - dense[(row, col)]).abs();
                assert!(
                    err < 1e-7 * dense[(row, col)].abs().max(1.0),
                    "entry ({row}, {col}): {} vs {fd}",
                    dense[(row, col)]
                );
                largest = largest.max(fd.abs());
                contacts += usize::from(row != col && fd != 0.0);
            }
        }
        assert!(contacts > 100 && largest > 0.05, "a state with contacts");
        let walls = (0..n)
            .filter(|&i| {
                field
                    .arena
                    .wall_overlap(disks.pos[i], disks.radius[i])
                    .is_some()
            })
            .count();
        assert!(walls > 0, "a state pressing on the wall");
    }
}
