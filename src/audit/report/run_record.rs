//! What a run leaves beside its figures (`DIR/run.json`, [`RunRecord`]): enough for
//! `isojam report --from` to judge and draw the report again without recomputing.

use crate::audit::claims::MeasurementRecord;
use serde::{Deserialize, Serialize};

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
    /// The counting rule of `--count` when the scenes did not count under their own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<String>,
    pub seconds: f64,
    pub measurements: Vec<MeasurementRecord>,
    pub findings_md: String,
    pub findings_html: String,
}
