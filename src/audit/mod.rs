//! The paper-claim audit: each claim of `reference/paper_claims.toml`, its value in the paper,
//! the value measured here with its uncertainty, a verdict, and the plots that show it.
//!
//! [`data`] collects the measurements once; [`measure::registry`] maps every claim id to a
//! function of them (the packing, theory and Fig. 3 claims in [`measure`], the supplementary
//! scenes and Fig. 4 in [`scene_claims`], the Hébraud–Lequeux solver in [`hl_claims`]);
//! [`report`] judges and writes.

pub mod claims;
pub mod data;
pub mod decide;
pub mod hl_claims;
pub mod measure;
pub mod plots;
pub mod report;
pub mod rounding;
pub mod scene_claims;
pub mod shard;
pub mod speed;
pub mod stability;

pub use claims::{
    parse_claims, Claim, ClaimKind, ClaimTest, Comparison, Judgement, Measured, Spread, Verdict,
    CLAIMS_TOML,
};
pub use data::{collect, AuditData, ChainSegment, ForceChains, SceneFailure, SceneId, Variant};

/// Every claim id with its measurement: the registries of the claims modules.
pub fn registry() -> Vec<(&'static str, measure::Measure)> {
    let mut all = measure::claims();
    all.extend(scene_claims::claims());
    all.extend(hl_claims::claims());
    all
}
pub use report::{
    audit_rows, judge_all, measure_claims, report_from, write_report, AuditRow, MeasurementRecord,
    RunRecord, Tally, FIGURES,
};
