//! Judging: each claim measured on the run's data through its record ([`measure_claims`]),
//! the measurements judged under the claims' tests ([`judge_all`]), and the verdicts counted
//! ([`Tally`]).

use super::claim::{Absence, Claim, ClaimKind, Judgement, Measured, Verdict};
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
    /// Without a measurement: what kind of absence (absent from runs before 2026-12-23, read
    /// as a failed measurement).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub absence: Option<Absence>,
}

/// Measures every claim on the collected data with the measurement of its record in the claim
/// table.
pub fn measure_claims(claims: &[Claim], d: &AuditData) -> Vec<MeasurementRecord> {
    claims
        .iter()
        .map(|c| {
            let outcome = record(&c.id).map(|r| measure(r, d, claims));
            let (measured, why_not, absence) = match outcome {
                Some(Ok(m)) => (Some(m), None, None),
                Some(Err(why)) => (None, Some(why.to_string()), Some(why.absence())),
                None => (
                    None,
                    Some(format!("no measurement is registered for `{}`", c.id)),
                    Some(Absence::Failed),
                ),
            };
            MeasurementRecord {
                id: c.id.clone(),
                measured,
                why_not,
                absence,
            }
        })
        .collect()
}

/// Judges every claim on its recorded measurement (a claim the run did not measure is *not
/// measured* and says why).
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
                judgement: c.unmeasured(
                    r.why_not.clone().unwrap_or_default(),
                    r.absence.clone().unwrap_or(Absence::Failed),
                ),
                measured: None,
                claim: c.clone(),
            },
            None => AuditRow {
                judgement: c.unmeasured(
                    format!(
                        "the run has no measurement of `{}` (a claim added after it)",
                        c.id
                    ),
                    Absence::OtherRun("isojam audit".into()),
                ),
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

/// Verdict counts: the reproductions (the unmeasured apart, by what would measure them), the
/// claims the paper fails on its own numbers, the formula checks and the conventions.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Default)]
pub struct Tally {
    /// Reproduction claims the paper does not fail on its own numbers.
    pub reproductions: usize,
    pub reproduced: usize,
    pub not_reproduced: usize,
    /// Measured, and the test could not decide.
    pub inconclusive: usize,
    /// Reproductions this run has no measurement of (the three counts below).
    pub not_measured: usize,
    /// … that another run measures: (its command, how many), in order of first appearance.
    pub measured_by: Vec<(String, usize)>,
    /// … that the protocol this run follows cannot measure.
    pub not_measurable: usize,
    /// … whose measurement failed in this run.
    pub measurement_failed: usize,
    /// Claims (of any kind) the paper fails on its own numbers: counted apart.
    pub paper_inconsistent: usize,
    pub formula_checks: usize,
    pub formula_agrees: usize,
    pub formula_disagrees: usize,
    pub formula_inconclusive: usize,
    pub conventions: usize,
    pub convention_agrees: usize,
    pub convention_differs: usize,
    pub convention_inconclusive: usize,
}

impl Tally {
    /// Counts `rows`.
    pub fn of(rows: &[AuditRow]) -> Tally {
        let mut t = Tally::default();
        for r in rows {
            if let Verdict::PaperInconsistent(_) = r.verdict() {
                t.paper_inconsistent += 1;
                continue;
            }
            match r.claim.kind {
                ClaimKind::Reproduction => t.count_reproduction(r.verdict()),
                ClaimKind::Formula => {
                    t.formula_checks += 1;
                    *match r.verdict() {
                        Verdict::Reproduced => &mut t.formula_agrees,
                        Verdict::NotReproduced => &mut t.formula_disagrees,
                        _ => &mut t.formula_inconclusive,
                    } += 1;
                }
                ClaimKind::Convention => {
                    t.conventions += 1;
                    *match r.verdict() {
                        Verdict::Reproduced => &mut t.convention_agrees,
                        Verdict::NotReproduced => &mut t.convention_differs,
                        _ => &mut t.convention_inconclusive,
                    } += 1;
                }
            }
        }
        t
    }

    fn count_reproduction(&mut self, v: &Verdict) {
        self.reproductions += 1;
        match v {
            Verdict::Reproduced => self.reproduced += 1,
            Verdict::NotReproduced => self.not_reproduced += 1,
            // (paper-inconsistent claims are counted apart before they reach here)
            Verdict::Inconclusive(_) | Verdict::PaperInconsistent(_) => self.inconclusive += 1,
            Verdict::NotMeasured { absence, .. } => {
                self.not_measured += 1;
                match absence {
                    Absence::OtherRun(command) => {
                        match self.measured_by.iter_mut().find(|(c, _)| c == command) {
                            Some((_, k)) => *k += 1,
                            None => self.measured_by.push((command.clone(), 1)),
                        }
                    }
                    Absence::Protocol => self.not_measurable += 1,
                    Absence::Failed => self.measurement_failed += 1,
                }
            }
        }
    }

    /// Where the unmeasured reproductions would be measured: "8 by `isojam audit --full`, 4 that
    /// this run's protocol cannot measure, 1 whose measurement failed".
    fn unmeasured_parts(&self) -> String {
        let mut parts: Vec<String> = self
            .measured_by
            .iter()
            .map(|(command, k)| format!("{k} by `{command}`"))
            .collect();
        if self.not_measurable > 0 {
            parts.push(format!(
                "{} that this run's protocol cannot measure",
                self.not_measurable
            ));
        }
        if self.measurement_failed > 0 {
            parts.push(format!(
                "{} whose measurement failed",
                self.measurement_failed
            ));
        }
        if parts.is_empty() {
            String::new()
        } else {
            format!(" ({})", parts.join(", "))
        }
    }

    /// "X of Y reproductions reproduced, Z not, W inconclusive, U not measured by this run (…);
    /// P paper inconsistent; F formula checks (…); C conventions (…)".
    pub fn sentence(&self) -> String {
        format!(
            "{} of {} reproductions reproduced, {} not, {} inconclusive, {} not measured by this run{}; {} paper inconsistent (the paper fails the claim on its own numbers); {} formula checks ({} agree, {} disagree, {} inconclusive); {} conventions ({} agree, {} differ, {} inconclusive)",
            self.reproduced,
            self.reproductions,
            self.not_reproduced,
            self.inconclusive,
            self.not_measured,
            self.unmeasured_parts(),
            self.paper_inconsistent,
            self.formula_checks,
            self.formula_agrees,
            self.formula_disagrees,
            self.formula_inconclusive,
            self.conventions,
            self.convention_agrees,
            self.convention_differs,
            self.convention_inconclusive
        )
    }
}
