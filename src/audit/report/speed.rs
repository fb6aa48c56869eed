//! The "Speed against accuracy" section of the report: the reference setting with its own
//! noise, how many errors are below that noise, the Pareto front, the default chosen from it
//! and whether the shipped scenes use it.

use super::document::{code, link, subheading, text, Block, Table};
use crate::audit::figure::FigureId;
use crate::audit::rounding::pm;
use crate::audit::rounding::sig;
use crate::experiments::fire_reference::CapRow;
use crate::experiments::fire_step::{FireStepRow, SETTINGS};
use crate::experiments::packing_cost::{n_slope, CostRow, ScheduleRow};
use crate::experiments::scene::{Scene, EMBEDDED};
use crate::experiments::speed_accuracy::{
    chosen_default, describe, reference, Design, Engine, Point, Setting,
};

/// Whether a shipped scene's default (not `[full]`) settings are `s`: all four for `fig3b`
/// (the scene the chart measures), the tolerance and method for the others.
fn scene_verdicts(s: &Setting) -> Vec<String> {
    EMBEDDED
        .iter()
        .filter_map(|(name, text)| Scene::parse(text, name).ok())
        .map(|sc| {
            let same_relax = sc.relax.ftol == s.ftol && sc.relax.method.name() == s.method_name();
            let verdict = if sc.name == "fig3b" {
                let same =
                    same_relax && sc.packing.n == [s.n] && sc.packing.seeds.len() == s.packings;
                format!(
                    "{} (N = {:?}, ftol {:e}, {} packings, {}): {}",
                    sc.name,
                    sc.packing.n,
                    sc.relax.ftol,
                    sc.packing.seeds.len(),
                    sc.relax.method,
                    if same {
                        "uses them"
                    } else {
                        "does not use them"
                    }
                )
            } else {
                format!(
                    "{} (ftol {:e}, {}): {}",
                    sc.name,
                    sc.relax.ftol,
                    sc.relax.method,
                    if same_relax {
                        "same tolerance and method"
                    } else {
                        "different tolerance or method"
                    }
                )
            };
            verdict
        })
        .collect()
}

/// The section's sentences (empty data gives one sentence saying so).
pub fn sentences(points: &[Point]) -> Vec<String> {
    let Some(r) = reference(points).map(|i| points[i]) else {
        return vec!["No speed-against-accuracy data.".into()];
    };
    let noise = r.alpha_stderr;
    let others: Vec<&Point> = points.iter().filter(|p| **p != r).collect();
    let below = others.iter().filter(|p| p.error <= noise).count();
    let front: Vec<String> = {
        let mut f: Vec<&Point> = points.iter().filter(|p| p.pareto).collect();
        f.sort_by(|a, b| a.seconds.total_cmp(&b.seconds));
        f.iter()
            .map(|p| {
                format!(
                    "{} ({:.0} s, error {:.0})",
                    describe(&p.setting),
                    p.seconds,
                    p.error
                )
            })
            .collect()
    };
    let mut out = vec![
        format!(
            "{} settings of the audit's Fig. 3b estimand (α and B of Eq. 2, the paper's reading, r_out/r_in = 8, Δφ from P_init), from `reference/speed_accuracy.csv` (`isojam speed-accuracy`). Cost = relaxation seconds + the generation seconds of the setting's packings; a k-packing point is its run's first k seeds. Reference (most accurate setting): {}, α = {} and B = {}.",
            points.len(),
            describe(&r.setting),
            pm(r.alpha, noise),
            pm(r.b, r.b_stderr),
        ),
        format!(
            "{below} of {} other settings have |α − α_ref| below the reference's own standard error {noise:.0}: among those the chart ranks nothing, they cannot be told from the reference at this sample size.",
            others.len()
        ),
        format!("Pareto front, cheapest first: {}.", front.join("; ")),
    ];
    // the tolerance is compared on the same packings, so its effect is free of sample noise:
    // every pair of settings equal but for the tolerance
    let by_ftol = points
        .iter()
        .flat_map(|a| {
            points
                .iter()
                .filter(move |b| {
                    Setting {
                        ftol: a.setting.ftol,
                        ..b.setting
                    } == a.setting
                })
                .map(move |b| (a.alpha - b.alpha).abs())
        })
        .fold(0.0, f64::max);
    out.push(format!(
        "The force tolerance is compared on the same packings (no sample noise): across tolerances at fixed N, packings, method and design α changes by at most {by_ftol:.2}, against the reference stderr {noise:.0}."
    ));
    let unfitted: Vec<String> = points
        .iter()
        .filter(|p| !p.alpha.is_finite())
        .map(|p| format!("{} ({:.0} s)", describe(&p.setting), p.seconds))
        .collect();
    if !unfitted.is_empty() {
        out.push(format!(
            "No relaxation converged, so no α was fitted, for: {} (see docs/performance.md).",
            unfitted.join("; ")
        ));
    }
    out.extend(decide_sentence(points, &r));
    if let Some(c) = chosen_default(points) {
        out.push(format!(
            "Chosen default (the cheapest Pareto point as precise as the reference, stderr ≤ its stderr, and within that stderr of it): {}. Shipped scenes: {}.",
            describe(&c.setting),
            scene_verdicts(&c.setting).join("; ")
        ));
    }
    out
}

