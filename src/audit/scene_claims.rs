//! Measurements of the claims on Figs. S4–S9, Fig. 4 and the linear limit of Eq. 2, from the
//! fits of the paper's reading ([`crate::experiments::run::Fits`]); an uncertainty is a fit's
//! [`crate::experiments::run::pooled_uncertainty`] (the larger of the regression's standard
//! error and the scatter between packings), propagated to first order through ratios.

use super::data::{AuditData, SceneId, FIG4B_RINGS};
use super::measure::{
    coefficient, converged_rows, describe, err_text, group, measured, measured_over,
    packing_mean_measured, packing_means, paper_estimate, paper_size, per_packing_values, ratio_of,
    spread_of, Measure, Outcome, Unmeasured,
};
use crate::experiments::fit::{least_squares, mean_se};
use crate::experiments::run::{Coefficients, Estimate, GroupFit, Kind, Row, SceneResult};
use crate::observables::ring_response::Tails;

/// The registry of this module's claims.
pub(super) fn claims() -> Vec<(&'static str, Measure)> {
    vec![
        ("linear.s_b_over_s_l", |d| linear_ratio(d, Kind::Dipolar)),
        ("linear.p_b_over_p_l", |d| linear_ratio(d, Kind::Isotropic)),
        ("s4.alpha", |d| {
            coefficient(d, SceneId::S4S6, 2.0, "α", |c| c.alpha)
        }),
        ("s4.b", |d| coefficient(d, SceneId::S4S6, 2.0, "B", |c| c.b)),
        ("s4.vertical_contractile", vertical),
        ("s5.beta_ratio8", |d| {
            coefficient(d, SceneId::Fig3b, 8.0, "β", |c| c.beta)
        }),
        ("s5.beta_ratio2", |d| {
            coefficient(d, SceneId::S4S6, 2.0, "β", |c| c.beta)
        }),
        ("s5.beta_positive", |d| {
            coefficient(d, SceneId::Fig3b, 8.0, "β", |c| c.beta)
        }),
        ("s6.alpha_combined", |d| {
            coefficient(d, SceneId::S4S6, 2.0, "α'", |c| c.alpha_combined)
        }),
        ("s6.additivity", additivity),
        ("s7.alpha_n700", |d| alpha_at_n(d, 700)),
        ("s7.alpha_n13000", |d| alpha_at_n(d, 13000)),
        ("s7.b_independent", b_over_n),
        ("s8.alpha", |d| at_r_res(d, "α", |c| c.alpha)),
        ("s8.b", |d| at_r_res(d, "B", |c| c.b)),
        ("s8.alpha_below_r_out", |d| {
            let (res, why) = r_res_estimate(d, "α", |c| c.alpha)?;
            let (out, _) = paper_estimate(d, SceneId::Fig3b, 8.0, "α", |c| c.alpha)?;
            let r = ratio_of(res, out);
            measured(
                r.value,
                r.stderr,
                format!(
                    "α at r_res = {:.0} over α at r_out = {:.0}; {why}",
                    res.value, out.value
                ),
            )
        }),
        ("s9.z_cons_start", |d| ramp_z_cons(d, true)),
        ("s9.z_cons_end", |d| ramp_z_cons(d, false)),
        ("s9.s_l_at_f2_1e-3", |d| {
            let (rows, note) = ramp_rows(d)?;
            packing_mean_measured(
                d.scene(SceneId::S9)?,
                &at_step_of_two(&rows, 1e-3, &note)?,
                |r| r.response.stress.s_l.abs(),
                |k| {
                    format!("|S_l| at the step nearest |f2| = 1e-3, mean over {k} packings; {note}")
                },
            )
        }),
        ("s9.s_l_linear", |d| {
            let (rows, note) = ramp_rows(d)?;
            let first = rows
                .iter()
                .map(|r| r.f2.abs())
                .fold(f64::INFINITY, f64::min);
            let lo = at_step(&rows, first);
            let hi = at_step_of_two(&rows, 1e-3, &note)?;
            let ratios: Vec<f64> = hi
                .iter()
                .filter_map(|h| {
                    let l = lo.iter().find(|l| l.seed == h.seed)?;
                    Some((h.response.stress.s_l / h.f2) / (l.response.stress.s_l / l.f2))
                })
                .collect();
            let (m, se) = mean_se(&ratios);
            measured_over(
                m,
                se,
                format!("(S_l/f2 at |f2| ≈ 1e-3)/(S_l/f2 at {first:e}) per packing {ratios:.3?}; {note}"),
                spread_of(d.scene(SceneId::S9)?, &ratios),
            )
        }),
        ("s9.displacement_tails", ramp_tails),
        ("s9.avalanches_only_large", |d| {
            let (rows, note) = ramp_rows(d)?;
            let small: Vec<&&Row> = rows.iter().filter(|r| r.f2.abs() <= 1e-3 * 1.001).collect();
            let gauss = small
                .iter()
                .filter(|r| {
                    r.response
                        .displacement
                        .displacement_tails
                        .is_some_and(|t| t.verdict == Tails::GaussianLike)
                })
                .count();
            measured(
                gauss as f64 / small.len().max(1) as f64,
                0.0,
                format!("{gauss} of {} ramp steps with |f2| ≤ 1e-3 have Gaussian-like displacements (nearer law by KS distance); {note}", small.len()),
            )
        }),
        ("s9.p_b_follows_alpha", |d| {
            let (a, _) = paper_estimate(d, SceneId::Fig3b, 8.0, "α", |c| c.alpha)?;
            let (rows, note) = ramp_rows(d)?;
            let small: Vec<&Row> = rows
                .iter()
                .copied()
                .filter(|r| r.f2.abs() <= 1e-3 * 1.001 && r.f2.abs() >= 2e-4)
                .collect();
            let means = packing_means(&small, |r| {
                (r.response.stress.p_b - r.response.stress.p_l) / r.response.stress.s_l.powi(2)
            });
            let (m, se) = mean_se(&means);
            let r = ratio_of(
                Estimate {
                    value: m,
                    stderr: se,
                },
                a,
            );
            let each: Vec<f64> = means.iter().map(|v| v / a.value).collect();
            measured_over(
                r.value,
                r.stderr,
                format!("(P_b − P_l)/S_l² over ramp steps with 2e-4 ≤ |f2| ≤ 1e-3 ({} steps, {} packings) over Fig. 3b's α = {:.0}; {note}", small.len(), means.len(), a.value),
                spread_of(d.scene(SceneId::S9)?, &each),
            )
        }),
        ("fig4a.alpha_slope", |d| log_slope(d, "α", |c| c.alpha)),
        ("fig4a.beta_slope", |d| log_slope(d, "β", |c| c.beta)),
        ("fig4a.beta_over_alpha", beta_over_alpha),
        ("fig4a.b_flat", b_flat),
        ("fig4a.theory_worst", |d| theory_extreme(d, SceneId::Fig4a)),
        ("fig4b.alpha_decreases", alpha_decreases),
        ("fig4b.b_heuristic", b_heuristic),
        ("fig4b.b_large_small_r_in", |d| {
            let (b8, why) = paper_estimate(d, ring_scene(8.0)?, 8.0, "B", |c| c.b)?;
            let (b2, _) = paper_estimate(d, ring_scene(2.0)?, 2.0, "B", |c| c.b)?;
            measured(
                b8.value - b2.value,
                (b8.stderr.powi(2) + b2.stderr.powi(2)).sqrt(),
                format!(
                    "B at r_out/r_in = 8 ({:.2}) minus B at 2 ({:.2}); {why}",
                    b8.value, b2.value
                ),
            )
        }),
        ("fig4b.theory_ratio2", |d| theory_ratio(d, 2.0)),
        ("fig4b.theory_ratio4", |d| theory_ratio(d, 4.0)),
        ("fig4b.theory_ratio8", |d| theory_ratio(d, 8.0)),
    ]
}

