//! The repository's committed verdicts shown in every report's headline beside that run's own:
//! the last decided verdict (`isojam audit --decide --record .`, the second stage's claims in
//! [`DECIDED_FILE`]) and the default audit under the other counting rule (`isojam audit
//! --count converged`, its claims in [`CONVERGED_FILE`]), each with its provenance.

use crate::provenance::{FileRecord, PROVENANCE_FILE};
use crate::{IsojamError, Result};
use serde::Deserialize;

/// Where the last decided claims are kept, from the repository root.
pub const DECIDED_FILE: &str = "reference/decide/claims.csv";

/// The committed decided claims (`claims.csv`'s columns).
const DECIDED_CSV: &str = include_str!("../../../reference/decide/claims.csv");

/// Where the default audit's claims under `--count converged` are kept, from the repository
/// root (the same packings as the default audit's, every converged relaxation counted).
pub const CONVERGED_FILE: &str = "reference/count_converged/claims.csv";

/// The committed claims of the default audit under `--count converged`.
const CONVERGED_CSV: &str = include_str!("../../../reference/count_converged/claims.csv");

/// The committed provenance records (their `files`).
const PROVENANCE_JSON: &str = include_str!("../../../reference/PROVENANCE.json");

/// One decided claim: what it measured and its verdict.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct DecidedClaim {
    pub id: String,
    pub measured: Option<f64>,
    pub uncertainty: Option<f64>,
    pub verdict: String,
}

/// The last decided verdict: its claims and the record of the run that made them.
#[derive(Debug, Clone, PartialEq)]
pub struct Decided {
    pub claims: Vec<DecidedClaim>,
    pub record: FileRecord,
}

impl Decided {
    /// The committed decided verdict, or why there is none to show.
    pub fn committed() -> Result<Decided> {
        Self::parse(DECIDED_CSV, PROVENANCE_JSON, DECIDED_FILE)
    }

    /// The committed default audit under `--count converged`, or why there is none to show.
    pub fn converged() -> Result<Decided> {
        Self::parse(CONVERGED_CSV, PROVENANCE_JSON, CONVERGED_FILE)
    }

    /// The verdict of `csv` (claims.csv's columns) with the record of `file` among the `files`
    /// of `provenance`.
    pub fn parse(csv: &str, provenance: &str, file: &str) -> Result<Decided> {
        let bad = |path: &str, message: String| IsojamError::BadInput {
            path: path.into(),
            message,
        };
        let mut rdr = csv::Reader::from_reader(csv.as_bytes());
        let claims = rdr
            .deserialize()
            .collect::<std::result::Result<Vec<DecidedClaim>, _>>()
            .map_err(|e| bad(file, e.to_string()))?;
        let json: serde_json::Value =
            serde_json::from_str(provenance).map_err(|e| bad(PROVENANCE_FILE, e.to_string()))?;
        let files: Vec<FileRecord> = json
            .get("files")
            .map(|f| serde_json::from_value(f.clone()))
            .transpose()
            .map_err(|e| bad(PROVENANCE_FILE, e.to_string()))?
            .unwrap_or_default();
        let record = files
            .into_iter()
            .find(|r| r.file == file)
            .ok_or_else(|| bad(PROVENANCE_FILE, format!("no record of {file}")))?;
        Ok(Decided { claims, record })
    }

    /// The decided claim `id`, when the decision judged it.
    pub fn claim(&self, id: &str) -> Option<&DecidedClaim> {
        self.claims.iter().find(|c| c.id == id)
    }

    /// The day it was decided (the record's date up to its `T`).
    pub fn day(&self) -> &str {
        self.record
            .date
            .split('T')
            .next()
            .unwrap_or(&self.record.date)
    }
}
