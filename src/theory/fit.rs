//! Power-law fits on log-log data: least-squares slope and local (pointwise) exponents.

use super::{Result, TheoryError};
use serde::Serialize;

/// Least-squares fit ln y = ln c + n ln x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerFit {
    /// Exponent n.
    pub exponent: f64,
    /// Prefactor c.
    pub prefactor: f64,
    /// Standard error of n from the residuals (0 for two points).
    pub exponent_stderr: f64,
    /// Smallest x used.
    pub x_min: f64,
    /// Largest x used.
    pub x_max: f64,
    /// Number of points used.
    pub points: usize,
}

/// Fits y ∝ xⁿ by linear least squares on (ln x, ln y). Needs ≥ 2 points with x, y > 0 and
/// finite, and at least two distinct x.
pub fn fit_power_law(x: &[f64], y: &[f64]) -> Result<PowerFit> {
    if x.len() != y.len() {
        return Err(TheoryError::InvalidParameter {
            name: "y",
            value: format!("{} values", y.len()),
            allowed: format!("as many values as x ({})", x.len()),
        });
    }
    let pts: Vec<(f64, f64)> = x.iter().zip(y).map(|(&a, &b)| (a, b)).collect();
    if let Some(&(a, b)) = pts
        .iter()
        .find(|(a, b)| !(a.is_finite() && b.is_finite() && *a > 0.0 && *b > 0.0))
    {
        return Err(TheoryError::InvalidParameter {
            name: "data point",
            value: format!("({a}, {b})"),
            allowed: "finite x > 0 and y > 0".into(),
        });
    }
    let n = pts.len();
    if n < 2 {
        return Err(TheoryError::invalid("points", n as f64, "at least 2"));
    }
    let lx: Vec<f64> = pts.iter().map(|p| p.0.ln()).collect();
    let ly: Vec<f64> = pts.iter().map(|p| p.1.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n as f64;
    let my = ly.iter().sum::<f64>() / n as f64;
    let sxx: f64 = lx.iter().map(|v| (v - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return Err(TheoryError::NoSolution {
            detail: "all x are equal, no slope".into(),
        });
    }
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let icpt = my - slope * mx;
    let stderr = if n > 2 {
        let ssr: f64 = lx
            .iter()
            .zip(&ly)
            .map(|(a, b)| (b - icpt - slope * a).powi(2))
            .sum();
        (ssr / (n as f64 - 2.0) / sxx).sqrt()
    } else {
        0.0
    };
    Ok(PowerFit {
        exponent: slope,
        prefactor: icpt.exp(),
        exponent_stderr: stderr,
        x_min: pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
        x_max: pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
        points: n,
    })
}

/// Local exponents d ln y / d ln x between consecutive points, attributed to the geometric
/// mean of the two x. Returns (x_mid, exponent) pairs; needs positive finite data.
pub fn local_exponents(x: &[f64], y: &[f64]) -> Result<Vec<(f64, f64)>> {
    if x.len() != y.len() || x.len() < 2 {
        return Err(TheoryError::invalid(
            "points",
            x.len().min(y.len()) as f64,
            "at least 2, same length",
        ));
    }
    let mut out = Vec::with_capacity(x.len() - 1);
    for i in 0..x.len() - 1 {
        let (x0, x1, y0, y1) = (x[i], x[i + 1], y[i], y[i + 1]);
        if !(x0 > 0.0 && x1 > 0.0 && y0 > 0.0 && y1 > 0.0) || x0 == x1 {
            return Err(TheoryError::InvalidParameter {
                name: "data point",
                value: format!("({x0}, {y0}), ({x1}, {y1})"),
                allowed: "positive, finite, distinct x".into(),
            });
        }
        out.push(((x0 * x1).sqrt(), (y1 / y0).ln() / (x1 / x0).ln()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn recovers_exact_power_law() {
        let x: Vec<f64> = (1..20).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 * v.powf(0.37)).collect();
        let f = fit_power_law(&x, &y).unwrap();
        assert_relative_eq!(f.exponent, 0.37, max_relative = 1e-12);
        assert_relative_eq!(f.prefactor, 3.0, max_relative = 1e-12);
        assert!(f.exponent_stderr < 1e-12);
        for (_, e) in local_exponents(&x, &y).unwrap() {
            assert_relative_eq!(e, 0.37, max_relative = 1e-10);
        }
    }

    #[test]
    fn rejects_bad_data() {
        assert!(fit_power_law(&[1.0, 2.0], &[1.0, -1.0]).is_err());
        assert!(fit_power_law(&[1.0], &[1.0]).is_err());
        assert!(fit_power_law(&[1.0, 1.0], &[1.0, 2.0]).is_err());
        assert!(fit_power_law(&[1.0, 2.0], &[1.0]).is_err());
        assert!(local_exponents(&[1.0, 2.0], &[0.0, 1.0]).is_err());
    }
}
