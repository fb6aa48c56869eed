//! Provenance of the committed reference data: one record per file of `reference/` in
//! `reference/PROVENANCE.json` (key `files`), naming the file's SHA-256, the isojam version
//! and commit whose code made it, the date, the protocol (what was measured, on what) and the
//! exact command. `tests/reference_data.rs` checks every file against its record and
//! re-measures one cheap row of each with today's code.
//!
//! A regenerated file fits in by replacing its record ([`record_files`]): `isojam reference
//! regenerate` does so for the LAMMPS sets; a file remade by another command gets its record
//! updated with that command (the test's failure message gives the new hash).

use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The provenance file, relative to the repository root.
pub const PROVENANCE_FILE: &str = "reference/PROVENANCE.json";

/// Where a reference file came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileRecord {
    /// Path from the repository root (`reference/…`).
    pub file: String,
    /// SHA-256 of the file's bytes (lowercase hex).
    pub sha256: String,
    /// `CARGO_PKG_VERSION` of the isojam that made it.
    pub isojam_version: String,
    /// The commit whose code made it (`git rev-parse HEAD` at generation; `+changes` when
    /// `src/` differed from it).
    pub commit: String,
    /// When it was made (UTC, ISO 8601; a day where only the day is known).
    pub date: String,
    /// What was measured, on what (packings, sizes, seeds, tolerances).
    pub protocol: String,
    /// The exact command, run from the repository root, that remakes it.
    pub command: String,
    /// The packings the file's numbers rest on, where that is their sample size (a decided
    /// verdict's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub packings: Option<usize>,
    /// The engine that relaxed them, where the file holds relaxation results.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
}

fn bad(message: String) -> IsojamError {
    IsojamError::BadInput {
        path: PROVENANCE_FILE.into(),
        message,
    }
}

fn read_json(root: &Path) -> Result<serde_json::Value> {
    let path = root.join(PROVENANCE_FILE);
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text).map_err(|e| bad(e.to_string())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(serde_json::json!({})),
        Err(source) => Err(IsojamError::Io { path, source }),
    }
}

/// The file records of `root/reference/PROVENANCE.json` (none when it has no `files`).
pub fn read_records(root: &Path) -> Result<Vec<FileRecord>> {
    match read_json(root)?.get("files") {
        None => Ok(Vec::new()),
        Some(v) => serde_json::from_value(v.clone()).map_err(|e| bad(e.to_string())),
    }
}

/// Writes `set` (the set-level keys of the LAMMPS reference, when given) and `records` into
/// `root/reference/PROVENANCE.json`: each record replaces the one of the same file, every
/// other record and key is kept; records sorted by file.
pub fn record_files(
    root: &Path,
    set: Option<serde_json::Value>,
    records: Vec<FileRecord>,
) -> Result<()> {
    let mut all = read_records(root)?;
    all.retain(|r| !records.iter().any(|n| n.file == r.file));
    all.extend(records);
    all.sort_by(|a, b| a.file.cmp(&b.file));
    let mut json = set.unwrap_or(read_json(root)?);
    json["files"] = serde_json::to_value(&all).map_err(|e| bad(e.to_string()))?;
    let text = serde_json::to_string_pretty(&json).map_err(|e| bad(e.to_string()))?;
    crate::io::write_atomic(&root.join(PROVENANCE_FILE), format!("{text}\n").as_bytes())
}

/// The record of `file` (relative to `root`) as it is now, made by today's code with
/// `protocol` and `command`.
pub fn record_of(root: &Path, file: &str, protocol: &str, command: &str) -> Result<FileRecord> {
    let path = root.join(file);
    let bytes = std::fs::read(&path).map_err(|source| IsojamError::Io { path, source })?;
    Ok(FileRecord {
        file: file.into(),
        sha256: crate::io::sha256_hex(&bytes),
        isojam_version: crate::VERSION.into(),
        commit: current_commit(root),
        date: chrono::Utc::now().format("%Y-%m-%dT%H:%M:%SZ").to_string(),
        protocol: protocol.into(),
        command: command.into(),
        packings: None,
        engine: None,
    })
}

/// `git rev-parse HEAD` of `root`, `+changes` appended when `src/`, `Cargo.toml` or
/// `Cargo.lock` differ from it; `unknown` outside a git checkout.
fn current_commit(root: &Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(root)
            .args(args)
            .output()
            .ok()
    };
    let Some(head) = git(&["rev-parse", "HEAD"]).filter(|o| o.status.success()) else {
        return "unknown".into();
    };
    let hash = String::from_utf8_lossy(&head.stdout).trim().to_string();
    let clean = git(&[
        "diff",
        "--quiet",
        "HEAD",
        "--",
        "src",
        "Cargo.toml",
        "Cargo.lock",
    ])
    .is_some_and(|o| o.status.success());
    if clean {
        hash
    } else {
        format!("{hash}+changes")
    }
}
