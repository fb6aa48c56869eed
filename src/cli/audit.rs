//! `isojam audit`: the paper-claim audit report.

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use isojam::audit::{audit_rows, collect, parse_claims, write_report, CLAIMS_TOML};
use std::path::PathBuf;
use std::sync::Mutex;

/// Judge every claim of reference/paper_claims.toml: theory claims exactly, simulation claims
/// on the small default scenes (paper sizes with --full); write DIR/report.md, DIR/report.html
/// (plots inline) and DIR/claims.csv.
#[derive(Debug, Args)]
pub struct AuditArgs {
    /// Paper-size scenes (N ≈ 6700; long).
    #[arg(long)]
    pub full: bool,
    /// Output folder.
    #[arg(long, default_value = "out/audit")]
    pub out: PathBuf,
}

/// Runs `isojam audit`.
pub fn run(a: &AuditArgs, json: bool) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let claims = parse_claims(CLAIMS_TOML)?;
    let bar = Mutex::new(ProgressBar::new_spinner());
    if let Ok(b) = bar.lock() {
        b.set_style(
            ProgressStyle::with_template("{spinner} audit [{elapsed_precise}] {msg}")
                .expect("static template"),
        );
        b.enable_steady_tick(std::time::Duration::from_millis(200));
    }
    let step = |msg: &str| {
        if let Ok(b) = bar.lock() {
            b.set_message(msg.to_string());
        }
    };
    let data = collect(a.full, &a.out, &step);
    if let Ok(b) = bar.lock() {
        b.finish_and_clear();
    }
    let data = data?;
    let rows = audit_rows(&claims, &data);
    let seconds = start.elapsed().as_secs_f64();
    write_report(&a.out, &rows, &data, seconds)?;
    let count = |l: &str| rows.iter().filter(|r| r.verdict.label() == l).count();
    if json {
        println!(
            "{}",
            serde_json::json!({
                "out": a.out.display().to_string(),
                "claims": rows.len(),
                "reproduced": count("reproduced"),
                "not_reproduced": count("not reproduced"),
                "inconclusive": count("inconclusive"),
                "seconds": seconds,
            })
        );
    } else {
        for r in &rows {
            let m = r.measured.as_ref().map_or("—".to_string(), |m| {
                format!("{:.4e} ± {:.1e}", m.value, m.uncertainty)
            });
            println!(
                "{:32} paper {:>11.4e}  measured {:24} {}",
                r.claim.id,
                r.claim.paper_value,
                m,
                r.verdict.label()
            );
        }
        println!(
            "{} reproduced, {} not reproduced, {} inconclusive in {seconds:.0} s -> {}/report.html",
            count("reproduced"),
            count("not reproduced"),
            count("inconclusive"),
            a.out.display()
        );
    }
    Ok(())
}
