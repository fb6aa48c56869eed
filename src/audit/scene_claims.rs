//! Measurements of the claims that rest on the supplementary scenes (Figs. 4a, 4b, S4–S6,
//! S7, S8, S9) and on the linear limit of Eq. 2. Every value comes from the fits of
//! [`crate::experiments::run`] over the elastic relaxations (the elastic rule is fixed before
//! any fit, [`crate::experiments::response::Response::is_elastic`]); an uncertainty is a fit's
//! [`crate::experiments::run::pooled_uncertainty`] (the larger of the regression's standard
//! error and the scatter between packings), propagated to first order through ratios.

use super::claims::Measured;
use super::measure::{mean_se, AuditData};
use crate::experiments::fit::least_squares;
use crate::experiments::run::{Estimate, GroupFit, Kind, Row, SceneResult};

type Outcome = std::result::Result<Measured, String>;

/// The measurement of a scene claim, or `None` when `id` is not one.
pub fn measure(id: &str, d: &AuditData) -> Option<Outcome> {
    let not_run = |name: &str| {
        let why: Vec<&String> = d
            .failures
            .iter()
            .filter(|f| f.contains(&format!("scene {name} ")))
            .collect();
        format!(
            "the {name} scene was not run{}",
            why.first().map_or(String::new(), |w| format!(": {w}"))
        )
    };
    let s4_s6 = d.s4_s6.as_ref().ok_or_else(|| not_run("s4-s6"));
    let fig4a = d.fig4a.as_ref().ok_or_else(|| not_run("fig4a"));
    let fig4b = d.fig4b.as_ref().ok_or_else(|| not_run("fig4b"));
    let s7 = d.s7.as_ref().ok_or_else(|| not_run("s7"));
    let s8 = d.s8.as_ref().ok_or_else(|| not_run("s8"));
    Some(match id {
        "linear.s_b_over_s_l" => s4_s6.clone().and_then(|s| linear_ratio(s, Kind::Dipolar)),
        "linear.p_b_over_p_l" => s4_s6.clone().and_then(|s| linear_ratio(s, Kind::Isotropic)),
        "s4.alpha" => s4_s6
            .clone()
            .and_then(|s| coefficient(s, 2.0, "α", |f| f.alpha)),
        "s4.b" => s4_s6
            .clone()
            .and_then(|s| coefficient(s, 2.0, "B", |f| f.b)),
        "s4.vertical_contractile" => s4_s6.clone().and_then(vertical),
        "s5.beta_ratio8" => coefficient(&d.fig3b, 8.0, "β", |f| f.beta),
        "s5.beta_ratio2" => s4_s6
            .clone()
            .and_then(|s| coefficient(s, 2.0, "β", |f| f.beta)),
        "s6.alpha_combined" => s4_s6
            .clone()
            .and_then(|s| coefficient(s, 2.0, "α_combined", |f| f.alpha_combined)),
        "s6.additivity" => s4_s6.clone().and_then(additivity),
        "fig4a.alpha_slope" => fig4a.clone().and_then(|s| log_slope(s, "α", |f| f.alpha)),
        "fig4a.beta_slope" => fig4a.clone().and_then(|s| log_slope(s, "β", |f| f.beta)),
        "fig4a.beta_over_alpha" => fig4a.clone().and_then(beta_over_alpha),
        "fig4a.b_flat" => fig4a.clone().and_then(b_flat),
        "fig4b.alpha_decreases" => fig4b.clone().and_then(alpha_decreases),
        "fig4b.b_heuristic" => fig4b.clone().and_then(b_heuristic),
        "fig4b.theory_agreement" => fig4b.clone().and_then(theory_agreement),
        "s7.n_independence" => s7.clone().and_then(n_independence),
        "s8.alpha" => s8
            .clone()
            .and_then(|s| coefficient(s, 8.0, "α", |f| f.alpha)),
        "s8.b" => s8.clone().and_then(|s| coefficient(s, 8.0, "B", |f| f.b)),
        "s9.s_l_at_f2_1e-3" | "s9.kept_fraction" | "s9.s_l_linear" => {
            d.s9.as_ref()
                .ok_or_else(|| not_run("s9"))
                .and_then(|s| ramp(id, s))
        }
        _ => return None,
    })
}

