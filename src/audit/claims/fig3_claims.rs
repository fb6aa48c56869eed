//! Measurements of the Fig. 3 claims (dipolar forcing at the Fig. 3b ring): the symmetry of
//! σ^b, Eq. 2's description of the data, the local response and Eq. 4 with the engine's own
//! moduli. Each reads the estimands of its record ([`super::table`]).

use super::measure::{
    describe, err_text, mean_se, measured, measured_over, packing_mean_measured, paper_estimate,
    path_sigma, per_packing_values, spread_of,
};
use super::record::{Input, Outcome, Unmeasured};
use crate::experiments::fit::least_squares;
use crate::experiments::run::{Estimate, Kind, Row};

/// `values` as `[a, b, …]` in scientific notation, three digits.
fn sci(values: &[f64]) -> String {
    let v: Vec<String> = values.iter().map(|v| format!("{v:.2e}")).collect();
    format!("[{}]", v.join(", "))
}

/// The seeds of `rows`, in order.
fn seeds_of(rows: &[&Row]) -> Vec<u64> {
    let s: std::collections::BTreeSet<u64> = rows.iter().map(|r| r.seed).collect();
    s.into_iter().collect()
}

/// Where the anisotropy `|S_b|/(|S_b| + |P_b|)` of one packing's mean response (over the
/// relaxations at each amplitude: both signs, every orientation) first falls under 1/2, in
/// |S_l|, interpolated in ln |S_l| between the amplitudes it falls between; `Err` with the
/// largest mean |S_l| its data reach when it never does (or is under 1/2 from the start).
fn anisotropy_crossing(rows: &[&Row]) -> std::result::Result<f64, f64> {
    let mut amps: Vec<f64> = rows.iter().map(|r| r.f2.abs()).collect();
    amps.sort_by(f64::total_cmp);
    amps.dedup();
    let points: Vec<(f64, f64)> = amps
        .iter()
        .map(|&a| {
            let at: Vec<&&Row> = rows.iter().filter(|r| r.f2.abs() == a).collect();
            let n = at.len() as f64;
            let mean = |f: &dyn Fn(&Row) -> f64| at.iter().map(|r| f(r)).sum::<f64>() / n;
            let (s_l, s_b, p_b) = (
                mean(&|r| r.response.stress.s_l.abs()),
                mean(&|r| r.response.stress.s_b.abs()),
                mean(&|r| r.response.stress.p_b),
            );
            (s_l.ln(), s_b / (s_b + p_b.abs()))
        })
        .collect();
    let reached = points.last().map_or(0.0, |p| p.0.exp());
    if points.first().is_none_or(|p| p.1 < 0.5) {
        return Err(reached);
    }
    points
        .windows(2)
        .find(|w| w[1].1 < 0.5)
        .map(|w| {
            let ((x0, a0), (x1, a1)) = (w[0], w[1]);
            (x0 + (x1 - x0) * (a0 - 0.5) / (a0 - a1)).exp()
        })
        .ok_or(reached)
}

/// Fig. 3c: the |S_l| at which the anisotropy of the data falls under 1/2, packing by packing
/// ([`anisotropy_crossing`]); unmeasured unless every packing's data cross (a packing that
/// does not only bounds its crossing, and leaving it out would bias the mean low).
pub(super) fn s_l_half(i: &Input) -> Outcome {
    let (s, rows) = i.rows(0)?;
    let why = describe(s, i.group(0)?.1);
    let mut each = Vec::new();
    let mut above = Vec::new();
    for seed in seeds_of(&rows) {
        let own: Vec<&Row> = rows.iter().copied().filter(|r| r.seed == seed).collect();
        match anisotropy_crossing(&own) {
            Ok(x) => each.push(x),
            Err(reached) => above.push(format!("seed {seed} up to |S_l| = {reached:.2e}")),
        }
    }
    if !above.is_empty() || each.len() < 2 {
        return Err(Unmeasured::from(format!(
            "the anisotropy of the data does not fall under 1/2 within the converged range of every packing ({}; crossings of the others: {}); {why}",
            above.join(", "),
            sci(&each)
        )));
    }
    let (m, se) = mean_se(&each);
    measured_over(
        m,
        se,
        format!(
            "|S_l| where the anisotropy |S_b|/(|S_b| + |P_b|) of each packing's mean response per amplitude falls under 1/2 (interpolated in ln |S_l|), per packing {}; {why}",
            sci(&each)
        ),
        spread_of(s, &each),
    )
}

