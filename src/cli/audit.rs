//! `isojam audit`: the paper-claim audit report.

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::audit::decide::{self, Decision};
use isojam::audit::rounding::pm;
use isojam::audit::run::engine::EngineSwitch;
use isojam::audit::run::shard::{is_shard, run_shard, ShardOf, SHARD_FILE};
use isojam::audit::{
    collect, judge_and_write, parse_claims, report_from, AuditRow, Claim, Judged, Switches, Tally,
    Variant, CLAIMS_TOML,
};
use isojam::experiments::engine::Engine;
use isojam::experiments::response::CountRule;
use isojam::forcing::EdgeRule;
use std::path::PathBuf;
use std::sync::Mutex;

/// Judge every claim of reference/paper_claims.toml: theory claims exactly, simulation claims at
/// the paper's sizes (N ≈ 6700, three packings at the paper's Δφ ≈ 0.03) for Figs. 3, S4–S6,
/// S8, S9 and 4b; --full adds Fig. 4a's Δφ series and Fig. S7's N series; --quick runs every
/// scene small. Writes DIR/report.md, DIR/report.html (plots inline) and DIR/claims.csv.
#[derive(Debug, Args)]
pub struct AuditArgs {
    /// Add Fig. 4a (Δφ from 0.006 to 0.1) and Fig. S7 (N from 700 to 13000).
    #[arg(long, conflicts_with = "quick")]
    pub full: bool,
    /// Small scenes only, for a one-minute look (response claims are then inconclusive).
    #[arg(long)]
    pub quick: bool,
    /// Output folder.
    #[arg(long, default_value = "out/audit")]
    pub out: PathBuf,
    /// Run every relaxation to its own end (the paper as written), not stopping the ones that
    /// can no longer count (a forced disk more than D from r_in): for comparing verdicts.
    #[arg(long)]
    pub no_early_stop: bool,
    /// Run every scene under this ring-edge rule instead of its own (dynamic-then-frozen:20000):
    /// dynamic, frozen, dynamic-then-frozen:N or dynamic-until-still[:N]. Freezing once the
    /// packing stands still (dynamic-until-still) halves the relaxation seconds of the default
    /// audit and moves values within their path noise (docs/verdicts.md); the report names it.
    #[arg(long, value_parser = super::args::edge, value_name = "RULE", conflicts_with = "decide")]
    pub edge: Option<EdgeRule>,
    /// After the default audit (the pilot; reused from --out when it holds one), run a second
    /// stage on fresh packings sized to decide the headline claims, judged on its own
    /// (DIR/decide/).
    #[arg(long, conflicts_with_all = ["quick", "full"])]
    pub decide: bool,
    /// Wall-time budget of --decide's second stage, e.g. 20m, 900s, 1h.
    #[arg(long, default_value = "20m", value_parser = parse_duration, requires = "decide")]
    pub budget: f64,
    /// Run only the K-th of N deterministic slices of the relaxation batch (and the packings
    /// it needs), writing DIR/shard.json; merge and judge the N shards with
    /// `isojam report --from DIR1 DIR2 … --out DIR`. With --decide: the K-th slice of the
    /// second stage planned from the pilot already in --out (on N × this machine's cores),
    /// written to DIR/decide/shard-K-of-N/ (no top-up).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<ShardOf>,
    #[command(flatten)]
    pub engine: super::args::EngineArgs,
    /// With --engine lammps: only these scenes (comma-separated, e.g. fig3b,s4-s6) are relaxed
    /// by LAMMPS, the others by isojam; default every scene of the audit.
    #[arg(long, value_name = "LIST")]
    pub scenes: Option<String>,
    /// With --decide: record the second stage's claims as the repository's last decided
    /// verdict, ROOT/reference/decide/claims.csv with its provenance in
    /// ROOT/reference/PROVENANCE.json (ROOT: the repository root, e.g. `.`); the default
    /// report's headline shows it beside its own verdict.
    #[arg(
        long,
        value_name = "ROOT",
        requires = "decide",
        conflicts_with = "shard"
    )]
    pub record: Option<PathBuf>,
    /// Which relaxations count toward the fits: ring-intact (the default: converged with the
    /// forced disks still the ring) or converged (every converged relaxation, as LAMMPS counts
    /// and the paper's text reads; it turns the early stop off, so the run is slower).
    #[arg(long, value_parser = super::args::count, value_name = "RULE", conflicts_with = "decide")]
    pub count: Option<CountRule>,
}

