//! `isojam fire-step`: FIRE's time step against cost and outcome on one packing.

use clap::Args;
use isojam::experiments::fire_step::{scan, to_csv};
use std::path::PathBuf;

/// Relax one packing perturbed by 0.002 D and under the Fig. 3b ring forcing (r_out/r_in = 8,
/// f2 = 1e-4) with several FIRE steps dt and caps dt_max; compare each with the default
/// (dt = 0.1, dt_max = 1): iterations, seconds, same minimum or not. Writes FILE (CSV).
#[derive(Debug, Args)]
pub struct FireStepArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// Output CSV.
    #[arg(long, default_value = "out/fire_step.csv")]
    pub out: PathBuf,
}

/// Runs `isojam fire-step`.
pub fn run(a: &FireStepArgs, json: bool) -> anyhow::Result<()> {
    use super::args::{refuse_output_over_input, Place, PACKING_FILES};
    refuse_output_over_input(
        &[Place::File("out", &a.out)],
        &[Place::Folder("packing", &a.packing, PACKING_FILES)],
    )?;
    let p = isojam::packing::read_packing(&a.packing)?;
    let rows = scan(&p)?;
    isojam::io::write_atomic(&a.out, to_csv(&rows)?.as_bytes())?;
    if json {
        println!("{}", serde_json::to_string(&rows)?);
    } else {
        for r in &rows {
            println!(
                "{:9} dt {:4} dt_max {:4}: {:?} in {:6} iterations, {:6.2} s, same minimum {} (max |Δx| {:.1e} D)",
                r.case, r.dt, r.dt_max, r.termination, r.iterations, r.seconds, r.same_minimum, r.max_position_change
            );
        }
        println!("-> {}", a.out.display());
    }
    Ok(())
}