/// What a group fit rests on, for the evidence column.
fn describe(scene: &SceneResult, f: &GroupFit) -> String {
    format!(
        "scene {}: N = {}, Δφ = {:.4}, r_out/r_in = {:.1}, r_in = {:.2}, {} packings, {} of {} relaxations elastic",
        scene.scene, f.n, f.dphi, f.ratio, f.r_in, f.packings, f.elastic, f.relaxations
    )
}

/// The group whose ratio is nearest `ratio`.
fn group(scene: &SceneResult, ratio: f64) -> std::result::Result<&GroupFit, String> {
    scene
        .fits
        .iter()
        .min_by(|a, b| (a.ratio - ratio).abs().total_cmp(&(b.ratio - ratio).abs()))
        .ok_or_else(|| format!("scene {} has no fit", scene.scene))
}

/// A fitted coefficient of the group nearest `ratio`.
fn coefficient(
    scene: &SceneResult,
    ratio: f64,
    name: &str,
    pick: fn(&GroupFit) -> Option<Estimate>,
) -> Outcome {
    let f = group(scene, ratio)?;
    let e = pick(f).ok_or_else(|| {
        format!(
            "{name} could not be fitted with an uncertainty: too few elastic relaxations (three of its kind in each of at least two packings, to estimate the scatter between packings; {})",
            describe(scene, f)
        )
    })?;
    Ok(Measured {
        value: e.value,
        uncertainty: e.stderr,
        evidence: describe(scene, f),
    })
}

/// `a/b` with first-order error propagation.
fn ratio_of(a: Estimate, b: Estimate) -> Estimate {
    let r = a.value / b.value;
    Estimate {
        value: r,
        stderr: r.abs() * ((a.stderr / a.value).powi(2) + (b.stderr / b.value).powi(2)).sqrt(),
    }
}

/// `S_b/S_l` (dipolar) or `P_b/P_l` (isotropic) at the scene's smallest amplitude, over the
/// elastic relaxations of both signs.
fn linear_ratio(scene: &SceneResult, kind: Kind) -> Outcome {
    let amp = |r: &Row| match kind {
        Kind::Isotropic => r.f0.abs(),
        _ => r.f2.abs(),
    };
    let rows: Vec<&Row> = scene.rows.iter().filter(|r| r.kind == kind).collect();
    let smallest = rows.iter().map(|r| amp(r)).fold(f64::INFINITY, f64::min);
    let v: Vec<f64> = rows
        .iter()
        .filter(|r| r.elastic && amp(r) == smallest)
        .map(|r| match kind {
            Kind::Isotropic => r.response.p_b / r.response.p_l,
            _ => r.response.s_b / r.response.s_l,
        })
        .collect();
    if v.is_empty() {
        return Err(format!(
            "no elastic {} relaxation at the smallest amplitude in scene {}",
            kind.name(),
            scene.scene
        ));
    }
    let (m, se) = mean_se(&v);
    let f = group(scene, 2.0)?;
    Ok(Measured {
        value: m,
        uncertainty: se,
        evidence: format!(
            "mean over {} elastic {} relaxations at amplitude {smallest:.0e} (both signs); {}",
            v.len(),
            kind.name(),
            describe(scene, f)
        ),
    })
}

/// The largest `P_b − |S_b|` over the elastic dipolar relaxations.
fn vertical(scene: &SceneResult) -> Outcome {
    let el: Vec<&Row> = scene
        .rows
        .iter()
        .filter(|r| r.elastic && r.kind == Kind::Dipolar)
        .collect();
    let worst = el
        .iter()
        .max_by(|a, b| {
            let v = |r: &Row| r.response.p_b - r.response.s_b.abs();
            v(a).total_cmp(&v(b))
        })
        .ok_or("no elastic dipolar relaxation")?;
    let f = group(scene, 2.0)?;
    Ok(Measured {
        value: worst.response.p_b - worst.response.s_b.abs(),
        uncertainty: 0.0,
        evidence: format!(
            "largest P_b − |S_b| of {} elastic dipolar relaxations (seed {}, f2 = {:.0e}); {}",
            el.len(),
            worst.seed,
            worst.f2,
            describe(scene, f)
        ),
    })
}

