//! The report's findings the paper does not state, as document blocks: what was not measured,
//! the readings of the same relaxations, which converged, the scatter between packings, the Δφ
//! readings, the rotation mode and the ring-edge rule; then the method studies (stability map,
//! speed against accuracy, FIRE time step, packing cost).

use super::document::{strong, text, Block, Spans, Table};
use crate::audit::rounding::{pm, sig};
use crate::audit::run::data::{AuditData, SceneId, CHAINS_F2};
use crate::experiments::run::{Estimate, Fits, GroupFit, SceneResult};

/// A paragraph opening with a bold lead.
fn lead(title: &str, rest: String) -> Block {
    Block::Paragraph(vec![strong(title), text(rest)])
}

/// One readings row of a group: the paper's fit beside the odd-term and elastic-subset fits.
fn readings(scene: &SceneResult, f: &GroupFit) -> Vec<String> {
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
    vec![
        scene.scene.clone(),
        f.key.n.to_string(),
        format!("{:.1}", f.ratio),
        format!("{:.4} / {:.4}", f.dphi, f.dphi_z),
        show(&f.paper),
        show(&f.odd_term),
        show(&f.elastic_subset),
    ]
}

/// The readings and convergence tables over every scene that ran.
fn scene_tables(scenes: &[&SceneResult]) -> Vec<Block> {
    let mut readings_table = Table::new(&[
        "scene",
        "N",
        "r_out/r_in",
        "Δφ (P / Z)",
        "paper",
        "with odd term",
        "elastic subset",
    ]);
    let mut converged = Table::new(&["scene", "relaxations", "converged", "elastic", "failed"]);
    for s in scenes {
        for f in &s.fits {
            readings_table.row(readings(s, f));
        }
        converged.row([
            s.scene.clone(),
            s.rows.len().to_string(),
            s.rows.iter().filter(|r| r.converged).count().to_string(),
            s.rows.iter().filter(|r| r.elastic).count().to_string(),
            s.failed.len().to_string(),
        ]);
    }
    vec![
        lead(
            "Readings of the same relaxations.",
            " The verdicts use the paper's reading (every converged relaxation, Eq. 2 as written); beside it, the same relaxations with a linear term free (γ S_l, c P_l), and the elastic subset (≥ 95 % of contacts kept and stresses that return once unloaded, a reversibility test the paper does not apply).".into(),
        ),
        Block::Table(readings_table),
        lead(
            "Which relaxations converged.",
            " A relaxation whose disk chatters across the ring's edge ends stagnated and enters no fit (as with LAMMPS at |f2| = 1e-3, ratio 8).".into(),
        ),
        Block::Table(converged),
    ]
}

/// The Fig. 3b findings: scatter between packings, Δφ readings, the rotation mode.
fn fig3b_findings(d: &AuditData, s: &SceneResult) -> Vec<Block> {
    let mut scatter = Table::new(&["ring", "pooled α", "regression ±", "per packing"]);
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
            scatter.row([
                format!("{:.1}", f.ratio),
                pm(a.value, a.stderr),
                sig(r.stderr, 2),
                each.join(", "),
            ]);
        }
    }
    let mut out = vec![
        lead(
            "Scatter between packings.",
            " A pooled fit's regression error treats every relaxation as independent; the verdicts' uncertainty is the larger of it and SD/√k of the packings fitted alone.".into(),
        ),
        Block::Table(scatter),
    ];
    if let Some(f) = s.fits.first() {
        let own = d
            .own_moduli_alpha
            .map_or("not measured".to_string(), |o| format!("{:.0}", o.alpha));
        out.push(lead(
            "Δφ readings.",
            format!(
                " The Fig. 3b packings are made at the paper's P_init for Δφ = 0.03; their Δφ from P_init is {:.4} and from Z_init {:.4}. Eq. 4 (O'Hern's K, M) at ratio {:.0} gives α = {} at Δφ from P and {} at Δφ from Z; with this engine's own κ0, μ0, κ1, μ1 on the first packing: {own}.",
                f.dphi,
                f.dphi_z,
                f.ratio,
                f.alpha_theory.map_or("n/a".into(), |v| format!("{v:.0}")),
                f.alpha_theory_z.map_or("n/a".into(), |v| format!("{v:.0}")),
            ),
        ));
    }
    let rot = s
        .rows
        .iter()
        .map(|r| r.response.displacement.rotation.abs())
        .fold(0.0, f64::max);
    out.push(lead(
        "Rotation mode.",
        format!(" The frictionless circular arena has a rigid-rotation zero mode: relaxations turned the packing by up to {rot:.2e} rad; σ^b is measured after turning the state back by the best-fit angle."),
    ));
    out
}

/// The ring-edge rule comparison on the first Fig. 3b packing.
fn edge_rules(d: &AuditData) -> Vec<Block> {
    if d.edge_rules.is_empty() {
        return Vec::new();
    }
    let mut t = Table::new(&[
        "rule",
        "P_b",
        "S_b",
        "end",
        "iterations",
        "chattering disks",
    ]);
    for (rule, r) in &d.edge_rules {
        t.row([
            rule.clone(),
            sig(r.stress.p_b, 3),
            sig(r.stress.s_b, 3),
            r.relaxation.termination.to_string(),
            r.relaxation.iterations.to_string(),
            r.chattering.len().to_string(),
        ]);
    }
    let head: Spans = vec![
        strong("Ring-edge rule"),
        text(format!(" (first Fig. 3b packing, f2 = {CHAINS_F2:e}).")),
    ];
    vec![Block::Paragraph(head), Block::Table(t)]
}

/// Every finding of the run, then the method studies' sections.
pub fn findings(d: &AuditData) -> Vec<Block> {
    let mut out: Vec<Block> = d
        .failures
        .iter()
        .map(|f| lead("Not measured.", format!(" {f}.")))
        .collect();
    let scenes: Vec<&SceneResult> = d.scenes.values().filter_map(|r| r.as_ref().ok()).collect();
    out.extend(scene_tables(&scenes));
    if let Ok(s) = d.scene(SceneId::Fig3b) {
        out.extend(fig3b_findings(d, s));
        out.extend(super::paths::section(s));
    }
    out.extend(edge_rules(d));
    out.extend(super::stability::section(&d.stability_map));
    out.extend(super::speed::section(&d.speed_accuracy));
    out.extend(super::speed::fire_step_section(&d.fire_step));
    out.extend(super::speed::fire_reference_section(&d.fire_reference));
    for ((c, pairs), figure) in crate::experiments::crosscheck::COMMITTED
        .iter()
        .zip(&d.crosschecks)
        .zip(super::crosscheck::COMMITTED_FIGURES)
    {
        out.extend(super::crosscheck::reference_section(c, pairs, figure));
    }
    out.extend(super::speed::packing_section(
        &d.packing_cost,
        &d.anneal_schedule,
    ));
    out
}
