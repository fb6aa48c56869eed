//! The audit report: `report.md`, a self-contained `report.html` (plots inline as SVG) and
//! `claims.csv` (id, source, paper_value, measured, uncertainty, tolerance, verdict, evidence).

use super::claims::{Claim, Measured, Verdict};
use super::measure::{measure, AuditData};
use super::plots;
use crate::experiments::run::{Estimate, SceneResult};
use crate::io::write_atomic;
use crate::Result;
use serde::Serialize;
use std::path::Path;

/// One judged claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AuditRow {
    pub claim: Claim,
    pub measured: Option<Measured>,
    pub verdict: Verdict,
}

/// Judges every claim on the collected data.
pub fn audit_rows(claims: &[Claim], d: &AuditData) -> Vec<AuditRow> {
    claims
        .iter()
        .map(|c| match measure(&c.id, d) {
            Ok(m) => AuditRow {
                verdict: c.judge(&m),
                measured: Some(m),
                claim: c.clone(),
            },
            Err(why) => AuditRow {
                verdict: Verdict::Inconclusive(why),
                measured: None,
                claim: c.clone(),
            },
        })
        .collect()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn fmt(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e-3 && v.abs() < 1e5 {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

fn evidence(r: &AuditRow) -> String {
    match (&r.measured, &r.verdict) {
        (_, Verdict::Inconclusive(why)) => why.clone(),
        (Some(m), _) => m.evidence.clone(),
        (None, _) => String::new(),
    }
}

/// Findings the paper does not state, from the same data.
fn findings(d: &AuditData) -> Vec<String> {
    let mut out: Vec<String> = d
        .failures
        .iter()
        .map(|f| format!("Not measured: {f}."))
        .collect();
    let irreversible: Vec<&crate::experiments::run::Row> = [
        Some(&d.fig3b),
        d.s4_s6.as_ref(),
        d.fig4a.as_ref(),
        d.s7.as_ref(),
    ]
    .into_iter()
    .flatten()
    .flat_map(|s| s.rows.iter())
    .filter(|r| {
        r.response
            .holds_contacts(crate::experiments::response::ELASTIC_MIN_KEPT)
            && r.response.returned() == Some(false)
    })
    .collect();
    if !irreversible.is_empty() {
        let kept = irreversible.iter().filter(|r| r.elastic).count();
        let residual = |r: &&crate::experiments::run::Row| r.response.residual_displacement;
        out.push(format!(
            "Rearrangements that keep most contacts: {} converged relaxations of the Fig. 3b, S4–S6, Fig. 4a and S7 scenes kept at least {:.0} % of their contacts yet did not return once the forcing was removed (residual displacement {:.3}–{:.3} D against ≤ 1e-3 D for a response that returns). The elastic rule judges them by the stress offset they leave after unloading (at most {:.0} % of the response's P_b − P_l and, under dipolar forcing, of S_b): {} of them enter the fits, {} are excluded.",
            irreversible.len(),
            100.0 * crate::experiments::response::ELASTIC_MIN_KEPT,
            irreversible.iter().filter_map(residual).fold(f64::MAX, f64::min),
            irreversible.iter().filter_map(residual).fold(0.0, f64::max),
            100.0 * crate::experiments::response::ELASTIC_MAX_STRESS_OFFSET,
            kept,
            irreversible.len() - kept,
        ));
    }
    if let Some(f) = d.fig3b.fits.first() {
        if let Some(g) = f.gamma {
            out.push(format!(
                "P_b has a term odd in S_l: γ = {:.3} ± {:.3} in P_b − P_l = γ S_l + α S_l² (Fig. 3b scene, {} packings). Symmetry makes its average over disorder vanish, but in a few packings it is as large as α S_l² at small forcing, so α is fitted on both signs of f2 with γ free.",
                g.value, g.stderr, f.packings
            ));
        }
    }
    let rot = d
        .fig3b
        .rows
        .iter()
        .map(|r| r.response.rotation.abs())
        .fold(0.0, f64::max);
    out.push(format!(
        "The frictionless circular arena has a rigid-rotation zero mode: relaxations turned the packing by up to {rot:.2e} rad; σ^b is measured after turning the state back by the best-fit angle (Eq. A3 is not rotation invariant)."
    ));
    if !d.edge_rules.is_empty() {
        let parts: Vec<String> = d
            .edge_rules
            .iter()
            .map(|(rule, r)| {
                format!(
                    "{rule}: P_b = {:.3e}, S_b = {:.3e}, {} after {} iterations, {} disks chattered",
                    r.p_b,
                    r.s_b,
                    r.termination,
                    r.iterations,
                    r.chattering.len()
                )
            })
            .collect();
        out.push(format!(
            "Ring-edge rule (first Fig. 3b packing, largest f2): {}.",
            parts.join("; ")
        ));
    }
    let plastic = d.fig3b.rows.iter().filter(|r| !r.elastic).count();
    out.push(format!(
        "{plastic} of {} Fig. 3b relaxations were not elastic (not converged, lost more than 5 % of the initial contacts, or kept a stress offset above 10 % of the response once unloaded) and were left out of the fits, by a rule fixed before fitting.",
        d.fig3b.rows.len()
    ));
    if let Some(f) = packing_scatter(d) {
        out.push(f);
    }
    if let Some(f) = unloading_test_effect(d) {
        out.push(f);
    }
    out
}

/// The scenes whose groups are fitted with Eq. 2 and that the audit ran.
fn fitted_scenes(d: &AuditData) -> impl Iterator<Item = &SceneResult> {
    [
        Some(&d.fig3b),
        d.s4_s6.as_ref(),
        d.fig4a.as_ref(),
        d.fig4b.as_ref(),
        d.s7.as_ref(),
        d.s8.as_ref(),
    ]
    .into_iter()
    .flatten()
}

/// α fitted packing by packing against the pooled fit's regression standard error, for every
/// group with at least two packings fitted alone: the regression's error does not contain the
/// packing-to-packing scatter, which the paper's Fig. 4 bars show and which the verdicts'
/// uncertainty includes ([`crate::experiments::run::pooled_uncertainty`]).
fn packing_scatter(d: &AuditData) -> Option<String> {
    let mut parts = Vec::new();
    for sc in fitted_scenes(d) {
        for f in &sc.fits {
            let each: Vec<Estimate> = f.per_packing.iter().filter_map(|p| p.alpha).collect();
            let (Some(pooled), Some(regression)) = (f.alpha, f.regression_stderr.alpha) else {
                continue;
            };
            if each.len() < 2 {
                continue;
            }
            let values: Vec<f64> = each.iter().map(|e| e.value).collect();
            let (_, scatter) = super::measure::mean_se(&values);
            let each: Vec<String> = each
                .iter()
                .map(|e| format!("{:.0} ± {:.0}", e.value, e.stderr))
                .collect();
            parts.push(format!(
                "{} (N = {}, Δφ ≈ {}, r_in = {:.1}): pooled {:.0}, regression stderr {:.0}, per packing {} (SD/√k = {:.0})",
                sc.scene,
                f.n,
                f.dphi_target,
                f.r_in,
                pooled.value,
                regression,
                each.join(", "),
                scatter
            ));
        }
    }
    (!parts.is_empty()).then(|| {
        format!(
            "Packing-to-packing scatter of α: a pooled fit's regression standard error treats every relaxation as independent and leaves out the scatter between packings, so each verdict's uncertainty of α, β, B and α_combined is the larger of the two (SD/√k of the packings fitted alone, k ≥ 2). Where two or more packings could be fitted alone: {}.",
            parts.join("; ")
        )
    })
}

/// The fits with and without the unloading test, group by group: the paper states no
/// reversibility test, so the contact rule alone is the measurement as its protocol reads.
fn unloading_test_effect(d: &AuditData) -> Option<String> {
    let show = |e: Option<Estimate>| {
        e.map_or("n/a".to_string(), |e| {
            format!("{:.3e} ± {:.1e}", e.value, e.stderr)
        })
    };
    let mut parts = Vec::new();
    for sc in fitted_scenes(d) {
        for f in &sc.fits {
            let c = &f.contact_rule;
            if c.relaxations == f.elastic {
                continue;
            }
            parts.push(format!(
                "{} (N = {}, Δφ ≈ {}, r_in = {:.1}): elastic rule {} relaxations, α = {}, β = {}, B = {}; contact rule alone {}, α = {}, β = {}, B = {}",
                sc.scene,
                f.n,
                f.dphi_target,
                f.r_in,
                f.elastic,
                show(f.alpha),
                show(f.beta),
                show(f.b),
                c.relaxations,
                show(c.alpha),
                show(c.beta),
                show(c.b),
            ));
        }
    }
    (!parts.is_empty()).then(|| {
        format!(
            "The unloading test: the paper states no reversibility test, so the same fits on every converged relaxation that kept ≥ {:.0} % of its contacts (the contact rule alone) are the measurement as its protocol reads; the verdicts use the elastic rule. Where the two differ: {}.",
            100.0 * crate::experiments::response::ELASTIC_MIN_KEPT,
            parts.join("; ")
        )
    })
}

/// Writes `report.md`, `report.html` and `claims.csv` into `dir`.
pub fn write_report(dir: &Path, rows: &[AuditRow], d: &AuditData, seconds: f64) -> Result<()> {
    let mut csv =
        String::from("id,source,paper_value,measured,uncertainty,tolerance,verdict,evidence\n");
    for r in rows {
        let (m, u) = r
            .measured
            .as_ref()
            .map_or((String::new(), String::new()), |m| {
                (format!("{:?}", m.value), format!("{:?}", m.uncertainty))
            });
        csv.push_str(&format!(
            "{},{},{:?},{},{},{:?},{},{}\n",
            csv_field(&r.claim.id),
            csv_field(&r.claim.source),
            r.claim.paper_value,
            m,
            u,
            r.claim.absolute_tolerance(),
            r.verdict.label(),
            csv_field(&evidence(r))
        ));
    }
    write_atomic(&dir.join("claims.csv"), csv.as_bytes())?;

    let count = |l: &str| rows.iter().filter(|r| r.verdict.label() == l).count();
    let mut md = format!(
        "# isojam audit of \"Stress Isotropization in Weakly Jammed Granular Packings\"\n\n\
         isojam {} — {} scenes — {:.0} s. {} reproduced, {} not reproduced, {} inconclusive.\n\n\
         A claim is *reproduced* when |measured − paper| ≤ tolerance + 2 × uncertainty (bounds: on \
         the claimed side within 2 × uncertainty); tolerances and their reasons are in \
         `reference/paper_claims.toml`. *Inconclusive* says why no honest measurement was made.\n\n\
         | claim | source | paper | measured | ± | tolerance | verdict |\n|---|---|---|---|---|---|---|\n",
        crate::VERSION,
        if d.full { "paper-size" } else { "small default" },
        seconds,
        count("reproduced"),
        count("not reproduced"),
        count("inconclusive"),
    );
    for r in rows {
        let (m, u) = r.measured.as_ref().map_or(("—".into(), "—".into()), |m| {
            (fmt(m.value), fmt(m.uncertainty))
        });
        md.push_str(&format!(
            "| `{}` {} | {} | {} | {} | {} | {} | **{}** |\n",
            r.claim.id,
            r.claim.wording,
            r.claim.source,
            fmt(r.claim.paper_value),
            m,
            u,
            fmt(r.claim.absolute_tolerance()),
            r.verdict.label()
        ));
    }
    md.push_str("\n## Evidence\n\n");
    for r in rows {
        md.push_str(&format!("- `{}`: {}\n", r.claim.id, evidence(r)));
    }
    md.push_str("\n## Findings the paper does not state\n\n");
    for f in findings(d) {
        md.push_str(&format!("- {f}\n"));
    }
    md.push_str(&super::stability::markdown(&d.stability_map));
    md.push_str(&super::speed::markdown(&d.speed_accuracy));
    let figs: Vec<(&str, std::result::Result<String, String>)> = vec![
        ("pressure_scaling", plots::pressure_scaling(d)),
        ("contact_scaling", plots::contact_scaling(d)),
        ("fig3a", plots::fig3a(d)),
        ("fig3b", plots::fig3b(d)),
        ("fig3c", plots::fig3c(d)),
        ("fig4a", plots::fig4a(d)),
        ("fig4b", plots::fig4b(d)),
        ("fig_s9", plots::fig_s9(d)),
        ("fig5", plots::fig5()),
        ("stability_map", super::stability::plot(&d.stability_map)),
        ("speed_accuracy", plots::speed_accuracy(&d.speed_accuracy)),
        ("fig_s10a", plots::fig_s10a()),
        ("fig_s10d", plots::fig_s10d()),
        ("hl_flow", plots::hl_flow()),
    ];
    md.push_str("\n## Figures\n\n");
    let mut html_figs = String::new();
    for (name, svg) in &figs {
        match svg {
            Ok(svg) => {
                write_atomic(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
                md.push_str(&format!("![{name}]({name}.svg)\n\n"));
                html_figs.push_str(&format!("<figure id=\"{name}\">{svg}</figure>\n"));
            }
            Err(e) => {
                md.push_str(&format!("- {name}: not drawn ({e})\n\n"));
                html_figs.push_str(&format!("<p>{name}: not drawn ({})</p>\n", esc(e)));
            }
        }
    }
    write_atomic(&dir.join("report.md"), md.as_bytes())?;
    let mut html = String::from(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>isojam audit</title>\
         <style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}\
         td,th{border:1px solid #999;padding:3px 6px;font-size:13px}.reproduced{background:#dfd}\
         .not{background:#fdd}.inconclusive{background:#ffd}</style></head><body>\n",
    );
    html.push_str(&format!(
        "<h1>isojam audit</h1><p>isojam {} — {} scenes — {:.0} s</p><table><tr><th>claim</th><th>source</th><th>paper</th><th>measured</th><th>±</th><th>tolerance</th><th>verdict</th><th>evidence</th></tr>\n",
        crate::VERSION,
        if d.full { "paper-size" } else { "small default" },
        seconds
    ));
    for r in rows {
        let class = match r.verdict {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not",
            Verdict::Inconclusive(_) => "inconclusive",
        };
        let (m, u) = r.measured.as_ref().map_or(("—".into(), "—".into()), |m| {
            (fmt(m.value), fmt(m.uncertainty))
        });
        html.push_str(&format!(
            "<tr class=\"{class}\"><td><code>{}</code><br>{}</td><td>{}</td><td>{}</td><td>{m}</td><td>{u}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&r.claim.id),
            esc(&r.claim.wording),
            esc(&r.claim.source),
            fmt(r.claim.paper_value),
            fmt(r.claim.absolute_tolerance()),
            r.verdict.label(),
            esc(&evidence(r))
        ));
    }
    html.push_str("</table><h2>Findings the paper does not state</h2><ul>");
    for f in findings(d) {
        html.push_str(&format!("<li>{}</li>", esc(&f)));
    }
    html.push_str("</ul>");
    html.push_str(&super::stability::html(&d.stability_map));
    html.push_str(&super::speed::html(&d.speed_accuracy));
    html.push_str("<h2>Figures</h2>\n");
    html.push_str(&html_figs);
    html.push_str("</body></html>\n");
    write_atomic(&dir.join("report.html"), html.as_bytes())
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
