//! `isojam pack-cost` and `isojam anneal-schedule`: what a packing costs, and what its
//! annealing schedule buys downstream.

use clap::Args;
use isojam::experiments::packing_cost::{cost_scan, n_slope, schedule_scan, COST_POINTS};
use std::path::PathBuf;

/// Time one annealed packing at the paper's P_init (seed 1, one core) for N from 700 to 13000
/// at Δφ = 0.03 and for Δφ from 0.006 to 0.1 at N = 6700; write FILE (CSV) and the log–log
/// slope of seconds against N.
#[derive(Debug, Args)]
pub struct PackCostArgs {
    /// Output CSV.
    #[arg(long, default_value = "out/packing_cost.csv")]
    pub out: PathBuf,
}

/// Runs `isojam pack-cost`.
pub fn run_cost(a: &PackCostArgs, json: bool) -> anyhow::Result<()> {
    let rows = cost_scan(&COST_POINTS)?;
    isojam::io::write_atomic(&a.out, isojam::io::csv_string(&rows)?.as_bytes())?;
    let slope = n_slope(&rows);
    if json {
        println!("{}", serde_json::json!({ "rows": rows, "n_slope": slope }));
    } else {
        for r in &rows {
            println!(
                "N = {:6}, Δφ = {:5}: {:6.1} s, {:7} FIRE iterations, {} Langevin steps",
                r.n, r.dphi, r.seconds, r.iterations, r.langevin_steps
            );
        }
        if let Some(s) = slope {
            println!("seconds ∝ N^{s:.2} at Δφ = 0.03 -> {}", a.out.display());
        }
    }
    Ok(())
}

/// Run the quick Fig. 3b scene (N = 1700, three packings) on packings annealed by several
/// schedules (cycles, hold and cool lengths) and compare cost with energy per disk, the share
/// of elastic relaxations and α's scatter; write DIR/anneal_schedule.csv.
#[derive(Debug, Args)]
pub struct ScheduleArgs {
    /// Output folder (packings cached under it per schedule).
    #[arg(long, default_value = "out/anneal_schedule")]
    pub out: PathBuf,
}

/// Runs `isojam anneal-schedule`.
pub fn run_schedule(a: &ScheduleArgs, json: bool) -> anyhow::Result<()> {
    let rows = schedule_scan(&a.out)?;
    isojam::io::write_atomic(
        &a.out.join("anneal_schedule.csv"),
        isojam::io::csv_string(&rows)?.as_bytes(),
    )?;
    if json {
        println!("{}", serde_json::to_string(&rows)?);
    } else {
        for r in &rows {
            println!(
                "{} cycles, hold {}, cool {}: {:.1} s per packing, E/N {:.3e}, {:.0} % elastic, α = {}",
                r.cycles,
                r.hold_steps,
                r.cool_steps,
                r.seconds,
                r.energy_per_disk,
                100.0 * r.elastic_fraction,
                match (r.alpha, r.alpha_stderr) {
                    (Some(v), Some(e)) => isojam::audit::rounding::pm(v, e),
                    _ => "n/a".into(),
                }
            );
        }
    }
    Ok(())
}