/// The largest off-diagonal share of σ^b over the packings: per packing,
/// `Σ(|σ12| + |σ21|)/Σ(|σ11| + |σ22|)` over its converged relaxations (each relaxation weighs
/// as its diagonal response, so the smallest amplitudes, where σ^b is noise, do not decide it).
pub(super) fn offdiag_max(i: &Input) -> Outcome {
    let (s, rows) = i.rows(0)?;
    let diagonal = |r: &Row| {
        let st = &r.response.stress;
        (st.p_b + st.s_b).abs() + (st.p_b - st.s_b).abs()
    };
    let each: Vec<(u64, f64)> = seeds_of(&rows)
        .into_iter()
        .map(|seed| {
            let own = rows.iter().filter(|r| r.seed == seed);
            let (off, diag) = own.fold((0.0, 0.0), |(o, d), r| {
                let w = diagonal(r);
                (o + r.response.stress.offdiag_ratio * w, d + w)
            });
            (seed, off / diag)
        })
        .collect();
    let max = each.iter().map(|e| e.1).fold(0.0, f64::max);
    let worst = rows
        .iter()
        .map(|r| r.response.stress.offdiag_ratio)
        .fold(0.0, f64::max);
    measured(
        max,
        0.0,
        format!(
            "largest over the packings of Σ(|σ12| + |σ21|)/Σ(|σ11| + |σ22|) of σ^b over each packing's converged dipolar relaxations ({}; the largest single relaxation's ratio, at small amplitude, {worst:.3}); {}",
            each.iter()
                .map(|(seed, v)| format!("seed {seed}: {v:.3}"))
                .collect::<Vec<_>>()
                .join(", "),
            describe(s, i.group(0)?.1)
        ),
    )
}

/// The off-diagonal Q_b of σ^b relative to its diagonal, averaged packing by packing.
pub(super) fn offdiag_mean(i: &Input) -> Outcome {
    let (s, rows) = i.rows(0)?;
    packing_mean_measured(
        s,
        &rows,
        |r| r.response.stress.q_b / r.response.stress.s_b.abs().max(r.response.stress.p_b.abs()),
        |k| {
            format!(
                "off-diagonal Q_b of σ^b over the larger of |P_b|, |S_b|, averaged over {} converged dipolar relaxations (both signs, all orientations), packing by packing (SE over {k} packings)",
                rows.len()
            )
        },
    )
}

/// The odd term γ of the fit with it free, its uncertainty at least the packings' scatter.
pub(super) fn odd_term(i: &Input) -> Outcome {
    let (s, f) = i.group(0)?;
    let c = i.coefficient(0)?;
    let g = c
        .pick(&f.odd_term.coefficients)
        .ok_or("the odd term γ could not be fitted")?;
    let spread = f
        .odd_term
        .per_packing
        .iter()
        .filter_map(|p| c.pick(&p.coefficients))
        .map(|e| e.value)
        .collect::<Vec<_>>();
    let (_, se) = mean_se(&spread);
    measured_over(
        g.value,
        g.stderr.max(se),
        format!(
            "γ of P_b − P_l = γ S_l + α S_l² pooled over both signs and every orientation (each packing alone: {spread:.3?}); {}",
            describe(s, f)
        ),
        spread_of(s, &spread),
    )
}

