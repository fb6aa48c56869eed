//! Parsers of shared command-line values, with messages naming the parameter and its range.

use clap::Args;
use isojam::contact::Law;
use isojam::experiments::engine::Engine;
use isojam::experiments::response::{CountRule, Method, ResponseSpec};
use isojam::forcing::EdgeRule;
use isojam::geometry::WallCurvature;
use isojam::minimise::Tolerance;
use isojam::packing::Protocol;
use std::path::{Path, PathBuf};

/// `--law hertz|harmonic`.
pub fn law(s: &str) -> Result<Law, String> {
    Law::parse(s).map_err(|e| e.to_string())
}

/// `--wall lammps|concave|flat`.
pub fn wall(s: &str) -> Result<WallCurvature, String> {
    WallCurvature::parse(s).map_err(|e| e.to_string())
}

/// `--protocol quench|anneal`.
pub fn protocol(s: &str) -> Result<Protocol, String> {
    Protocol::parse(s).map_err(|e| e.to_string())
}

/// `--method fire|damped|overdamped`.
pub fn method(s: &str) -> Result<Method, String> {
    Method::parse(s).map_err(|e| e.to_string())
}

/// `--forcing dynamic|frozen|dynamic-then-frozen[:N]|dynamic-until-still[:N]`.
pub fn count(s: &str) -> Result<CountRule, String> {
    CountRule::parse(s).map_err(|e| e.to_string())
}

pub fn edge(s: &str) -> Result<EdgeRule, String> {
    EdgeRule::parse(s).map_err(|e| e.to_string())
}

/// `--engine isojam|lammps` and `--ranks R` (`run`, `audit`).
#[derive(Debug, Args)]
pub struct EngineArgs {
    /// The engine that relaxes the scenes' relaxations: isojam (its own minimiser) or lammps
    /// (the generated ring deck, `min_style fire`, run by ISOJAM_LMP, default lmp; every end
    /// state measured with isojam's observables). The packings, rings, amplitudes, edge rule
    /// and force threshold are the same.
    #[arg(long, default_value = "isojam", value_parser = ["isojam", "lammps"])]
    pub engine: String,
    /// MPI ranks of each LAMMPS relaxation (--engine lammps; ISOJAM_MPIRUN launches them).
    #[arg(long, default_value_t = 1)]
    pub ranks: usize,
}

impl EngineArgs {
    /// The engine asked for (`--ranks` other than 1 only with `--engine lammps`).
    pub fn engine(&self) -> isojam::Result<Engine> {
        if self.engine == "isojam" && self.ranks != 1 {
            return Err(isojam::IsojamError::invalid(
                "ranks",
                self.ranks,
                "1 with --engine isojam (ranks are LAMMPS's MPI ranks: add --engine lammps)",
            ));
        }
        Engine::parse(&self.engine, self.ranks)
    }
}

/// The ring forcing of Eq. A1 and its relaxation tolerance (`respond`, `decks --r-in`).
#[derive(Debug, Args)]
pub struct ForcingArgs {
    /// Isotropic forcing amplitude f0 (units of k).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub f0: f64,
    /// Dipolar forcing amplitude f2 (units of k).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub f2: f64,
    /// Ring-edge rule: dynamic, frozen, dynamic-then-frozen[:N] or dynamic-until-still[:N]
    /// (default N = 20000; decks take all but dynamic-until-still).
    #[arg(long, default_value = "dynamic-then-frozen", value_parser = edge)]
    pub forcing: EdgeRule,
    /// Force tolerance relative to the mean contact force.
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    pub ftol: f64,
    /// Absolute force tolerance instead of --ftol.
    #[arg(long, allow_hyphen_values = true)]
    pub ftol_abs: Option<f64>,
}

impl ForcingArgs {
    /// Checks the forcing against the packing it acts on: an absolute tolerance must lie below
    /// the mean contact force (else the unforced packing already counts as relaxed); forcing far
    /// beyond the paper's regime (Appendix A: f0, f2 ≲ P_init) is legal but warned about.
    pub fn check_against(&self, packing: &isojam::packing::Packing) -> anyhow::Result<()> {
        let mean_force = packing.mean_contact_force();
        if let Some(f) = self.ftol_abs {
            if !(f > 0.0 && f < mean_force) {
                return Err(isojam::IsojamError::invalid(
                    "ftol-abs",
                    f,
                    format!(
                        "in (0, {mean_force:.3e}): below the packing's mean contact force, or its unforced state already passes"
                    ),
                )
                .into());
            }
        }
        let p = packing.meta.state.pressure;
        for (flag, v) in [("f0", self.f0), ("f2", self.f2)] {
            warn_regime(flag, v.abs() <= 10.0 * p, &format!(
                "|{v:e}| is more than 10 P_init = {:.2e}: the paper's forcing stays ≲ P_init (Appendix A) and the ring may tear out of the packing",
                10.0 * p
            ));
        }
        Ok(())
    }

