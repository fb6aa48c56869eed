//! `isojam run` and `isojam scenes`: experiments as data.

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::experiments::run::{rows_csv, run_scene_cached};
use isojam::experiments::scene::{Scene, EMBEDDED};
use std::path::PathBuf;

/// Run a scene (an embedded name such as fig3b, or a TOML file): generate or reuse its
/// packings, run every relaxation and write DIR/relaxations.csv and DIR/summary.json.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Embedded scene name (see `isojam scenes`) or path to a scene TOML file.
    pub scene: String,
    /// Paper sizes (the scene's [full] overrides).
    #[arg(long)]
    pub full: bool,
    /// Output folder (packings are cached in DIR/packings/ unless --packings is given).
    #[arg(long, default_value = "out/run")]
    pub out: PathBuf,
    /// Packing cache shared between runs (for example the Fig. 4a and 4b grids, which use the
    /// same packings at Δφ = 0.03); default DIR/packings.
    #[arg(long)]
    pub packings: Option<PathBuf>,
}

/// Runs `isojam run`.
pub fn run(a: &RunArgs, json: bool) -> anyhow::Result<()> {
    let scene = Scene::load(&a.scene)?;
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
    let cache = a.packings.clone().unwrap_or_else(|| a.out.join("packings"));
    let result = run_scene_cached(&scene, a.full, &cache, &progress);
    bar.finish_and_clear();
    let result = result?;
    isojam::io::write_atomic(
        &a.out.join("relaxations.csv"),
        rows_csv(&result.rows).as_bytes(),
    )?;
    let summary = serde_json::json!({
        "scene": result.scene,
        "paper": scene.paper,
        "full": result.full,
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
            "{} ({}): {} relaxations in {:.1} s -> {}",
            result.scene,
            scene.paper,
            result.rows.len(),
            result.seconds,
            a.out.display()
        );
        for f in &result.fits {
            let e = |x: Option<isojam::experiments::run::Estimate>| {
                x.map_or("n/a".to_string(), |v| {
                    format!("{:.3e} ± {:.1e}", v.value, v.stderr)
                })
            };
            println!(
                "  N = {}, Δφ = {:.4}, r_out/r_in = {:.2} (r_in = {:.2}): {} of {} elastic\n    \
                 α = {}  γ = {}  B = {}  β = {}  α(combined) = {}  α(theory) = {}",
                f.n,
                f.dphi,
                f.ratio,
                f.r_in,
                f.elastic,
                f.relaxations,
                e(f.alpha),
                e(f.gamma),
                e(f.b),
                e(f.beta),
                e(f.alpha_combined),
                f.alpha_theory.map_or("n/a".into(), |v| format!("{v:.3e}")),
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
