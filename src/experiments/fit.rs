//! Least-squares fits with standard errors.

use crate::{IsojamError, Result};
use serde::Serialize;

/// A straight line `y = intercept + slope·x` fitted by ordinary least squares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LineFit {
    pub slope: f64,
    pub intercept: f64,
    /// Standard error of the slope, `s / sqrt(Σ(x − x̄)²)` with `s² = RSS/(n − 2)`.
    pub slope_se: f64,
    /// Standard error of the intercept.
    pub intercept_se: f64,
    /// Number of points.
    pub n: usize,
}

/// OLS line through `(x, y)`; needs ≥ 3 finite points with distinct `x`.
pub fn fit_line(x: &[f64], y: &[f64]) -> Result<LineFit> {
    if x.len() != y.len() || x.len() < 3 {
        return Err(IsojamError::invalid(
            "points",
            x.len().min(y.len()),
            ">= 3 paired points",
        ));
    }
    if x.iter().chain(y).any(|v| !v.is_finite()) {
        return Err(IsojamError::NonFinite {
            what: "fit data".into(),
        });
    }
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return Err(IsojamError::invalid(
            "x",
            "all equal",
            "at least two distinct values",
        ));
    }
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let rss: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    let s2 = rss / (n - 2.0);
    Ok(LineFit {
        slope,
        intercept,
        slope_se: (s2 / sxx).sqrt(),
        intercept_se: (s2 * (1.0 / n + mx * mx / sxx)).sqrt(),
        n: x.len(),
    })
}

/// A power law `y = prefactor · x^exponent` fitted as a line in log–log.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLawFit {
    pub exponent: f64,
    pub exponent_se: f64,
    pub prefactor: f64,
    /// Relative standard error of the prefactor (that of its logarithm).
    pub prefactor_rel_se: f64,
}

/// Fits `y = A x^a` on positive data.
pub fn fit_power_law(x: &[f64], y: &[f64]) -> Result<PowerLawFit> {
    if x.iter().chain(y).any(|v| v.is_nan() || *v <= 0.0) {
        return Err(IsojamError::invalid(
            "data",
            "a non-positive value",
            "all > 0 for a log-log fit",
        ));
    }
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let l = fit_line(&lx, &ly)?;
    Ok(PowerLawFit {
        exponent: l.slope,
        exponent_se: l.slope_se,
        prefactor: l.intercept.exp(),
        prefactor_rel_se: l.intercept_se,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_known_power_law_and_its_error_scale() {
        let x: Vec<f64> = (1..=20).map(|i| 1e-3 * 1.3f64.powi(i)).collect();
        let exact: Vec<f64> = x.iter().map(|v| 0.27 * v.powf(1.5)).collect();
        let f = fit_power_law(&x, &exact).unwrap();
        assert!((f.exponent - 1.5).abs() < 1e-12 && (f.prefactor - 0.27).abs() < 1e-12);
        assert!(f.exponent_se < 1e-10);
        // ±1 % deterministic alternating noise: the slope error must be nonzero and small
        let noisy: Vec<f64> = exact
            .iter()
            .enumerate()
            .map(|(i, v)| v * if i % 2 == 0 { 1.01 } else { 0.99 })
            .collect();
        let g = fit_power_law(&x, &noisy).unwrap();
        assert!((g.exponent - 1.5).abs() < 3.0 * g.exponent_se + 1e-6 && g.exponent_se > 0.0);
    }

    #[test]
    fn too_few_points_is_an_error() {
        assert!(fit_line(&[1.0, 2.0], &[1.0, 2.0]).is_err());
        assert!(fit_power_law(&[1.0, 2.0, 3.0], &[1.0, -2.0, 3.0]).is_err());
    }
}
