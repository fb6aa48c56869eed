//! The coefficients of the numerical differentiation formulas (NDF, orders 1–5; Shampine &
//! Reichelt 1997, "The MATLAB ODE suite", as in `ode15s` and scipy's `BDF`) in the
//! backward-difference form: the state is the array `D` of the modified divided differences
//! `D^k y_n`, `k = 0 … order + 2`, at a constant step `h`.
//!
//! With `γ_k = Σ_{j ≤ k} 1/j` and the NDF's `κ_k`, the implicit step of order `q` solves
//! `y_{n+1} − y_pred − (h/α_q)(F(y_{n+1}) − ψ)`… in the form `(I − c J) Δ = c F(y) − ψ − d`
//! with `c = h/α_q`, `α_q = (1 − κ_q) γ_q`, `ψ = Σ_{k=1}^{q} γ_k D^k/α_q`, `y_pred = Σ_{k≤q} D^k`,
//! and its local error is `(κ_q γ_q + 1/(q + 1)) d`, `d = y_{n+1} − y_pred`.

use crate::geometry::Vec2;

/// Highest order.
pub(super) const MAX_ORDER: usize = 5;

/// The NDF's `κ_q` (order 0 unused, order 5 plain BDF).
const KAPPA: [f64; MAX_ORDER + 1] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0];

/// `γ_q = Σ_{j=1}^{q} 1/j`.
pub(super) fn gamma(q: usize) -> f64 {
    (1..=q).map(|j| 1.0 / j as f64).sum()
}

/// `α_q = (1 − κ_q) γ_q`.
pub(super) fn alpha(q: usize) -> f64 {
    (1.0 - KAPPA[q]) * gamma(q)
}

/// The local error constant `κ_q γ_q + 1/(q + 1)` (orders 1 … [`MAX_ORDER`]).
pub(super) fn error_const(q: usize) -> f64 {
    KAPPA[q] * gamma(q) + 1.0 / (q + 1) as f64
}

/// The matrix `R(q, factor)` that maps the differences of step `h` to those of step
/// `factor h`: `R_ij = Π_{k=1}^{i} (k − 1 − factor j)/k` for `j ≥ 1`, `R_i0 = [i = 0]` (row 0
/// all ones).
fn compute_r(q: usize, factor: f64) -> Vec<Vec<f64>> {
    let entry = |i: usize, j: usize| -> f64 {
        (1..=i)
            .map(|k| (k as f64 - 1.0 - factor * j as f64) / k as f64)
            .product()
    };
    (0..=q)
        .map(|i| {
            (0..=q)
                .map(|j| {
                    if j == 0 {
                        f64::from(u8::from(i == 0))
                    } else {
                        entry(i, j)
                    }
                })
                .collect()
        })
        .collect()
}

/// Rescales the differences `d[0..=q]` from step `h` to step `factor h`:
/// `D ← (R(q, factor) R(q, 1))ᵀ D`.
pub(super) fn change_d(d: &mut [Vec<Vec2>], q: usize, factor: f64) {
    let r = compute_r(q, factor);
    let u = compute_r(q, 1.0);
    let ru: Vec<Vec<f64>> = r
        .iter()
        .map(|ri| {
            (0..=q)
                .map(|j| ri.iter().zip(&u).map(|(a, uk)| a * uk[j]).sum())
                .collect()
        })
        .collect();
    let old: Vec<Vec<Vec2>> = d[..=q].to_vec();
    for (i, row) in d.iter_mut().enumerate().take(q + 1) {
        for (c, v) in row.iter_mut().enumerate() {
            *v = (0..=q).map(|k| old[k][c] * ru[k][i]).sum();
        }
    }
}

/// The RMS norm `sqrt(Σ_c (x_c/s_c)² / (2N))` over every coordinate, with the scale
/// `s_c = atol + rtol |y_c|`.
pub(super) fn scaled_norm(x: &[Vec2], y: &[Vec2], rtol: f64, atol: f64) -> f64 {
    let mut sum = 0.0;
    for (v, p) in x.iter().zip(y) {
        for c in 0..2 {
            let s = atol + rtol * p[c].abs();
            let q = v[c] / s;
            sum += q * q;
        }
    }
    (sum / (2 * x.len()).max(1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constants of the NDF table (Shampine & Reichelt 1997, Table 1, and scipy's
    /// `error_const`): α_1 = 1.185, error constants 0.315 … 0.1667 to the table's digits.
    #[test]
    fn coefficients_are_the_ndf_table() {
        assert!((alpha(1) - 1.185).abs() < 1e-12);
        assert!((error_const(1) - (0.5 - 0.185)).abs() < 1e-12);
        assert!((error_const(5) - 1.0 / 6.0).abs() < 1e-12);
        assert!((gamma(3) - 11.0 / 6.0).abs() < 1e-15);
    }

    /// Rescaling the differences of a polynomial of degree ≤ q is exact: the differences of
    /// `y(t) = 1 + 2t + 3t²` at step h = 0.5, rescaled by 0.3, are those at step 0.15
    /// (backward differences at t = 0).
    #[test]
    fn change_d_rescales_polynomial_differences() {
        let y = |t: f64| 1.0 + 2.0 * t + 3.0 * t * t;
        let diffs = |h: f64| {
            let v = [y(0.0), y(-h), y(-2.0 * h)];
            vec![
                vec![Vec2::new(v[0], 0.0)],
                vec![Vec2::new(v[0] - v[1], 0.0)],
                vec![Vec2::new(v[0] - 2.0 * v[1] + v[2], 0.0)],
            ]
        };
        let mut d = diffs(0.5);
        change_d(&mut d, 2, 0.3);
        for (a, b) in d.iter().zip(diffs(0.15)) {
            assert!((a[0] - b[0]).norm() < 1e-13, "{a:?} vs {b:?}");
        }
    }
}