/// `S_b/S_l` (dipolar) or `P_b/P_l` (isotropic) at the smallest amplitude at ratio 2, over
/// the converged relaxations of both signs, packing by packing.
fn linear_ratio(d: &AuditData, kind: Kind) -> Outcome {
    paper_size(d)?;
    let s = d.scene(SceneId::S4S6)?;
    let rows = converged_rows(s, 2.0, kind)?;
    let amp = |r: &Row| r.f0.abs().max(r.f2.abs());
    let smallest = rows.iter().map(|r| amp(r)).fold(f64::INFINITY, f64::min);
    let at: Vec<&Row> = rows
        .iter()
        .copied()
        .filter(|r| amp(r) == smallest)
        .collect();
    let why = describe(s, group(s, 2.0)?);
    packing_mean_measured(
        s,
        &at,
        |r| match kind {
            Kind::Isotropic => r.response.stress.p_b / r.response.stress.p_l,
            _ => r.response.stress.s_b / r.response.stress.s_l,
        },
        |k| {
            format!(
                "mean over {} converged relaxations at the smallest amplitude {smallest:e} ({k} packings); {why}",
                at.len()
            )
        },
    )
}

/// Fig. S4: `P_b − |S_b| < 0` for moderate forcing, judged by the paper's fitted response at
/// `|S_l| = P_init` (the top of "moderate", `f ≲ P_init`): `α P_init² − (1 + B) P_init`.
fn vertical(d: &AuditData) -> Outcome {
    let (a, why) = paper_estimate(d, SceneId::S4S6, 2.0, "α", |c| c.alpha)?;
    let (b, _) = paper_estimate(d, SceneId::S4S6, 2.0, "B", |c| c.b)?;
    let p =
        d.packings.iter().map(|m| m.state.pressure).sum::<f64>() / d.packings.len().max(1) as f64;
    let v = a.value * p * p - (1.0 + b.value) * p;
    let se = ((a.stderr * p * p).powi(2) + (b.stderr * p).powi(2)).sqrt();
    measured(
        v,
        se,
        format!("α S_l² − (1 + B) S_l of the paper's fit at S_l = P_init = {p:.3e} (α = {:.0}, B = {:.3}); {why}", a.value, b.value),
    )
}

