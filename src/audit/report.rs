//! The audit report: `report.md`, a self-contained `report.html` (plots inline as SVG) and
//! `claims.csv` (`id,source,paper_value,measured,uncertainty,tolerance,verdict,evidence,kind,
//! test,paper_n,sigma_paper,interval_low,interval_high,packings_to_decide`).
//! It opens with the paper's headline claims, counts reproductions apart from formula checks,
//! and prints every number rounded to its uncertainty.

use super::claims::{Claim, ClaimKind, ClaimTest, Judgement, Measured, Verdict};
use super::data::{AuditData, SceneId};
use super::figures::{draw_all, FIGURES};
pub use super::rounding::pm;
use super::rounding::sig;
use super::table::{record, Section};
use crate::experiments::run::{Estimate, Fits, GroupFit, SceneResult};
use crate::io::write_atomic;
use crate::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One judged claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AuditRow {
    pub claim: Claim,
    pub measured: Option<Measured>,
    pub judgement: Judgement,
}

impl AuditRow {
    /// The verdict.
    pub fn verdict(&self) -> &Verdict {
        &self.judgement.verdict
    }

    /// The verdict's label for this claim's kind.
    pub fn label(&self) -> &'static str {
        self.verdict().label(self.claim.kind)
    }

    /// Projected CPU seconds of the packings that would decide it (inconclusive sampled and
    /// band claims), from this run's cost per packing.
    pub fn seconds_to_decide(&self) -> Option<f64> {
        let k = self.judgement.packings_to_decide?;
        let spread = self.measured.as_ref()?.spread?;
        Some(k as f64 * spread.cpu_seconds_per_packing)
    }
}

/// One claim's measurement as a run recorded it, or why there is none (`run.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasurementRecord {
    pub id: String,
    pub measured: Option<Measured>,
    pub why_not: Option<String>,
}

/// What a run leaves beside its figures for `isojam report --from` (`DIR/run.json`): the
/// measurement of every claim, the findings (Markdown and HTML), the variant and the seconds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub version: String,
    pub variant: String,
    pub seconds: f64,
    pub measurements: Vec<MeasurementRecord>,
    pub findings_md: String,
    pub findings_html: String,
}

/// Measures every claim on the collected data with the measurement of its record in the claim
/// table.
pub fn measure_claims(claims: &[Claim], d: &AuditData) -> Vec<MeasurementRecord> {
    claims
        .iter()
        .map(|c| {
            let outcome = record(&c.id).map(|r| super::measure::measure(r, d, claims));
            let (measured, why_not) = match outcome {
                Some(Ok(m)) => (Some(m), None),
                Some(Err(why)) => (None, Some(why.to_string())),
                None => (
                    None,
                    Some(format!("no measurement is registered for `{}`", c.id)),
                ),
            };
            MeasurementRecord {
                id: c.id.clone(),
                measured,
                why_not,
            }
        })
        .collect()
}

/// Judges every claim on its recorded measurement (a claim the run did not measure is
/// inconclusive and says so).
pub fn judge_all(claims: &[Claim], records: &[MeasurementRecord]) -> Vec<AuditRow> {
    claims
        .iter()
        .map(|c| match records.iter().find(|r| r.id == c.id) {
            Some(MeasurementRecord {
                measured: Some(m), ..
            }) => AuditRow {
                judgement: c.judge(m),
                measured: Some(m.clone()),
                claim: c.clone(),
            },
            Some(r) => AuditRow {
                judgement: Judgement::unmeasured(r.why_not.clone().unwrap_or_default()),
                measured: None,
                claim: c.clone(),
            },
            None => AuditRow {
                judgement: Judgement::unmeasured(format!(
                    "the run has no measurement of `{}` (a claim added after it)",
                    c.id
                )),
                measured: None,
                claim: c.clone(),
            },
        })
        .collect()
}

/// Judges every claim on the collected data with its registered measurement.
pub fn audit_rows(claims: &[Claim], d: &AuditData) -> Vec<AuditRow> {
    judge_all(claims, &measure_claims(claims, d))
}

/// Verdict counts, reproductions apart from formula checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Tally {
    pub reproductions: usize,
    pub reproduced: usize,
    pub not_reproduced: usize,
    pub inconclusive: usize,
    pub formula_checks: usize,
    pub formula_agrees: usize,
    pub formula_disagrees: usize,
    pub formula_inconclusive: usize,
}

