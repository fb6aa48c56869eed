//! The paper-claim audit: each claim of `reference/paper_claims.toml`, its value in the paper,
//! the value measured here with its uncertainty, a verdict, and the plots that show it.
//!
//! Three folders, each importing only those before it, over two leaves ([`rounding`],
//! [`figure`]):
//! 1. [`run`] runs the work: the scenes' relaxation batch and the measurements beside it,
//!    collected once ([`run::AuditData`]), in shards, and the second stage of `--decide`;
//! 2. [`claims`] measures each claim on that data through its typed record and judges it;
//! 3. [`report`] renders the judged claims, findings and figures to Markdown and HTML and
//!    writes them with `claims.csv` and `run.json`.
//!
//! [`decide`] sits above the three: the two-stage design of `--decide`, which knows the claims
//! it decides, runs their scenes and writes their report.

pub mod claims;
pub mod decide;
pub mod figure;
pub mod report;
pub mod rounding;
pub mod run;

pub use claims::{
    audit_rows, judge_all, measure_claims, parse_claims, record, Absence, AuditRow, Claim,
    ClaimKind, ClaimTest, Comparison, Judgement, Measured, MeasurementRecord, Record, Section,
    Spread, Tally, Verdict, CLAIMS_TOML, RECORDS,
};
pub use figure::{FigureId, FIGURES};
pub use report::{judge_and_write, report_from, write_report, Judged, RunRecord};
pub use run::{
    collect, AuditData, ChainSegment, ForceChains, SceneFailure, SceneId, Switches, Variant,
};
