//! Theory: the continuum prediction of α (Eq. 4, Appendix B) and the Hébraud–Lequeux model with
//! drift b (Eq. 6 and the supplement section "Mean-field elasto-plastic model").
//!
//! * [`continuum`] — κ0, μ0, κ1, μ1 (Eq. B4), ν (Eq. B5), α1, α2, X (End Matter), α (Eq. 4) and
//!   its asymptotic expansion (Eqs. B6–B8).
//! * [`hebraud_lequeux`] — the closed-form stationary state of Eq. 6 and an independent
//!   time-dependent finite-volume solver.
//! * [`fit`] — log-log fits and local exponents.
//! * [`roots`] — bracketing root finder shared by the above.
//!
//! Equation numbers: main text Eqs. 1–7; End Matter Appendix B numbered as in the LaTeX source
//! (the counter is reset): B1 = `eq:moduli`, B2 = `eq:k,mu_Hertz`, B3 = `eq:K,G_wnl1`,
//! B4 = `eq:k0,mu0,k1,mu1`, B5 = `eq:nu_Hertz`, B6 = the expansion α ∼ α⁽⁰⁾Δφ⁻² + α⁽¹⁾Δφ⁻³ᐟ²,
//! B7 = α⁽⁰⁾, B8 = α⁽¹⁾. The α1, α2, X expressions are unnumbered (`align*`).

pub mod continuum;
pub mod fit;
pub mod hebraud_lequeux;
pub mod roots;

pub use crate::error::TheoryError;

/// Result alias of the theory module.
pub type Result<T> = std::result::Result<T, TheoryError>;

/// Checks that `value` is finite and lies in the open interval (lo, hi) (`None` = unbounded).
pub(crate) fn check_open(
    name: &'static str,
    value: f64,
    lo: Option<f64>,
    hi: Option<f64>,
) -> Result<f64> {
    let ok = value.is_finite() && lo.is_none_or(|l| value > l) && hi.is_none_or(|h| value < h);
    checked(name, value, ok, || range_text(lo, hi, false, false))
}

/// Checks that `value` is finite and lies in [lo, hi) (`None` = unbounded above).
pub(crate) fn check_closed_lo(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: Option<f64>,
) -> Result<f64> {
    let ok = value.is_finite() && value >= lo && hi.is_none_or(|h| value < h);
    checked(name, value, ok, || range_text(Some(lo), hi, true, false))
}

/// `value` when `ok`, else the error naming `name` and the allowed `range`.
fn checked(
    name: &'static str,
    value: f64,
    ok: bool,
    range: impl FnOnce() -> String,
) -> Result<f64> {
    if ok {
        Ok(value)
    } else {
        Err(TheoryError::invalid(name, value, range()))
    }
}

/// Checks that `value` is finite.
pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TheoryError::invalid(name, value, "a finite number"))
    }
}

fn range_text(lo: Option<f64>, hi: Option<f64>, lo_closed: bool, hi_closed: bool) -> String {
    let l = match lo {
        Some(l) => format!("{}{l}", if lo_closed { "[" } else { "(" }),
        None => "(-inf".to_string(),
    };
    let h = match hi {
        Some(h) => format!("{h}{}", if hi_closed { "]" } else { ")" }),
        None => "inf)".to_string(),
    };
    format!("finite and in {l}, {h}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_checks_name_parameter_and_range() {
        let e = check_open("rho", 1.0, Some(1.0), None).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("`rho`") && msg.contains("(1, inf)"), "{msg}");
        assert!(check_open("x", f64::NAN, None, None).is_err());
        assert!(check_open("x", f64::INFINITY, None, None).is_err());
        assert!(check_closed_lo("b", 0.0, 0.0, Some(1.0)).is_ok());
        assert!(check_closed_lo("b", 1.0, 0.0, Some(1.0)).is_err());
        assert!(check_finite("y", -3.0).is_ok());
    }
}