/// The engine switch of `a` for the audit `variant`, checked before any work starts: a LAMMPS
/// that cannot run here is refused naming ISOJAM_LMP, `--scenes` must name the audit's own
/// scenes and needs `--engine lammps`, and `--decide` runs isojam's engine only.
fn engine_switch(a: &AuditArgs, variant: Variant) -> anyhow::Result<EngineSwitch> {
    let engine = a.engine.engine()?;
    if engine == Engine::Isojam {
        if let Some(list) = &a.scenes {
            return Err(isojam::IsojamError::invalid(
                "scenes",
                list,
                "only with --engine lammps (the scenes LAMMPS relaxes)",
            )
            .into());
        }
        return Ok(EngineSwitch::default());
    }
    if a.decide {
        anyhow::bail!(
            "invalid parameter `engine` = {}: allowed isojam with --decide (the second stage runs isojam's engine)",
            engine.name()
        );
    }
    engine.check()?;
    Ok(EngineSwitch::new(engine, a.scenes.as_deref(), variant)?)
}

/// A duration in seconds from `900`, `900s`, `20m` or `1h`.
fn parse_duration(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, unit) = match t.char_indices().find(|(_, c)| c.is_ascii_alphabetic()) {
        Some((i, _)) => t.split_at(i),
        None => (t, "s"),
    };
    let scale = match unit {
        "s" => 1.0,
        "m" | "min" => 60.0,
        "h" => 3600.0,
        _ => return Err(format!("unit `{unit}`: use s, m or h (e.g. 20m)")),
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v * scale),
        _ => Err(format!(
            "`{text}`: a positive duration such as 900s, 20m or 1h"
        )),
    }
}

