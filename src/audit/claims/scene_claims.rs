//! Measurements of the claims on Figs. S4–S9, Fig. 4 and the linear limit of Eq. 2, from the
//! fits of the paper's reading ([`crate::experiments::run::Fits`]); an uncertainty is a fit's
//! [`crate::experiments::run::pooled_uncertainty`] (the larger of the regression's standard
//! error and the scatter between packings), propagated to first order through ratios.

use super::estimand::At;
use super::measure::{
    describe, difference_path, err_text, measured, measured_over, packing_mean_measured,
    packing_means, paper_estimate, path_sigma, path_split, per_packing_values, ratio_of,
    ratio_path, spread_of,
};
use super::record::{Input, Outcome, Unmeasured};
use crate::audit::run::data::FIG4A_SHARED;
use crate::experiments::fit::{least_squares, mean_se};
use crate::experiments::run::{Estimate, GroupFit, Row, SceneResult};
use crate::observables::ring_response::Tails;

/// `P_b/P_l` at the smallest isotropic amplitude at ratio 2, over the converged relaxations of
/// both signs, packing by packing.
pub(super) fn linear_ratio(i: &Input) -> Outcome {
    let (s, rows) = i.rows(0)?;
    let amp = |r: &Row| r.f0.abs().max(r.f2.abs());
    let smallest = rows.iter().map(|r| amp(r)).fold(f64::INFINITY, f64::min);
    let at: Vec<&Row> = rows
        .iter()
        .copied()
        .filter(|r| amp(r) == smallest)
        .collect();
    let why = describe(s, i.group(0)?.1);
    packing_mean_measured(
        s,
        &at,
        |r| r.response.stress.p_b / r.response.stress.p_l,
        |k| {
            format!(
                "mean over {} converged relaxations at the smallest amplitude {smallest:e} ({k} packings); {why}",
                at.len()
            )
        },
    )
}

/// The top of the forcing range of Figs. 3b and S4: "|f2| ≃ 1e-3" (supplement, Fig. S9).
const TOP_F2: f64 = 1e-3;

/// Fig. S4: `P_b − |S_b| < 0` for moderate forcing, judged by the paper's fitted response
/// `α S_l² − (1 + B) S_l` at the top of the figure's range, |f2| = [`TOP_F2`], with S_l there
/// from this run's S_l/f2 (the mean over the converged dipolar relaxations of the third
/// estimand).
pub(super) fn vertical(i: &Input) -> Outcome {
    let (a, why) = paper_estimate(i, 0)?;
    let (b, _) = paper_estimate(i, 1)?;
    let (_, rows) = i.rows(2)?;
    let per: Vec<f64> = rows.iter().map(|r| r.response.stress.s_l / r.f2).collect();
    let p = TOP_F2 * mean_se(&per).0;
    let v = a.value * p * p - (1.0 + b.value) * p;
    let se = ((a.stderr * p * p).powi(2) + (b.stderr * p).powi(2)).sqrt();
    measured(
        v,
        se,
        format!("α S_l² − (1 + B) S_l of the paper's fit at |f2| = {TOP_F2:e}, S_l = {p:.3e} (S_l/f2 = {:.3} over {} converged dipolar relaxations; α = {:.0}, B = {:.3}); {why}", p / TOP_F2, per.len(), a.value, b.value),
    )
}

