//! The paper's claims (`reference/paper_claims.toml`, embedded) and how a measurement is
//! judged against one.
//!
//! The rule (README, "Reading a verdict"), with `m ± σ` the measurement, `p` the paper's value
//! and `tol` the claim's tolerance (fixed from the paper's stated precision before measuring):
//! * *not reproduced*: the paper's value lies outside the measured 95 % interval widened by
//!   the tolerance, `|m − p| > tol + 2σ`;
//! * *reproduced*: `|m − p| ≤ tol + 2σ` **and** the measurement is decisive, `2σ ≤ tol` (it
//!   would have rejected a value a few tolerances away);
//! * *inconclusive*: anything else (close but too imprecise), or no honest measurement.
//!
//! A bound (`comparison = "at_most"`: the paper says `m ≤ p`; `"below"`: `m < p`; `"above"`:
//! `m > p`) holds when the whole interval `m ± 2σ` lies on the paper's side of `p`, fails when
//! the whole interval lies on the other side, and is inconclusive when it straddles `p`.
//!
//! A claim of kind *formula* evaluates the paper's own formula (it can only test arithmetic or
//! rounding); its verdicts read "formula agrees" / "formula disagrees" and are counted apart
//! from the reproductions.

use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// The claims file shipped with the binary.
pub const CLAIMS_TOML: &str = include_str!("../../reference/paper_claims.toml");

/// What a claim tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClaimKind {
    /// A value measured here by simulation or an independent numerical method.
    Reproduction,
    /// The paper's own formula evaluated here: a check of arithmetic and rounding.
    Formula,
}

impl ClaimKind {
    /// Name in `claims.csv`.
    pub fn name(self) -> &'static str {
        match self {
            ClaimKind::Reproduction => "reproduction",
            ClaimKind::Formula => "formula",
        }
    }
}

/// How the measurement is compared with the paper's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Comparison {
    /// `|m − p|` against the tolerance.
    #[default]
    Value,
    /// The paper says `m ≤ p`.
    AtMost,
    /// The paper says `m < p`.
    Below,
    /// The paper says `m > p`.
    Above,
}

/// One quantitative claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    pub id: String,
    pub source: String,
    pub wording: String,
    pub paper_value: f64,
    /// Relative unless `absolute`.
    pub tolerance: f64,
    #[serde(default)]
    pub absolute: bool,
    pub kind: ClaimKind,
    #[serde(default)]
    pub comparison: Comparison,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ClaimsFile {
    version: u32,
    claim: Vec<Claim>,
}

/// Parses a claims file.
pub fn parse_claims(text: &str) -> Result<Vec<Claim>> {
    let f: ClaimsFile = toml::from_str(text).map_err(|e| IsojamError::BadInput {
        path: "paper_claims.toml".into(),
        message: e.to_string(),
    })?;
    if f.version != 2 {
        return Err(IsojamError::invalid("version", f.version, "2"));
    }
    Ok(f.claim)
}

/// A measured value with its standard uncertainty and where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    pub value: f64,
    pub uncertainty: f64,
    pub evidence: String,
}

/// The verdict on a claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Verdict {
    Reproduced,
    NotReproduced,
    /// No decisive or no honest measurement; the reason.
    Inconclusive(String),
}

impl Verdict {
    /// Label used in reports for a claim of `kind`.
    pub fn label(&self, kind: ClaimKind) -> &'static str {
        match (self, kind) {
            (Verdict::Reproduced, ClaimKind::Reproduction) => "reproduced",
            (Verdict::NotReproduced, ClaimKind::Reproduction) => "not reproduced",
            (Verdict::Reproduced, ClaimKind::Formula) => "formula agrees",
            (Verdict::NotReproduced, ClaimKind::Formula) => "formula disagrees",
            (Verdict::Inconclusive(_), _) => "inconclusive",
        }
    }
}

impl Claim {
    /// The tolerance in the claim's units.
    pub fn absolute_tolerance(&self) -> f64 {
        if self.absolute {
            self.tolerance
        } else {
            self.tolerance * self.paper_value.abs()
        }
    }

