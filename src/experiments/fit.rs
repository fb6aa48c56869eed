//! Linear least squares with standard errors, for the response fits of Eq. 2:
//! `P_b − P_l = γ S_l + α S_l²` (dipolar), `P_b − P_l = c P_l + β P_l²` (isotropic),
//! `S_b = (1 + B) S_l`.

use crate::{IsojamError, Result};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Coefficients of `y = Σ_k c_k x_k` and their standard errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeastSquares {
    /// Fitted coefficients, one per regressor.
    pub coef: Vec<f64>,
    /// Standard errors `sqrt(s² (XᵀX)⁻¹_kk)`, `s² = RSS/(n − k)`.
    pub stderr: Vec<f64>,
    /// Number of points.
    pub n: usize,
    /// Residual RMS.
    pub rms_residual: f64,
}

/// Fits `y` on the regressor columns (no intercept unless a column of ones is given). Needs
/// more points than regressors and a well-conditioned design.
pub fn least_squares(columns: &[Vec<f64>], y: &[f64]) -> Result<LeastSquares> {
    let k = columns.len();
    let n = y.len();
    if k == 0 || columns.iter().any(|c| c.len() != n) {
        return Err(IsojamError::invalid(
            "regressors",
            k,
            "columns as long as y",
        ));
    }
    if n <= k {
        return Err(IsojamError::invalid(
            "points",
            n,
            format!("more than the {k} fitted coefficients"),
        ));
    }
    if y.iter()
        .chain(columns.iter().flatten())
        .any(|v| !v.is_finite())
    {
        return Err(IsojamError::NonFinite {
            what: "least-squares data".into(),
        });
    }
    let x = DMatrix::from_fn(n, k, |i, j| columns[j][i]);
    let yv = DVector::from_column_slice(y);
    let xtx = x.transpose() * &x;
    let inv = xtx
        .clone()
        .try_inverse()
        .ok_or_else(|| IsojamError::NotConverged {
            what: "least squares".into(),
            detail: "singular design (regressors linearly dependent)".into(),
        })?;
    let coef = &inv * x.transpose() * &yv;
    let resid = &yv - &x * &coef;
    let rss = resid.norm_squared();
    let s2 = rss / (n - k) as f64;
    Ok(LeastSquares {
        coef: coef.iter().cloned().collect(),
        stderr: (0..k).map(|j| (s2 * inv[(j, j)]).sqrt()).collect(),
        n,
        rms_residual: (rss / n as f64).sqrt(),
    })
}

/// Mean and standard error of the mean, `SD/√n` with the `n − 1` variance (0 for a single
/// value).
pub fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, (var / n).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Synthetic data with known α, γ and a deterministic ±1 % noise: coefficients recovered
    /// within three standard errors, which are nonzero.
    #[test]
    fn recovers_known_coefficients() {
        let s: Vec<f64> = (-10..=10)
            .filter(|&i| i != 0)
            .map(|i| i as f64 * 1e-5)
            .collect();
        let (alpha, gamma) = (4400.0, 0.2);
        let y: Vec<f64> = s
            .iter()
            .enumerate()
            .map(|(i, x)| (gamma * x + alpha * x * x) * if i % 2 == 0 { 1.01 } else { 0.99 })
            .collect();
        let f = least_squares(&[s.clone(), s.iter().map(|x| x * x).collect()], &y).unwrap();
        assert!((f.coef[0] - gamma).abs() < 3.0 * f.stderr[0], "{f:?}");
        assert!((f.coef[1] - alpha).abs() < 3.0 * f.stderr[1], "{f:?}");
        assert!(f.stderr[1] > 0.0 && f.stderr[1] < 0.05 * alpha);
        let exact: Vec<f64> = s.iter().map(|x| gamma * x + alpha * x * x).collect();
        let g = least_squares(&[s.clone(), s.iter().map(|x| x * x).collect()], &exact).unwrap();
        assert!((g.coef[1] / alpha - 1.0).abs() < 1e-9);
    }

    #[test]
    fn too_few_points_and_singular_designs_are_errors() {
        assert!(least_squares(&[vec![1.0]], &[1.0]).is_err());
        let c = vec![1.0, 2.0, 3.0];
        assert!(least_squares(&[c.clone(), c.clone()], &[1.0, 2.0, 3.0]).is_err());
    }
}