impl Tally {
    /// Counts `rows`.
    pub fn of(rows: &[AuditRow]) -> Tally {
        let mut t = Tally::default();
        for r in rows {
            let reproduction = r.claim.kind == ClaimKind::Reproduction;
            let slot = match (r.verdict(), reproduction) {
                (Verdict::Reproduced, true) => &mut t.reproduced,
                (Verdict::NotReproduced, true) => &mut t.not_reproduced,
                (Verdict::Inconclusive(_), true) => &mut t.inconclusive,
                (Verdict::Reproduced, false) => &mut t.formula_agrees,
                (Verdict::NotReproduced, false) => &mut t.formula_disagrees,
                (Verdict::Inconclusive(_), false) => &mut t.formula_inconclusive,
            };
            *slot += 1;
            if reproduction {
                t.reproductions += 1;
            } else {
                t.formula_checks += 1;
            }
        }
        t
    }

    /// "X of Y reproductions reproduced, Z not, W inconclusive; F formula checks (…)".
    pub fn sentence(&self) -> String {
        format!(
            "{} of {} reproductions reproduced, {} not, {} inconclusive; {} formula checks ({} agree, {} disagree, {} inconclusive)",
            self.reproduced,
            self.reproductions,
            self.not_reproduced,
            self.inconclusive,
            self.formula_checks,
            self.formula_agrees,
            self.formula_disagrees,
            self.formula_inconclusive
        )
    }
}

/// The evidence of a row: the measurement's, with the reason first when inconclusive.
fn evidence(r: &AuditRow) -> String {
    match (&r.measured, r.verdict()) {
        (Some(m), Verdict::Inconclusive(why)) => format!("{why}. {}", m.evidence),
        (None, Verdict::Inconclusive(why)) => why.clone(),
        (Some(m), _) => m.evidence.clone(),
        (None, _) => String::new(),
    }
}

/// The figure a claim is drawn in (anchor of its plot in the report), from its record.
fn figure_of(id: &str) -> Option<&'static str> {
    record(id)?.figure.map(|f| f.name)
}

/// How the verdicts are reached, as the report states it.
const RULE: &str = "Each claim is judged by its test (README, \"Reading a verdict\"). *Sampled* \
     (a number the paper measured on its own packings): the 95 % prediction interval m ± \
     [2√(σ_m² + σ_paper²) + half the last printed digit], with σ_paper = this run's SD between \
     packings / √paper_n; *not reproduced* when the paper's value lies outside it, *reproduced* \
     when inside and σ_m ≤ σ_paper. *Band* (agreement within a margin): *reproduced* when the \
     whole m ± 2σ_m lies inside the band, *not reproduced* when wholly outside. *Bound*: the \
     whole m ± 2σ_m on the paper's side. *Exact* (the paper's own formulae): within the \
     printed rounding + 2σ_m, with 2σ_m ≤ the rounding. Anything else is *inconclusive*. \
     Tolerances, margins and sample sizes are justified in `reference/paper_claims.toml`; \
     *formula* claims evaluate the paper's own formulae and are counted apart.";

/// What the "packings to decide" table projects.
const DECIDE_NOTE: &str = "Every inconclusive sampled or band claim: the number of packings k at which its uncertainty, falling as 1/√k from the scatter between this run's packings, would decide it (the measured value unchanged), and the CPU time of k packings at this run's cost per packing (generation and relaxations). `isojam audit --decide` runs such a second stage on fresh packings.";

/// One readings line of a group: the paper's fit beside the odd-term and elastic-subset fits.
fn readings(scene: &SceneResult, f: &GroupFit) -> String {
    let show = |fits: &Fits| {
        let c = &fits.coefficients;
        let e = |x: Option<Estimate>| x.map_or("n/a".to_string(), |e| pm(e.value, e.stderr));
        format!(
            "{} relaxations: α = {}, B = {}, β = {}",
            fits.relaxations,
            e(c.alpha),
            e(c.b),
            e(c.beta)
        )
    };
    format!(
        "| {} | {} | {:.1} | {:.4} / {:.4} | {} | {} | {} |",
        scene.scene,
        f.key.n,
        f.ratio,
        f.dphi,
        f.dphi_z,
        show(&f.paper),
        show(&f.odd_term),
        show(&f.elastic_subset)
    )
}

