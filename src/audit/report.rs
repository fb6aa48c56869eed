//! The audit report: `report.md`, a self-contained `report.html` (plots inline as SVG) and
//! `claims.csv` (`id,source,paper_value,measured,uncertainty,tolerance,verdict,evidence,kind,
//! test,paper_n,sigma_paper,interval_low,interval_high,packings_to_decide,measured_by`).
//! It opens with the paper's headline claims, counts reproductions apart from formula checks,
//! conventions and the claims the paper fails on its own numbers (the unmeasured apart, by the
//! command that measures them), and prints every number rounded to its uncertainty.

use super::claims::{Absence, Claim, ClaimKind, Judgement, Measured, Verdict};
use super::data::AuditData;
use super::document::{markdown, Rendered};
use super::figures::{draw_all, FIGURES};
use super::findings::findings;
use super::layout::{document, evidence, page};
pub use super::rounding::pm;
use super::table::record;
use crate::io::write_atomic;
use crate::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;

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

/// What a run leaves beside its figures for `isojam report --from` (`DIR/run.json`): the
/// measurement of every claim, the findings (Markdown and HTML), the variant and the seconds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub version: String,
    pub variant: String,
    /// The ring-edge rule of `--edge` when the scenes did not run under their own (the
    /// report's first line names it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<String>,
    pub seconds: f64,
    pub measurements: Vec<MeasurementRecord>,
    pub findings_md: String,
    pub findings_html: String,
}

/// Measures every claim on the collected data with the measurement of its record in the claim
/// table.
pub fn measure_claims(claims: &[Claim], d: &AuditData) -> Vec<MeasurementRecord> {
    claims
        .iter()
        .map(|c| {
            let outcome = record(&c.id).map(|r| super::measure::measure(r, d, claims));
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

/// One row of `claims.csv`: the eight historical columns, `kind`, then the test's numbers, then
/// the command that measures a claim this run did not (`measured_by`).
#[derive(Serialize)]
struct CsvRow<'a> {
    id: &'a str,
    source: &'a str,
    paper_value: f64,
    measured: Option<f64>,
    uncertainty: Option<f64>,
    tolerance: f64,
    verdict: &'a str,
    evidence: String,
    kind: &'a str,
    test: &'a str,
    paper_n: Option<u32>,
    sigma_paper: Option<f64>,
    interval_low: Option<f64>,
    interval_high: Option<f64>,
    packings_to_decide: Option<usize>,
    measured_by: Option<&'a str>,
}

/// Writes an audit run's report into `dir`: `claims.csv`, `report.md`, `report.html`, the
/// figures, and `run.json` (what `report --from` redraws the report from).
pub fn write_report(
    dir: &Path,
    rows: &[AuditRow],
    measurements: &[MeasurementRecord],
    d: &AuditData,
    seconds: f64,
) -> Result<()> {
    let findings = Rendered::of(&findings(d));
    let run = RunRecord {
        version: crate::VERSION.into(),
        variant: d.variant.label().into(),
        edge: d.edge.map(|e| e.to_string()),
        seconds,
        measurements: measurements.to_vec(),
        findings_md: findings.markdown,
        findings_html: findings.html,
    };
    let json = serde_json::to_string_pretty(&run).map_err(|e| crate::IsojamError::BadInput {
        path: dir.join("run.json"),
        message: e.to_string(),
    })?;
    write_atomic(&dir.join("run.json"), json.as_bytes())?;
    compose(dir, rows, &run, &draw_all(d))
}

/// Redraws the report of the run in `from` into `out` without recomputing anything: the
/// measurements of its `run.json` judged again under `claims` (today's paper values,
/// tolerances and rule), its findings and its figures (`NAME.svg`). Returns the judged rows.
pub fn report_from(from: &Path, out: &Path, claims: &[Claim]) -> Result<Vec<AuditRow>> {
    let path = from.join("run.json");
    let text = std::fs::read_to_string(&path).map_err(|source| crate::IsojamError::Io {
        path: path.clone(),
        source,
    })?;
    let run: RunRecord = serde_json::from_str(&text).map_err(|e| crate::IsojamError::BadInput {
        path: path.clone(),
        message: format!(
            "{e} (written by `isojam audit`; rerun the audit if it predates run.json)"
        ),
    })?;
    let rows = judge_all(claims, &run.measurements);
    let figs: Vec<(&str, std::result::Result<String, String>)> = FIGURES
        .iter()
        .map(|&name| {
            let svg = std::fs::read_to_string(from.join(format!("{name}.svg")))
                .map_err(|_| "not drawn by the run".to_string());
            (name, svg)
        })
        .collect();
    compose(out, &rows, &run, &figs)?;
    Ok(rows)
}

/// Writes `claims.csv`, `report.md`, `report.html` and the figures of `rows` into `dir`, with
/// the run's findings and figures (`Err`: why a figure was not drawn).
fn compose(
    dir: &Path,
    rows: &[AuditRow],
    run: &RunRecord,
    figs: &[(&str, std::result::Result<String, String>)],
) -> Result<()> {
    let records: Vec<CsvRow> = rows
        .iter()
        .map(|r| CsvRow {
            id: &r.claim.id,
            source: &r.claim.source,
            paper_value: r.claim.paper_value,
            measured: r.measured.as_ref().map(|m| m.value),
            uncertainty: r.measured.as_ref().map(|m| m.uncertainty),
            tolerance: r.claim.absolute_tolerance(),
            verdict: r.label(),
            evidence: evidence(r),
            kind: r.claim.kind.name(),
            test: r.claim.test.name(),
            paper_n: r.claim.paper_n,
            sigma_paper: r.judgement.sigma_paper,
            interval_low: r.judgement.interval.map(|i| i.0),
            interval_high: r.judgement.interval.map(|i| i.1),
            packings_to_decide: r.judgement.packings_to_decide,
            measured_by: match r.verdict() {
                Verdict::NotMeasured {
                    absence: Absence::OtherRun(command),
                    ..
                } => Some(command.as_str()),
                _ => None,
            },
        })
        .collect();
    write_atomic(
        &dir.join("claims.csv"),
        crate::io::csv_string(&records)?.as_bytes(),
    )?;
    for (name, svg) in figs {
        if let Ok(svg) = svg {
            write_atomic(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
        }
    }
    let doc = document(rows, run, figs);
    write_atomic(&dir.join("report.md"), markdown(&doc).as_bytes())?;
    write_atomic(&dir.join("report.html"), page(&doc).as_bytes())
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