/// α of the fit over α of Eq. 4 from this engine's own moduli on the first packing.
pub(super) fn theory_own_moduli(i: &Input) -> Outcome {
    let own = i
        .data
        .own_moduli_alpha
        .ok_or("this engine's moduli could not be measured on the first Fig. 3b packing")?;
    let (a, why) = paper_estimate(i, 0)?;
    let r = Estimate {
        value: a.value / own.alpha,
        stderr: a.stderr / own.alpha,
    };
    let (scene, f) = i.group(0)?;
    let each: Vec<f64> = per_packing_values(f, i.coefficient(0)?)
        .iter()
        .map(|v| v / own.alpha)
        .collect();
    measured_over(
        r.value,
        r.stderr,
        format!(
            "α_fit / α of Eq. 4 from this engine's measured κ0, μ0, κ1, μ1 (packing seed {}, r_out/r_in = {}: {:.0}); {why}",
            own.seed, own.ratio, own.alpha
        ),
        spread_of(scene, &each),
    )
    .map(|m| m.with_sigma_path(path_sigma(i, 0).map(|p| p / own.alpha)))
}

/// Under dipolar forcing, `P_b > |S_b|` once `|S_l| ≳ 1/α` (α the paper's value, from the
/// toml): the fraction of the converged relaxations beyond `2/α` in which it holds (binomial
/// error).
pub(super) fn dilation_dominates(i: &Input) -> Outcome {
    let (_, rows) = i.rows(0)?;
    let alpha = i.paper_input()?;
    let beyond: Vec<&&Row> = rows
        .iter()
        .filter(|r| r.response.stress.s_l.abs() > 2.0 / alpha)
        .collect();
    if beyond.is_empty() {
        return Err(Unmeasured::from(format!(
            "no converged dipolar relaxation with |S_l| > 2/{alpha} = {:.1e} (the largest converged |S_l| is {:.1e})",
            2.0 / alpha,
            rows.iter().map(|r| r.response.stress.s_l.abs()).fold(0.0, f64::max)
        )));
    }
    let n = beyond.len() as f64;
    let k = beyond
        .iter()
        .filter(|r| r.response.stress.p_b > r.response.stress.s_b.abs())
        .count() as f64;
    let p = k / n;
    measured(
        p,
        (p * (1.0 - p) / n).sqrt(),
        format!(
            "{k} of {n} converged dipolar relaxations with |S_l| > 2/α = {:.1e} have P_b > |S_b|",
            2.0 / alpha
        ),
    )
}

/// Fig. 3c: the slope of the anisotropy `|S_b|/(|S_b| + |P_b|)` against `log10 |S_l|` over the
/// converged dipolar relaxations (least squares; its standard error).
pub(super) fn anisotropy_falls(i: &Input) -> Outcome {
    let (s, rows) = i.rows(0)?;
    let x: Vec<f64> = rows
        .iter()
        .map(|r| r.response.stress.s_l.abs().log10())
        .collect();
    let y: Vec<f64> = rows
        .iter()
        .map(|r| {
            let (p, q) = (r.response.stress.p_b.abs(), r.response.stress.s_b.abs());
            q / (p + q)
        })
        .collect();
    let ones = vec![1.0; x.len()];
    let f = least_squares(&[ones, x], &y).map_err(err_text)?;
    measured(
        f.coef[1],
        f.stderr[1],
        format!(
            "slope of |S_b|/(|S_b| + |P_b|) against log10 |S_l| over {} converged dipolar relaxations; {}",
            rows.len(),
            describe(s, i.group(0)?.1)
        ),
    )
}

