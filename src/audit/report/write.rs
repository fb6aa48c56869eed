//! The audit report: `report.md`, a self-contained `report.html` (plots inline as SVG) and
//! `claims.csv` (`id,source,paper_value,measured,uncertainty,tolerance,verdict,evidence,kind,
//! test,paper_n,sigma_paper,interval_low,interval_high,packings_to_decide,measured_by,sigma_path`).
//! It opens with the paper's headline claims, counts reproductions apart from formula checks,
//! conventions and the claims the paper fails on its own numbers (the unmeasured apart, by the
//! command that measures them), and prints every number rounded to its uncertainty.

use super::document::{markdown, Rendered};
use super::figures::draw_all;
use super::findings::findings;
use super::layout::{document, evidence, page};
use super::plots::PlotError;
use super::run_record::RunRecord;
use crate::audit::claims::{
    judge_all, measure_claims, Absence, AuditRow, Claim, MeasurementRecord, Verdict,
};
use crate::audit::figure::FIGURES;
use crate::audit::run::AuditData;
use crate::experiments::run::RelaxationTime;
use crate::io::write_atomic;
use crate::Result;
use serde::Serialize;
use std::path::Path;

/// One row of `claims.csv`: the eight historical columns, `kind`, then the test's numbers, then
/// the command that measures a claim this run did not (`measured_by`), then the path's part of
/// the uncertainty (`sigma_path`).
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
    /// The path's part of `uncertainty` (empty where no path was sampled).
    sigma_path: Option<f64>,
}

/// What [`judge_and_write`] judged, and where the relaxation seconds went.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    pub rows: Vec<AuditRow>,
    /// The relaxation seconds by outcome (also `relaxation_time.json`); `None` where not
    /// written (a second stage's merge).
    pub time: Option<RelaxationTime>,
}

/// Measures and judges every claim on `data` and writes the report, `claims.csv`, `run.json`
/// and where the relaxation seconds went (`relaxation_time.json`: the early stop's target)
/// into `out`; `start` is when the run began (its seconds go into `run.json`).
pub fn judge_and_write(
    claims: &[Claim],
    data: &AuditData,
    out: &Path,
    start: std::time::Instant,
) -> Result<Judged> {
    let time = RelaxationTime::of(
        data.scenes
            .values()
            .filter_map(|s| s.as_ref().ok())
            .flat_map(|s| s.all_rows()),
    );
    let json = serde_json::to_string_pretty(&time).map_err(|e| crate::IsojamError::BadInput {
        path: out.join("relaxation_time.json"),
        message: e.to_string(),
    })?;
    write_atomic(&out.join("relaxation_time.json"), json.as_bytes())?;
    let measurements = measure_claims(claims, data);
    let rows = judge_all(claims, &measurements);
    write_report(
        out,
        &rows,
        &measurements,
        data,
        start.elapsed().as_secs_f64(),
    )?;
    Ok(Judged {
        rows,
        time: Some(time),
    })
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
        count: d.count.map(|c| c.name().to_string()),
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
    let figs: Vec<(&str, std::result::Result<String, PlotError>)> = FIGURES
        .iter()
        .map(|&name| {
            let svg = std::fs::read_to_string(from.join(format!("{name}.svg")))
                .map_err(|_| PlotError::NotDrawnByTheRun);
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
    figs: &[(&str, std::result::Result<String, PlotError>)],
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
            sigma_path: r.measured.as_ref().and_then(|m| m.sigma_path),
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
