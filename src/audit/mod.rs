//! The paper-claim audit: each claim of `reference/paper_claims.toml`, its value in the paper,
//! the value measured here with its uncertainty, a verdict, and the plots that show it.

pub mod claims;
pub mod hl_claims;
pub mod measure;
pub mod plots;
pub mod report;
pub mod scene_claims;
pub mod speed;
pub mod stability;

pub use claims::{parse_claims, Claim, Measured, Verdict, CLAIMS_TOML};
pub use measure::{collect, measure, AuditData, ChainSegment, ForceChains};
pub use report::{audit_rows, write_report, AuditRow};