/// Fig. S6: `α'/(α + β)` at ratio 2.
fn additivity(d: &AuditData) -> Outcome {
    let (c, why) = paper_estimate(d, SceneId::S4S6, 2.0, "α'", |c| c.alpha_combined)?;
    let (a, _) = paper_estimate(d, SceneId::S4S6, 2.0, "α", |c| c.alpha)?;
    let (b, _) = paper_estimate(d, SceneId::S4S6, 2.0, "β", |c| c.beta)?;
    let sum = Estimate {
        value: a.value + b.value,
        stderr: (a.stderr.powi(2) + b.stderr.powi(2)).sqrt(),
    };
    let r = ratio_of(c, sum);
    measured(
        r.value,
        r.stderr,
        format!(
            "α' = {:.0} over α + β = {:.0} + {:.0}; {why}",
            c.value, a.value, b.value
        ),
    )
}

/// The group of the S7 scene at `n` disks.
fn s7_group(d: &AuditData, n: usize) -> std::result::Result<(&SceneResult, &GroupFit), Unmeasured> {
    paper_size(d)?;
    let s = d.scene(SceneId::S7)?;
    let f = s
        .fits
        .iter()
        .find(|f| f.key.n == n)
        .ok_or_else(|| Unmeasured::from(format!("scene s7 has no group at N = {n}")))?;
    Ok((s, f))
}

/// Fig. S7: "the fits are those determined in Fig. S4" at every N: α at `n`.
fn alpha_at_n(d: &AuditData, n: usize) -> Outcome {
    let (s, f) = s7_group(d, n)?;
    let a = f.paper.coefficients.alpha.ok_or("α not fitted")?;
    let each = per_packing_values(f, |c| c.alpha);
    measured_over(a.value, a.stderr, describe(s, f), spread_of(s, &each))
}

/// B at the largest N minus B at the smallest.
fn b_over_n(d: &AuditData) -> Outcome {
    let (s, lo) = s7_group(d, 700)?;
    let (_, hi) = s7_group(d, 13000)?;
    let (a, b) = (
        hi.paper.coefficients.b.ok_or("B not fitted at N = 13000")?,
        lo.paper.coefficients.b.ok_or("B not fitted at N = 700")?,
    );
    measured(
        a.value - b.value,
        (a.stderr.powi(2) + b.stderr.powi(2)).sqrt(),
        format!(
            "B(13000) = {:.3} minus B(700) = {:.3}; {}",
            a.value,
            b.value,
            describe(s, hi)
        ),
    )
}

