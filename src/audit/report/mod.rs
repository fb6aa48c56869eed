//! Rendering the audit: the report is a [`document`] of blocks ([`layout`], with the run's
//! [`findings`], the method studies of [`speed`] and [`stability`], and the [`figures`] drawn
//! by [`plots`]) rendered to Markdown and to HTML and written with `claims.csv` and `run.json`
//! ([`write`], [`run_record`]).

pub mod crosscheck;
pub mod decided;
pub mod document;
pub mod figures;
pub mod findings;
pub mod layout;
pub mod paths;
pub mod plots;
pub mod run_record;
pub mod speed;
pub mod stability;
pub mod write;

pub use run_record::RunRecord;
pub use write::{judge_and_write, report_from, write_report, Judged};
