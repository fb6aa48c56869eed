//! The paper's claims (`reference/paper_claims.toml`, embedded) and how a measurement is
//! judged against one.

use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// The claims file shipped with the binary.
pub const CLAIMS_TOML: &str = include_str!("../../reference/paper_claims.toml");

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
    /// `packing`, `theory`, `response`, `bound_above` (measured ≤ paper), `bound_below`
    /// (measured < paper).
    pub kind: String,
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
    if f.version != 1 {
        return Err(IsojamError::invalid("version", f.version, "1"));
    }
    Ok(f.claim)
}

/// A measured value with its standard uncertainty and where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// No honest measurement; the reason.
    Inconclusive(String),
}

impl Verdict {
    /// Label used in reports.
    pub fn label(&self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::Inconclusive(_) => "inconclusive",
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

    /// Judges a measurement: within `tolerance + 2 × uncertainty` of the paper's value (bounds:
    /// on the right side of it). A measurement too uncertain to test the claim is
    /// inconclusive rather than reproduced: a value whose 2 × uncertainty exceeds |paper
    /// value| (it cannot be told from zero), or a bound met only thanks to the allowance.
    pub fn judge(&self, m: &Measured) -> Verdict {
        if !(m.value.is_finite() && m.uncertainty.is_finite()) {
            return Verdict::Inconclusive("the measurement is not finite".into());
        }
        let slack = 2.0 * m.uncertainty;
        let too_uncertain = || {
            Verdict::Inconclusive(format!(
                "2 × uncertainty = {slack:.3e} is too large to test the claim: {:.3e} ± {:.3e}",
                m.value, m.uncertainty
            ))
        };
        let ok = match self.kind.as_str() {
            "bound_above" | "bound_below" => {
                let strict = if self.kind == "bound_above" {
                    m.value <= self.paper_value
                } else {
                    m.value < self.paper_value
                };
                if strict && m.value + slack >= self.paper_value && slack > 0.0 {
                    // within the allowance of the bound on both sides: cannot tell
                    return too_uncertain();
                }
                if !strict && m.value - slack < self.paper_value {
                    return too_uncertain();
                }
                strict
            }
            _ => {
                if self.paper_value != 0.0 && slack > self.paper_value.abs() {
                    return too_uncertain();
                }
                (m.value - self.paper_value).abs() <= self.absolute_tolerance() + slack
            }
        };
        if ok {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_claims_parse_and_judging_uses_tolerance_and_uncertainty() {
        let claims = parse_claims(CLAIMS_TOML).unwrap();
        assert!(claims.len() >= 15);
        let c = claims
            .iter()
            .find(|c| c.id == "packing.pressure_prefactor")
            .unwrap();
        let m = |v: f64, u: f64| Measured {
            value: v,
            uncertainty: u,
            evidence: String::new(),
        };
        assert_eq!(c.judge(&m(0.30, 0.0)), Verdict::Reproduced);
        assert_eq!(c.judge(&m(0.20, 0.0)), Verdict::NotReproduced);
        assert_eq!(c.judge(&m(0.20, 0.01)), Verdict::Reproduced);
        assert!(matches!(
            c.judge(&m(f64::NAN, 0.0)),
            Verdict::Inconclusive(_)
        ));
        // an estimate that cannot be told from zero tests nothing
        assert!(matches!(c.judge(&m(0.30, 0.2)), Verdict::Inconclusive(_)));
        let bound = claims
            .iter()
            .find(|c| c.id == "fig4b.alpha_decreases")
            .unwrap();
        assert_eq!(bound.judge(&m(0.5, 0.1)), Verdict::Reproduced);
        assert_eq!(bound.judge(&m(1.5, 0.1)), Verdict::NotReproduced);
        assert!(matches!(
            bound.judge(&m(0.9, 0.2)),
            Verdict::Inconclusive(_)
        ));
        assert!(matches!(
            bound.judge(&m(1.1, 0.2)),
            Verdict::Inconclusive(_)
        ));
    }
}