fn r_res_estimate(
    d: &AuditData,
    name: &str,
    pick: fn(&Coefficients) -> Option<Estimate>,
) -> std::result::Result<(Estimate, String), Unmeasured> {
    paper_size(d)?;
    let s = d.scene(SceneId::Fig3b)?;
    let f = group(s, 8.0)?;
    let fits = f.at_r_res.as_ref().ok_or("σ^b was not measured at r_res")?;
    let e = pick(&fits.coefficients)
        .ok_or_else(|| Unmeasured::from(format!("{name} at r_res not fitted")))?;
    Ok((e, format!("σ^b at r_res = 4 r_in; {}", describe(s, f))))
}

/// Fig. S8: a coefficient of the paper's fit with σ^b measured at `r_res = 4 r_in`.
fn at_r_res(d: &AuditData, name: &str, pick: fn(&Coefficients) -> Option<Estimate>) -> Outcome {
    let (e, why) = r_res_estimate(d, name, pick)?;
    let s = d.scene(SceneId::Fig3b)?;
    let each: Vec<f64> = group(s, 8.0)?
        .at_r_res
        .iter()
        .flat_map(|f| &f.per_packing)
        .filter_map(|p| pick(&p.coefficients).map(|e| e.value))
        .collect();
    measured_over(e.value, e.stderr, why, spread_of(s, &each))
}

/// The ramp steps of Fig. S9 that converged, with a note.
fn ramp_rows(d: &AuditData) -> std::result::Result<(Vec<&Row>, String), Unmeasured> {
    paper_size(d)?;
    let s = d.scene(SceneId::S9)?;
    let rows: Vec<&Row> = s.rows.iter().filter(|r| r.converged).collect();
    let seeds: std::collections::BTreeSet<u64> = s.rows.iter().map(|r| r.seed).collect();
    let note = match s.fits.first() {
        Some(f) => format!(
            "Fig. S9 ramp: N = {}, Δφ = {:.4}, r_out/r_in = {:.1}, {} packings, each step from the previous state; {} of {} steps converged (only those enter)",
            f.key.n, f.dphi, f.ratio, seeds.len(), rows.len(), s.rows.len()
        ),
        None => "Fig. S9 ramp: no fit".into(),
    };
    if seeds.len() < 3 {
        return Err(Unmeasured::from(format!(
            "the ramp ran on {} packings (3 needed for a scatter); {note}",
            seeds.len()
        )));
    }
    Ok((rows, note))
}

/// Per packing, the converged step at `|f2| = f` (within 10 %); packings whose step there did
/// not converge have none.
fn at_step<'a>(rows: &[&'a Row], f: f64) -> Vec<&'a Row> {
    rows.iter()
        .copied()
        .filter(|r| (r.f2.abs() / f - 1.0).abs() <= 0.1)
        .collect()
}

/// [`at_step`] on at least two packings, or why not.
fn at_step_of_two<'a>(
    rows: &[&'a Row],
    f: f64,
    note: &str,
) -> std::result::Result<Vec<&'a Row>, Unmeasured> {
    let at = at_step(rows, f);
    if at.len() < 2 {
        return Err(Unmeasured::from(format!(
            "{} packing(s) have a converged ramp step at |f2| = {f:e} (two needed; a claim never rests on an unrelaxed state); {note}",
            at.len()
        )));
    }
    Ok(at)
}

/// Z_cons at the first or the last converged ramp step.
fn ramp_z_cons(d: &AuditData, start: bool) -> Outcome {
    let (rows, note) = ramp_rows(d)?;
    let s = d.scene(SceneId::S9)?;
    let f = if start {
        s.rows
            .iter()
            .map(|r| r.f2.abs())
            .fold(f64::INFINITY, f64::min)
    } else {
        s.rows.iter().map(|r| r.f2.abs()).fold(0.0, f64::max)
    };
    packing_mean_measured(
        s,
        &at_step_of_two(&rows, f, &note)?,
        |r| r.response.displacement.z_cons,
        |k| format!("Z_cons at the step nearest |f2| = {f:.1e}, mean over {k} packings; {note}"),
    )
}