    /// The response spec at ring radius `r_in`, FIRE at the law's default time step.
    pub fn spec(&self, r_in: f64, law: Law) -> ResponseSpec {
        let mut spec = ResponseSpec::new(law, r_in, self.f0, self.f2);
        spec.edge = self.forcing;
        spec.ftol = match self.ftol_abs {
            Some(f) => Tolerance::Absolute(f),
            None => Tolerance::Relative(self.ftol),
        };
        spec
    }
}

/// Prints a warning on stderr when a legal value lies outside the regime the paper studied.
pub fn warn_regime(flag: &str, inside: bool, why: &str) {
    if !inside {
        eprintln!("warning: --{flag}: {why}; computed anyway");
    }
}

/// Warns when Δφ leaves [1e-3, 0.1], the range of the paper's Fig. 4 (its simulations span
/// 0.006 to 0.1).
pub fn warn_dphi_regime(flag: &str, dphi: f64) {
    warn_regime(
        flag,
        (1e-3..=0.1).contains(&dphi),
        &format!("Δφ = {dphi:e} is outside [1e-3, 0.1], the range of the paper's Fig. 4 and simulations (0.006 to 0.1)"),
    );
}

/// A path a command reads or writes, for [`refuse_output_over_input`]: a file, or a folder
/// and the files in it that the command reads or writes (a packing folder: `disks.csv` and
/// `packing.json`).
pub enum Place<'a> {
    File(&'static str, &'a Path),
    Folder(&'static str, &'a Path, &'static [&'static str]),
}

/// The files of a packing folder.
pub const PACKING_FILES: &[&str] = &["disks.csv", "packing.json"];

impl Place<'_> {
    fn flag(&self) -> &'static str {
        match self {
            Place::File(f, _) | Place::Folder(f, _, _) => f,
        }
    }

    fn path(&self) -> &Path {
        match self {
            Place::File(_, p) | Place::Folder(_, p, _) => p,
        }
    }

    /// The path itself and every file named in it.
    fn paths(&self) -> Vec<PathBuf> {
        match self {
            Place::File(_, p) => vec![p.to_path_buf()],
            Place::Folder(_, p, files) => std::iter::once(p.to_path_buf())
                .chain(files.iter().map(|f| p.join(f)))
                .collect(),
        }
    }
}

/// Whether two paths name the same file or folder: the same inode when both exist (hard and
/// symbolic links, `./` and `..` detours), else the same path once its existing parent is
/// resolved.
fn same_place(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        return x.dev() == y.dev() && x.ino() == y.ino();
    }
    let resolve = |p: &Path| -> Option<PathBuf> {
        let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
        let parent = parent.unwrap_or(Path::new(".")).canonicalize().ok()?;
        Some(parent.join(p.file_name()?))
    };
    match (resolve(a), resolve(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// Refuses, before anything is read or computed, a command whose output would replace one of
/// its own inputs (`contacts --packing P --out P/disks.csv` overwrote the packing with its
/// contact table and exited 0): an output path, or a file an output folder receives, that is
/// an input path or a file an input folder is read from. The error names the output's flag,
/// the input's flag and the file.
pub fn refuse_output_over_input(outputs: &[Place], inputs: &[Place]) -> anyhow::Result<()> {
    for out in outputs {
        for input in inputs {
            for o in out.paths() {
                if let Some(i) = input.paths().iter().find(|i| same_place(&o, i)) {
                    let what = if i.as_path() == input.path() {
                        format!("--{}", input.flag())
                    } else {
                        let name = i.file_name().unwrap_or_default().to_string_lossy();
                        format!("{name} of --{} {}", input.flag(), input.path().display())
                    };
                    return Err(isojam::IsojamError::invalid(
                        out.flag(),
                        out.path().display(),
                        format!(
                            "a path that is none of the command's inputs: {} is {what}, which the command reads (writing it would destroy the input)",
                            o.display()
                        ),
                    )
                    .into());
                }
            }
        }
    }
    Ok(())
}
