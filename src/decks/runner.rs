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

/// Whether `exe` names a program: one on PATH, or (a path) an existing file.
fn found(exe: &str) -> bool {
    on_path(exe) || (exe.contains('/') && Path::new(exe).is_file())
}

fn require(exe: &str, what: &str, package: &str) -> Result<()> {
    if found(exe) {
        Ok(())
    } else {
        Err(IsojamError::NotConverged {
            what: what.into(),
            detail: format!("`{exe}` is not on PATH (Debian: apt-get install {package})"),
        })
    }
}

/// Environment variable naming the LAMMPS executable (default `lmp`; e.g. `lmp_mpi`).
pub const LMP_ENV: &str = "ISOJAM_LMP";
/// Environment variable naming the MPI launcher, words split on whitespace (default `mpirun`;
/// e.g. `srun` or `srun --mpi=pmix`).
pub const MPIRUN_ENV: &str = "ISOJAM_MPIRUN";

/// How LAMMPS is launched: the executable and, for several ranks, the MPI launcher.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Launcher {
    /// LAMMPS executable ([`LMP_ENV`], default `lmp`).
    pub lmp: String,
    /// MPI launcher and its own arguments ([`MPIRUN_ENV`], default `mpirun`).
    pub mpirun: Vec<String>,
    /// Whether the process runs as root (Open MPI's `mpirun` then needs
    /// `--allow-run-as-root`).
    pub root: bool,
}

impl Launcher {
    /// The launcher of this environment: [`LMP_ENV`], [`MPIRUN_ENV`], the effective user.
    pub fn from_env() -> Self {
        let var = |k: &str, d: &str| {
            std::env::var(k)
                .ok()
                .filter(|v| !v.trim().is_empty())
                .unwrap_or_else(|| d.to_string())
        };
        Launcher {
            lmp: var(LMP_ENV, "lmp"),
            mpirun: var(MPIRUN_ENV, "mpirun")
                .split_whitespace()
                .map(String::from)
                .collect(),
            root: running_as_root(),
        }
    }

    /// The command line (program first) running `input` on `ranks` ranks: `lmp -in INPUT …`
    /// serially, `MPIRUN [root flags] -n K lmp -in INPUT …` otherwise. `-n K` is understood by
    /// Open MPI's and MPICH's `mpirun`/`mpiexec` and by Slurm's `srun`; Open MPI's root-only
    /// flags (`--allow-run-as-root --oversubscribe`) are added only when running as root and
    /// only for an `mpirun`/`mpiexec` launcher (`srun` has no such flags).
    pub fn command_line(&self, input: &str, log: &str, ranks: usize) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        if ranks > 1 {
            out.extend(self.mpirun.iter().cloned());
            let name = self
                .mpirun
                .first()
                .map(|m| {
                    Path::new(m)
                        .file_name()
                        .map_or(m.clone(), |f| f.to_string_lossy().into_owned())
                })
                .unwrap_or_default();
            if self.root && (name.starts_with("mpirun") || name.starts_with("mpiexec")) {
                out.extend(["--allow-run-as-root".into(), "--oversubscribe".into()]);
            }
            out.extend(["-n".into(), ranks.to_string()]);
        }
        out.push(self.lmp.clone());
        out.extend(
            ["-in", input, "-log", log, "-screen", "none"]
                .iter()
                .map(|s| s.to_string()),
        );
        out
    }
}

/// Whether the effective user is root (uid 0), read from `/proc/self/status` (false where
/// that cannot be read).
pub fn running_as_root() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("Uid:"))
                .and_then(|l| l.split_whitespace().nth(1).map(|e| e == "0"))
        })
        .unwrap_or(false)
}

/// Runs `lmp -in INPUT -log log.lammps` in `dir` (serial); returns the log text.
pub fn run_lammps(dir: &Path, input: &str) -> Result<String> {
    run_lammps_ranks(dir, input, 1)
}

/// Whether the LAMMPS executable of [`Launcher::from_env`] is on PATH (or an existing path).
pub fn lammps_available() -> bool {
    found(&Launcher::from_env().lmp)
}

/// Whether the MPI launcher of [`Launcher::from_env`] is on PATH (or an existing path).
pub fn mpirun_available() -> bool {
    Launcher::from_env()
        .mpirun
        .first()
        .is_some_and(|m| found(m))
}