/// Runs `isojam audit`.
pub fn run(a: &AuditArgs, json: bool) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let claims = parse_claims(CLAIMS_TOML)?;
    let variant = match (a.full, a.quick) {
        (true, _) => Variant::Full,
        (_, true) => Variant::Quick,
        _ => Variant::Paper,
    };
    let engine = engine_switch(a, variant)?;
    // before any work starts (an unwritable --out used to compute for minutes first): the
    // folder can be written, and no other audit or run is using it
    if let (true, Some(shard)) = (a.decide, a.shard) {
        return second_stage_shard(a, &claims, shard, json);
    }
    isojam::io::check_writable_dir(&a.out)
        .with_context(|| format!("--out {} cannot hold the audit", a.out.display()))?;
    let _lock = isojam::io::DirLock::acquire(&a.out, "isojam audit")?;
    let bar = Mutex::new(ProgressBar::new(0));
    if let Ok(b) = bar.lock() {
        b.set_style(
            ProgressStyle::with_template("audit [{elapsed_precise}] {bar:30} {pos}/{len} {msg}")
                .expect("static template"),
        );
        b.enable_steady_tick(std::time::Duration::from_millis(200));
    }
    let step = |msg: &str, done: usize, total: usize| {
        if let Ok(b) = bar.lock() {
            b.set_message(msg.to_string());
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let switches = Switches {
        early_stop: !a.no_early_stop,
        edge: a.edge,
        engine,
        count: a.count,
    };
    let pilot = if a.decide {
        decide::pilot(&a.out, &claims)
    } else {
        None
    };
    if let Some(shard) = a.shard {
        let record = run_shard(variant, &a.out, switches, shard, &step)?;
        if let Ok(b) = bar.lock() {
            b.finish_and_clear();
        }
        let relaxations: usize = record.outcomes.len();
        println!(
            "shard {shard}: {relaxations} of {} tasks in {:.0} s -> {}; merge all {} shards with `isojam report --from DIR1 DIR2 … --out DIR`",
            record.plan.tasks,
            record.seconds,
            a.out.join(SHARD_FILE).display(),
            shard.n
        );
        return Ok(());
    }
    let rows = match pilot {
        Some(rows) => rows,
        None => {
            let data = collect(variant, &a.out, switches, &step)?;
            let judged = judge_and_write(&claims, &data, &a.out, start)?;
            print_time(&judged);
            judged.rows
        }
    };
    if !a.decide {
        if let Ok(b) = bar.lock() {
            b.finish_and_clear();
        }
        return print_verdicts(&rows, &a.out, Some(start.elapsed().as_secs_f64()), json);
    }
    let cores = rayon::current_num_threads();
    let decided = decide::run(
        &decide::paper_design(),
        &a.out,
        &claims,
        &rows,
        a.budget,
        cores,
        &step,
    );
    if let Ok(b) = bar.lock() {
        b.finish_and_clear();
    }
    let decided = decided?;
    if let Some(root) = &a.record {
        let command = format!(
            "isojam audit --decide --out {} --budget {}s --record .",
            a.out.display(),
            a.budget
        );
        decide::record(&decided, &a.out, root, &command)?;
        eprintln!(
            "recorded {} with its provenance",
            root.join(decide::DECIDED_FILE).display()
        );
    }
    print_decision(
        &decided,
        &a.out.join("decide"),
        start.elapsed().as_secs_f64(),
        json,
    )
}

/// `isojam audit --decide --shard K/N`: the K-th slice of the second stage the pilot in --out
/// plans on N × this machine's cores, into `OUT/decide/shard-K-of-N`.
fn second_stage_shard(
    a: &AuditArgs,
    claims: &[Claim],
    shard: ShardOf,
    json: bool,
) -> anyhow::Result<()> {
    let Some(rows) = decide::pilot(&a.out, claims) else {
        anyhow::bail!(
            "invalid parameter `out` = {}: --decide --shard needs the pilot there (run `isojam audit --out {}` first, or merge its shards into it)",
            a.out.display(),
            a.out.display()
        );
    };
    let cores = rayon::current_num_threads() * shard.n;
    let design = decide::paper_design();
    let ran = decide::run_shard(
        &design,
        &a.out,
        &rows,
        a.budget,
        cores,
        shard,
        &|_: &str, _, _| {},
    )?;
    let Some(decide::StageShard {
        dir,
        packings,
        record,
    }) = ran
    else {
        println!("second stage: nothing to run (the pilot decides every decide claim)");
        return Ok(());
    };
    if json {
        println!(
            "{}",
            serde_json::json!({
                "out": dir.display().to_string(),
                "packings": packings,
                "tasks": record.plan.tasks,
                "relaxations": record.outcomes.len(),
                "seconds": record.seconds,
            })
        );
    } else {
        println!(
            "second-stage shard {shard} of {} packings: {} of {} tasks in {:.0} s -> {}; merge all {} with `isojam report --from {}/decide/shard-*-of-{} --out {}/decide`",
            packings,
            record.outcomes.len(),
            record.plan.tasks,
            record.seconds,
            dir.display(),
            shard.n,
            a.out.display(),
            shard.n,
            a.out.display()
        );
    }
    Ok(())
}

/// Prints where the relaxation seconds went (the early stop's target).
fn print_time(judged: &Judged) {
    if let Some(time) = &judged.time {
        eprintln!("{time}");
    }
}

/// Prints the second stage's plan and verdicts, or one JSON summary.
fn print_decision(
    d: &Decision,
    dir: &std::path::Path,
    seconds: f64,
    json: bool,
) -> anyhow::Result<()> {
    let (plan, rows, cpu_seconds) = (&d.plan, &d.rows, d.cpu_seconds);
    let packings = d.packings();
    // σ·√(CPU-s): what a design costs per unit of precision (σ falls as 1/√k packings)
    let merit = |r: &AuditRow| {
        r.measured
            .as_ref()
            .map(|m| m.uncertainty * cpu_seconds.sqrt())
    };
    let verdicts: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            serde_json::json!({
                "id": r.claim.id,
                "verdict": r.label(),
                "measured": r.measured.as_ref().map(|m| m.value),
                "uncertainty": r.measured.as_ref().map(|m| m.uncertainty),
                "sigma_sqrt_cpu_seconds": merit(r),
            })
        })
        .collect();
    if json {
        println!(
            "{}",
            serde_json::json!({
                "out": dir.display().to_string(),
                "packings": packings,
                "planned_packings": plan.packings,
                "top_up_packings": d.top_up,
                "cpu_seconds_per_packing": plan.cpu_seconds_per_packing,
                "cpu_seconds": cpu_seconds,
                "wanted": plan.wanted,
                "unreachable": plan.unreachable,
                "verdicts": verdicts,
                "seconds": seconds,
            })
        );
        return Ok(());
    }
    for (id, k) in &plan.wanted {
        let k = k.map_or("decided by the pilot or not projectable".into(), |k| {
            format!("k = {k}")
        });
        println!("pilot  {id:32} {k}");
    }
    for (id, k) in &plan.unreachable {
        println!("budget too small for {id}: it needs {k} packings");
    }
    println!(
        "second stage: {} fresh packings (seeds from {}) at {:.0} CPU-s each",
        plan.packings,
        decide::SECOND_STAGE_SEED,
        plan.cpu_seconds_per_packing
    );
    if d.top_up > 0 {
        println!(
            "top-up: {} more fresh packings in all (seeds from {}) to reach the precision targets",
            d.top_up,
            decide::SECOND_STAGE_SEED + plan.packings as u64
        );
    }
    for r in rows {
        let m = merit(r).map_or(String::new(), |m| format!("  σ·√CPU-s {m:.3}"));
        println!("{}{m}", claim_line(r));
    }
    println!(
        "second stage: {cpu_seconds:.0} CPU-s ({:.0} per packing); in {seconds:.0} s -> {}/report.html",
        cpu_seconds / packings.max(1) as f64,
        dir.display()
    );
    Ok(())
}

