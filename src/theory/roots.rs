//! A bracketing root finder (Brent's method) used by the continuum and Hébraud–Lequeux code.

use super::{Result, TheoryError};

/// Finds a root of `f` in the bracket [`lo`, `hi`] (with `f(lo)`, `f(hi)` of opposite signs or
/// zero) by Brent's method (inverse quadratic interpolation safeguarded by bisection).
///
/// Stops when the bracket is narrower than `xtol + rtol·|x|` or `f(x) == 0`. Returns
/// [`TheoryError::NoSolution`] if the bracket does not bracket a sign change,
/// [`TheoryError::NonFinite`] if `f` returns NaN, and [`TheoryError::NotConverged`] after
/// `max_iter` iterations.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    lo: f64,
    hi: f64,
    xtol: f64,
    rtol: f64,
    max_iter: usize,
) -> Result<f64> {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    if fa.is_nan() || fb.is_nan() {
        return Err(TheoryError::NonFinite {
            what: "root-finder bracket end".into(),
        });
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(TheoryError::NoSolution {
            detail: format!("[{lo:e}, {hi:e}] does not bracket a sign change ({fa:e}, {fb:e})"),
        });
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * (xtol + rtol * b.abs());
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if fb.is_nan() {
            return Err(TheoryError::NonFinite {
                what: format!("root-finder function at {b:e}"),
            });
        }
    }
    Err(TheoryError::NotConverged {
        what: "Brent root finder",
        iterations: max_iter,
        detail: format!("bracket [{b:e}, {c:e}]"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots_to_tolerance() {
        let r = brent(|x| x * x - 2.0, 0.0, 2.0, 0.0, 1e-15, 100).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
        let r = brent(|x| (x - 1e-3).powi(3), -1.0, 1.0, 1e-16, 0.0, 200).unwrap();
        assert!((r - 1e-3).abs() < 1e-5);
    }

    #[test]
    fn reports_missing_bracket_and_nan() {
        assert!(matches!(
            brent(|x| x * x + 1.0, -1.0, 1.0, 0.0, 1e-12, 50),
            Err(TheoryError::NoSolution { .. })
        ));
        assert!(matches!(
            brent(|_| f64::NAN, -1.0, 1.0, 0.0, 1e-12, 50),
            Err(TheoryError::NonFinite { .. })
        ));
        assert!(matches!(
            brent(|x| (x - 0.3f64).powi(3), 0.0, 1.0, 0.0, 0.0, 2),
            Err(TheoryError::NotConverged { .. })
        ));
    }
}
