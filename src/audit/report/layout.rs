//! The report as document blocks ([`super::document`]): the title and tally, the rule, the
//! headline claims, the contents, one section per [`Section`] of the claim table (its claims'
//! table and evidence), the packings that would decide the undecided claims, the run's
//! findings and the figures. Rendered to `report.md` and `report.html` by the report.

use super::decided::Decided;
use super::document::{
    anchor, code, emph, heading, link, number, strong, text, Block, Rendered, Spans, Table,
    TableRow,
};
use super::plots::PlotError;
use super::run_record::RunRecord;
use crate::audit::claims::{record, AuditRow, ClaimKind, ClaimTest, Section, Tally, Verdict};
use crate::audit::figure::FigureId;
use crate::audit::rounding::{pm, sig};
use crate::audit::run::data::Variant;
use crate::experiments::response::CountRule;

/// How the verdicts are reached, as the report states it.
fn rule() -> Spans {
    vec![
        text("Each claim is judged by its test (README, \"Reading a verdict\"). "),
        emph("Sampled"),
        text(" (a number the paper measured on its own packings): the 95 % prediction interval m ± [2√(σ_m² + σ_paper²) + half the last printed digit], with σ_paper = this run's SD between packings / √paper_n; "),
        emph("not reproduced"),
        text(" when the paper's value lies outside it, "),
        emph("reproduced"),
        text(" when inside and σ_m ≤ σ_paper. "),
        emph("Band"),
        text(" (agreement within a margin): "),
        emph("reproduced"),
        text(" when the whole m ± 2σ_m lies inside the band, "),
        emph("not reproduced"),
        text(" when wholly outside. "),
        emph("Bound"),
        text(": the whole m ± 2σ_m on the paper's side. "),
        emph("Exact"),
        text(" (the paper's own formulae): within the printed rounding + 2σ_m, with 2σ_m ≤ the rounding. Anything else is "),
        emph("inconclusive"),
        text(". A claim this run has no measurement of is "),
        emph("not measured"),
        text(", with why and the command that measures it. A claim whose reading the paper fails on its own numbers is "),
        emph("paper inconsistent"),
        text(" (how is stated in the toml; the engine's measurement and its test's verdict are shown beside), never a \"not reproduced\". Tolerances, margins and sample sizes are justified in "),
        code("reference/paper_claims.toml"),
        text("; "),
        emph("formula"),
        text(" claims evaluate the paper's own formulae, "),
        emph("convention"),
        text(" claims the calibrations the paper takes from the literature (their value depends on the unit convention named); both are counted apart."),
    ]
}