/// Which setting `audit --decide`'s second stage uses and why, from the points: its design
/// (the dipolar sweep at the Fig. 3b scene's N, tolerance and method) against the paper's
/// grid on the same packings (the most packings both have), by `σ(α) √(CPU s)`, and the
/// smaller systems at the reference's packings against the reference.
fn decide_sentence(points: &[Point], r: &Point) -> Option<String> {
    let sc = Scene::load("fig3b").ok()?;
    let at_paper = |p: &&Point| {
        p.setting.engine == Engine::Isojam
            && [p.setting.n] == sc.packing.n[..]
            && p.setting.ftol == sc.relax.ftol
            && p.setting.method == sc.relax.method
    };
    let (dip, grid) = points
        .iter()
        .filter(at_paper)
        .filter(|g| g.setting.design == Design::PaperGrid)
        .filter_map(|grid| {
            let same = grid.setting.with_design(Design::Dipolar);
            Some((points.iter().find(|d| d.setting == same)?, grid))
        })
        .max_by_key(|(d, _)| d.setting.packings)?;
    let merit = |p: &Point| p.sigma_root_cost();
    let z = |p: &Point| (p.alpha - r.alpha).abs() / p.alpha_stderr.hypot(r.alpha_stderr);
    let smaller: Vec<&Point> = points
        .iter()
        .filter(|p| p.setting.n < r.setting.n && p.setting.packings == r.setting.packings)
        .filter(|p| p.setting.engine == Engine::Isojam && p.setting.method == r.setting.method)
        .filter(|p| p.alpha.is_finite())
        .collect();
    let apart = if smaller.iter().all(|p| z(p) < 2.0) {
        "not told apart from"
    } else {
        "in part more than 2 σ from"
    };
    let small: Vec<String> = smaller
        .iter()
        .map(|p| {
            let z = z(p);
            format!(
                "N = {}: α = {}, {z:.1} σ from the reference, σ(α)·√(CPU s) {:.2}× the reference's",
                p.setting.n,
                pm(p.alpha, p.alpha_stderr),
                merit(p) / merit(r)
            )
        })
        .collect();
    Some(format!(
        "`audit --decide` relaxes N = {}, ftol {:e}, {}, the dipolar design, on fresh packings sized from the pilot. On the same {} packings the paper's whole grid gives the same α ({} against {}) for {:.0} s against {:.0} s, so the dipolar design's σ(α)·√(CPU s) is {:.2}× the grid's. Smaller systems on {} packings ({}) are cheaper per unit of precision and {apart} N = {} at this precision, but that α does not depend on N is what they would have to show, not what the audit may assume: --decide keeps the paper's N.",
        dip.setting.n,
        dip.setting.ftol,
        dip.setting.method_name(),
        dip.setting.packings,
        pm(grid.alpha, grid.alpha_stderr),
        pm(dip.alpha, dip.alpha_stderr),
        grid.seconds,
        dip.seconds,
        merit(dip) / merit(grid),
        r.setting.packings,
        small.join("; "),
        r.setting.n,
    ))
}

/// The "Speed against accuracy" section of the report's findings.
pub fn section(points: &[Point]) -> Vec<Block> {
    let mut out = vec![subheading("Speed against accuracy")];
    out.extend(
        sentences(points)
            .into_iter()
            .map(|s| Block::Paragraph(vec![text(s)])),
    );
    out
}

