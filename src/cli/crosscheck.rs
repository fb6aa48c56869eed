//! `isojam crosscheck`: a scene's relaxations from the same start states by isojam and by
//! LAMMPS or the overdamped flow, every pair classified.

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::audit::report::crosscheck::{section, FIGURE};
use isojam::audit::report::document::{html, markdown};
use isojam::audit::report::plots::crosscheck_differences;
use isojam::audit::Switches;
use isojam::experiments::crosscheck::{crosscheck, crosscheck_csv, Against, Class};
use isojam::experiments::run::rows_csv;
use isojam::experiments::scene::{Scene, EMBEDDED};
use isojam::forcing::EdgeRule;
use std::path::PathBuf;

/// Relax every relaxation of a scene from the same start states with isojam and with a second
/// engine — LAMMPS (the same ring, amplitudes, edge rule and force threshold) or the
/// overdamped flow (the same ring and amplitudes, both engines with the ring frozen) — and
/// classify each pair: same minimum, different minimum, counted by one engine only, counted
/// by neither. Writes DIR/crosscheck.csv, DIR/crosscheck.md, DIR/crosscheck.html,
/// DIR/crosscheck.svg and each engine's DIR/isojam/relaxations.csv and
/// DIR/lammps/relaxations.csv (DIR/overdamped/relaxations.csv).
#[derive(Debug, Args)]
pub struct CrosscheckArgs {
    /// Embedded scene name (see `isojam scenes`) or path to a scene TOML file; not a
    /// quasistatic ramp (its steps would start from each engine's own previous state).
    pub scene: String,
    /// The scene's small [quick] variant instead of the paper's sizes.
    #[arg(long)]
    pub quick: bool,
    /// Packing cache, as `isojam run --packings`: packings already there (of the same scene)
    /// are reused, so a crosscheck after `isojam run` relaxes those very start states; default
    /// DIR/packings.
    #[arg(long)]
    pub packings: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out/crosscheck")]
    pub out: PathBuf,
    /// The two engines: isojam,lammps (LAMMPS's min_style fire) or isojam,overdamped (the
    /// overdamped flow dx/dt = F(x) with error control, the inherent state; it takes only the
    /// frozen ring, so both engines relax with the ring's membership frozen at the start
    /// state and minimise the same energy).
    #[arg(long, default_value = "isojam,lammps", value_name = "LIST")]
    pub engines: String,
    /// MPI ranks of each LAMMPS relaxation (ISOJAM_MPIRUN launches them; unused with the
    /// overdamped engine).
    #[arg(long, default_value_t = 1)]
    pub ranks: usize,
    /// The ring-edge rule instead of the scene's `forcing.edge`, for both engines (dynamic,
    /// frozen or dynamic-then-frozen:N; a deck cannot carry dynamic-until-still; only frozen
    /// with isojam,overdamped).
    #[arg(long, value_parser = super::args::edge, value_name = "RULE")]
    pub edge: Option<EdgeRule>,
}

