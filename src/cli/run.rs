//! `isojam run` and `isojam scenes`: experiments as data.

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::audit::Switches;
use isojam::experiments::response::CountRule;
use isojam::experiments::run::{rows_csv, run_scene_cached};
use isojam::experiments::scene::{Scene, EMBEDDED};
use isojam::forcing::EdgeRule;
use std::path::PathBuf;

/// Run a scene (an embedded name such as fig3b, or a TOML file): generate or reuse its
/// packings, run every relaxation and write DIR/relaxations.csv and DIR/summary.json.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Embedded scene name (see `isojam scenes`) or path to a scene TOML file.
    pub scene: String,
    /// The scene's small [quick] variant instead of the paper's sizes.
    #[arg(long)]
    pub quick: bool,
    /// Paper sizes (the default since scenes version 2; kept so older scripts still run).
    #[arg(long, conflicts_with = "quick")]
    pub full: bool,
    /// Output folder (packings are cached in DIR/packings/ unless --packings is given).
    #[arg(long, default_value = "out/run")]
    pub out: PathBuf,
    /// Packing cache shared between runs (for example the Fig. 4a and 4b grids, which use the
    /// same packings at Δφ = 0.03); default DIR/packings.
    #[arg(long)]
    pub packings: Option<PathBuf>,
    /// Run every relaxation to its own end (the paper as written), not stopping the ones that
    /// can no longer count (a forced disk more than D from r_in); sets the scene's
    /// `relax.early_stop = false`.
    #[arg(long)]
    pub no_early_stop: bool,
    /// The ring-edge rule instead of the scene's `forcing.edge` (dynamic, frozen,
    /// dynamic-then-frozen:N or dynamic-until-still[:N]).
    #[arg(long, value_parser = super::args::edge, value_name = "RULE")]
    pub edge: Option<EdgeRule>,
    #[command(flatten)]
    pub engine: super::args::EngineArgs,
    /// Which relaxations count toward the fits instead of the scene's `relax.count`:
    /// ring-intact or converged (the latter turns the early stop off).
    #[arg(long, value_parser = super::args::count, value_name = "RULE")]
    pub count: Option<CountRule>,
}

/// Runs `isojam run`.
pub fn run(a: &RunArgs, json: bool) -> anyhow::Result<()> {
    use super::args::{refuse_output_over_input, Place};
    let engine = a.engine.engine()?;
    // before anything is made: the engine can run here (a missing lmp names ISOJAM_LMP)
    engine.check()?;
    let mut scene = Scene::load(&a.scene)?;
    Switches {
        early_stop: scene.relax.early_stop && !a.no_early_stop,
        edge: a.edge,
        count: a.count,
        ..Switches::default()
    }
    .apply(&mut scene);
    scene.relax.engine = engine;
    let cache = a.packings.clone().unwrap_or_else(|| a.out.join("packings"));
    if !EMBEDDED.iter().any(|(n, _)| *n == a.scene) {
        refuse_output_over_input(
            &[Place::Folder(
                "out",
                &a.out,
                &["relaxations.csv", "summary.json"],
            )],
            &[Place::File("scene", std::path::Path::new(&a.scene))],
        )?;
    }
    // before any packing is made: the folders can be written, and no other run uses --out
    isojam::io::check_writable_dir(&a.out)
        .with_context(|| format!("--out {} cannot hold the run", a.out.display()))?;
    isojam::io::check_writable_dir(&cache)
        .with_context(|| format!("the packing cache {} cannot be written", cache.display()))?;
    let _lock = isojam::io::DirLock::acquire(&a.out, &format!("isojam run {}", a.scene))?;
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{elapsed_precise}] {bar:30} {pos}/{len} relaxations",
        )
        .expect("static template"),
    );
    bar.set_prefix(format!("{} (packings first)", scene.name));
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let result = run_scene_cached(&scene, a.quick, &cache, &progress);
    bar.finish_and_clear();
    let result = result?;
    if result.rows.is_empty() {
        // a plan that ran nothing is no result: say why instead of "0 relaxations", exit 2
        let why = result
            .failed
            .first()
            .map_or("the scene asked for none".to_string(), |f| {
                format!(
                    "the first (seed {}, r_in = {}): {}",
                    f.seed, f.r_in, f.error
                )
            });
        anyhow::bail!(
            "scene {} ran no relaxation ({} failed; {why}); nothing written to {}",
            result.scene,
            result.failed.len(),
            a.out.display()
        );
    }
    isojam::io::write_atomic(
        &a.out.join("relaxations.csv"),
        rows_csv(result.all_rows())?.as_bytes(),
    )?;
    let summary = serde_json::json!({
        "scene": result.scene,
        "engine": engine.name(),
        "paper": scene.paper,
        "quick": result.quick,
        "failed": result.failed,
        "seconds": result.seconds,
        "relaxations": result.rows.len(),
        "fits": result.fits,
        "version": isojam::VERSION,
    });
    isojam::io::write_atomic(
        &a.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    if json {
        println!("{summary}");
    } else {
        println!(
            "{} ({}, relaxed by {engine}): {} relaxations in {:.1} s -> {}",
            result.scene,
            scene.paper,
            result.rows.len(),
            result.seconds,
            a.out.display()
        );
        println!(
            "  {}",
            isojam::experiments::run::RelaxationTime::of(result.all_rows())
        );
        for f in &result.fits {
            let e = |x: Option<isojam::experiments::run::Estimate>| {
                x.map_or("n/a".to_string(), |v| {
                    isojam::audit::rounding::pm(v.value, v.stderr)
                })
            };
            let c = &f.paper.coefficients;
            println!(
                "  N = {}, Δφ = {:.4} (Z: {:.4}), r_out/r_in = {:.2} (r_in = {:.2}): {} of {} converged, {} elastic\n    \
                 paper's reading: α = {}  B = {}  β = {}  α' = {}  α(theory) = {}",
                f.key.n,
                f.dphi,
                f.dphi_z,
                f.ratio,
                f.r_in,
                f.converged,
                f.relaxations,
                f.elastic,
                e(c.alpha),
                e(c.b),
                e(c.beta),
                e(c.alpha_combined),
                f.alpha_theory.map_or("n/a".into(), |v| format!("{v:.0}")),
            );
        }
    }
    Ok(())
}

/// Runs `isojam scenes`: lists the embedded scenes.
pub fn list(json: bool) -> anyhow::Result<()> {
    let mut all = Vec::new();
    for (name, text) in EMBEDDED {
        let s = Scene::parse(text, name)?;
        all.push(serde_json::json!({"name": name, "paper": s.paper, "description": s.description}));
        if !json {
            println!("{name:8} {:14} {}", s.paper, s.description);
        }
    }
    if json {
        println!("{}", serde_json::Value::Array(all));
    }
    Ok(())
}