/// Checks, before any work starts, that LAMMPS can be launched on `ranks` ranks as
/// [`Launcher::from_env`] launches it: the executable (named by [`LMP_ENV`]) and, for more
/// than one rank, the MPI launcher ([`MPIRUN_ENV`]). The error names the variable to set.
pub fn check_lammps(ranks: usize) -> Result<()> {
    let launcher = Launcher::from_env();
    if !found(&launcher.lmp) {
        return Err(IsojamError::invalid(
            LMP_ENV,
            &launcher.lmp,
            "a LAMMPS executable: a program on PATH or the path of one (default `lmp`; set ISOJAM_LMP to name another, e.g. lmp_mpi; Debian: apt-get install lammps)",
        ));
    }
    let mpirun = launcher.mpirun.first().map_or("", String::as_str);
    if ranks > 1 && !found(mpirun) {
        return Err(IsojamError::invalid(
            MPIRUN_ENV,
            mpirun,
            format!("an MPI launcher for {ranks} ranks: a program on PATH or the path of one (default `mpirun`; set ISOJAM_MPIRUN, e.g. srun; Debian: apt-get install openmpi-bin), or --ranks 1"),
        ));
    }
    Ok(())
}

/// Runs LAMMPS on `ranks` MPI ranks through [`Launcher::from_env`] (`mpirun -n K lmp …` when
/// K > 1).
pub fn run_lammps_ranks(dir: &Path, input: &str, ranks: usize) -> Result<String> {
    let launcher = Launcher::from_env();
    require(&launcher.lmp, "LAMMPS run", "lammps")?;
    if ranks > 1 {
        let m = launcher.mpirun.first().map_or("", String::as_str);
        require(m, "LAMMPS run", "openmpi-bin")?;
    }
    let line = launcher.command_line(input, "log.lammps", ranks);
    let mut cmd = Command::new(&line[0]);
    cmd.args(&line[1..]);
    run_engine(cmd, dir, "log.lammps", "LAMMPS run")
}

/// Runs `liggghts -in INPUT -log log.liggghts` in `dir`; returns the log text.
pub fn run_liggghts(dir: &Path, input: &str) -> Result<String> {
    require("liggghts", "LIGGGHTS run", "liggghts")?;
    let mut cmd = Command::new("liggghts");
    cmd.args(["-in", input, "-log", "log.liggghts", "-screen", "none"]);
    run_engine(cmd, dir, "log.liggghts", "LIGGGHTS run")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn launcher(mpirun: &str, root: bool) -> Launcher {
        Launcher {
            lmp: "lmp_mpi".into(),
            mpirun: mpirun.split_whitespace().map(String::from).collect(),
            root,
        }
    }

    #[test]
    fn root_flags_only_as_root_and_only_for_open_mpi_style_launchers() {
        let tail = [
            "lmp_mpi",
            "-in",
            "in.relax",
            "-log",
            "log.lammps",
            "-screen",
            "none",
        ];
        let line = |m: &str, root: bool, k: usize| {
            launcher(m, root).command_line("in.relax", "log.lammps", k)
        };
        assert_eq!(line("mpirun", true, 1), tail);
        let mut want = vec![
            "mpirun",
            "--allow-run-as-root",
            "--oversubscribe",
            "-n",
            "2",
        ];
        want.extend(tail);
        assert_eq!(line("mpirun", true, 2), want);
        let mut want = vec![
            "/usr/bin/mpiexec",
            "--allow-run-as-root",
            "--oversubscribe",
            "-n",
            "4",
        ];
        want.extend(tail);
        assert_eq!(line("/usr/bin/mpiexec", true, 4), want);
        let mut want = vec!["mpirun", "-n", "2"];
        want.extend(tail);
        assert_eq!(line("mpirun", false, 2), want);
        let mut want = vec!["srun", "--mpi=pmix", "-n", "8"];
        want.extend(tail);
        assert_eq!(line("srun --mpi=pmix", true, 8), want);
    }

    #[test]
    fn root_is_read_from_proc() {
        // this process's effective uid, as `id -u` reports it
        let uid = Command::new("id").arg("-u").output().unwrap();
        let uid = String::from_utf8_lossy(&uid.stdout).trim().to_string();
        assert_eq!(running_as_root(), uid == "0");
    }
}
