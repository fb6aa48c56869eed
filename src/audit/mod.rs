//! The paper-claim audit: each claim of `reference/paper_claims.toml`, its value in the paper,
//! the value measured here with its uncertainty, a verdict, and the plots that show it.
//!
//! [`data`] collects the measurements once; [`table`] holds one record per claim (its section,
//! figure, estimands and measurement: the packing and theory claims in [`theory_claims`], Fig.
//! 3 in [`fig3_claims`], the supplementary scenes and Fig. 4 in [`scene_claims`], the
//! Hébraud–Lequeux solver in [`hl_claims`]); [`report`] judges and writes: the report is a
//! [`document`] of blocks ([`layout`], with the run's [`findings`] and [`figures`]) rendered
//! to Markdown and to HTML.

pub mod claims;
pub mod crosscheck;
pub mod data;
pub mod decide;
pub mod document;
pub mod engine;
pub mod fig3_claims;
pub mod figures;
pub mod findings;
pub mod hl_claims;
pub mod layout;
pub mod measure;
pub mod plots;
pub mod report;
pub mod rounding;
pub mod scene_claims;
pub mod shard;
pub mod speed;
pub mod stability;
pub mod table;
pub mod theory_claims;

pub use claims::{
    parse_claims, Claim, ClaimKind, ClaimTest, Comparison, Judgement, Measured, Spread, Verdict,
    CLAIMS_TOML,
};
pub use data::{
    collect, AuditData, ChainSegment, ForceChains, SceneFailure, SceneId, Switches, Variant,
};
pub use figures::FIGURES;
pub use report::{
    audit_rows, judge_all, measure_claims, report_from, write_report, AuditRow, MeasurementRecord,
    RunRecord, Tally,
};
pub use table::{record, Record, Section, RECORDS};