/// Fig. S6: `α'/(α + β)` at ratio 2.
pub(super) fn additivity(i: &Input) -> Outcome {
    let (c, why) = paper_estimate(i, 0)?;
    let (a, _) = paper_estimate(i, 1)?;
    let (b, _) = paper_estimate(i, 2)?;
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

/// Fig. S7: "the fits are those determined in Fig. S4" at every N: the coefficient at the
/// record's size (the first estimand) over the coefficient at N = 6700 (the second), with the
/// same ratio packing by packing for the scatter.
pub(super) fn alpha_at_n(i: &Input) -> Outcome {
    let (s, f) = i.group(0)?;
    let (_, base) = i.group(1)?;
    let c = i.coefficient(0)?;
    let fitted = |f: &GroupFit| {
        c.pick(&f.paper.coefficients)
            .ok_or_else(|| format!("{} not fitted at N = {}", c.symbol(), f.key.n))
    };
    let r = ratio_of(fitted(f)?, fitted(base)?);
    let own = |f: &GroupFit| -> Vec<(u64, f64)> {
        f.paper
            .per_packing
            .iter()
            .filter_map(|p| Some((p.seed, c.pick(&p.coefficients)?.value)))
            .collect()
    };
    let base_each = own(base);
    let each: Vec<f64> = own(f)
        .iter()
        .filter_map(|(seed, v)| {
            let b = base_each.iter().find(|(s, _)| s == seed)?.1;
            Some(v / b)
        })
        .collect();
    measured_over(
        r.value,
        r.stderr,
        format!(
            "{} at N = {} over {} at N = {} (per packing {each:.3?}); {}",
            c.symbol(),
            f.key.n,
            c.symbol(),
            base.key.n,
            describe(s, f)
        ),
        spread_of(s, &each),
    )
}

/// B at the largest N (the second estimand) minus B at the smallest (the first).
pub(super) fn b_over_n(i: &Input) -> Outcome {
    let (s, lo) = i.group(0)?;
    let (_, hi) = i.group(1)?;
    let c = i.coefficient(0)?;
    let fitted = |f: &GroupFit| {
        c.pick(&f.paper.coefficients)
            .ok_or_else(|| format!("{} not fitted at N = {}", c.symbol(), f.key.n))
    };
    let (a, b) = (fitted(hi)?, fitted(lo)?);
    measured(
        a.value - b.value,
        (a.stderr.powi(2) + b.stderr.powi(2)).sqrt(),
        format!(
            "B({}) = {:.3} minus B({}) = {:.3}; {}",
            hi.key.n,
            a.value,
            lo.key.n,
            b.value,
            describe(s, hi)
        ),
    )
}

/// The coefficient of estimand `k` with σ^b measured at `r_res = 4 r_in`, and its path part
/// (`None` where no path was sampled).
fn r_res_estimate(
    i: &Input,
    k: usize,
) -> std::result::Result<(Estimate, Option<f64>, String), Unmeasured> {
    let (s, f) = i.group(k)?;
    let c = i.coefficient(k)?;
    let fits = f.at_r_res.as_ref().ok_or("σ^b was not measured at r_res")?;
    let e = c
        .pick(&fits.coefficients)
        .ok_or_else(|| Unmeasured::from(format!("{} at r_res not fitted", c.symbol())))?;
    let path = fits.paths.as_ref().and_then(|p| c.pick_path(&p.sigma));
    let split = path_split(fits, f.relaxations, c).map_or(String::new(), |p| format!("; {p}"));
    Ok((
        e,
        path,
        format!("σ^b at r_res = 4 r_in; {}{split}", describe(s, f)),
    ))
}

/// Fig. S8: a coefficient of the paper's fit with σ^b measured at `r_res = 4 r_in`.
pub(super) fn at_r_res(i: &Input) -> Outcome {
    let (e, path, why) = r_res_estimate(i, 0)?;
    let (s, f) = i.group(0)?;
    let c = i.coefficient(0)?;
    let each: Vec<f64> = f
        .at_r_res
        .iter()
        .flat_map(|f| &f.per_packing)
        .filter_map(|p| c.pick(&p.coefficients).map(|e| e.value))
        .collect();
    measured_over(e.value, e.stderr, why, spread_of(s, &each)).map(|m| m.with_sigma_path(path))
}

/// Fig. S8: B at r_res (the first estimand) minus Fig. 4b's B at the ring the second names.
pub(super) fn b_above_anticipated(i: &Input) -> Outcome {
    let (res, res_path, why) = r_res_estimate(i, 0)?;
    let (ring, _) = paper_estimate(i, 1)?;
    let ratio = i.group(1)?.1.ratio;
    measured(
        res.value - ring.value,
        res.stderr.hypot(ring.stderr),
        format!(
            "B at r_res = {:.2} minus B at r_out/r_in = {ratio} (Fig. 4b) = {:.2}; {why}",
            res.value, ring.value
        ),
    )
    .map(|m| m.with_sigma_path(difference_path(res_path, path_sigma(i, 1))))
}

/// Fig. S8: α at r_res over α at r_out.
pub(super) fn r_res_over_r_out(i: &Input) -> Outcome {
    let (res, res_path, why) = r_res_estimate(i, 0)?;
    let (out, _) = paper_estimate(i, 1)?;
    let r = ratio_of(res, out);
    measured(
        r.value,
        r.stderr,
        format!(
            "α at r_res = {:.0} over α at r_out = {:.0}; {why}",
            res.value, out.value
        ),
    )
    .map(|m| m.with_sigma_path(ratio_path(res, res_path, out, path_sigma(i, 1))))
}

/// The ramp steps of Fig. S9 that converged (the first estimand), with a note.
fn ramp_rows<'a>(i: &Input<'a>) -> std::result::Result<(Vec<&'a Row>, String), Unmeasured> {
    let s = i.scene(0)?;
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

/// [`at_step`] on at least two packings, or why not: when the ramp's steps there did not
/// converge, the ramp protocol cannot measure it ([`Unmeasured::Protocol`], with how each
/// packing's step there ended).
fn at_step_of_two<'a>(
    i: &Input<'a>,
    rows: &[&'a Row],
    f: f64,
    note: &str,
) -> std::result::Result<Vec<&'a Row>, Unmeasured> {
    let at = at_step(rows, f);
    if at.len() >= 2 {
        return Ok(at);
    }
    let s = i.scene(0)?;
    let seeds: std::collections::BTreeSet<u64> = s.rows.iter().map(|r| r.seed).collect();
    let ended: Vec<String> = seeds
        .iter()
        .map(|&seed| {
            let own: Vec<&Row> = s.rows.iter().filter(|r| r.seed == seed).collect();
            match at_step(&own, f).first() {
                Some(r) => {
                    let x = &r.response.relaxation;
                    format!(
                        "seed {seed}: {:?} after {} iterations (largest force {:.1e} against {:.1e}, ring intact: {})",
                        x.termination, x.iterations, x.max_force, x.threshold, x.ring_intact
                    )
                }
                None => format!(
                    "seed {seed}: not run, its ramp stopped after |f2| = {:.1e} (two unconverged steps in a row)",
                    own.iter().map(|r| r.f2.abs()).fold(0.0, f64::max)
                ),
            }
        })
        .collect();
    Err(Unmeasured::Protocol(format!(
        "{} packing(s) have a converged ramp step at |f2| = {f:e} (two needed; a claim never rests on an unrelaxed state): {}; so this ramp (each step relaxed by FIRE from the previous state to the scene's force tolerance and iteration limit) cannot measure it; {note}",
        at.len(),
        ended.join("; ")
    )))
}