/// `α_combined/(α + β)` of one group.
fn additivity(scene: &SceneResult) -> Outcome {
    let f = group(scene, 2.0)?;
    let (Some(c), Some(a), Some(b)) = (f.alpha_combined, f.alpha, f.beta) else {
        return Err(format!(
            "needs α, β and α_combined fitted ({})",
            describe(scene, f)
        ));
    };
    let sum = Estimate {
        value: a.value + b.value,
        stderr: a.stderr.hypot(b.stderr),
    };
    let r = ratio_of(c, sum);
    Ok(Measured {
        value: r.value,
        uncertainty: r.stderr,
        evidence: format!(
            "α_combined = {:.0} ± {:.0}, α + β = {:.0} ± {:.0}; {}",
            c.value,
            c.stderr,
            sum.value,
            sum.stderr,
            describe(scene, f)
        ),
    })
}

/// Least-squares line `y = a + b x`: slope and its standard error.
fn slope(x: &[f64], y: &[f64]) -> std::result::Result<Estimate, String> {
    let ones = vec![1.0; x.len()];
    let fit = least_squares(&[ones, x.to_vec()], y).map_err(|e| e.to_string())?;
    Ok(Estimate {
        value: fit.coef[1],
        stderr: fit.stderr[1],
    })
}

/// The log–log slope of a coefficient against Δφ over the scene's groups.
fn log_slope(scene: &SceneResult, name: &str, pick: fn(&GroupFit) -> Option<Estimate>) -> Outcome {
    let mut pts = Vec::new();
    for f in &scene.fits {
        match pick(f) {
            Some(e) if e.value > 0.0 => pts.push((f.dphi, e.value)),
            Some(e) => {
                return Err(format!(
                    "{name} = {:.3e} ± {:.1e} ≤ 0 at Δφ = {:.4}: no power law to fit",
                    e.value, e.stderr, f.dphi
                ))
            }
            None => return Err(format!("{name} not fitted at Δφ = {:.4}", f.dphi)),
        }
    }
    if pts.len() < 3 {
        return Err(format!("{name} at {} Δφ: a slope needs 3", pts.len()));
    }
    let x: Vec<f64> = pts.iter().map(|p| p.0.ln()).collect();
    let y: Vec<f64> = pts.iter().map(|p| p.1.ln()).collect();
    let s = slope(&x, &y)?;
    Ok(Measured {
        value: s.value,
        uncertainty: s.stderr,
        evidence: format!(
            "unweighted fit of ln {name} on ln Δφ over {}: {}",
            pts.iter()
                .map(|(d, v)| format!("{d:.4} → {v:.0}"))
                .collect::<Vec<_>>()
                .join(", "),
            scene_note(scene)
        ),
    })
}

fn scene_note(scene: &SceneResult) -> String {
    scene
        .fits
        .first()
        .map_or(String::new(), |f| describe(scene, f))
}

/// Mean of β/α over the scene's Δφ.
fn beta_over_alpha(scene: &SceneResult) -> Outcome {
    let mut v = Vec::new();
    for f in &scene.fits {
        let (Some(a), Some(b)) = (f.alpha, f.beta) else {
            return Err(format!("α or β not fitted at Δφ = {:.4}", f.dphi));
        };
        v.push(ratio_of(b, a));
    }
    if v.is_empty() {
        return Err("no fits".into());
    }
    let m = v.iter().map(|e| e.value).sum::<f64>() / v.len() as f64;
    let se = v.iter().map(|e| e.stderr.powi(2)).sum::<f64>().sqrt() / v.len() as f64;
    Ok(Measured {
        value: m,
        uncertainty: se,
        evidence: format!(
            "β/α per Δφ: {}; {}",
            scene
                .fits
                .iter()
                .zip(&v)
                .map(|(f, e)| format!("{:.4} → {:.3} ± {:.3}", f.dphi, e.value, e.stderr))
                .collect::<Vec<_>>()
                .join(", "),
            scene_note(scene)
        ),
    })
}

