//! Coarse-grained local and boundary stresses of the ring experiment (Eqs. A2, A3) and their
//! decomposition into pressure and shear (Eq. 1).

use crate::geometry::Vec2;
use crate::units::MEAN_DIAMETER;
use nalgebra::{Matrix2, SymmetricEigen};
use serde::Serialize;
use std::f64::consts::TAU;

/// Local stress of Eq. A2: `σ^l_ij = −(2D/A_l) Σ_{μ∈I_l} f^μ_i r̂^μ_j`, `A_l = 2π r_in D`,
/// from the forces actually applied (`(disk, force)`) at positions `pos`.
pub fn local_stress(applied: &[(usize, Vec2)], pos: &[Vec2], r_in: f64) -> Matrix2<f64> {
    let area = TAU * r_in * MEAN_DIAMETER;
    let mut s = Matrix2::zeros();
    for &(i, f) in applied {
        let rhat = pos[i] / pos[i].norm();
        s -= f * rhat.transpose();
    }
    s * (2.0 * MEAN_DIAMETER / area)
}

/// Boundary stress of Eq. A3 measured on the shell of radius `r_shell` (`r_out` in the paper,
/// an intermediate `r_res` in Fig. S8):
/// `σ^b_ij = (2/A_b)(r_shell²/r_in²) Σ_k Σ_{μ∈I_b} (σ^μ_ik − σ^{μ,init}_ik) r̂^μ_k r̂^μ_j`,
/// `A_b = 2π r_shell D`, `I_b` the disks with centres in `[r_shell − D/2, r_shell + D/2]` at
/// positions `pos`. Returns the tensor and the number of disks in the shell.
pub fn boundary_stress(
    sigma: &[Matrix2<f64>],
    sigma_init: &[Matrix2<f64>],
    pos: &[Vec2],
    r_shell: f64,
    r_in: f64,
) -> (Matrix2<f64>, usize) {
    let area = TAU * r_shell * MEAN_DIAMETER;
    let mut s = Matrix2::zeros();
    let mut n = 0;
    for (i, x) in pos.iter().enumerate() {
        let rho = x.norm();
        if (rho - r_shell).abs() <= 0.5 * MEAN_DIAMETER {
            let rhat = x / rho;
            s += (sigma[i] - sigma_init[i]) * rhat * rhat.transpose();
            n += 1;
        }
    }
    (s * (2.0 / area * (r_shell * r_shell) / (r_in * r_in)), n)
}

/// The eigenbasis of (the symmetric part of) `sigma_l`, as the columns `(e1, e2)` of a
/// rotation: `e1` is the eigenvector closest to the dipole's axis `axis` (rad; the x axis for
/// Eq. A1 as written), so that a dipolar forcing `f2 > 0` along any axis gives `S_l > 0`
/// (Eq. 1 with `S_l ≈ (D N_l/A_l) f2`) and a sign flip of f2 is a sign flip of S_l.
pub fn eigenbasis(sigma_l: &Matrix2<f64>, axis: f64) -> Matrix2<f64> {
    let sym = (sigma_l + sigma_l.transpose()) * 0.5;
    let eig = SymmetricEigen::new(sym);
    let (a, b) = (eig.eigenvectors.column(0), eig.eigenvectors.column(1));
    let (s, c) = axis.sin_cos();
    let along = |v: Vec2| v.x * c + v.y * s;
    let (a, b) = (Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]));
    let mut e1 = if along(a).abs() >= along(b).abs() {
        a
    } else {
        b
    };
    if along(e1) < 0.0 {
        e1 = -e1;
    }
    let e2 = Vec2::new(-e1.y, e1.x);
    Matrix2::from_columns(&[e1, e2])
}

/// Eq. 1 in a basis: `σ = −[[P + S, ·], [·, P − S]]`, with the off-diagonal weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PressureShear {
    /// `P = −(σ11 + σ22)/2`.
    pub p: f64,
    /// `S = −(σ11 − σ22)/2`.
    pub s: f64,
    /// `(|σ12| + |σ21|)/(|σ11| + |σ22|)` (0 for a zero tensor): the paper's "off-diagonal
    /// components relative to the diagonal ones".
    pub offdiag_ratio: f64,
    /// The signed off-diagonal part `Q = −(σ12 + σ21)/2` (its disorder average vanishes by
    /// symmetry, main text after Eq. 1).
    pub q: f64,
}

/// Decomposes `sigma` in the orthonormal `basis` (columns e1, e2).
pub fn decompose(sigma: &Matrix2<f64>, basis: &Matrix2<f64>) -> PressureShear {
    let t = basis.transpose() * sigma * basis;
    let diag = t[(0, 0)].abs() + t[(1, 1)].abs();
    PressureShear {
        p: -(t[(0, 0)] + t[(1, 1)]) / 2.0,
        s: -(t[(0, 0)] - t[(1, 1)]) / 2.0,
        offdiag_ratio: if diag > 0.0 {
            (t[(0, 1)].abs() + t[(1, 0)].abs()) / diag
        } else {
            0.0
        },
        q: -(t[(0, 1)] + t[(1, 0)]) / 2.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ring of N_l disks at evenly spread angles under Eq. A1:
    /// `σ^l = −(2D/A_l) Σ (f0 + 2 f2 cos 2θ) r̂ r̂ᵀ` sums to `P_l = (D N_l/A_l) f0` and
    /// `S_l = (D N_l/A_l) f2` exactly (outward forcing is a positive, dilational P_l).
    #[test]
    fn local_stress_of_an_even_ring_is_analytic() {
        let (r_in, n, f0, f2) = (5.0, 64usize, 1e-4, 3e-4);
        let pos: Vec<Vec2> = (0..n)
            .map(|k| {
                let t = TAU * k as f64 / n as f64 + 0.1;
                Vec2::new(r_in * t.cos(), r_in * t.sin())
            })
            .collect();
        let applied: Vec<(usize, Vec2)> = pos
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let c2 = (x.x * x.x - x.y * x.y) / x.norm_squared();
                (i, x / x.norm() * (f0 + 2.0 * f2 * c2))
            })
            .collect();
        let s = local_stress(&applied, &pos, r_in);
        let basis = eigenbasis(&s, 0.0);
        let ps = decompose(&s, &basis);
        let dn_a = MEAN_DIAMETER * n as f64 / (TAU * r_in * MEAN_DIAMETER);
        assert!((ps.p - dn_a * f0).abs() < 1e-15, "{ps:?}");
        assert!((ps.s - dn_a * f2).abs() < 1e-15, "{ps:?}");
        assert!(ps.offdiag_ratio < 1e-10);
    }
}
