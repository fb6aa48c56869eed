//! The "Speed against accuracy" section of the report: the reference setting with its own
//! noise, how many errors are below that noise, the Pareto front, the default chosen from it
//! and whether the shipped scenes use it.

use crate::experiments::scene::{Scene, EMBEDDED};
use crate::experiments::speed_accuracy::{chosen_default, describe, reference, Point, Setting};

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
                    "{} ({:.1} s, error {:.0})",
                    describe(&p.setting),
                    p.seconds,
                    p.error
                )
            })
            .collect()
    };
    let mut out = vec![
        format!(
            "{} settings of the Fig. 3b α measurement (same dipolar sweep, r_out/r_in, Δφ), from `reference/speed_accuracy.csv` (`isojam speed-accuracy`). That run predates the paper's protocol (own-φ_J packings at Δφ = 0.03, fits with the odd term on the elastic relaxations): its α values are not the audit's, its ranking of settings by cost is. Cost = relaxation seconds + the generation seconds of the setting's packings. Reference (most accurate setting): {}, α = {:.0} ± {:.0}.",
            points.len(),
            describe(&r.setting),
            r.alpha,
            noise
        ),
        format!(
            "{below} of {} other settings have |α − α_ref| below the reference's own standard error {noise:.0}: among those the chart ranks nothing, they cannot be told from the reference at this sample size.",
            others.len()
        ),
        format!("Pareto front, cheapest first: {}.", front.join("; ")),
    ];
    // the tolerance is compared on the same packings, so its effect is free of sample noise
    let spread = points
        .iter()
        .flat_map(|a| {
            points
                .iter()
                // same setting but for the tolerance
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
        "The force tolerance is compared on the same packings (no sample noise): across tolerances at fixed N, packings and method α changes by at most {spread:.2}, against the reference stderr {noise:.0}."
    ));
    if let Some(c) = chosen_default(points) {
        out.push(format!(
            "Chosen default (the cheapest Pareto point as precise as the reference, stderr ≤ its stderr, and within that stderr of it; the stderr condition was added after the committed run, whose first rule picked a 1-packing N = 400 point that matched the reference by chance): {}. Shipped scenes: {}.",
            describe(&c.setting),
            scene_verdicts(&c.setting).join("; ")
        ));
    }
    out
}

/// The section in Markdown.
pub fn markdown(points: &[Point]) -> String {
    let mut s = String::from("\n## Speed against accuracy\n\n");
    for line in sentences(points) {
        s.push_str(&format!("{line}\n\n"));
    }
    s
}

/// The section in HTML.
pub fn html(points: &[Point]) -> String {
    let mut s = String::from("<h2>Speed against accuracy</h2>");
    for line in sentences(points) {
        s.push_str(&format!(
            "<p>{}</p>",
            line.replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;")
        ));
    }
    s
}

/// The FIRE time-step scan (`reference/fire_step.csv`) as a section with its table.
pub fn fire_step_markdown(rows: &[crate::experiments::fire_step::FireStepRow]) -> String {
    let mut s = String::from(
        "\n## FIRE time step\n\nThe same two relaxations of an annealed 6700-disk packing at the paper's P_init (perturbed by 0.002 D; the Fig. 3b ring at f2 = 1e-4) with several initial steps dt and caps dt_max, each against the default (dt = 0.1, dt_max = 1): the default is kept because no cap within the stable range is faster on ring relaxations, and caps of 2 or more cost 25–60 times the iterations and end the ring in another minimum.\n\n| case | dt | dt_max | end | iterations | seconds | same minimum | max |Δx| (D) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.2} | {} | {:.1e} |\n",
            r.case,
            r.dt,
            r.dt_max,
            r.termination,
            r.iterations,
            r.seconds,
            r.same_minimum,
            r.max_position_change
        ));
    }
    s
}

/// The packing-cost scan and the annealing-schedule comparison as a section with tables.
pub fn packing_markdown(
    cost: &[crate::experiments::packing_cost::CostRow],
    schedules: &[crate::experiments::packing_cost::ScheduleRow],
) -> String {
    use crate::experiments::packing_cost::n_slope;
    let mut s = String::from("\n## Packing cost\n\n");
    if let Some(k) = n_slope(cost) {
        s.push_str(&format!(
            "One annealed packing at the paper's P_init, seed 1, one core (`isojam pack-cost`, `reference/packing_cost.csv`): seconds grow as N^{k:.2} at Δφ = 0.03.\n\n"
        ));
    }
    s.push_str("| N | Δφ (paper) | P_init | seconds | FIRE iterations | Langevin steps | E/N |\n|---|---|---|---|---|---|---|\n");
    for r in cost {
        s.push_str(&format!(
            "| {} | {} | {:.3e} | {:.1} | {} | {} | {:.3e} |\n",
            r.n, r.dphi, r.pressure, r.seconds, r.iterations, r.langevin_steps, r.energy_per_disk
        ));
    }
    if !schedules.is_empty() {
        s.push_str("\nAnnealing schedules against what they change downstream (`isojam anneal-schedule`, `reference/anneal_schedule.csv`: the quick Fig. 3b scene, N = 1700, three packings per schedule; 0 cycles is a quench):\n\n| cycles | hold | cool | seconds per packing | E/N | elastic share of converged | α |\n|---|---|---|---|---|---|---|\n");
        for r in schedules {
            let a = match (r.alpha, r.alpha_stderr) {
                (Some(v), Some(e)) => super::report::pm(v, e),
                _ => "n/a".into(),
            };
            s.push_str(&format!(
                "| {} | {} | {} | {:.1} | {:.3e} | {:.0} % | {a} |\n",
                r.cycles,
                r.hold_steps,
                r.cool_steps,
                r.seconds,
                r.energy_per_disk,
                100.0 * r.elastic_fraction
            ));
        }
    }
    s
}
