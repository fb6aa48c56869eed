//! `isojam fire-reference`: FIRE's largest step against the overdamped flow's end states.

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::experiments::fire_reference::{
    fire_reference, settings, DEFAULT_CAPS, DEFAULT_EDGES, REFERENCE_FILE,
};
use isojam::experiments::scene::Scene;
use isojam::forcing::EdgeRule;
use std::path::PathBuf;

/// Relax every relaxation of a scene once by the overdamped flow (the inherent state of each
/// start state, the ring frozen at the start state) and once by FIRE per setting: each cap on
/// its largest step (dt_max = TMAX × dt) with the ring frozen at the start, then each later
/// freeze of the ring (--edges) at the default cap; tabulate per setting the share of FIRE's
/// relaxations that end in the flow's minimum, α and B of both on the same relaxations, FIRE's
/// iterations and CPU seconds per relaxation. Writes DIR/fire_reference.csv and
/// DIR/fire_reference.svg.
#[derive(Debug, Args)]
pub struct FireReferenceArgs {
    /// Embedded scene name or scene TOML file.
    #[arg(default_value = "fig3b")]
    pub scene: String,
    /// The scene's small [quick] variant instead of the paper's sizes.
    #[arg(long)]
    pub quick: bool,
    /// Packing cache, as `isojam run --packings` (default DIR/packings).
    #[arg(long)]
    pub packings: Option<PathBuf>,
    /// FIRE's caps dt_max / dt (each finite and ≥ 1; LAMMPS's min_modify tmax).
    #[arg(long, value_delimiter = ',', default_values_t = DEFAULT_CAPS.to_vec(), value_name = "LIST")]
    pub tmax: Vec<f64>,
    /// FIRE's ring-edge rules at the default cap, each a later freeze than the flow's (at the
    /// start state): dynamic-then-frozen:N, dynamic-until-still[:N] or dynamic.
    #[arg(long, value_delimiter = ',', value_parser = super::args::edge, default_value = DEFAULT_EDGES, value_name = "LIST")]
    pub edges: Vec<EdgeRule>,
    /// Output folder.
    #[arg(long, default_value = "out/fire_reference")]
    pub out: PathBuf,
    /// Also write the CSV to ROOT/reference/fire_reference.csv and its record to
    /// ROOT/reference/PROVENANCE.json (ROOT: the repository's root).
    #[arg(long, value_name = "ROOT")]
    pub record: Option<PathBuf>,
}

/// Runs `isojam fire-reference`.
pub fn run(a: &FireReferenceArgs, json: bool) -> anyhow::Result<()> {
    let scene = Scene::load(&a.scene)?;
    let cache = a.packings.clone().unwrap_or_else(|| a.out.join("packings"));
    isojam::io::check_writable_dir(&a.out)
        .with_context(|| format!("--out {} cannot hold the study", a.out.display()))?;
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "fire-reference [{elapsed_precise}] {bar:30} {pos}/{len} relaxations (the flow, then FIRE per cap)",
        )
        .expect("static template"),
    );
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let r = fire_reference(
        &scene,
        a.quick,
        &cache,
        &settings(&a.tmax, &a.edges),
        &progress,
    );
    bar.finish_and_clear();
    let r = r?;
    let csv = isojam::io::csv_string(&r.rows)?;
    isojam::io::write_atomic(&a.out.join("fire_reference.csv"), csv.as_bytes())?;
    if let Some(root) = &a.record {
        isojam::io::write_atomic(&root.join(REFERENCE_FILE), csv.as_bytes())?;
        let protocol = format!(
            "scene {}{}: every relaxation by the overdamped flow (default tolerances, the inherent state of each start state, the ring frozen at the start state) and by FIRE at dt_max = tmax × dt for tmax in {:?} with the ring frozen at the start state, then at tmax = 10 with the edge rules {}, all to the scene's relative force tolerance; share_inherent = pairs in the same minimum (P_b, S_b within 1e-3 relative or 1e-9 absolute) over all pairs; α, B: the paper's regressions through the origin over the dipolar pairs both count; cpu_seconds: the process's CPU seconds per relaxation while FIRE ran, on {} cores (the flow: {:.3} s)",
            r.scene,
            if r.quick { " (quick)" } else { "" },
            a.tmax,
            a.edges
                .iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            rayon::current_num_threads(),
            r.flow_cpu_seconds
        );
        let command = format!(
            "isojam fire-reference {}{} --tmax {} --edges {} --out out/fire_reference --record .",
            a.scene,
            if a.quick { " --quick" } else { "" },
            a.tmax
                .iter()
                .map(|t| t.to_string())
                .collect::<Vec<_>>()
                .join(","),
            a.edges
                .iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join(",")
        );
        let record = isojam::provenance::record_of(root, REFERENCE_FILE, &protocol, &command)?;
        isojam::provenance::record_files(root, None, vec![record])?;
    }
    if let Ok(svg) = isojam::audit::report::plots::fire_reference(&r.rows) {
        isojam::io::write_atomic(&a.out.join("fire_reference.svg"), svg.as_bytes())?;
    }
    if json {
        println!(
            "{}",
            serde_json::json!({
                "scene": r.scene, "quick": r.quick, "rows": r.rows,
                "flow_cpu_seconds": r.flow_cpu_seconds, "out": a.out.display().to_string(),
            })
        );
        return Ok(());
    }
    println!(
        "{}{}: the flow {:.3} CPU s per relaxation -> {}",
        r.scene,
        if r.quick { " (quick)" } else { "" },
        r.flow_cpu_seconds,
        a.out.display()
    );
    let opt = |v: Option<f64>| v.map_or("n/a".into(), |v| format!("{v:.1}"));
    for c in &r.rows {
        println!(
            "  tmax {:>5} (dt_max {:.3}), {}: {} of {} in the flow's minimum, FIRE counts {}, α FIRE {} / flow {} on {} dipolar, {:.0} iterations (max {}), {:.3} CPU s per relaxation",
            c.fire_tmax,
            c.dt_max,
            c.edge,
            c.inherent,
            c.relaxations,
            c.fire_counts,
            opt(c.alpha_fire),
            opt(c.alpha_flow),
            c.dipolar_fitted,
            c.iterations_mean,
            c.iterations_max,
            c.cpu_seconds
        );
    }
    Ok(())
}