/// Findings the paper does not state, as short paragraphs, each with its table when it has one.
fn findings(d: &AuditData) -> Vec<String> {
    let mut out: Vec<String> = d
        .failures
        .iter()
        .map(|f| format!("**Not measured.** {f}."))
        .collect();
    let scenes: Vec<&SceneResult> = d.scenes.values().filter_map(|r| r.as_ref().ok()).collect();
    let mut table = String::from(
        "**Readings of the same relaxations.** The verdicts use the paper's reading (every converged relaxation, Eq. 2 as written); beside it, the same relaxations with a linear term free (γ S_l, c P_l), and the elastic subset (≥ 95 % of contacts kept and stresses that return once unloaded, a reversibility test the paper does not apply).\n\n\
         | scene | N | r_out/r_in | Δφ (P / Z) | paper | with odd term | elastic subset |\n|---|---|---|---|---|---|---|\n",
    );
    for s in &scenes {
        for f in &s.fits {
            table.push_str(&readings(s, f));
            table.push('\n');
        }
    }
    out.push(table);
    let mut conv = String::from(
        "**Which relaxations converged.** A relaxation whose disk chatters across the ring's edge ends stagnated and enters no fit (as with LAMMPS at |f2| = 1e-3, ratio 8).\n\n| scene | relaxations | converged | elastic | failed |\n|---|---|---|---|---|\n",
    );
    for s in &scenes {
        conv.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            s.scene,
            s.rows.len(),
            s.rows.iter().filter(|r| r.converged).count(),
            s.rows.iter().filter(|r| r.elastic).count(),
            s.failed.len()
        ));
    }
    out.push(conv);
    if let Ok(s) = d.scene(SceneId::Fig3b) {
        let mut scatter = String::from("**Scatter between packings.** A pooled fit's regression error treats every relaxation as independent; the verdicts' uncertainty is the larger of it and SD/√k of the packings fitted alone.\n\n| ring | pooled α | regression ± | per packing |\n|---|---|---|---|\n");
        for f in &s.fits {
            let each: Vec<String> = f
                .paper
                .per_packing
                .iter()
                .filter_map(|p| {
                    p.coefficients
                        .alpha
                        .map(|a| format!("{} ({})", pm(a.value, a.stderr), p.seed))
                })
                .collect();
            if let (Some(a), Some(r)) = (f.paper.coefficients.alpha, f.paper.regression.alpha) {
                scatter.push_str(&format!(
                    "| {:.1} | {} | {} | {} |\n",
                    f.ratio,
                    pm(a.value, a.stderr),
                    sig(r.stderr, 2),
                    each.join(", ")
                ));
            }
        }
        out.push(scatter);
        if let Some(f) = s.fits.first() {
            let own = d
                .own_moduli_alpha
                .map_or("not measured".to_string(), |o| format!("{:.0}", o.alpha));
            out.push(format!(
                "**Δφ readings.** The Fig. 3b packings are made at the paper's P_init for Δφ = 0.03; their Δφ from P_init is {:.4} and from Z_init {:.4}. Eq. 4 (O'Hern's K, M) at ratio {:.0} gives α = {} at Δφ from P and {} at Δφ from Z; with this engine's own κ0, μ0, κ1, μ1 on the first packing: {own}.",
                f.dphi,
                f.dphi_z,
                f.ratio,
                f.alpha_theory.map_or("n/a".into(), |v| format!("{v:.0}")),
                f.alpha_theory_z.map_or("n/a".into(), |v| format!("{v:.0}")),
            ));
        }
        let rot = s
            .rows
            .iter()
            .map(|r| r.response.displacement.rotation.abs())
            .fold(0.0, f64::max);
        out.push(format!(
            "**Rotation mode.** The frictionless circular arena has a rigid-rotation zero mode: relaxations turned the packing by up to {rot:.2e} rad; σ^b is measured after turning the state back by the best-fit angle."
        ));
    }
    if !d.edge_rules.is_empty() {
        let mut t = format!(
            "**Ring-edge rule** (first Fig. 3b packing, f2 = {:e}).\n\n| rule | P_b | S_b | end | iterations | chattering disks |\n|---|---|---|---|---|---|\n",
            super::data::CHAINS_F2
        );
        for (rule, r) in &d.edge_rules {
            t.push_str(&format!(
                "| {rule} | {} | {} | {} | {} | {} |\n",
                sig(r.stress.p_b, 3),
                sig(r.stress.s_b, 3),
                r.relaxation.termination,
                r.relaxation.iterations,
                r.chattering.len()
            ));
        }
        out.push(t);
    }
    out
}