/// What the FIRE time-step scan shows, from its rows: whether a cap other than the default's
/// relaxes the ring in fewer iterations within the stable range (caps below the smallest that
/// ends the ring in another minimum), and the range of the iteration counts at or above that
/// cap relative to the default's on the same relaxation.
fn fire_step_conclusion(rows: &[FireStepRow]) -> String {
    let (dt, dt_max) = SETTINGS[0];
    let is_default = |r: &FireStepRow| r.dt == dt && r.dt_max == dt_max;
    let default_of = |case: &str| rows.iter().find(|r| is_default(r) && r.case == case);
    let unstable = rows
        .iter()
        .filter(|r| r.case == "ring" && !r.same_minimum)
        .map(|r| r.dt_max)
        .fold(f64::INFINITY, f64::min);
    let faster: Vec<String> = rows
        .iter()
        .filter(|r| r.case == "ring" && r.dt_max != dt_max && r.dt_max < unstable)
        .filter(|r| default_of("ring").is_some_and(|d| r.iterations < d.iterations))
        .map(|r| format!("dt_max = {}", r.dt_max))
        .collect();
    let kept = if faster.is_empty() {
        "the default is kept because no cap within the stable range is faster on ring relaxations"
            .to_string()
    } else {
        format!(
            "within the stable range, {} relax the ring in fewer iterations than the default",
            faster.join(", ")
        )
    };
    let ratios: Vec<f64> = rows
        .iter()
        .filter(|r| r.dt_max >= unstable)
        .filter_map(|r| Some(r.iterations as f64 / default_of(&r.case)?.iterations as f64))
        .collect();
    if ratios.is_empty() {
        return format!("{kept}.");
    }
    let lo = ratios.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = ratios.iter().cloned().fold(0.0, f64::max);
    format!(
        "{kept}, and caps of {unstable} or more cost {lo:.0}–{hi:.0} times the iterations and end the ring in another minimum."
    )
}

/// The FIRE time-step scan (`reference/fire_step.csv`) as a section with its table.
pub fn fire_step_section(rows: &[FireStepRow]) -> Vec<Block> {
    let mut t = Table::new(&[
        "case",
        "dt",
        "dt_max",
        "end",
        "iterations",
        "seconds",
        "same minimum",
        "max |Δx| (D)",
    ]);
    for r in rows {
        t.row([
            r.case.clone(),
            r.dt.to_string(),
            r.dt_max.to_string(),
            r.termination.to_string(),
            r.iterations.to_string(),
            format!("{:.2}", r.seconds),
            r.same_minimum.to_string(),
            format!("{:.1e}", r.max_position_change),
        ]);
    }
    let (dt, dt_max) = SETTINGS[0];
    vec![
        subheading("FIRE time step"),
        Block::Paragraph(vec![text(format!(
            "The same two relaxations of an annealed 6700-disk packing at the paper's P_init (perturbed by 0.002 D; the Fig. 3b ring at f2 = 1e-4) with several initial steps dt and caps dt_max, each against the default (dt = {dt}, dt_max = {dt_max}): {}",
            fire_step_conclusion(rows)
        ))]),
        Block::Table(t),
    ]
}

/// FIRE against the reference (the committed `reference/fire_reference.csv`): per cap on FIRE's
/// largest step, the share of its relaxations in the inherent state, α and B of FIRE and of the
/// overdamped flow on the same relaxations, FIRE's iterations and CPU seconds; nothing without
/// rows.
pub fn fire_reference_section(rows: &[CapRow]) -> Vec<Block> {
    if rows.is_empty() {
        return Vec::new();
    }
    let mut t = Table::new(&[
        "dt_max (cap)",
        "ring edge",
        "in the flow's minimum",
        "FIRE counts",
        "α FIRE / flow",
        "B FIRE / flow",
        "dipolar fitted",
        "FIRE iterations (mean, max)",
        "FIRE CPU s per relaxation",
    ]);
    let pair = |a: Option<f64>, b: Option<f64>, digits: i32| match (a, b) {
        (Some(a), Some(b)) => format!("{} / {}", sig(a, digits), sig(b, digits)),
        _ => "n/a".into(),
    };
    for r in rows {
        t.row([
            format!("{} ({})", r.dt_max, r.fire_tmax),
            r.edge.clone(),
            format!("{} of {}", r.inherent, r.relaxations),
            r.fire_counts.to_string(),
            pair(r.alpha_fire, r.alpha_flow, 5),
            pair(r.b_fire, r.b_flow, 4),
            r.dipolar_fitted.to_string(),
            format!("{:.0}, {}", r.iterations_mean, r.iterations_max),
            sig(r.cpu_seconds, 2).to_string(),
        ]);
    }
    let figure = FigureId::FireReference.name();
    vec![
        subheading("FIRE against the reference"),
        Block::Paragraph(vec![
            text("Fig. 3b's quick scene relaxed once by the overdamped flow (the inherent state of each start state, the ring frozen at the start state) and once by FIRE per setting: each cap on its largest step with the ring frozen at the start (the flow's energy: the same minimum is the inherent state), then the default cap with the ring's membership dynamic until a later freeze (FIRE then ends in a minimum of that moment's energy, which the flow does not share: the same minimum says its stresses still agree with the frozen-ring reference) (reference/fire_reference.csv, "),
            code("isojam fire-reference fig3b --quick"),
            text("). α and B are the paper's regressions over the dipolar relaxations both count, printed to more digits than their standard error (in the committed file) so that the gap to the flow shows; the chart is "),
            link(figure, format!("#{figure}")),
            text("."),
        ]),
        Block::Table(t),
    ]
}