/// Slope of B against log10 Δφ.
fn b_flat(scene: &SceneResult) -> Outcome {
    let pts: Vec<(f64, f64)> = scene
        .fits
        .iter()
        .filter_map(|f| f.b.map(|b| (f.dphi.log10(), b.value)))
        .collect();
    if pts.len() < 3 {
        return Err(format!("B fitted at {} Δφ: a slope needs 3", pts.len()));
    }
    let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().cloned().unzip();
    let s = slope(&x, &y)?;
    Ok(Measured {
        value: s.value,
        uncertainty: s.stderr,
        evidence: format!(
            "fit of B on log10 Δφ over {}; {}",
            pts.iter()
                .map(|(x, b)| format!("{:.4} → {b:.3}", 10f64.powf(*x)))
                .collect::<Vec<_>>()
                .join(", "),
            scene_note(scene)
        ),
    })
}

/// The groups ordered by increasing r_in.
fn by_r_in(scene: &SceneResult) -> Vec<&GroupFit> {
    let mut g: Vec<&GroupFit> = scene.fits.iter().collect();
    g.sort_by(|a, b| a.r_in.total_cmp(&b.r_in));
    g
}

/// α at the last of `g` over α at the first (the groups in order along the varied axis).
fn end_ratio(
    g: &[&GroupFit],
    axis: fn(&GroupFit) -> String,
) -> std::result::Result<Estimate, String> {
    let (Some(first), Some(last)) = (g.first(), g.last()) else {
        return Err("no fits".into());
    };
    let (Some(a), Some(b)) = (first.alpha, last.alpha) else {
        return Err(format!(
            "α not fitted at both {} and {}",
            axis(first),
            axis(last)
        ));
    };
    if a.value <= 0.0 {
        return Err(format!(
            "α = {:.0} ± {:.0} ≤ 0 at {}: no ratio",
            a.value,
            a.stderr,
            axis(first)
        ));
    }
    Ok(ratio_of(b, a))
}