/// The end of Fig. S9's ramp, the range its panels show: panel d's |f2| = 2e-3 (the S9 scene's
/// last step).
const RAMP_END: f64 = 2e-3;

/// Z_cons at the ramp's first step, or at its end ([`RAMP_END`]).
pub(super) fn ramp_z_cons(i: &Input, start: bool) -> Outcome {
    let (rows, note) = ramp_rows(i)?;
    let s = i.scene(0)?;
    let f = if start {
        s.rows
            .iter()
            .map(|r| r.f2.abs())
            .fold(f64::INFINITY, f64::min)
    } else {
        RAMP_END
    };
    packing_mean_measured(
        s,
        &at_step_of_two(i, &rows, f, &note)?,
        |r| r.response.displacement.z_cons,
        |k| format!("Z_cons at the step nearest |f2| = {f:.1e}, mean over {k} packings; {note}"),
    )
}

/// Fig. S9d: Gaussian-like at |f2| = 1e-3, exponential tails at 2e-3: the fraction of the two
/// steps, over the packings, whose nearer law matches.
pub(super) fn ramp_tails(i: &Input) -> Outcome {
    let (rows, note) = ramp_rows(i)?;
    let mut matched = Vec::new();
    let mut parts = Vec::new();
    for (f, paper) in [(1e-3, Tails::GaussianLike), (2e-3, Tails::Exponential)] {
        for r in at_step_of_two(i, &rows, f, &note)? {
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

/// |S_l| at the ramp step |f2| = 1e-3, packing by packing.
pub(super) fn ramp_s_l(i: &Input) -> Outcome {
    let (rows, note) = ramp_rows(i)?;
    packing_mean_measured(
        i.scene(0)?,
        &at_step_of_two(i, &rows, 1e-3, &note)?,
        |r| r.response.stress.s_l.abs(),
        |k| format!("|S_l| at the step nearest |f2| = 1e-3, mean over {k} packings; {note}"),
    )
}

/// `S_l/f2` at |f2| ≈ 1e-3 over `S_l/f2` at the first step, per packing.
pub(super) fn ramp_linear(i: &Input) -> Outcome {
    let (rows, note) = ramp_rows(i)?;
    let first = rows
        .iter()
        .map(|r| r.f2.abs())
        .fold(f64::INFINITY, f64::min);
    let lo = at_step(&rows, first);
    let hi = at_step_of_two(i, &rows, 1e-3, &note)?;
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
        spread_of(i.scene(0)?, &ratios),
    )
}

/// The fraction of each packing's initial contacts kept at the ramp's end ([`RAMP_END`]), mean
/// over the packings.
pub(super) fn ramp_contacts_kept(i: &Input) -> Outcome {
    let (rows, note) = ramp_rows(i)?;
    let s = i.scene(0)?;
    let f = RAMP_END;
    packing_mean_measured(
        s,
        &at_step_of_two(i, &rows, f, &note)?,
        |r| r.response.displacement.kept_fraction,
        |k| {
            format!(
                "fraction of the initial contacts kept at the ramp's end |f2| = {f:.1e}, mean over {k} packings; {note}"
            )
        },
    )
}

/// `(P_b − P_l)/S_l²` over the ramp steps beyond |f2| = 1e-3 (the avalanche-rich regime), over
/// α of the second estimand (Fig. 3b).
pub(super) fn ramp_follows_beyond(i: &Input) -> Outcome {
    let (a, _) = paper_estimate(i, 1)?;
    let (rows, note) = ramp_rows(i)?;
    let s = i.scene(0)?;
    let beyond: Vec<f64> = {
        let mut f: Vec<f64> = s
            .rows
            .iter()
            .map(|r| r.f2.abs())
            .filter(|f| *f > 1e-3 * 1.001)
            .collect();
        f.sort_by(f64::total_cmp);
        f.dedup();
        f
    };
    let mut steps = Vec::new();
    for &f in &beyond {
        steps.extend(at_step_of_two(i, &rows, f, &note)?);
    }
    if steps.is_empty() {
        return Err(Unmeasured::Protocol(format!(
            "the ramp has no step beyond |f2| = 1e-3; {note}"
        )));
    }
    let (r, each) = dilation_over(&steps, a);
    measured_over(
        r.value,
        r.stderr,
        format!("(P_b − P_l)/S_l² over the ramp steps at |f2| ∈ {beyond:?} ({} steps, {} packings) over Fig. 3b's α = {:.0}; {note}", steps.len(), each.len(), a.value),
        spread_of(s, &each),
    )
    .map(|m| m.with_sigma_path(over_alpha_path(i, r, a)))
}

/// The share of the ramp steps with |f2| ≤ 1e-3 whose displacements are Gaussian-like.
pub(super) fn ramp_avalanches(i: &Input) -> Outcome {
    let (rows, note) = ramp_rows(i)?;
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
}

/// `(P_b − P_l)/S_l²` of `steps`, one mean per packing (the packings are the independent
/// samples), over `a`: the ratio with its standard error, and each packing's ratio.
fn dilation_over(steps: &[&Row], a: Estimate) -> (Estimate, Vec<f64>) {
    let means = packing_means(steps, |r| {
        (r.response.stress.p_b - r.response.stress.p_l) / r.response.stress.s_l.powi(2)
    });
    let (m, se) = mean_se(&means);
    let each = means.iter().map(|v| v / a.value).collect();
    (
        ratio_of(
            Estimate {
                value: m,
                stderr: se,
            },
            a,
        ),
        each,
    )
}

/// The path part of `r`, a ramp's value over Fig. 3b's α `a` (the second estimand): α's path
/// part carried to the ratio (the ramp itself samples no path).
fn over_alpha_path(i: &Input, r: Estimate, a: Estimate) -> Option<f64> {
    path_sigma(i, 1).map(|p| r.value.abs() * p / a.value.abs())
}

/// `(P_b − P_l)/S_l²` over the ramp's small steps, over α of the second estimand (Fig. 3b).
pub(super) fn ramp_follows_alpha(i: &Input) -> Outcome {
    let (a, _) = paper_estimate(i, 1)?;
    let (rows, note) = ramp_rows(i)?;
    let small: Vec<&Row> = rows
        .iter()
        .copied()
        .filter(|r| r.f2.abs() <= 1e-3 * 1.001 && r.f2.abs() >= 2e-4)
        .collect();
    let (r, each) = dilation_over(&small, a);
    measured_over(
        r.value,
        r.stderr,
        format!("(P_b − P_l)/S_l² over ramp steps with 2e-4 ≤ |f2| ≤ 1e-3 ({} steps, {} packings) over Fig. 3b's α = {:.0}; {note}", small.len(), each.len(), a.value),
        spread_of(i.scene(0)?, &each),
    )
    .map(|m| m.with_sigma_path(over_alpha_path(i, r, a)))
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

/// Fig. 4a's series ([`AuditData::fig4a_series`]: the first estimand's scene, with Fig. S4's
/// relaxation set at its Δφ) and where its groups come from, for the evidence.
fn series_groups<'a>(
    i: &Input<'a>,
) -> std::result::Result<(Vec<&'a GroupFit>, String), Unmeasured> {
    let s = i.scene(0)?;
    let groups = i.data.fig4a_series()?;
    let (_, shared) = FIG4A_SHARED;
    let source = match i.data.fig4a_shared() {
        Some(f) => format!("scene {}, Δφ {:.4} from {shared}", s.scene, f.dphi),
        None => format!("scene {}", s.scene),
    };
    Ok((groups, source))
}

/// Fig. 4a's groups with the first estimand's coefficient fitted, against Δφ.
fn series_points(i: &Input) -> std::result::Result<(String, Points), Unmeasured> {
    let (groups, source) = series_groups(i)?;
    let c = i.coefficient(0)?;
    let pts = groups
        .iter()
        .filter_map(|f| c.pick(&f.paper.coefficients).map(|e| (f.dphi, e)))
        .collect();
    Ok((source, pts))
}

/// The log–log slope of a coefficient against Δφ (weighted by 1/SE of ln).
pub(super) fn log_slope(i: &Input) -> Outcome {
    let (source, pts) = series_points(i)?;
    let name = i.coefficient(0)?.symbol();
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
            "log–log slope of {name} over Δφ (from P_init): {}; {source}",
            table(&pts),
        ),
    )
}