/// One judged claim as a line: id, the paper's value, the measurement rounded to its σ, the
/// verdict.
fn claim_line(r: &AuditRow) -> String {
    let m = r
        .measured
        .as_ref()
        .map_or("—".to_string(), |m| pm(m.value, m.uncertainty));
    format!(
        "{:34} paper {:>10}  measured {:26} {}",
        r.claim.id,
        format!("{}", r.claim.paper_value),
        m,
        r.label()
    )
}

/// Prints the judged claims (one line each) and the tally, or one JSON summary.
fn print_verdicts(
    rows: &[AuditRow],
    out: &std::path::Path,
    seconds: Option<f64>,
    json: bool,
) -> anyhow::Result<()> {
    let tally = Tally::of(rows);
    if json {
        println!(
            "{}",
            serde_json::json!({
                "out": out.display().to_string(),
                "claims": rows.len(),
                "reproduced": tally.reproduced,
                "not_reproduced": tally.not_reproduced,
                "inconclusive": tally.inconclusive,
                "not_measured": tally.not_measured,
                "paper_inconsistent": tally.paper_inconsistent,
                "tally": tally,
                "seconds": seconds,
            })
        );
    } else {
        for r in rows {
            println!("{}", claim_line(r));
        }
        let took = seconds.map_or(String::new(), |s| format!(" in {s:.0} s"));
        println!(
            "{}{took} -> {}/report.html",
            tally.sentence(),
            out.display()
        );
    }
    Ok(())
}