/// `axis → α ± SE` for each group.
fn alpha_table(g: &[&GroupFit], axis: fn(&GroupFit) -> String) -> String {
    g.iter()
        .map(|f| {
            format!(
                "{} → {}",
                axis(f),
                f.alpha.map_or("n/a".into(), |a| format!(
                    "{:.0} ± {:.0}",
                    a.value, a.stderr
                ))
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// α at the largest r_in over α at the smallest.
fn alpha_decreases(scene: &SceneResult) -> Outcome {
    let g = by_r_in(scene);
    let axis = |f: &GroupFit| format!("r_in {:.2} (ratio {:.1})", f.r_in, f.ratio);
    let r = end_ratio(&g, axis)?;
    Ok(Measured {
        value: r.value,
        uncertainty: r.stderr,
        evidence: format!(
            "α by r_in: {}; {}",
            alpha_table(&g, axis),
            scene_note(scene)
        ),
    })
}

/// α at the largest N over α at the smallest.
fn n_independence(scene: &SceneResult) -> Outcome {
    let mut g: Vec<&GroupFit> = scene.fits.iter().collect();
    g.sort_by_key(|f| f.n);
    let axis = |f: &GroupFit| format!("N = {}", f.n);
    let r = end_ratio(&g, axis)?;
    Ok(Measured {
        value: r.value,
        uncertainty: r.stderr,
        evidence: format!("α by N: {}; {}", alpha_table(&g, axis), scene_note(scene)),
    })
}

/// Weighted least-squares slope of B on `ratio − 1` through the origin.
fn b_heuristic(scene: &SceneResult) -> Outcome {
    let pts: Vec<(f64, Estimate)> = scene
        .fits
        .iter()
        .filter_map(|f| f.b.map(|b| (f.ratio - 1.0, b)))
        .filter(|(_, b)| b.stderr > 0.0)
        .collect();
    if pts.len() < 2 {
        return Err(format!("B fitted at {} rings: needs 2", pts.len()));
    }
    let w = |b: &Estimate| 1.0 / (b.stderr * b.stderr);
    let sxx: f64 = pts.iter().map(|(x, b)| w(b) * x * x).sum();
    let sxy: f64 = pts.iter().map(|(x, b)| w(b) * x * b.value).sum();
    Ok(Measured {
        value: sxy / sxx,
        uncertainty: 1.0 / sxx.sqrt(),
        evidence: format!(
            "B by ratio: {}; weights 1/SE²; {}",
            pts.iter()
                .map(|(x, b)| format!("{:.1} → {:.2} ± {:.2}", x + 1.0, b.value, b.stderr))
                .collect::<Vec<_>>()
                .join(", "),
            scene_note(scene)
        ),
    })
}

/// α_fit/α_theory at the ring where it lies farthest from 1 (in ln): "agreement without
/// adjustable parameters" must hold at every ring, and a mean of ratios would let a factor 2
/// above at one ring cancel a factor 2 below at another.
fn theory_agreement(scene: &SceneResult) -> Outcome {
    let mut v = Vec::new();
    for f in &scene.fits {
        let (Some(a), Some(t)) = (f.alpha, f.alpha_theory) else {
            return Err(format!("α or α_theory missing at ratio {:.1}", f.ratio));
        };
        v.push((f.ratio, a.value / t, a.stderr / t));
    }
    let far = |r: f64| if r > 0.0 { r.ln().abs() } else { f64::INFINITY };
    let worst = v
        .iter()
        .max_by(|a, b| far(a.1).total_cmp(&far(b.1)))
        .ok_or("no fits")?;
    Ok(Measured {
        value: worst.1,
        uncertainty: worst.2,
        evidence: format!(
            "α_fit/α_theory (O'Hern prefactors) by ratio: {}; the farthest from 1 is judged; {}",
            v.iter()
                .map(|(q, r, s)| format!("{q:.1} → {r:.2} ± {s:.2}"))
                .collect::<Vec<_>>()
                .join(", "),
            scene_note(scene)
        ),
    })
}

/// The Fig. S9 ramp claims.
fn ramp(id: &str, s9: &SceneResult) -> Outcome {
    let nearest = |f2: f64| {
        s9.rows
            .iter()
            .min_by(|a, b| (a.f2.abs() - f2).abs().total_cmp(&(b.f2.abs() - f2).abs()))
            .ok_or("no ramp steps")
    };
    let (first, last) = (
        s9.rows.first().ok_or("no ramp steps")?,
        s9.rows.last().ok_or("no ramp steps")?,
    );
    let at = nearest(1e-3)?;
    let note = format!(
        "Fig. S9 ramp, one packing (no error bar); {}",
        scene_note(s9)
    );
    let (value, evidence) = match id {
        "s9.s_l_at_f2_1e-3" => (
            at.response.s_l.abs(),
            format!("|S_l| at |f2| = {:.1e}; {note}", at.f2.abs()),
        ),
        "s9.kept_fraction" => (
            last.response.kept_fraction,
            format!(
                "fraction of initial contacts kept at |f2| = {:.1e}; {note}",
                last.f2.abs()
            ),
        ),
        _ => {
            let lin = |r: &Row| r.response.s_l / r.f2;
            (
                lin(at) / lin(first),
                format!(
                    "S_l/f2 = {:.4} at |f2| = {:.1e} against {:.4} at {:.1e}; {note}",
                    lin(at),
                    at.f2.abs(),
                    lin(first),
                    first.f2.abs()
                ),
            )
        }
    };
    Ok(Measured {
        value,
        uncertainty: 0.0,
        evidence,
    })
}