fn table(pts: &[(f64, Estimate)]) -> String {
    pts.iter()
        .map(|(x, e)| format!("{x:.4} → {:.3e} ± {:.1e}", e.value, e.stderr))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Fig. 4a: the mean of β/α (the second estimand's coefficient over the first's) over the
/// Δφ where both were fitted.
pub(super) fn beta_over_alpha(i: &Input) -> Outcome {
    let (groups, source) = series_groups(i)?;
    let (alpha, beta) = (i.coefficient(0)?, i.coefficient(1)?);
    let r: Vec<Estimate> = groups
        .iter()
        .filter_map(|f| {
            Some(ratio_of(
                beta.pick(&f.paper.coefficients)?,
                alpha.pick(&f.paper.coefficients)?,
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
            "mean β/α over {} Δφ: {:.3?}; {source}",
            r.len(),
            r.iter().map(|e| e.value).collect::<Vec<_>>()
        ),
    )
}

/// Fig. 4a inset: slope of B against log10 Δφ.
pub(super) fn b_flat(i: &Input) -> Outcome {
    let (source, pts) = series_points(i)?;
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
        format!("slope dB/dlog10 Δφ: {}; {source}", table(&pts)),
    )
}

/// α_fit/α_theory at the group where it lies farthest from 1 in ln (agreement "without
/// adjustable parameters" must hold at every point), with the others in the evidence.
pub(super) fn theory_extreme(i: &Input) -> Outcome {
    let (groups, source) = series_groups(i)?;
    let c = i.coefficient(0)?;
    let r: Vec<(f64, Estimate)> = groups
        .iter()
        .filter_map(|f| {
            let a = c.pick(&f.paper.coefficients)?;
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
            "α_fit/α_theory (Eq. 4, O'Hern's K, M, exact ν) by Δφ: {}; the farthest from 1 judged; {source}",
            table(&r)
        ),
    )
}

/// The rings the record reads (the Fig. 4b rings, [`crate::audit::run::data::FIG4B_RINGS`]) that their
/// scenes measured, with each estimand's index.
fn ring_groups<'a>(i: &Input<'a>) -> Vec<(usize, &'a SceneResult, &'a GroupFit)> {
    (0..i.record.reads.len())
        .filter_map(|k| i.group(k).ok().map(|(s, f)| (k, s, f)))
        .collect()
}

/// Each ring's coefficient in the paper's fit, against `x` of its group.
fn ring_points(i: &Input, x: fn(&GroupFit) -> f64) -> std::result::Result<Points, Unmeasured> {
    let mut pts = Vec::new();
    for (k, _, f) in ring_groups(i) {
        if let Some(e) = i.coefficient(k)?.pick(&f.paper.coefficients) {
            pts.push((x(f), e));
        }
    }
    Ok(pts)
}

/// Which scene each ring the record reads comes from.
fn rings_note(i: &Input) -> String {
    i.record
        .reads
        .iter()
        .filter_map(|e| match e.at {
            At::Ring(r) => Some(format!("{} from {}", r.given(), e.scene)),
            _ => None,
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Fig. 4b: α decreases with r_in, i.e. grows with r_out/r_in: the slope of ln α against
/// ln(r_out/r_in) over the rings (weighted by each point's relative error).
pub(super) fn alpha_decreases(i: &Input) -> Outcome {
    let pts = ring_points(i, |f| f.ratio)?;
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
            rings_note(i)
        ),
    )
}

/// Weighted least-squares slope of B on `ratio − 1` through the origin.
pub(super) fn b_heuristic(i: &Input) -> Outcome {
    let pts: Vec<(f64, Estimate)> = ring_points(i, |f| f.ratio - 1.0)?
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
    let rings = ring_groups(i);
    let seeds: std::collections::BTreeSet<u64> = rings
        .iter()
        .flat_map(|(_, _, f)| f.paper.per_packing.iter().map(|p| p.seed))
        .collect();
    let c = i.coefficient(0)?;
    let each: Vec<f64> = seeds
        .iter()
        .filter_map(|&seed| {
            let mut num = 0.0;
            for (x, b) in &pts {
                let (_, _, f) = rings
                    .iter()
                    .find(|(_, _, f)| (f.ratio - 1.0 - x).abs() < 1e-9)?;
                let own = f.paper.per_packing.iter().find(|p| p.seed == seed)?;
                num += w(b) * x * c.pick(&own.coefficients)?.value;
            }
            Some(num / sxx)
        })
        .collect();
    let first = rings.first().map(|(_, s, _)| *s).ok_or("no Fig. 4b ring")?;
    measured_over(
        sxy / sxx,
        1.0 / sxx.sqrt(),
        format!(
            "B against r_out/r_in − 1: {}; weights 1/SE²; rings {}",
            table(&pts),
            rings_note(i)
        ),
        spread_of(first, &each),
    )
}

/// B at the first estimand's ring minus B at the second's.
pub(super) fn b_difference(i: &Input) -> Outcome {
    let (b8, why) = paper_estimate(i, 0)?;
    let (b2, _) = paper_estimate(i, 1)?;
    let (large, small) = (i.group(0)?.1.ratio, i.group(1)?.1.ratio);
    measured(
        b8.value - b2.value,
        (b8.stderr.powi(2) + b2.stderr.powi(2)).sqrt(),
        format!(
            "B at r_out/r_in = {large} ({:.2}) minus B at {small} ({:.2}); {why}",
            b8.value, b2.value
        ),
    )
}

/// Fig. 4b: α_fit/α_theory at one ring, α read from that ring's estimand.
pub(super) fn theory_ratio(i: &Input) -> Outcome {
    let (a, why) = paper_estimate(i, 0)?;
    let (s, f) = i.group(0)?;
    let t = f.alpha_theory.ok_or("no theory value")?;
    let z = f.alpha_theory_z.map_or("n/a".into(), |v| format!("{v:.0}"));
    let each: Vec<f64> = per_packing_values(f, i.coefficient(0)?)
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
    .map(|m| m.with_sigma_path(path_sigma(i, 0).map(|p| p / t)))
}