/// Redraw an audit's report from its output folder without recomputing: the recorded
/// measurements (DIR/run.json) judged again under a claims file (--claims, default the
/// reference/paper_claims.toml compiled into this binary) and today's judging rule, with the
/// run's findings and figures. Writes report.md, report.html, claims.csv and the figures into
/// --out (default: DIR itself). Given the folders of the N shards of one audit (`isojam audit
/// --shard K/N`), merges them and judges them as one run (--out needed).
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The audit's output folder (with run.json and the figures), or the folders of every
    /// shard of one audit (each with shard.json).
    #[arg(long, num_args = 1.., required = true)]
    pub from: Vec<PathBuf>,
    /// Where to write the redrawn report (default: FROM/report); not --from itself, whose
    /// claims.csv and report are the run's own.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Claims file to judge under (the format of reference/paper_claims.toml; default: the copy
    /// compiled into this binary, so an edited file counts without a rebuild).
    #[arg(long)]
    pub claims: Option<PathBuf>,
}

/// Runs `isojam report`.
pub fn report(a: &ReportArgs, json: bool) -> anyhow::Result<()> {
    let claims = match &a.claims {
        None => parse_claims(CLAIMS_TOML)?,
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                anyhow::anyhow!("invalid parameter `claims` = {}: {e}", path.display())
            })?;
            parse_claims(&text).map_err(|e| {
                anyhow::anyhow!(
                    "invalid parameter `claims` = {}: not a claims file ({e})",
                    path.display()
                )
            })?
        }
    };
    let shards = a.from.iter().filter(|d| is_shard(d)).count();
    if shards > 0 {
        return merge(a, &claims, json);
    }
    let [from] = a.from.as_slice() else {
        anyhow::bail!(
            "invalid parameter `from` = {:?}: one audit folder (with run.json), or the folders of every shard of one audit (with shard.json)",
            a.from
        );
    };
    let out = a.out.clone().unwrap_or_else(|| from.join("report"));
    // the redrawn claims.csv and report would replace the run's own, which `report` reads
    // beside run.json (and an interleaved audit would be read half-written)
    use super::args::{refuse_output_over_input, Place};
    refuse_output_over_input(
        &[Place::Folder(
            "out",
            &out,
            &["claims.csv", "report.md", "report.html"],
        )],
        &[Place::Folder("from", from, &["run.json"])],
    )?;
    isojam::io::check_writable_dir(&out)?;
    let _lock = isojam::io::DirLock::acquire(&out, "isojam report")?;
    let rows = report_from(from, &out, &claims)?;
    print_verdicts(&rows, &out, None, json)
}

/// `isojam report --from SHARD1 SHARD2 … --out DIR`: the shards merged and judged as one run.
fn merge(a: &ReportArgs, claims: &[Claim], json: bool) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    if let Some(d) = a.from.iter().find(|d| !is_shard(d)) {
        anyhow::bail!(
            "invalid parameter `from` = {}: holds no {}; give the folders of every shard of one audit",
            d.display(),
            SHARD_FILE
        );
    }
    let Some(out) = &a.out else {
        anyhow::bail!("merging shards needs --out DIR (a folder that is none of the shards)");
    };
    use super::args::{refuse_output_over_input, Place};
    let inputs: Vec<Place> = a
        .from
        .iter()
        .map(|d| Place::Folder("from", d, &[SHARD_FILE, "packings"]))
        .collect();
    refuse_output_over_input(&[Place::Folder("out", out, &["claims.csv"])], &inputs)?;
    isojam::io::check_writable_dir(out)?;
    let _lock = isojam::io::DirLock::acquire(out, "isojam report")?;
    let judged = decide::merge(
        &decide::paper_design(),
        &a.from,
        out,
        claims,
        start,
        &|_: &str, _, _| {},
    )?;
    print_time(&judged);
    let rows = judged.rows;
    print_verdicts(&rows, out, Some(start.elapsed().as_secs_f64()), json)
}