/// Runs `isojam crosscheck`.
pub fn run(a: &CrosscheckArgs, json: bool) -> anyhow::Result<()> {
    use super::args::{refuse_output_over_input, Place};
    // before anything is made: the engine can run here (a missing lmp names ISOJAM_LMP)
    let against = Against::parse(&a.engines, a.ranks)?;
    against.check()?;
    if let (Against::Overdamped, Some(edge)) = (against, a.edge) {
        if edge != EdgeRule::Frozen {
            return Err(isojam::IsojamError::invalid(
                "edge",
                edge,
                "frozen with --engines isojam,overdamped (the overdamped flow takes only the frozen ring)",
            )
            .into());
        }
    }
    let mut scene = Scene::load(&a.scene)?;
    Switches {
        edge: a.edge,
        ..Switches::default()
    }
    .apply(&mut scene);
    let cache = a.packings.clone().unwrap_or_else(|| a.out.join("packings"));
    if !EMBEDDED.iter().any(|(n, _)| *n == a.scene) {
        refuse_output_over_input(
            &[Place::Folder("out", &a.out, &["crosscheck.csv"])],
            &[Place::File("scene", std::path::Path::new(&a.scene))],
        )?;
    }
    isojam::io::check_writable_dir(&a.out)
        .with_context(|| format!("--out {} cannot hold the crosscheck", a.out.display()))?;
    isojam::io::check_writable_dir(&cache)
        .with_context(|| format!("the packing cache {} cannot be written", cache.display()))?;
    let _lock = isojam::io::DirLock::acquire(&a.out, &format!("isojam crosscheck {}", a.scene))?;
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{elapsed_precise}] {bar:30} {pos}/{len} relaxations (isojam, then {msg})",
        )
        .expect("static template"),
    );
    bar.set_message(against.label());
    bar.set_prefix(format!("{} (packings first)", scene.name));
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let c = crosscheck(&scene, a.quick, &cache, against, &progress);
    bar.finish_and_clear();
    let c = c?;
    let write =
        |name: &str, text: &str| isojam::io::write_atomic(&a.out.join(name), text.as_bytes());
    write("crosscheck.csv", &crosscheck_csv(&c)?)?;
    write("isojam/relaxations.csv", &rows_csv(&c.isojam.rows)?)?;
    write(
        &format!("{}/relaxations.csv", against.name()),
        &rows_csv(&c.other.rows)?,
    )?;
    let blocks = section(&c);
    write("crosscheck.md", &markdown(&blocks))?;
    write(
        "crosscheck.html",
        &format!(
            "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>isojam crosscheck {}</title></head><body>\n{}</body></html>\n",
            c.scene,
            html(&blocks)
        ),
    )?;
    if let Ok(svg) = crosscheck_differences(&c) {
        write(&format!("{FIGURE}.svg"), &svg)?;
    }
    let table = c.table();
    let fit = |fits: &[isojam::experiments::run::GroupFit]| {
        fits.iter()
            .map(|f| {
                let k = &f.paper.coefficients;
                serde_json::json!({
                    "n": f.key.n, "ratio": f.ratio, "relaxations": f.converged,
                    "alpha": k.alpha, "b": k.b,
                })
            })
            .collect::<Vec<_>>()
    };
    if json {
        let by_amplitude: Vec<serde_json::Value> = table
            .iter()
            .map(|(kind, amp, counts)| {
                let mut v = serde_json::json!({"kind": kind, "amplitude": amp});
                for (c, n) in Class::ALL.iter().zip(counts) {
                    v[c.name(against)] = (*n).into();
                }
                v
            })
            .collect();
        let o = against.name();
        let mut v = serde_json::json!({
            "scene": c.scene,
            "quick": c.quick,
            "pairs": c.pairs.len(),
            "by_amplitude": by_amplitude,
            "isojam": fit(&c.isojam.fits),
            "both_isojam": fit(&c.both_isojam),
            "isojam_seconds": c.isojam.seconds,
            "cost_ratio": c.cost_ratio(),
            "out": a.out.display().to_string(),
        });
        v[o] = fit(&c.other.fits).into();
        v[format!("both_{o}")] = fit(&c.both_other).into();
        v[format!("{o}_seconds")] = c.other.seconds.into();
        v["cpu_seconds"] = c.cpu_seconds.map(|(a, b)| vec![a, b]).into();
        v["cpu_ratio"] = c.cpu_ratio().into();
        println!("{v}");
        return Ok(());
    }
    let other = against.label();
    println!(
        "{}: {} pairs, isojam {:.1} s, {other} {:.1} s ({other}/isojam per relaxation {}) -> {}",
        c.scene,
        c.pairs.len(),
        c.isojam.seconds,
        c.other.seconds,
        c.cost_ratio().map_or("n/a".into(), |r| format!("{r:.2}")),
        a.out.display()
    );
    if let Some((x, y)) = c.cpu_seconds {
        println!(
            "  CPU seconds: isojam {x:.1}, {other} {y:.1} ({other}/isojam per relaxation {})",
            c.cpu_ratio().map_or("n/a".into(), |r| format!("{r:.2}"))
        );
    }
    let names: Vec<&str> = Class::ALL.iter().map(|c| c.name(against)).collect();
    println!("  kind       |f|       {}", names.join("  "));
    for (kind, amp, counts) in &table {
        let cells: Vec<String> = counts
            .iter()
            .zip(&names)
            .map(|(n, name)| format!("{n:>w$}", w = name.len()))
            .collect();
        println!(
            "  {:10} {amp:<9e} {}",
            format!("{kind:?}"),
            cells.join("  ")
        );
    }
    for (who, engine, fits) in [
        ("isojam", "its own counted", &c.isojam.fits),
        (other, "its own counted", &c.other.fits),
        ("isojam", "both counted", &c.both_isojam),
        (other, "both counted", &c.both_other),
    ] {
        for f in fits.iter() {
            let e = |x: Option<isojam::experiments::run::Estimate>| {
                x.map_or("n/a".to_string(), |v| {
                    isojam::audit::rounding::pm(v.value, v.stderr)
                })
            };
            let k = &f.paper.coefficients;
            println!(
                "  {who}, {engine}: {} of {}: α = {}  B = {}",
                f.converged,
                f.relaxations,
                e(k.alpha),
                e(k.b)
            );
        }
    }
    Ok(())
}