/// What the "packings to decide" table projects.
fn decide_note() -> Spans {
    vec![
        text("Every inconclusive sampled or band claim: the number of packings k at which its uncertainty, falling as 1/√k from the scatter between this run's packings, would decide it (the measured value unchanged), and the CPU time of k packings at this run's cost per packing (generation and relaxations). "),
        code("isojam audit --decide"),
        text(" runs such a second stage on fresh packings."),
    ]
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

/// The evidence of a row: the measurement's, with the reason first when undecided (and a
/// convention's unit convention first of all).
pub fn evidence(r: &AuditRow) -> String {
    let body = match (&r.measured, r.verdict().reason()) {
        (Some(m), Some(why)) => format!("{why}. {}", m.evidence),
        (None, Some(why)) => why.to_string(),
        (Some(m), None) => m.evidence.clone(),
        (None, None) => String::new(),
    };
    match &r.claim.convention {
        Some(c) => format!("Convention: {c}. {body}"),
        None => body,
    }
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

fn measured_cell(r: &AuditRow) -> Spans {
    vec![r
        .measured
        .as_ref()
        .map_or(text("—"), |m| number(m.value, m.uncertainty))]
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

/// The colour class of a verdict in HTML.
fn class(r: &AuditRow) -> &'static str {
    match (r.verdict(), r.claim.kind) {
        (Verdict::PaperInconsistent(_), _) => "paper",
        (Verdict::NotMeasured { .. }, _) => "unmeasured",
        (Verdict::Inconclusive(_), _) => "inconclusive",
        (_, ClaimKind::Formula | ClaimKind::Convention) => "formula",
        (Verdict::Reproduced, _) => "reproduced",
        (Verdict::NotReproduced, _) => "not",
    }
}

/// The table of judged claims: the claim with its wording and a link to its figure, the
/// test, the paper's value, the measurement, the interval compared and the verdict.
fn claims_table(rows: &[&AuditRow]) -> Block {
    let mut t = Table::new(&[
        "claim", "source", "test", "paper", "measured", "interval", "verdict",
    ]);
    for r in rows {
        let mut claim = vec![code(&r.claim.id), text(format!(" {}", r.claim.wording))];
        if let Some(f) = record(&r.claim.id).and_then(|t| t.figure) {
            claim.push(text(" "));
            claim.push(link("plot", format!("#{}", f.name())));
        }
        t.rows.push(TableRow {
            class: Some(class(r)),
            cells: vec![
                claim,
                vec![text(&r.claim.source)],
                vec![text(test_cell(r))],
                vec![text(sig(r.claim.paper_value, 4))],
                measured_cell(r),
                vec![text(interval_cell(r))],
                vec![strong(r.label())],
            ],
        });
    }
    Block::Table(t)
}

/// The evidence of each claim, one item each.
fn evidence_list(rows: &[&AuditRow]) -> Block {
    Block::List(
        rows.iter()
            .map(|r| vec![code(&r.claim.id), text(format!(": {}", evidence(r)))])
            .collect(),
    )
}

/// The inconclusive sampled and band claims.
fn undecided(rows: &[AuditRow]) -> impl Iterator<Item = &AuditRow> {
    rows.iter().filter(|r| {
        matches!(r.claim.test, ClaimTest::Sampled | ClaimTest::Band)
            && matches!(r.verdict(), Verdict::Inconclusive(_))
    })
}

/// Every inconclusive sampled or band claim with the packings that would decide it and their
/// projected CPU time.
fn decide_table(rows: &[AuditRow]) -> Block {
    let mut t = Table::new(&[
        "claim",
        "test",
        "measured",
        "σ_paper",
        "packings now",
        "packings to decide",
        "projected CPU",
    ]);
    for r in undecided(rows) {
        let now = r
            .measured
            .as_ref()
            .and_then(|m| m.spread)
            .map_or("—".into(), |s| s.packings.to_string());
        let (k, cpu) = match (r.judgement.packings_to_decide, r.seconds_to_decide()) {
            (Some(k), Some(cpu)) => (k.to_string(), format!("{:.0} min", cpu / 60.0)),
            _ => (
                "not projected (no scatter between packings, or no measurement)".into(),
                "—".into(),
            ),
        };
        t.rows.push(TableRow {
            class: None,
            cells: vec![
                vec![code(&r.claim.id)],
                vec![text(test_cell(r))],
                measured_cell(r),
                vec![text(
                    r.judgement.sigma_paper.map_or("—".into(), |s| sig(s, 2)),
                )],
                vec![text(now)],
                vec![text(k)],
                vec![text(cpu)],
            ],
        });
    }
    Block::Table(t)
}

/// The headline block: the headline claims (from their records) that this run's `variant`
/// measures, a line naming the ones only a larger variant measures, and Fig. 3b. A run of
/// unknown variant shows every headline claim.
fn headline(
    rows: &[AuditRow],
    run: &RunRecord,
    figs: &[(&str, Result<String, PlotError>)],
) -> Block {
    let variant = Variant::of_label(&run.variant);
    let (claims, elsewhere): (Vec<&AuditRow>, Vec<&AuditRow>) = rows
        .iter()
        .filter(|r| record(&r.claim.id).is_some_and(|t| t.headline))
        .partition(|r| {
            variant.is_none_or(|v| record(&r.claim.id).is_some_and(|t| t.measured_by(v)))
        });
    let mut blocks = vec![
        Block::Heading {
            level: 2,
            anchor: None,
            text: "Headline".into(),
        },
        claims_table(&claims),
    ];
    blocks.extend(decided_beside(&claims, Decided::committed()));
    blocks.extend(counting_rule(
        run.count.as_deref(),
        &claims,
        Decided::converged(),
    ));
    blocks.push(Block::Paragraph(path_noise(&claims)));
    if !elsewhere.is_empty() {
        let mut line = vec![
            text("Not measured by this run (its scenes run in "),
            code("isojam audit --full"),
            text("): "),
        ];
        for (k, r) in elsewhere.iter().enumerate() {
            if k > 0 {
                line.push(text(", "));
            }
            let section = record(&r.claim.id).map_or("", |t| t.section.title());
            line.push(link(r.claim.id.clone(), format!("#{}", anchor(section))));
        }
        line.push(text("."));
        blocks.push(Block::Paragraph(line));
    }
    if let Some((name, svg)) = figs.iter().find(|(n, _)| *n == FigureId::Fig3b.name()) {
        blocks.push(Block::Figure {
            name: name.to_string(),
            svg: rendered(svg),
            anchor: false,
        });
    }
    Block::Group {
        tag: "section",
        id: "headline",
        blocks,
    }
}

/// This run's headline claims beside a committed verdict's (`committed`, its two columns
/// named by `theirs`): each claim it judged and measured, this run's value and verdict, its
/// value and verdict.
fn beside_table(claims: &[&AuditRow], committed: &Decided, theirs: [&'static str; 2]) -> Table {
    let mut t = Table::new(&["claim", "this run", "verdict", theirs[0], theirs[1]]);
    for r in claims {
        // a claim it judged and measured
        let Some(c) = committed
            .claim(&r.claim.id)
            .filter(|c| c.measured.is_some())
        else {
            continue;
        };
        let value = match (c.measured, c.uncertainty) {
            (Some(v), Some(u)) => number(v, u),
            (Some(v), None) => text(sig(v, 4)),
            _ => text("—"),
        };
        t.rows.push(TableRow {
            // two verdicts in one row: no colour of either
            class: None,
            cells: vec![
                vec![code(&r.claim.id)],
                measured_cell(r),
                vec![text(r.label())],
                vec![value],
                vec![strong(&c.verdict)],
            ],
        });
    }
    t
}

/// The repository's last decided verdict beside this run's, for the headline claims it
/// judged, with how to decide again; or why there is none to show.
fn decided_beside(claims: &[&AuditRow], decided: crate::Result<Decided>) -> Vec<Block> {
    let again = [
        text(" Decide again with "),
        code("isojam audit --decide --record ."),
        text(" (this default audit is its pilot; a second stage of fresh packings within --budget, 20 minutes by default)."),
    ];
    let decided = match decided {
        Ok(d) => d,
        Err(why) => {
            let mut line = vec![text(format!("No decided verdict to show ({why})."))];
            line.extend(again);
            return vec![Block::Paragraph(line)];
        }
    };
    let k = decided
        .record
        .packings
        .map_or("?".to_string(), |k| k.to_string());
    let t = beside_table(
        claims,
        &decided,
        ["decided on K packings", "decided verdict"],
    );
    let short = decided
        .record
        .commit
        .get(..10)
        .unwrap_or(&decided.record.commit);
    let mut line = vec![text(format!(
        "The headline as this run judges it (above, on its own packings) and as the repository's last decided verdict judged it: decided on {k} packings ({}; fresh seeds, the second stage of isojam audit --decide), commit {short}, engine {} ({}).",
        decided.day(),
        decided.record.engine.as_deref().unwrap_or("isojam"),
        crate::audit::report::decided::DECIDED_FILE
    ))];
    line.extend(again);
    vec![Block::Paragraph(line), Block::Table(t)]
}

/// Which relaxations this run's fits counted and, under the default rule, the headline under
/// the other (`converged`: the committed default audit under `--count converged`, on the
/// default audit's packings) beside it; otherwise where the other rule is measured.
fn counting_rule(
    count: Option<&str>,
    claims: &[&AuditRow],
    converged: crate::Result<Decided>,
) -> Vec<Block> {
    let (this, other) = match count.map_or(Ok(CountRule::default()), CountRule::parse) {
        Ok(CountRule::Converged) => (
            "every converged relaxation (--count converged)".to_string(),
            CountRule::RingIntact,
        ),
        Ok(CountRule::RingIntact) => (
            "converged relaxations with the ring intact (the default rule)".to_string(),
            CountRule::Converged,
        ),
        Err(e) => (
            format!("relaxations by a rule this isojam does not know ({e})"),
            CountRule::RingIntact,
        ),
    };
    let rerun = [
        code(format!("isojam audit --count {}", other.name())),
        text("."),
    ];
    let mut line = vec![text(format!(
        "Counting rule: this run's fits count {this}. "
    ))];
    match converged {
        Ok(c) if other == CountRule::Converged => {
            let k = c.record.packings.map_or("?".to_string(), |k| k.to_string());
            line.push(text(format!(
                "Beside them, the default audit under --count converged (every converged relaxation wherever its forced disks went, as LAMMPS counts and as far as the paper's text says the paper did; the early stop off), on the default audit's {k} packings ({}, commit {}, {}; not remade by this run). Rerun it with ",
                c.day(),
                c.record.commit.get(..10).unwrap_or(&c.record.commit),
                c.record.file,
            )));
            line.extend(rerun);
            vec![
                Block::Paragraph(line),
                Block::Table(beside_table(
                    claims,
                    &c,
                    ["--count converged", "its verdict"],
                )),
            ]
        }
        other_case => {
            if let Err(why) = other_case {
                line.push(text(format!(
                    "No committed run under the other rule to show ({why}). "
                )));
            }
            line.push(text("α and B under both rules on the same packings are in docs/verdicts.md (\"The counting rule\"); rerun with "));
            line.extend(rerun);
            vec![Block::Paragraph(line)]
        }
    }
}

/// The headline's line on path noise: the path's part of each headline σ that carries one
/// (`sigma_path`), or that this run sampled no path.
fn path_noise(claims: &[&AuditRow]) -> Spans {
    let parts: Vec<String> = claims
        .iter()
        .filter_map(|r| {
            let m = r.measured.as_ref()?;
            m.sigma_path.map(|p| {
                format!(
                    "{} σ_path {} of σ {}",
                    r.claim.id,
                    two_digits(p),
                    two_digits(m.uncertainty)
                )
            })
        })
        .collect();
    if parts.is_empty() {
        return vec![text(
            "Path noise: this run sampled no relaxation path beside the scenes' own, so σ carries no path variance.",
        )];
    }
    vec![
        text("Path noise: each packing's coefficient is its mean over the relaxation paths of "),
        code("forcing.path_freezes"),
        text(format!(
            ", and σ carries the path variance ({}; docs/verdicts.md, \"Path noise in σ\").",
            parts.join("; ")
        )),
    ]
}

/// `v` rounded to two significant digits (966 → 970, as a σ is printed).
fn two_digits(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return sig(v, 2);
    }
    let unit = 10f64.powi(v.abs().log10().floor() as i32 - 1);
    sig((v / unit).round() * unit, 2)
}

const PACKINGS_TO_DECIDE: &str = "Packings to decide";
const FINDINGS: &str = "Findings";
const FIGURES: &str = "Figures";

/// The whole report: `rows` judged, with the run's findings and figures (`Err`: why a figure
/// was not drawn).
pub fn document(
    rows: &[AuditRow],
    run: &RunRecord,
    figs: &[(&str, Result<String, PlotError>)],
) -> Vec<Block> {
    let sections: Vec<(&str, Vec<&AuditRow>)> = sections(rows)
        .into_iter()
        .filter(|(_, group)| !group.is_empty())
        .collect();
    let entry = |title: &str| vec![link(title, format!("#{}", anchor(title)))];
    let mut contents: Vec<Spans> = sections.iter().map(|(t, _)| entry(t)).collect();
    contents.extend([PACKINGS_TO_DECIDE, FINDINGS, FIGURES].map(entry));
    let mut doc = vec![
        Block::Heading {
            level: 1,
            anchor: None,
            text: "isojam audit of \"Stress Isotropization in Weakly Jammed Granular Packings\""
                .into(),
        },
        Block::Paragraph(vec![
            text(format!(
                "isojam {} — {}{}{} — {:.0} s. ",
                crate::VERSION,
                run.variant,
                run.edge.as_ref().map_or(String::new(), |e| format!(
                    ", ring edge {e} (--edge, not the scenes' own; docs/verdicts.md, path noise)"
                )),
                run.count.as_ref().map_or(String::new(), |c| format!(
                    ", counting rule {c} (--count, not the scenes' own ring-intact)"
                )),
                run.seconds
            )),
            strong(format!("{}.", Tally::of(rows).sentence())),
        ]),
        Block::Paragraph(rule()),
        headline(rows, run, figs),
        Block::Group {
            tag: "nav",
            id: "contents",
            blocks: vec![
                Block::Heading {
                    level: 2,
                    anchor: None,
                    text: "Contents".into(),
                },
                Block::List(contents),
            ],
        },
    ];
    for (title, group) in &sections {
        doc.extend([heading(title), claims_table(group), evidence_list(group)]);
    }
    doc.extend([
        heading(PACKINGS_TO_DECIDE),
        Block::Paragraph(decide_note()),
        decide_table(rows),
        heading(FINDINGS),
        Block::Rendered(Rendered {
            markdown: run.findings_md.clone(),
            html: run.findings_html.clone(),
        }),
        heading(FIGURES),
    ]);
    doc.extend(figs.iter().map(|(name, svg)| Block::Figure {
        name: name.to_string(),
        svg: rendered(svg),
        anchor: true,
    }));
    doc
}

/// The report as a self-contained HTML page.
pub fn page(doc: &[Block]) -> String {
    format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>isojam audit</title>\
         <style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #999;padding:3px 6px;font-size:13px}}.reproduced{{background:#dfd}}\
         .not{{background:#fdd}}.inconclusive{{background:#ffd}}.formula{{background:#eef}}\
         .unmeasured{{background:#eee}}.paper{{background:#fde8c8}}\
         #headline{{border:2px solid #333;padding:8px;margin:12px 0}}</style></head><body>\n{}</body></html>\n",
        super::document::html(doc)
    )
}

/// A figure's SVG, or why it was not drawn as the report says it.
fn rendered(svg: &Result<String, PlotError>) -> Result<String, String> {
    match svg {
        Ok(svg) => Ok(svg.clone()),
        Err(e) => Err(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: &str = "id,source,paper_value,measured,uncertainty,tolerance,verdict\n\
                       fig3b.alpha,Fig. 3b,4400,3000,200,100,not reproduced\n";
    const PROVENANCE: &str = r#"{"files": [{"file": "reference/decide/claims.csv",
        "sha256": "0", "isojam_version": "0.1.0", "commit": "0123456789abcdef",
        "date": "2026-12-23T18:00:00Z", "protocol": "p", "command": "c", "packings": 23,
        "engine": "isojam"}]}"#;

    /// The headline names the decided verdict's sample size and day, and how to decide again;
    /// without a record it says why there is none.
    #[test]
    fn the_headline_shows_the_decided_verdict_with_its_packings() {
        let decided = Decided::parse(CSV, PROVENANCE, "reference/decide/claims.csv").unwrap();
        assert_eq!(decided.claim("fig3b.alpha").unwrap().measured, Some(3000.0));
        let md = Rendered::of(&decided_beside(&[], Ok(decided))).markdown;
        assert!(md.contains("decided on 23 packings (2026-12-23"), "{md}");
        assert!(md.contains("isojam audit --decide --record ."), "{md}");
        let none = Decided::parse(CSV, r#"{"files": []}"#, "reference/decide/claims.csv");
        let md = Rendered::of(&decided_beside(&[], none)).markdown;
        assert!(md.contains("No decided verdict to show"), "{md}");
    }

    /// Under the default rule the headline shows the committed run under `--count converged`
    /// beside this run's claims, with its packings and how to rerun it; under `converged`, or
    /// without its record, it says where the other rule is measured.
    #[test]
    fn the_headline_shows_the_other_counting_rule_beside_it() {
        use crate::audit::claims::{parse_claims, Absence, Judgement, Measured, CLAIMS_TOML};
        const FILE: &str = "reference/count_converged/claims.csv";
        let provenance = PROVENANCE.replace("reference/decide/claims.csv", FILE);
        let claim = parse_claims(CLAIMS_TOML)
            .unwrap()
            .into_iter()
            .find(|c| c.id == "fig3b.alpha")
            .unwrap();
        let row = AuditRow {
            claim,
            measured: Some(Measured {
                value: 4010.0,
                uncertainty: 966.0,
                evidence: String::new(),
                spread: None,
                sigma_path: None,
            }),
            judgement: Judgement::unmeasured(String::new(), Absence::Failed),
        };
        let md = |count, c| Rendered::of(&counting_rule(count, &[&row], c)).markdown;
        let beside = md(None, Decided::parse(CSV, &provenance, FILE));
        assert!(
            beside.contains("on the default audit's 23 packings (2026-12-23, commit 0123456789"),
            "{beside}"
        );
        assert!(
            beside.contains("| `fig3b.alpha` | 4010 ± 970 |"),
            "{beside}"
        );
        assert!(
            beside.contains("| 3000 ± 200 | **not reproduced** |"),
            "{beside}"
        );
        assert!(
            beside.contains("isojam audit --count converged"),
            "{beside}"
        );
        let under = md(Some("converged"), Decided::parse(CSV, &provenance, FILE));
        assert!(!under.contains("Beside them"), "{under}");
        assert!(
            under.contains("isojam audit --count ring-intact"),
            "{under}"
        );
        let none = md(None, Decided::parse(CSV, r#"{"files": []}"#, FILE));
        assert!(
            none.contains("No committed run under the other rule to show"),
            "{none}"
        );
    }

    /// The headline names the path's part of each σ that carries one, and says so when the
    /// run sampled no path.
    #[test]
    fn the_headline_names_the_path_part_of_sigma() {
        use crate::audit::claims::{parse_claims, Absence, Judgement, Measured, CLAIMS_TOML};
        let claim = parse_claims(CLAIMS_TOML)
            .unwrap()
            .into_iter()
            .find(|c| c.id == "fig3b.alpha")
            .unwrap();
        let row = |sigma_path| AuditRow {
            claim: claim.clone(),
            measured: Some(Measured {
                value: 4010.0,
                uncertainty: 966.0,
                evidence: String::new(),
                spread: None,
                sigma_path,
            }),
            judgement: Judgement::unmeasured(String::new(), Absence::Failed),
        };
        let line = |r: AuditRow| Rendered::of(&[Block::Paragraph(path_noise(&[&r]))]).markdown;
        let md = line(row(Some(170.0)));
        assert!(md.contains("fig3b.alpha σ_path 170 of σ 970"), "{md}");
        assert!(line(row(None)).contains("sampled no relaxation path"));
    }
}
