//! `isojam bench --vs lammps`: the same relaxation with isojam and LAMMPS, as a ratio.

use clap::{Args, ValueEnum};
use isojam::decks::bench::{versus_lammps, versus_liggghts, EngineRun};
use isojam::minimise::DampedParams;
use std::path::PathBuf;

/// Engines to compare against.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Versus {
    /// FIRE against LAMMPS `min_style fire` (serial and on more ranks).
    Lammps,
    /// Damped dynamics against LIGGGHTS `nve/sphere` + `viscous` for the same step count.
    Liggghts,
}

/// Relax the same perturbed start state to the same max|F| tolerance with isojam's FIRE and
/// LAMMPS `min_style fire` (serial and on more ranks), or with isojam's damped dynamics and
/// LIGGGHTS's (same steps), timing both in one run.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Engine to compare against.
    #[arg(long = "vs", value_enum, default_value = "lammps")]
    pub versus: Versus,
    /// Packing folder.
    #[arg(long)]
    pub packing: PathBuf,
    /// Displacement of every disk in the start state (units of D).
    #[arg(long, default_value_t = 0.002, allow_hyphen_values = true)]
    pub perturb: f64,
    /// Absolute tolerance on max|F|.
    #[arg(long, default_value_t = 1e-10, allow_hyphen_values = true)]
    pub ftol: f64,
    /// MPI rank counts for LAMMPS.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub ranks: Vec<usize>,
    /// Damped dynamics (--vs liggghts): time step.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub dt: f64,
    /// Damped dynamics (--vs liggghts): drag coefficient γ.
    #[arg(long, default_value_t = 0.2, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Folder for the engine's deck and logs.
    #[arg(long, default_value = "out/bench")]
    pub out: PathBuf,
}

/// Runs `isojam bench`.
pub fn run(a: &BenchArgs, json: bool) -> anyhow::Result<()> {
    use super::args::{refuse_output_over_input, Place, PACKING_FILES};
    // the engines' decks, dumps and logs go to --out: never into the packing's own folder
    refuse_output_over_input(
        &[Place::Folder("out", &a.out, &[])],
        &[Place::Folder("packing", &a.packing, PACKING_FILES)],
    )?;
    let p = isojam::packing::read_packing(&a.packing)?;
    let r = match a.versus {
        Versus::Lammps => {
            let isojam_ring = |p: &isojam::packing::Packing,
                               spec: &isojam::forcing::ResponseSpec| {
                isojam::experiments::response::respond(p, spec).map(|(r, _)| r.relaxation)
            };
            versus_lammps(&p, a.perturb, a.ftol, &a.ranks, &a.out, &isojam_ring)?
        }
        Versus::Liggghts => {
            let params = DampedParams {
                dt: a.dt,
                gamma: a.gamma,
            };
            let r = versus_liggghts(&p, a.perturb, a.ftol, params, &a.out)?;
            if json {
                println!("{}", serde_json::to_string(&r)?);
            } else {
                println!(
                    "N = {}, perturbation {} D, damped dynamics dt {} γ {}, isojam to max|F| < {:e}",
                    r.n, r.perturbation, params.dt, params.gamma, r.ftol
                );
                print_runs(&r.runs);
                println!(
                    "  final positions differ by at most {:.2e} D; isojam is {:.1}x faster than LIGGGHTS",
                    r.max_position_difference, r.speedup
                );
            }
            return Ok(());
        }
    };
    if json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "N = {}, perturbation {} D, max|F| < {:e}",
            r.n, r.perturbation, r.ftol
        );
        print_runs(&r.runs);
        println!(
            "  the ring relaxation (r_out/r_in = 2, f2 = 1e-5, 1e-9 of the mean contact force):"
        );
        print_runs(&r.ring);
        if let Some(s) = r.speedup_vs_serial {
            println!("  isojam is {s:.1}x faster than serial LAMMPS");
        }
        if let Some(s) = r.speedup_vs_serial_without_fixes {
            println!(
                "  ({s:.1}x against serial LAMMPS less its time in fixes, the atom-style wall)"
            );
        }
    }
    Ok(())
}

fn print_runs(runs: &[EngineRun]) {
    for e in runs {
        println!(
            "  {:34} ranks {}  {:7} iterations  {:8.3} s  {:6.1} ns/disk-step  max|F| {:.2e}  ({}){}",
            e.engine,
            e.ranks,
            e.iterations,
            e.seconds,
            e.ns_per_disk_step,
            e.final_max_force,
            e.stopping,
            e.modify_seconds
                .map_or(String::new(), |m| format!(", {m:.3} s in fixes"))
        );
    }
}
