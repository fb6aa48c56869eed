//! Judging: each claim measured on the run's data through its record ([`measure_claims`]),
//! the measurements judged under the claims' tests ([`judge_all`]), and the verdicts counted
//! ([`Tally`]).

use super::claim::{Claim, ClaimKind, Judgement, Measured, Verdict};
use super::record::measure;
use super::table::record;
use crate::audit::run::AuditData;
use serde::{Deserialize, Serialize};

/// One judged claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AuditRow {
    pub claim: Claim,
    pub measured: Option<Measured>,
    pub judgement: Judgement,
}

impl AuditRow {
    /// The verdict.
    pub fn verdict(&self) -> &Verdict {
        &self.judgement.verdict
    }

    /// The verdict's label for this claim's kind.
    pub fn label(&self) -> &'static str {
        self.verdict().label(self.claim.kind)
    }

    /// Projected CPU seconds of the packings that would decide it (inconclusive sampled and
    /// band claims), from this run's cost per packing.
    pub fn seconds_to_decide(&self) -> Option<f64> {
        let k = self.judgement.packings_to_decide?;
        let spread = self.measured.as_ref()?.spread?;
        Some(k as f64 * spread.cpu_seconds_per_packing)
    }
}

/// One claim's measurement as a run recorded it, or why there is none (`run.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasurementRecord {
    pub id: String,
    pub measured: Option<Measured>,
    pub why_not: Option<String>,
}

/// Measures every claim on the collected data with the measurement of its record in the claim
/// table.
pub fn measure_claims(claims: &[Claim], d: &AuditData) -> Vec<MeasurementRecord> {
    claims
        .iter()
        .map(|c| {
            let outcome = record(&c.id).map(|r| measure(r, d, claims));
            let (measured, why_not) = match outcome {
                Some(Ok(m)) => (Some(m), None),
                Some(Err(why)) => (None, Some(why.to_string())),
                None => (
                    None,
                    Some(format!("no measurement is registered for `{}`", c.id)),
                ),
            };
            MeasurementRecord {
                id: c.id.clone(),
                measured,
                why_not,
            }
        })
        .collect()
}

/// Judges every claim on its recorded measurement (a claim the run did not measure is
/// inconclusive and says so).
pub fn judge_all(claims: &[Claim], records: &[MeasurementRecord]) -> Vec<AuditRow> {
    claims
        .iter()
        .map(|c| match records.iter().find(|r| r.id == c.id) {
            Some(MeasurementRecord {
                measured: Some(m), ..
            }) => AuditRow {
                judgement: c.judge(m),
                measured: Some(m.clone()),
                claim: c.clone(),
            },
            Some(r) => AuditRow {
                judgement: Judgement::unmeasured(r.why_not.clone().unwrap_or_default()),
                measured: None,
                claim: c.clone(),
            },
            None => AuditRow {
                judgement: Judgement::unmeasured(format!(
                    "the run has no measurement of `{}` (a claim added after it)",
                    c.id
                )),
                measured: None,
                claim: c.clone(),
            },
        })
        .collect()
}

/// Judges every claim on the collected data with its registered measurement.
pub fn audit_rows(claims: &[Claim], d: &AuditData) -> Vec<AuditRow> {
    judge_all(claims, &measure_claims(claims, d))
}

/// Verdict counts, reproductions apart from formula checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Tally {
    pub reproductions: usize,
    pub reproduced: usize,
    pub not_reproduced: usize,
    pub inconclusive: usize,
    pub formula_checks: usize,
    pub formula_agrees: usize,
    pub formula_disagrees: usize,
    pub formula_inconclusive: usize,
}

impl Tally {
    /// Counts `rows`.
    pub fn of(rows: &[AuditRow]) -> Tally {
        let mut t = Tally::default();
        for r in rows {
            let reproduction = r.claim.kind == ClaimKind::Reproduction;
            let slot = match (r.verdict(), reproduction) {
                (Verdict::Reproduced, true) => &mut t.reproduced,
                (Verdict::NotReproduced, true) => &mut t.not_reproduced,
                (Verdict::Inconclusive(_), true) => &mut t.inconclusive,
                (Verdict::Reproduced, false) => &mut t.formula_agrees,
                (Verdict::NotReproduced, false) => &mut t.formula_disagrees,
                (Verdict::Inconclusive(_), false) => &mut t.formula_inconclusive,
            };
            *slot += 1;
            if reproduction {
                t.reproductions += 1;
            } else {
                t.formula_checks += 1;
            }
        }
        t
    }

    /// "X of Y reproductions reproduced, Z not, W inconclusive; F formula checks (…)".
    pub fn sentence(&self) -> String {
        format!(
            "{} of {} reproductions reproduced, {} not, {} inconclusive; {} formula checks ({} agree, {} disagree, {} inconclusive)",
            self.reproduced,
            self.reproductions,
            self.not_reproduced,
            self.inconclusive,
            self.formula_checks,
            self.formula_agrees,
            self.formula_disagrees,
            self.formula_inconclusive
        )
    }
}