/// Eq. 2 "describes our data well even where the nonlinear terms are comparable to or larger
/// than the linear ones": the share of the variance of `P_b − P_l` that `α S_l²` explains
/// over the converged dipolar relaxations with `α |S_l| ≥ 1`, packing by packing.
pub(super) fn describes_data(i: &Input) -> Outcome {
    let (a, why) = paper_estimate(i, 0)?;
    let (s, rows) = i.rows(1)?;
    let strong: Vec<&Row> = rows
        .iter()
        .copied()
        .filter(|r| a.value * r.response.stress.s_l.abs() >= 1.0)
        .collect();
    let mut seeds: Vec<u64> = strong.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let r2: Vec<f64> = seeds
        .iter()
        .filter_map(|&seed| {
            let own: Vec<&Row> = strong.iter().copied().filter(|r| r.seed == seed).collect();
            let y: Vec<f64> = own
                .iter()
                .map(|r| r.response.stress.p_b - r.response.stress.p_l)
                .collect();
            if y.len() < 3 {
                return None;
            }
            let mean = y.iter().sum::<f64>() / y.len() as f64;
            let tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
            let res: f64 = own
                .iter()
                .zip(&y)
                .map(|(r, v)| (v - a.value * r.response.stress.s_l.powi(2)).powi(2))
                .sum();
            (tot > 0.0).then(|| 1.0 - res / tot)
        })
        .collect();
    if r2.len() < 2 {
        return Err(Unmeasured::from(format!(
            "fewer than two packings with three converged relaxations where α |S_l| ≥ 1 ({} such relaxations); {why}",
            strong.len()
        )));
    }
    let (m, se) = mean_se(&r2);
    measured_over(
        m,
        se,
        format!(
            "R² of P_b − P_l = α S_l² (α = {:.0} pooled) over the {} converged dipolar relaxations with α |S_l| ≥ 1, per packing {r2:.3?}; {why}",
            a.value,
            strong.len()
        ),
        spread_of(s, &r2),
    )
}

/// `S_l/((D N_l/A_l) f2)` or `P_l/((D N_l/A_l) f0)` (supplement): one by the geometry of the
/// ring, a formula check, averaged over the converged relaxations of Fig. 3b at the smallest
/// amplitude (where the ring has not moved).
pub(super) fn geometric_ratio(i: &Input) -> Outcome {
    let kind = i.kind(0)?;
    let (s, f) = i.group(0)?;
    let at_ring = |r: &&Row| r.kind == kind && r.ring == f.key.ring;
    let amp = |r: &Row| r.f0.abs().max(r.f2.abs());
    let smallest = s
        .rows
        .iter()
        .filter(at_ring)
        .map(amp)
        .fold(f64::INFINITY, f64::min);
    let v: Vec<f64> = s
        .rows
        .iter()
        .filter(|r| at_ring(r) && r.converged && amp(r) == smallest && r.response.stress.n_l > 0)
        .map(|r| {
            let dn_a = r.response.stress.n_l as f64 / (std::f64::consts::TAU * r.r_in);
            match kind {
                Kind::Isotropic => r.response.stress.p_l / (dn_a * r.f0),
                _ => r.response.stress.s_l / (dn_a * r.f2),
            }
        })
        .collect();
    if v.len() < 2 {
        return Err(Unmeasured::from(format!(
            "fewer than two {kind:?} relaxations"
        )));
    }
    let (m, se) = mean_se(&v);
    measured(
        m,
        se,
        format!(
            "mean over {} converged {kind:?} relaxations of the Fig. 3b scene at the smallest amplitude {smallest:e} of the local stress over (D N_l/A_l) × amplitude",
            v.len()
        ),
    )
}

/// Per packing of `rows`, `per` at its largest amplitude (`amp`, up to `cap`) over `per` at its
/// smallest, for the packings whose amplitudes span more than a factor 2; with the largest
/// amplitude used; fewer than two such packings is no measurement.
fn end_to_end(
    rows: &[&Row],
    amp: impl Fn(&Row) -> f64,
    per: impl Fn(&Row) -> f64,
    cap: f64,
) -> Result<(Vec<f64>, f64), Unmeasured> {
    let mut ratios = Vec::new();
    let mut top = 0.0f64;
    for seed in seeds_of(rows) {
        let own: Vec<&&Row> = rows
            .iter()
            .filter(|r| r.seed == seed && amp(r).abs() <= cap)
            .collect();
        let lo = own
            .iter()
            .min_by(|a, b| amp(a).abs().total_cmp(&amp(b).abs()));
        let hi = own
            .iter()
            .max_by(|a, b| amp(a).abs().total_cmp(&amp(b).abs()));
        if let (Some(lo), Some(hi)) = (lo, hi) {
            if amp(hi).abs() > 2.0 * amp(lo).abs() {
                ratios.push(per(hi) / per(lo));
                top = top.max(amp(hi).abs());
            }
        }
    }
    if ratios.len() < 2 {
        return Err(
            "fewer than two packings with converged relaxations over a factor 2 in amplitude"
                .into(),
        );
    }
    Ok((ratios, top))
}

