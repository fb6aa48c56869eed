//! The claims and their judgement: each claim of `reference/paper_claims.toml` ([`claim`]),
//! its typed record in the claim table ([`table`]: what it reads, [`estimand`], and how it is
//! measured, [`record`]), the measurements ([`measure`] and the claims modules: the packing and
//! theory claims in [`theory_claims`], Fig. 3 in [`fig3_claims`], the supplementary scenes and
//! Fig. 4 in [`scene_claims`], the Hébraud–Lequeux solver in [`hl_claims`]), and the verdicts
//! ([`judge`]).

pub mod claim;
pub mod estimand;
pub mod fig3_claims;
pub mod hl_claims;
pub mod judge;
pub mod measure;
pub mod record;
pub mod scene_claims;
pub mod table;
pub mod theory_claims;

pub use claim::{
    parse_claims, Absence, Claim, ClaimKind, ClaimTest, Comparison, Judgement, Measured, Spread,
    Verdict, CLAIMS_TOML,
};
pub use estimand::{Precision, Section};
pub use judge::{audit_rows, judge_all, measure_claims, AuditRow, MeasurementRecord, Tally};
pub use record::{Record, Unmeasured};
pub use table::{record, RECORDS};