/// The packing-cost scan and the annealing-schedule comparison as a section with tables.
pub fn packing_section(cost: &[CostRow], schedules: &[ScheduleRow]) -> Vec<Block> {
    let mut out = vec![subheading("Packing cost")];
    if let Some(k) = n_slope(cost) {
        out.push(Block::Paragraph(vec![text(format!(
            "One annealed packing at the paper's P_init, seed 1, one core (`isojam pack-cost`, `reference/packing_cost.csv`): seconds grow as N^{k:.2} at Δφ = 0.03."
        ))]));
    }
    let mut t = Table::new(&[
        "N",
        "Δφ (paper)",
        "P_init",
        "seconds",
        "FIRE iterations",
        "Langevin steps",
        "E/N",
    ]);
    for r in cost {
        t.row([
            r.n.to_string(),
            r.dphi.to_string(),
            format!("{:.3e}", r.pressure),
            format!("{:.1}", r.seconds),
            r.iterations.to_string(),
            r.langevin_steps.to_string(),
            format!("{:.3e}", r.energy_per_disk),
        ]);
    }
    out.push(Block::Table(t));
    if !schedules.is_empty() {
        out.push(Block::Paragraph(vec![text("Annealing schedules against what they change downstream (`isojam anneal-schedule`, `reference/anneal_schedule.csv`: the quick Fig. 3b scene, N = 1700, three packings per schedule; 0 cycles is a quench):")]));
        let mut t = Table::new(&[
            "cycles",
            "hold",
            "cool",
            "seconds per packing",
            "E/N",
            "elastic share of converged",
            "α",
        ]);
        for r in schedules {
            let a = match (r.alpha, r.alpha_stderr) {
                (Some(v), Some(e)) => crate::audit::rounding::pm(v, e),
                _ => "n/a".into(),
            };
            t.row([
                r.cycles.to_string(),
                r.hold_steps.to_string(),
                r.cool_steps.to_string(),
                format!("{:.1}", r.seconds),
                format!("{:.3e}", r.energy_per_disk),
                format!("{:.0} %", 100.0 * r.elastic_fraction),
                a,
            ]);
        }
        out.push(Block::Table(t));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed scan's conclusion, from its rows: no stable cap is faster on the ring;
    /// caps of 2 or more take 28 (ring) to 56 (perturbed) times the default's iterations.
    #[test]
    fn the_fire_step_conclusion_comes_from_the_scan() {
        let rows = crate::experiments::fire_step::from_csv(
            crate::experiments::fire_step::REFERENCE_CSV,
            "reference/fire_step.csv",
        )
        .unwrap();
        assert_eq!(
            fire_step_conclusion(&rows),
            "the default is kept because no cap within the stable range is faster on ring relaxations, and caps of 2 or more cost 28–56 times the iterations and end the ring in another minimum."
        );
        let mut faster = rows.clone();
        for r in &mut faster {
            if r.case == "ring" && r.dt_max == 1.3 {
                r.iterations = 10;
            }
        }
        assert!(fire_step_conclusion(&faster).contains("dt_max = 1.3 relax the ring in fewer"));
    }
}
