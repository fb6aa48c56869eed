//! `isojam probe`: a packing's response to a small random test force.

use clap::Args;
use isojam::experiments::stability::stability_probe;
use std::path::PathBuf;

/// Apply seeded random radial forces (torque-free), up to `amplitude` × mean contact force, to every disk,
/// relax, and report energy, contacts kept and displacements.
#[derive(Debug, Args)]
pub struct ProbeArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// Force per disk relative to the mean contact force (> 0).
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub amplitude: f64,
    /// Seed of the force directions.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Relative force tolerance of the relaxation.
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    pub ftol: f64,
}

/// Runs `isojam probe`.
pub fn run(a: &ProbeArgs, json: bool) -> anyhow::Result<()> {
    let p = isojam::packing::read_packing(&a.packing)?;
    let r = stability_probe(&p, a.amplitude, a.seed, a.ftol)?;
    if json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "energy/disk {:.3e}; force {:.3e}: kept {}/{} contacts ({:.1} %), gained {}; \
             displacement max {:.3e} rms {:.3e} D; {} iterations",
            r.energy_per_disk,
            r.force,
            r.contacts_kept,
            r.contacts_before,
            100.0 * r.kept_fraction,
            r.contacts_gained,
            r.max_displacement,
            r.rms_displacement,
            r.iterations
        );
    }
    Ok(())
}