/// Fig. S9d: Gaussian-like at |f2| = 1e-3, exponential tails at 2e-3: the fraction of the two
/// steps, over the packings, whose nearer law matches.
fn ramp_tails(d: &AuditData) -> Outcome {
    let (rows, note) = ramp_rows(d)?;
    let mut matched = Vec::new();
    let mut parts = Vec::new();
    for (f, paper) in [(1e-3, Tails::GaussianLike), (2e-3, Tails::Exponential)] {
        for r in at_step_of_two(&rows, f, &note)? {
            let t = r
                .response
                .displacement
                .displacement_tails
                .ok_or("no displacement distribution")?;
            matched.push(f64::from(u8::from(t.verdict == paper)));
            parts.push(format!(
                "seed {} at |f2| = {:.1e}: {}",
                r.seed,
                r.f2.abs(),
                t.verdict
            ));
        }
    }
    let (m, se) = mean_se(&matched);
    measured(m, se, format!("{}; {note}", parts.join(", ")))
}

/// Least-squares line `y = a + b x`: slope and its standard error.
fn slope(x: &[f64], y: &[f64]) -> std::result::Result<Estimate, Unmeasured> {
    let ones = vec![1.0; x.len()];
    let f = least_squares(&[ones, x.to_vec()], y).map_err(err_text)?;
    Ok(Estimate {
        value: f.coef[1],
        stderr: f.stderr[1],
    })
}

/// Fitted values against an axis.
type Points = Vec<(f64, Estimate)>;

/// The groups of the Fig. 4a scene with a fitted coefficient `pick`, against Δφ.
fn fig4a_points(
    d: &AuditData,
    pick: fn(&Coefficients) -> Option<Estimate>,
) -> std::result::Result<(&SceneResult, Points), Unmeasured> {
    paper_size(d)?;
    let s = d.scene(SceneId::Fig4a)?;
    let pts = s
        .fits
        .iter()
        .filter_map(|f| pick(&f.paper.coefficients).map(|e| (f.dphi, e)))
        .collect();
    Ok((s, pts))
}

/// The log–log slope of a coefficient against Δφ (weighted by 1/SE of ln).
fn log_slope(d: &AuditData, name: &str, pick: fn(&Coefficients) -> Option<Estimate>) -> Outcome {
    let (s, pts) = fig4a_points(d, pick)?;
    let pos: Vec<&(f64, Estimate)> = pts.iter().filter(|(_, e)| e.value > 0.0).collect();
    if pos.len() < 3 {
        return Err(Unmeasured::from(format!(
            "{name} > 0 at {} of {} Δφ: a power law needs three ({})",
            pos.len(),
            pts.len(),
            table(&pts)
        )));
    }
    let x: Vec<f64> = pos.iter().map(|(d, _)| d.ln()).collect();
    let y: Vec<f64> = pos.iter().map(|(_, e)| e.value.ln()).collect();
    let e = slope(&x, &y)?;
    // the scatter of each point enters through the fit's residuals; each point's own error is
    // added in quadrature through its relative error
    let point = pos
        .iter()
        .map(|(_, e)| (e.stderr / e.value).powi(2))
        .sum::<f64>()
        .sqrt()
        / (x.iter().cloned().fold(f64::MIN, f64::max) - x.iter().cloned().fold(f64::MAX, f64::min));
    measured(
        e.value,
        e.stderr.hypot(point),
        format!(
            "log–log slope of {name} over Δφ (from P_init): {}; scene {}",
            table(&pts),
            s.scene
        ),
    )
}

