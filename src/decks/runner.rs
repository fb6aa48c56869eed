//! Running an engine on a written deck.

use crate::{IsojamError, Result};
use std::path::Path;
use std::process::Command;

/// Whether an executable is on PATH.
pub fn on_path(exe: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(exe).is_file()))
}

/// Runs `lmp -in INPUT -log log.lammps` in `dir` (serial); returns the log text.
pub fn run_lammps(dir: &Path, input: &str) -> Result<String> {
    if !on_path("lmp") {
        return Err(IsojamError::NotConverged {
            what: "LAMMPS run".into(),
            detail: "`lmp` is not on PATH (Debian: apt-get install lammps)".into(),
        });
    }
    let out = Command::new("lmp")
        .args(["-in", input, "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir)
        .output()
        .map_err(|source| IsojamError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
    let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
    if !out.status.success() || log.contains("ERROR") {
        let tail: Vec<&str> = log.lines().rev().take(8).collect();
        return Err(IsojamError::NotConverged {
            what: "LAMMPS run".into(),
            detail: format!(
                "exit {:?} in {}: {}",
                out.status.code(),
                dir.display(),
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            ),
        });
    }
    Ok(log)
}
