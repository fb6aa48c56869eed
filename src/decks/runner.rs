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
    run_lammps_ranks(dir, input, 1)
}

/// Runs LAMMPS on `ranks` MPI ranks (`mpirun -np K lmp …` when K > 1).
pub fn run_lammps_ranks(dir: &Path, input: &str, ranks: usize) -> Result<String> {
    if !on_path("lmp") {
        return Err(IsojamError::NotConverged {
            what: "LAMMPS run".into(),
            detail: "`lmp` is not on PATH (Debian: apt-get install lammps)".into(),
        });
    }
    let lmp_args = ["-in", input, "-log", "log.lammps", "-screen", "none"];
    let mut cmd = if ranks > 1 {
        let mut c = Command::new("mpirun");
        c.args([
            "--allow-run-as-root",
            "--oversubscribe",
            "-np",
            &ranks.to_string(),
            "lmp",
        ]);
        c
    } else {
        Command::new("lmp")
    };
    let out = cmd
        .args(lmp_args)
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
