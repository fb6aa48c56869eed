//! `isojam audit`: the paper-claim audit report.

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::audit::report::pm;
use isojam::audit::{
    collect, judge_all, measure_claims, parse_claims, report_from, write_report, AuditRow, Tally,
    Variant, CLAIMS_TOML,
};
use isojam::experiments::run::RelaxationTime;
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
    let data = collect(variant, &a.out, !a.no_early_stop, &step);
    if let Ok(b) = bar.lock() {
        b.finish_and_clear();
    }
    let data = data?;
    // where the relaxation seconds went (the early stop's target): one line, and its record
    let time = RelaxationTime::of(
        data.scenes
            .values()
            .filter_map(|s| s.as_ref().ok())
            .flat_map(|s| &s.rows),
    );
    eprintln!("{time}");
    isojam::io::write_atomic(
        &a.out.join("relaxation_time.json"),
        serde_json::to_string_pretty(&time)?.as_bytes(),
    )?;
    let measurements = measure_claims(&claims, &data);
    let rows = judge_all(&claims, &measurements);
    let seconds = start.elapsed().as_secs_f64();
    write_report(&a.out, &rows, &measurements, &data, seconds)?;
    print_verdicts(&rows, &a.out, Some(seconds), json)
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
                "tally": tally,
                "seconds": seconds,
            })
        );
    } else {
        for r in rows {
            let m = r
                .measured
                .as_ref()
                .map_or("—".to_string(), |m| pm(m.value, m.uncertainty));
            println!(
                "{:34} paper {:>10}  measured {:26} {}",
                r.claim.id,
                format!("{}", r.claim.paper_value),
                m,
                r.label()
            );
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
/// measurements (DIR/run.json) judged again under today's reference/paper_claims.toml and
/// judging rule, with the run's findings and figures. Writes report.md, report.html,
/// claims.csv and the figures into --out (default: DIR itself).
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The audit's output folder (with run.json and the figures).
    #[arg(long)]
    pub from: PathBuf,
    /// Where to write the redrawn report (default: --from).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `isojam report`.
pub fn report(a: &ReportArgs, json: bool) -> anyhow::Result<()> {
    let claims = parse_claims(CLAIMS_TOML)?;
    let out = a.out.clone().unwrap_or_else(|| a.from.clone());
    let rows = report_from(&a.from, &out, &claims)?;
    print_verdicts(&rows, &out, None, json)
}