    /// Judges a measurement by the rule of the module documentation.
    pub fn judge(&self, m: &Measured) -> Verdict {
        if !(m.value.is_finite() && m.uncertainty.is_finite() && m.uncertainty >= 0.0) {
            return Verdict::Inconclusive(format!(
                "the measurement is not finite: {} ± {}",
                m.value, m.uncertainty
            ));
        }
        let slack = 2.0 * m.uncertainty;
        let interval = super::rounding::pm(m.value, m.uncertainty);
        match self.comparison {
            Comparison::AtMost | Comparison::Below | Comparison::Above => {
                let holds = |v: f64| match self.comparison {
                    Comparison::AtMost => v <= self.paper_value,
                    Comparison::Below => v < self.paper_value,
                    _ => v > self.paper_value,
                };
                match (holds(m.value - slack), holds(m.value + slack)) {
                    (true, true) => Verdict::Reproduced,
                    (false, false) => Verdict::NotReproduced,
                    _ => Verdict::Inconclusive(format!(
                        "the 95 % interval of {interval} straddles the bound {}",
                        self.paper_value
                    )),
                }
            }
            Comparison::Value => {
                let tol = self.absolute_tolerance();
                if (m.value - self.paper_value).abs() > tol + slack {
                    Verdict::NotReproduced
                } else if slack <= tol {
                    Verdict::Reproduced
                } else {
                    Verdict::Inconclusive(format!(
                        "not decisive: 2σ = {slack:.2e} exceeds the tolerance {tol:.2e} ({interval})"
                    ))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rstest::rstest;

    fn claim(comparison: Comparison) -> Claim {
        Claim {
            id: "t".into(),
            source: "test".into(),
            wording: "test".into(),
            paper_value: 100.0,
            tolerance: 0.1,
            absolute: false,
            kind: ClaimKind::Reproduction,
            comparison,
        }
    }

    fn m(value: f64, uncertainty: f64) -> Measured {
        Measured {
            value,
            uncertainty,
            evidence: String::new(),
        }
    }

    /// The table of the verdicts issue: tolerance 10 (10 % of 100).
    #[rstest]
    #[case::precise_and_close(105.0, 2.0, "reproduced")]
    #[case::precise_at_the_edge(114.0, 2.0, "reproduced")]
    #[case::precise_and_far(130.0, 2.0, "not reproduced")]
    #[case::imprecise_and_close(105.0, 20.0, "inconclusive")]
    #[case::imprecise_but_far_beyond(300.0, 20.0, "not reproduced")]
    #[case::zero_uncertainty_close(100.0, 0.0, "reproduced")]
    #[case::not_finite(f64::NAN, 1.0, "inconclusive")]
    fn value_claims(#[case] value: f64, #[case] sigma: f64, #[case] verdict: &str) {
        let v = claim(Comparison::Value).judge(&m(value, sigma));
        assert_eq!(v.label(ClaimKind::Reproduction), verdict, "{v:?}");
    }

    #[rstest]
    #[case::well_below(50.0, 10.0, "reproduced", "not reproduced")]
    #[case::straddling(95.0, 10.0, "inconclusive", "inconclusive")]
    #[case::well_above(150.0, 10.0, "not reproduced", "reproduced")]
    fn bound_claims(
        #[case] value: f64,
        #[case] sigma: f64,
        #[case] upper: &str,
        #[case] lower: &str,
    ) {
        for (c, verdict) in [
            (Comparison::AtMost, upper),
            (Comparison::Below, upper),
            (Comparison::Above, lower),
        ] {
            let v = claim(c).judge(&m(value, sigma));
            assert_eq!(v.label(ClaimKind::Reproduction), verdict, "{c:?}: {v:?}");
        }
    }

    #[test]
    fn formula_verdicts_have_their_own_labels() {
        assert_eq!(
            Verdict::Reproduced.label(ClaimKind::Formula),
            "formula agrees"
        );
        assert_eq!(
            Verdict::NotReproduced.label(ClaimKind::Formula),
            "formula disagrees"
        );
    }

    #[test]
    fn shipped_claims_parse_with_unique_ids() {
        let claims = parse_claims(CLAIMS_TOML).unwrap();
        let mut ids: Vec<&str> = claims.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        let n = ids.len();
        ids.dedup();
        assert_eq!(ids.len(), n, "duplicate claim ids");
        assert!(claims.iter().all(|c| c.tolerance >= 0.0));
    }
}