/// `S_l ∝ f2` (`P_l ∝ f0`) for `f ≲ P_init` (Appendix A): `S_l/f2` at the largest converged
/// amplitude up to P_init over `S_l/f2` at the smallest, per packing, averaged.
pub(super) fn linearity(i: &Input) -> Outcome {
    let kind = i.kind(0)?;
    let (s, rows) = i.rows(0)?;
    let p_init = i
        .data
        .packings
        .iter()
        .map(|m| m.state.pressure)
        .fold(f64::INFINITY, f64::min);
    let amp = |r: &Row| if kind == Kind::Isotropic { r.f0 } else { r.f2 };
    let per = |r: &Row| {
        if kind == Kind::Isotropic {
            r.response.stress.p_l / r.f0
        } else {
            r.response.stress.s_l / r.f2
        }
    };
    let (ratios, top) = end_to_end(&rows, amp, per, p_init)?;
    let (m, se) = mean_se(&ratios);
    measured_over(
        m,
        se,
        format!(
            "local stress per unit amplitude at the largest converged amplitude ≤ P_init (up to {top:.1e}) over that at the smallest, per packing {ratios:.3?}"
        ),
        spread_of(s, &ratios),
    )
}

/// Eq. 2's `S_b ∝ S_l` over the whole forcing range: `S_b/S_l` at each packing's largest
/// converged |f2| over `S_b/S_l` at its smallest, averaged over the packings.
pub(super) fn s_b_proportional(i: &Input) -> Outcome {
    let (s, rows) = i.rows(0)?;
    let (ratios, top) = end_to_end(
        &rows,
        |r| r.f2,
        |r| r.response.stress.s_b / r.response.stress.s_l,
        f64::INFINITY,
    )?;
    let (m, se) = mean_se(&ratios);
    measured_over(
        m,
        se,
        format!(
            "S_b/S_l at the largest converged |f2| (up to {top:.1e}) over S_b/S_l at the smallest, per packing {ratios:.3?}; {}",
            describe(s, i.group(0)?.1)
        ),
        spread_of(s, &ratios),
    )
}

/// α fitted up to the largest forcing over α up to the smallest forcing that resolves it
/// ([`crate::experiments::forcing_range`]), on Fig. 3b's converged dipolar relaxations; the
/// evidence lists the whole ladder beside Eq. 4's small-forcing α.
pub(super) fn alpha_range_independent(i: &Input) -> Outcome {
    let (s, f) = i.group(0)?;
    let rungs = crate::experiments::forcing_range::ladder(s, f);
    let (r, each, low, top) =
        crate::experiments::forcing_range::range_ratio(&rungs).ok_or_else(|| {
            Unmeasured::from(format!(
                "fewer than two forcing ranges with a resolved α (α ≥ 2σ); {}",
                describe(s, f)
            ))
        })?;
    let ladder: Vec<String> = rungs
        .iter()
        .map(|g| {
            format!(
                "|f2| ≤ {:.0e} (S_max = {:.1e}, {} relaxations): {}",
                g.amplitude,
                g.s_max,
                g.fits.relaxations,
                g.alpha()
                    .map_or("n/a".into(), |a| crate::audit::rounding::pm(
                        a.value, a.stderr
                    ))
            )
        })
        .collect();
    measured_over(
        r.value,
        r.stderr,
        format!(
            "α up to |f2| = {:.0e} over α up to {:.0e}; ladder {}; Eq. 4 (the small-forcing limit of a weakly nonlinear expansion) at this Δφ and ring: {}; {}",
            top.amplitude,
            low.amplitude,
            ladder.join("; "),
            f.alpha_theory.map_or("n/a".into(), |t| format!("{t:.0}")),
            describe(s, f)
        ),
        spread_of(s, &each),
    )
}
