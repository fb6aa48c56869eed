//! `isojam speed-accuracy`: the error of α against CPU seconds over settings of N, force
//! tolerance, packings and relaxation method, with its Pareto front.

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::experiments::scene::Scene;
use isojam::experiments::speed_accuracy::{
    chosen_default, default_grid, describe, quick_grid, reference, run_grid, to_csv,
};
use std::path::PathBuf;

/// Rerun the Fig. 3b α measurement over a grid of settings (N, relative force tolerance,
/// packings, FIRE, damped dynamics or LAMMPS FIRE); write DIR/speed_accuracy.csv and DIR/speed_accuracy.svg.
/// Packings are cached in DIR/packings/ and shared between settings; each setting's cost
/// counts its packings' generation seconds.
#[derive(Debug, Args)]
pub struct SpeedArgs {
    /// Output folder.
    #[arg(long, default_value = "out/speed_accuracy")]
    pub out: PathBuf,
    /// A small grid (N ≤ 500) of a minute or so instead of the default one.
    #[arg(long)]
    pub quick: bool,
    /// Also write the CSV to ROOT/reference/speed_accuracy.csv and its record to
    /// ROOT/reference/PROVENANCE.json (ROOT: the repository's root).
    #[arg(long, value_name = "ROOT", conflicts_with = "quick")]
    pub record: Option<PathBuf>,
}

/// The file `--record` writes, relative to the repository root.
const REFERENCE_FILE: &str = "reference/speed_accuracy.csv";

/// Runs `isojam speed-accuracy`.
pub fn run(a: &SpeedArgs, json: bool) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let base = Scene::load("fig3b")?;
    let grid = if a.quick {
        quick_grid()
    } else {
        default_grid()
    };
    let bar = ProgressBar::new(grid.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "speed-accuracy [{elapsed_precise}] {bar:30} {pos}/{len} settings",
        )
        .expect("static template"),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(500));
    let progress = |done: usize, _total: usize| bar.set_position(done as u64);
    // LAMMPS settings run where `lmp` is installed, and are left out otherwise
    let external = isojam::experiments::speed_lammps::installed_engines();
    if external.is_empty() {
        eprintln!("lmp not found: the LAMMPS settings of the grid are left out");
    }
    let points = run_grid(&base, &grid, &a.out, &external, &progress);
    bar.finish_and_clear();
    let points = points?;
    let csv = to_csv(&points)?;
    isojam::io::write_atomic(&a.out.join("speed_accuracy.csv"), csv.as_bytes())?;
    if let Some(root) = &a.record {
        isojam::io::write_atomic(&root.join(REFERENCE_FILE), csv.as_bytes())?;
        let protocol = format!(
            "α and B of Eq. 2 (the paper's reading of Fig. 3b: every converged relaxation with its ring intact, r_out/r_in = 8, Δφ = 0.03 from P_init, annealed packings, seeds 1..k) over {} settings of N, relative ftol, packings, method (fire, damped, lammps-fire where installed) and design (dipolar: the dipolar sweep only, both signs; paper-grid: the scene's whole grid); a k-packing point is the fit on the first k seeds of its run; seconds = relaxation plus packing-generation seconds of the setting, on {} cores",
            points.len(),
            rayon::current_num_threads()
        );
        let record = isojam::provenance::record_of(
            root,
            REFERENCE_FILE,
            &protocol,
            "isojam speed-accuracy --out out/speed_accuracy --record .",
        )?;
        isojam::provenance::record_files(root, None, vec![record])?;
    }
    let svg = isojam::audit::report::plots::speed_accuracy(&points).map_err(anyhow::Error::msg)?;
    isojam::io::write_atomic(&a.out.join("speed_accuracy.svg"), svg.as_bytes())?;
    let seconds = start.elapsed().as_secs_f64();
    let chosen = chosen_default(&points).map(|p| describe(&p.setting));
    let r = reference(&points).map(|i| points[i]);
    if json {
        println!(
            "{}",
            serde_json::json!({
                "out": a.out.display().to_string(),
                "settings": points.len(),
                "reference": r.map(|p| describe(&p.setting)),
                "reference_alpha": r.map(|p| p.alpha),
                "reference_stderr": r.map(|p| p.alpha_stderr),
                "chosen_default": chosen,
                "seconds": seconds,
            })
        );
    } else {
        for p in &points {
            println!(
                "{:60} α = {:>7.0} ± {:>5.0}  B = {:>5.2} ± {:>4.2}  {:>8.2} s  error {:>6.0}{}",
                describe(&p.setting),
                p.alpha,
                p.alpha_stderr,
                p.b,
                p.b_stderr,
                p.seconds,
                p.error,
                if p.pareto { "  pareto" } else { "" }
            );
        }
        if let Some(r) = r {
            println!(
                "reference: {} (α = {:.1} ± {:.1}); chosen default: {}; {seconds:.0} s wall -> {}",
                describe(&r.setting),
                r.alpha,
                r.alpha_stderr,
                chosen.unwrap_or_else(|| "none".into()),
                a.out.display()
            );
        }
    }
    Ok(())
}
