//! Numbers as the report prints them: a value rounded to its uncertainty (two significant
//! digits of the uncertainty), or to a number of significant digits.

/// `value ± uncertainty` rounded to the uncertainty's first two significant digits
/// (`1290 ± 360`, `0.71 ± 0.12`, `3.9e-4 ± 4.1e-5`); a value without uncertainty to four.
pub fn pm(value: f64, uncertainty: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    // no uncertainty, or one below the value's own rounding: the value alone
    if !(uncertainty > 1e-9 * value.abs() && uncertainty.is_finite()) {
        return sig(value, 4);
    }
    let e = uncertainty.log10().floor() as i32 - 1;
    let big = value.abs().max(uncertainty);
    if !(1e-3..1e5).contains(&big) {
        let x = big.log10().floor() as i32;
        let digits = (x - e).max(1) as usize;
        return format!(
            "{:.*e} ± {:.1e}",
            digits.saturating_sub(1),
            value,
            uncertainty
        );
    }
    let decimals = (-e).max(0) as usize;
    let scale = 10f64.powi(e);
    let round = |v: f64| (v / scale).round() * scale;
    format!(
        "{:.*} ± {:.*}",
        decimals,
        round(value),
        decimals,
        round(uncertainty)
    )
}

/// `v` to `n` significant digits.
pub fn sig(v: f64, n: i32) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let x = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&x) {
        return format!("{:.*e}", (n - 1) as usize, v);
    }
    let decimals = (n - 1 - x).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use rstest::rstest;

    #[rstest]
    #[case(1288.3, 355.0, "1290 ± 360")]
    #[case(0.7123, 0.118, "0.71 ± 0.12")]
    #[case(3.87e-4, 4.1e-5, "3.9e-4 ± 4.1e-5")]
    #[case(4400.0, 0.0, "4400")]
    fn numbers_round_to_their_uncertainty(#[case] v: f64, #[case] u: f64, #[case] text: &str) {
        assert_eq!(pm(v, u), text);
    }
}
