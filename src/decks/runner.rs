//! Running an engine on a written deck.

use crate::{IsojamError, Result};
use std::path::Path;
use std::process::Command;

/// Whether an executable is on PATH.
pub fn on_path(exe: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(exe).is_file()))
}

/// Runs `cmd` in `dir`, which writes its log to `dir/log`; returns the log text, or a typed
/// error with the log's last lines when the engine failed.
fn run_engine(mut cmd: Command, dir: &Path, log: &str, what: &str) -> Result<String> {
    let out = cmd
        .current_dir(dir)
        .output()
        .map_err(|source| IsojamError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
    let text = std::fs::read_to_string(dir.join(log)).unwrap_or_default();
    if !out.status.success() || text.contains("ERROR") {
        let tail: Vec<&str> = text.lines().rev().take(8).collect();
        return Err(IsojamError::NotConverged {
            what: what.into(),
            detail: format!(
                "exit {:?} in {}: {}",
                out.status.code(),
                dir.display(),
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            ),
        });
    }
    Ok(text)
}

fn require(exe: &str, what: &str, package: &str) -> Result<()> {
    if on_path(exe) {
        Ok(())
    } else {
        Err(IsojamError::NotConverged {
            what: what.into(),
            detail: format!("`{exe}` is not on PATH (Debian: apt-get install {package})"),
        })
    }
}

/// Runs `lmp -in INPUT -log log.lammps` in `dir` (serial); returns the log text.
pub fn run_lammps(dir: &Path, input: &str) -> Result<String> {
    run_lammps_ranks(dir, input, 1)
}

/// Runs LAMMPS on `ranks` MPI ranks (`mpirun -np K lmp …` when K > 1).
pub fn run_lammps_ranks(dir: &Path, input: &str, ranks: usize) -> Result<String> {
    require("lmp", "LAMMPS run", "lammps")?;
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
    cmd.args(["-in", input, "-log", "log.lammps", "-screen", "none"]);
    run_engine(cmd, dir, "log.lammps", "LAMMPS run")
}

/// Runs `liggghts -in INPUT -log log.liggghts` in `dir`; returns the log text.
pub fn run_liggghts(dir: &Path, input: &str) -> Result<String> {
    require("liggghts", "LIGGGHTS run", "liggghts")?;
    let mut cmd = Command::new("liggghts");
    cmd.args(["-in", input, "-log", "log.liggghts", "-screen", "none"]);
    run_engine(cmd, dir, "log.liggghts", "LIGGGHTS run")
}
