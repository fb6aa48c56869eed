//! Parsers of shared command-line values, with messages naming the parameter and its range.

use clap::Args;
use isojam::contact::Law;
use isojam::experiments::response::ResponseSpec;
use isojam::forcing::EdgeRule;
use isojam::geometry::WallCurvature;
use isojam::minimise::{FireParams, Tolerance};
use isojam::packing::Protocol;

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

/// `--forcing dynamic|frozen|dynamic-then-frozen[:N]`.
pub fn edge(s: &str) -> Result<EdgeRule, String> {
    EdgeRule::parse(s).map_err(|e| e.to_string())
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
    /// Ring-edge rule: dynamic, frozen or dynamic-then-frozen[:N] (default N = 20000).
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
        let p = packing.meta.pressure;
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
        let mut spec = ResponseSpec::new(r_in, self.f0, self.f2);
        spec.edge = self.forcing;
        spec.fire = FireParams::with_dt(FireParams::default_dt(law));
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