/// One row of `claims.csv`: the eight historical columns, `kind`, then the test's numbers.
#[derive(Serialize)]
struct CsvRow<'a> {
    id: &'a str,
    source: &'a str,
    paper_value: f64,
    measured: Option<f64>,
    uncertainty: Option<f64>,
    tolerance: f64,
    verdict: &'a str,
    evidence: String,
    kind: &'a str,
    test: &'a str,
    paper_n: Option<u32>,
    sigma_paper: Option<f64>,
    interval_low: Option<f64>,
    interval_high: Option<f64>,
    packings_to_decide: Option<usize>,
}

fn claims_table_md(rows: &[&AuditRow]) -> String {
    let mut md = String::from(
        "| claim | source | test | paper | measured | interval | verdict |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let link = figure_of(&r.claim.id).map_or(String::new(), |f| format!(" [plot](#{f})"));
        md.push_str(&format!(
            "| `{}` {}{link} | {} | {} | {} | {} | {} | **{}** |\n",
            r.claim.id,
            r.claim.wording,
            r.claim.source,
            test_cell(r),
            sig(r.claim.paper_value, 4),
            measured_cell(r),
            interval_cell(r),
            r.label()
        ));
    }
    md
}

/// The test, with the paper's sample size or the band's margin.
fn test_cell(r: &AuditRow) -> String {
    let c = &r.claim;
    match c.test {
        ClaimTest::Sampled => format!("sampled, n = {}", c.paper_n.unwrap_or(0)),
        ClaimTest::Band => format!("band ± {}", sig(c.absolute_tolerance(), 2)),
        ClaimTest::Exact => format!("exact ± {}", sig(c.absolute_tolerance(), 2)),
        ClaimTest::Bound => "bound".into(),
    }
}

fn measured_cell(r: &AuditRow) -> String {
    r.measured
        .as_ref()
        .map_or("—".into(), |m| pm(m.value, m.uncertainty))
}

/// The interval the test compared, rounded like the measurement.
fn interval_cell(r: &AuditRow) -> String {
    match (r.judgement.interval, &r.measured) {
        (Some((lo, hi)), Some(m)) => {
            let round = |v: f64| pm(v, m.uncertainty.max((hi - lo) / 20.0));
            let bare = |t: String| t.split(" ± ").next().unwrap_or_default().to_string();
            format!("[{}, {}]", bare(round(lo)), bare(round(hi)))
        }
        _ => "—".into(),
    }
}

/// Every inconclusive sampled or band claim with the packings that would decide it and their
/// projected CPU time.
fn decide_table_md(rows: &[AuditRow]) -> String {
    let mut md = String::from(
        "| claim | test | measured | σ_paper | packings now | packings to decide | projected CPU |\n|---|---|---|---|---|---|---|\n",
    );
    for r in undecided(rows) {
        let (k, now, cpu) = decide_cells(r);
        md.push_str(&format!(
            "| `{}` | {} | {} | {} | {now} | {k} | {cpu} |\n",
            r.claim.id,
            test_cell(r),
            measured_cell(r),
            r.judgement.sigma_paper.map_or("—".into(), |s| sig(s, 2)),
        ));
    }
    md
}

/// The inconclusive sampled and band claims.
fn undecided(rows: &[AuditRow]) -> impl Iterator<Item = &AuditRow> {
    rows.iter().filter(|r| {
        matches!(r.claim.test, ClaimTest::Sampled | ClaimTest::Band)
            && matches!(r.verdict(), Verdict::Inconclusive(_))
    })
}

/// (packings to decide, packings now, projected CPU) of an undecided claim, as text.
fn decide_cells(r: &AuditRow) -> (String, String, String) {
    let now = r
        .measured
        .as_ref()
        .and_then(|m| m.spread)
        .map_or("—".into(), |s| s.packings.to_string());
    match (r.judgement.packings_to_decide, r.seconds_to_decide()) {
        (Some(k), Some(cpu)) => (k.to_string(), now, format!("{:.0} min", cpu / 60.0)),
        _ => (
            "not projected (no scatter between packings, or no measurement)".into(),
            now,
            "—".into(),
        ),
    }
}

/// The heading of the claims a claims file holds but the claim table does not (`report
/// --claims` with a claim added after the build): shown, judged inconclusive.
const UNTABLED: &str = "Claims without a record in the claim table";

/// The report's groups of claims, by the sections of their records (in the claims' order),
/// and last the claims without a record.
fn sections(rows: &[AuditRow]) -> Vec<(&'static str, Vec<&AuditRow>)> {
    let section = |r: &AuditRow| record(&r.claim.id).map(|t| t.section);
    let mut out: Vec<(&'static str, Vec<&AuditRow>)> = Section::ALL
        .iter()
        .map(|&s| {
            (
                s.title(),
                rows.iter().filter(|r| section(r) == Some(s)).collect(),
            )
        })
        .collect();
    out.push((
        UNTABLED,
        rows.iter().filter(|r| section(r).is_none()).collect(),
    ));
    out
}

/// The headline claims opening the report, from their records.
fn headline(rows: &[AuditRow]) -> Vec<&AuditRow> {
    rows.iter()
        .filter(|r| record(&r.claim.id).is_some_and(|t| t.headline))
        .collect()
}

fn anchor(title: &str) -> String {
    title
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == ' ')
        .collect::<String>()
        .trim()
        .replace(' ', "-")
        .to_lowercase()
}

/// Writes an audit run's report into `dir`: `claims.csv`, `report.md`, `report.html`, the
/// figures, and `run.json` (what `report --from` redraws the report from).
pub fn write_report(
    dir: &Path,
    rows: &[AuditRow],
    measurements: &[MeasurementRecord],
    d: &AuditData,
    seconds: f64,
) -> Result<()> {
    let variant = d.variant.label();
    let findings = findings(d);
    let mut findings_md = String::new();
    let mut findings_html = String::new();
    for f in &findings {
        findings_md.push_str(&format!("{f}\n\n"));
        findings_html.push_str(&markdown_block_html(f));
    }
    let fire_step = super::speed::fire_step_markdown(&d.fire_step);
    let packing = super::speed::packing_markdown(&d.packing_cost, &d.anneal_schedule);
    for (md, html) in [
        (
            super::stability::markdown(&d.stability_map),
            super::stability::html(&d.stability_map),
        ),
        (
            super::speed::markdown(&d.speed_accuracy),
            super::speed::html(&d.speed_accuracy),
        ),
        (fire_step.clone(), markdown_block_html(&fire_step)),
        (packing.clone(), markdown_block_html(&packing)),
    ] {
        findings_md.push_str(&md);
        findings_html.push_str(&html);
    }
    let run = RunRecord {
        version: crate::VERSION.into(),
        variant: variant.into(),
        seconds,
        measurements: measurements.to_vec(),
        findings_md,
        findings_html,
    };
    let json = serde_json::to_string_pretty(&run).map_err(|e| crate::IsojamError::BadInput {
        path: dir.join("run.json"),
        message: e.to_string(),
    })?;
    write_atomic(&dir.join("run.json"), json.as_bytes())?;
    compose(dir, rows, &run, &draw_all(d))
}

/// Redraws the report of the run in `from` into `out` without recomputing anything: the
/// measurements of its `run.json` judged again under `claims` (today's paper values,
/// tolerances and rule), its findings and its figures (`NAME.svg`). Returns the judged rows.
pub fn report_from(from: &Path, out: &Path, claims: &[Claim]) -> Result<Vec<AuditRow>> {
    let path = from.join("run.json");
    let text = std::fs::read_to_string(&path).map_err(|source| crate::IsojamError::Io {
        path: path.clone(),
        source,
    })?;
    let run: RunRecord = serde_json::from_str(&text).map_err(|e| crate::IsojamError::BadInput {
        path: path.clone(),
        message: format!(
            "{e} (written by `isojam audit`; rerun the audit if it predates run.json)"
        ),
    })?;
    let rows = judge_all(claims, &run.measurements);
    let figs: Vec<(&str, std::result::Result<String, String>)> = FIGURES
        .iter()
        .map(|&name| {
            let svg = std::fs::read_to_string(from.join(format!("{name}.svg")))
                .map_err(|_| "not drawn by the run".to_string());
            (name, svg)
        })
        .collect();
    compose(out, &rows, &run, &figs)?;
    Ok(rows)
}

/// Writes `claims.csv`, `report.md`, `report.html` and the figures of `rows` into `dir`, with
/// the run's findings and figures (`Err`: why a figure was not drawn).
fn compose(
    dir: &Path,
    rows: &[AuditRow],
    run: &RunRecord,
    figs: &[(&str, std::result::Result<String, String>)],
) -> Result<()> {
    let (variant, seconds) = (run.variant.as_str(), run.seconds);
    let records: Vec<CsvRow> = rows
        .iter()
        .map(|r| CsvRow {
            id: &r.claim.id,
            source: &r.claim.source,
            paper_value: r.claim.paper_value,
            measured: r.measured.as_ref().map(|m| m.value),
            uncertainty: r.measured.as_ref().map(|m| m.uncertainty),
            tolerance: r.claim.absolute_tolerance(),
            verdict: r.label(),
            evidence: evidence(r),
            kind: r.claim.kind.name(),
            test: r.claim.test.name(),
            paper_n: r.claim.paper_n,
            sigma_paper: r.judgement.sigma_paper,
            interval_low: r.judgement.interval.map(|i| i.0),
            interval_high: r.judgement.interval.map(|i| i.1),
            packings_to_decide: r.judgement.packings_to_decide,
        })
        .collect();
    write_atomic(
        &dir.join("claims.csv"),
        crate::io::csv_string(&records)?.as_bytes(),
    )?;

    let tally = Tally::of(rows);
    let headline = headline(rows);
    let sections = sections(rows);
    let mut md = format!(
        "# isojam audit of \"Stress Isotropization in Weakly Jammed Granular Packings\"\n\n\
         isojam {} — {variant} — {:.0} s. **{}.**\n\n\
         {}\n\n\
         ## Headline\n\n{}\n![fig3b](fig3b.svg)\n\n## Contents\n\n",
        crate::VERSION,
        seconds,
        tally.sentence(),
        RULE,
        claims_table_md(&headline),
    );
    for (title, group) in &sections {
        if !group.is_empty() {
            md.push_str(&format!("- [{title}](#{})\n", anchor(title)));
        }
    }
    md.push_str("- [Packings to decide](#packings-to-decide)\n- [Findings](#findings)\n- [Figures](#figures)\n\n");
    for (title, group) in &sections {
        if group.is_empty() {
            continue;
        }
        md.push_str(&format!("## {title}\n\n{}\n", claims_table_md(group)));
        for r in group {
            md.push_str(&format!("- `{}`: {}\n", r.claim.id, evidence(r)));
        }
        md.push('\n');
    }
    md.push_str(&format!(
        "## Packings to decide\n\n{DECIDE_NOTE}\n\n{}\n",
        decide_table_md(rows)
    ));
    md.push_str("## Findings\n\n");
    md.push_str(&run.findings_md);
    md.push_str("\n## Figures\n\n");
    let mut html_figs = String::new();
    for (name, svg) in figs {
        match svg {
            Ok(svg) => {
                write_atomic(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
                md.push_str(&format!("<a id=\"{name}\"></a>\n![{name}]({name}.svg)\n\n"));
                html_figs.push_str(&format!("<figure id=\"{name}\">{svg}</figure>\n"));
            }
            Err(e) => {
                md.push_str(&format!("- {name}: not drawn ({e})\n\n"));
                html_figs.push_str(&format!(
                    "<p id=\"{name}\">{name}: not drawn ({})</p>\n",
                    esc(&e.to_string())
                ));
            }
        }
    }
    write_atomic(&dir.join("report.md"), md.as_bytes())?;

    let mut html = String::from(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>isojam audit</title>\
         <style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}\
         td,th{border:1px solid #999;padding:3px 6px;font-size:13px}.reproduced{background:#dfd}\
         .not{background:#fdd}.inconclusive{background:#ffd}.formula{background:#eef}\
         #headline{border:2px solid #333;padding:8px;margin:12px 0}</style></head><body>\n",
    );
    html.push_str(&format!(
        "<h1>isojam audit</h1><p>isojam {} — {variant} — {seconds:.0} s. <b>{}</b></p>\n",
        crate::VERSION,
        esc(&tally.sentence())
    ));
    html.push_str("<section id=\"headline\"><h2>Headline</h2>");
    html.push_str(&claims_table_html(&headline));
    if let Some((_, Ok(svg))) = figs.iter().find(|(n, _)| *n == super::figures::FIG3B.name) {
        html.push_str(&format!("<figure>{svg}</figure>"));
    }
    html.push_str("</section>\n<nav id=\"contents\"><h2>Contents</h2><ul>");
    for (title, group) in &sections {
        if !group.is_empty() {
            html.push_str(&format!(
                "<li><a href=\"#{}\">{}</a></li>",
                anchor(title),
                esc(title)
            ));
        }
    }
    html.push_str("<li><a href=\"#packings-to-decide\">Packings to decide</a></li><li><a href=\"#findings\">Findings</a></li><li><a href=\"#figures\">Figures</a></li></ul></nav>\n");
    for (title, group) in &sections {
        if group.is_empty() {
            continue;
        }
        html.push_str(&format!("<h2 id=\"{}\">{}</h2>", anchor(title), esc(title)));
        html.push_str(&claims_table_html(group));
    }
    html.push_str(&format!(
        "<h2 id=\"packings-to-decide\">Packings to decide</h2><p>{}</p>",
        esc(DECIDE_NOTE)
    ));
    html.push_str(&markdown_block_html(&decide_table_md(rows)));
    html.push_str("<h2 id=\"findings\">Findings</h2>");
    html.push_str(&run.findings_html);
    html.push_str("<h2 id=\"figures\">Figures</h2>\n");
    html.push_str(&html_figs);
    html.push_str("</body></html>\n");
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

fn claims_table_html(rows: &[&AuditRow]) -> String {
    let mut html = String::from("<table><tr><th>claim</th><th>source</th><th>test</th><th>paper</th><th>measured</th><th>interval</th><th>verdict</th><th>evidence</th></tr>\n");
    for r in rows {
        let class = match (r.verdict(), r.claim.kind) {
            (Verdict::Inconclusive(_), _) => "inconclusive",
            (_, ClaimKind::Formula) => "formula",
            (Verdict::Reproduced, _) => "reproduced",
            (Verdict::NotReproduced, _) => "not",
        };
        let link =
            figure_of(&r.claim.id).map_or(String::new(), |f| format!(" <a href=\"#{f}\">plot</a>"));
        html.push_str(&format!(
            "<tr class=\"{class}\"><td><code>{}</code><br>{}{link}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&r.claim.id),
            esc(&r.claim.wording),
            esc(&r.claim.source),
            esc(&test_cell(r)),
            sig(r.claim.paper_value, 4),
            esc(&measured_cell(r)),
            esc(&interval_cell(r)),
            r.label(),
            esc(&evidence(r))
        ));
    }
    html.push_str("</table>\n");
    html
}

/// A finding (a bold lead, a paragraph, maybe a pipe table) as HTML.
fn markdown_block_html(block: &str) -> String {
    let mut html = String::new();
    let mut in_table = false;
    for line in block.lines() {
        let l = line.trim();
        if l.starts_with('|') {
            if l.starts_with("|---") {
                continue;
            }
            if !in_table {
                html.push_str("<table>");
                in_table = true;
            }
            let cells: Vec<String> = l
                .trim_matches('|')
                .split('|')
                .map(|c| format!("<td>{}</td>", esc(c.trim())))
                .collect();
            html.push_str(&format!("<tr>{}</tr>", cells.concat()));
        } else {
            if in_table {
                html.push_str("</table>");
                in_table = false;
            }
            if let Some(h) = l.strip_prefix("## ") {
                html.push_str(&format!("<h2>{}</h2>", esc(h)));
            } else if !l.is_empty() {
                let t = esc(l);
                let t = t.replacen("**", "<b>", 1).replacen("**", "</b>", 1);
                html.push_str(&format!("<p>{t}</p>"));
            }
        }
    }
    if in_table {
        html.push_str("</table>");
    }
    html
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use rstest::rstest;

    #[rstest]
    #[case(1288.3, 355.0, "1290 ± 360")]
    #[case(0.7123, 0.118, "0.71 ± 0.12")]
    #[case(3.87e-4, 4.1e-5, "3.9e-4 ± 4.1e-5")]
    #[case(4400.0, 0.0, "4400")]
    fn numbers_round_to_their_uncertainty(#[case] v: f64, #[case] u: f64, #[case] text: &str) {
        assert_eq!(pm(v, u), text);
    }
}