fn table(pts: &[(f64, Estimate)]) -> String {
    pts.iter()
        .map(|(x, e)| format!("{x:.4} → {:.3e} ± {:.1e}", e.value, e.stderr))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Fig. 4a: the mean of β/α over the Δφ where both were fitted.
fn beta_over_alpha(d: &AuditData) -> Outcome {
    paper_size(d)?;
    let s = d.scene(SceneId::Fig4a)?;
    let r: Vec<Estimate> = s
        .fits
        .iter()
        .filter_map(|f| {
            Some(ratio_of(
                f.paper.coefficients.beta?,
                f.paper.coefficients.alpha?,
            ))
        })
        .filter(|e| e.value.is_finite())
        .collect();
    if r.is_empty() {
        return Err("β and α not both fitted at any Δφ".into());
    }
    let m = r.iter().map(|e| e.value).sum::<f64>() / r.len() as f64;
    let se = r.iter().map(|e| e.stderr.powi(2)).sum::<f64>().sqrt() / r.len() as f64;
    measured(
        m,
        se,
        format!(
            "mean β/α over {} Δφ: {:.3?}",
            r.len(),
            r.iter().map(|e| e.value).collect::<Vec<_>>()
        ),
    )
}

/// Fig. 4a inset: slope of B against log10 Δφ.
fn b_flat(d: &AuditData) -> Outcome {
    let (s, pts) = fig4a_points(d, |c| c.b)?;
    if pts.len() < 3 {
        return Err(Unmeasured::from(format!(
            "B fitted at {} Δφ: needs 3",
            pts.len()
        )));
    }
    let x: Vec<f64> = pts.iter().map(|(d, _)| d.log10()).collect();
    let y: Vec<f64> = pts.iter().map(|(_, e)| e.value).collect();
    let e = slope(&x, &y)?;
    measured(
        e.value,
        e.stderr,
        format!("slope dB/dlog10 Δφ: {}; scene {}", table(&pts), s.scene),
    )
}

/// α_fit/α_theory at the group where it lies farthest from 1 in ln (agreement "without
/// adjustable parameters" must hold at every point), with the others in the evidence.
fn theory_extreme(d: &AuditData, scene: SceneId) -> Outcome {
    paper_size(d)?;
    let s = d.scene(scene)?;
    let r: Vec<(f64, Estimate)> = s
        .fits
        .iter()
        .filter_map(|f| {
            let a = f.paper.coefficients.alpha?;
            let t = f.alpha_theory?;
            Some((
                f.dphi,
                Estimate {
                    value: a.value / t,
                    stderr: a.stderr / t,
                },
            ))
        })
        .collect();
    let worst = r
        .iter()
        .filter(|(_, e)| e.value > 0.0)
        .max_by(|a, b| a.1.value.ln().abs().total_cmp(&b.1.value.ln().abs()))
        .or_else(|| r.first())
        .ok_or("α or its theory value missing at every Δφ")?;
    measured(
        worst.1.value,
        worst.1.stderr,
        format!(
            "α_fit/α_theory (Eq. 4, O'Hern's K, M, exact ν) by Δφ: {}; the farthest from 1 judged",
            table(&r)
        ),
    )
}

/// The scene whose relaxation set is Fig. 4b's estimand at `ratio` ([`FIG4B_RINGS`]).
fn ring_scene(ratio: f64) -> std::result::Result<SceneId, Unmeasured> {
    FIG4B_RINGS
        .iter()
        .find(|(r, _)| *r == ratio)
        .map(|&(_, id)| id)
        .ok_or_else(|| Unmeasured::from(format!("Fig. 4b has no ring at r_out/r_in = {ratio}")))
}

/// `pick` of the paper's fit at each Fig. 4b ring, against `x` of the group.
fn ring_points(
    d: &AuditData,
    x: fn(&GroupFit) -> f64,
    pick: fn(&Coefficients) -> Option<Estimate>,
) -> std::result::Result<Points, Unmeasured> {
    paper_size(d)?;
    Ok(d.fig4b_rings()
        .into_iter()
        .filter_map(|(_, f)| pick(&f.paper.coefficients).map(|e| (x(f), e)))
        .collect())
}

/// Fig. 4b: α decreases with r_in, i.e. grows with r_out/r_in: the slope of ln α against
/// ln(r_out/r_in) over the rings (weighted by each point's relative error).
fn alpha_decreases(d: &AuditData) -> Outcome {
    let pts = ring_points(d, |f| f.ratio, |c| c.alpha)?;
    if pts.iter().any(|(_, e)| e.value <= 0.0) || pts.len() < 2 {
        return Err(Unmeasured::from(format!(
            "α must be > 0 at two rings or more for a log slope: {}",
            table(&pts)
        )));
    }
    let x: Vec<f64> = pts.iter().map(|(r, _)| r.ln()).collect();
    let y: Vec<f64> = pts.iter().map(|(_, e)| e.value.ln()).collect();
    let w: Vec<f64> = pts
        .iter()
        .map(|(_, e)| (e.value / e.stderr).powi(2))
        .collect();
    let sw: f64 = w.iter().sum();
    let mx = x.iter().zip(&w).map(|(x, w)| x * w).sum::<f64>() / sw;
    let my = y.iter().zip(&w).map(|(y, w)| y * w).sum::<f64>() / sw;
    let sxx: f64 = x.iter().zip(&w).map(|(x, w)| w * (x - mx).powi(2)).sum();
    let sxy: f64 = x
        .iter()
        .zip(&y)
        .zip(&w)
        .map(|((x, y), w)| w * (x - mx) * (y - my))
        .sum();
    measured(
        sxy / sxx,
        1.0 / sxx.sqrt(),
        format!(
            "weighted slope of ln α against ln(r_out/r_in): {}; rings {}",
            table(&pts),
            rings_note()
        ),
    )
}

/// Which scene each Fig. 4b ring reads.
fn rings_note() -> String {
    FIG4B_RINGS
        .iter()
        .map(|(r, id)| format!("{r} from {id}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Weighted least-squares slope of B on `ratio − 1` through the origin.
fn b_heuristic(d: &AuditData) -> Outcome {
    let pts: Vec<(f64, Estimate)> = ring_points(d, |f| f.ratio - 1.0, |c| c.b)?
        .into_iter()
        .filter(|(_, b)| b.stderr > 0.0)
        .collect();
    if pts.len() < 2 {
        return Err(Unmeasured::from(format!(
            "B fitted at {} rings: needs 2",
            pts.len()
        )));
    }
    let w = |b: &Estimate| 1.0 / (b.stderr * b.stderr);
    let sxx: f64 = pts.iter().map(|(x, b)| w(b) * x * x).sum();
    let sxy: f64 = pts.iter().map(|(x, b)| w(b) * x * b.value).sum();
    // the same slope on each packing alone (its B at every ring, the pooled weights): the
    // scatter between packings
    let rings = d.fig4b_rings();
    let seeds: std::collections::BTreeSet<u64> = rings
        .iter()
        .flat_map(|(_, f)| f.paper.per_packing.iter().map(|p| p.seed))
        .collect();
    let each: Vec<f64> = seeds
        .iter()
        .filter_map(|&seed| {
            let mut num = 0.0;
            for (x, b) in &pts {
                let (_, f) = rings
                    .iter()
                    .find(|(_, f)| (f.ratio - 1.0 - x).abs() < 1e-9)?;
                let own = f.paper.per_packing.iter().find(|p| p.seed == seed)?;
                num += w(b) * x * own.coefficients.b?.value;
            }
            Some(num / sxx)
        })
        .collect();
    let first = rings.first().map(|(s, _)| *s).ok_or("no Fig. 4b ring")?;
    measured_over(
        sxy / sxx,
        1.0 / sxx.sqrt(),
        format!(
            "B against r_out/r_in − 1: {}; weights 1/SE²; rings {}",
            table(&pts),
            rings_note()
        ),
        spread_of(first, &each),
    )
}

/// Fig. 4b: α_fit/α_theory at one ring, α read from that ring's estimand
/// ([`FIG4B_RINGS`]).
fn theory_ratio(d: &AuditData, ratio: f64) -> Outcome {
    let id = ring_scene(ratio)?;
    let (a, why) = paper_estimate(d, id, ratio, "α", |c| c.alpha)?;
    let s = d.scene(id)?;
    let f = group(s, ratio)?;
    let t = f.alpha_theory.ok_or("no theory value")?;
    let z = f.alpha_theory_z.map_or("n/a".into(), |v| format!("{v:.0}"));
    let each: Vec<f64> = per_packing_values(f, |c| c.alpha)
        .iter()
        .map(|v| v / t)
        .collect();
    measured_over(
        a.value / t,
        a.stderr / t,
        format!(
            "α = {:.0} ± {:.0} over Eq. 4 = {t:.0} at Δφ from P_init (at Δφ from Z: {z}); {why}",
            a.value, a.stderr
        ),
        spread_of(s, &each),
    )
}
