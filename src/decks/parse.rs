//! Parsers of LAMMPS outputs: dump tables (`dump local`, `dump custom`) and the version line
//! of a log.

use crate::{IsojamError, Result};
use std::path::Path;

/// The last snapshot of a LAMMPS dump: column names and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpTable {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl DumpTable {
    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| IsojamError::BadInput {
                path: name.into(),
                message: format!("dump has no column `{name}` (has {:?})", self.columns),
            })
    }
}

/// Parses the last `ITEM: ENTRIES`/`ITEM: ATOMS` block of a dump file.
pub fn read_dump(path: &Path) -> Result<DumpTable> {
    let text = std::fs::read_to_string(path).map_err(|source| IsojamError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |m: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message: m,
    };
    let mut table = None;
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let head = line
            .strip_prefix("ITEM: ENTRIES")
            .or_else(|| line.strip_prefix("ITEM: ATOMS"));
        let Some(head) = head else { continue };
        let columns: Vec<String> = head.split_whitespace().map(String::from).collect();
        let mut rows = Vec::new();
        while let Some(l) = lines.peek() {
            if l.starts_with("ITEM:") {
                break;
            }
            let l = lines.next().unwrap_or_default();
            if l.trim().is_empty() {
                continue;
            }
            let row: Vec<f64> = l
                .split_whitespace()
                .map(|v| {
                    v.parse::<f64>()
                        .map_err(|_| bad(format!("not a number: {v:?}")))
                })
                .collect::<Result<_>>()?;
            if row.len() != columns.len() {
                return Err(bad(format!(
                    "row {:?} has {} values for {} columns",
                    l,
                    row.len(),
                    columns.len()
                )));
            }
            rows.push(row);
        }
        table = Some(DumpTable { columns, rows });
    }
    table.ok_or_else(|| bad("no ITEM: ENTRIES or ITEM: ATOMS block".into()))
}

/// The `LAMMPS (…)` version line of a log.
pub fn lammps_version(log: &str) -> Option<String> {
    log.lines()
        .find(|l| l.starts_with("LAMMPS ("))
        .map(|l| l.trim().to_string())
}
