//! What a measurement is given ([`Input`]: the data and its claim's record, whose estimands
//! it reads) and the helpers every claims module shares. Response claims read the fits of the
//! paper's reading ([`crate::experiments::run::Fits`]: every converged relaxation, Eq. 2 as
//! written), whose uncertainty includes the scatter between packings.

use super::claim::{Measured, Spread};
use super::estimand::Coefficient;
use super::record::{Input, Outcome, Unmeasured};
pub(super) use crate::experiments::fit::mean_se;
use crate::experiments::run::{Estimate, Fits, GroupFit, Row, SceneResult};

/// An error as the text of an inconclusive verdict.
pub(super) fn err_text<E: std::fmt::Display>(e: E) -> Unmeasured {
    Unmeasured::Because(e.to_string())
}

/// A value with its uncertainty and evidence.
pub(super) fn measured(value: f64, uncertainty: f64, evidence: String) -> Outcome {
    Ok(Measured {
        value,
        uncertainty,
        evidence,
        spread: None,
        sigma_path: None,
    })
}

/// A value resting on packings: with the scatter between them (`spread`).
pub(super) fn measured_over(
    value: f64,
    uncertainty: f64,
    evidence: String,
    spread: Option<Spread>,
) -> Outcome {
    Ok(Measured {
        value,
        uncertainty,
        evidence,
        spread,
        sigma_path: None,
    })
}

/// CPU seconds per packing of one group of `scene`: its packings' generation and its
/// relaxations, as this run spent them, shared evenly between the scene's groups.
pub(super) fn cost_per_packing(scene: &SceneResult) -> f64 {
    let seeds: std::collections::BTreeSet<u64> = scene.rows.iter().map(|r| r.seed).collect();
    let shares = (seeds.len() * scene.fits.len()).max(1) as f64;
    (scene.seconds + scene.packing_seconds) / shares
}

/// The scatter of `values`, one per packing of `scene` (`None` below two).
pub(super) fn spread_of(scene: &SceneResult, values: &[f64]) -> Option<Spread> {
    (values.len() >= 2).then(|| Spread {
        sd: mean_se(values).1 * (values.len() as f64).sqrt(),
        packings: values.len(),
        cpu_seconds_per_packing: cost_per_packing(scene),
    })
}

/// Coefficient `c` of each packing of `f` fitted alone (the paper's reading).
pub(super) fn per_packing_values(f: &GroupFit, c: Coefficient) -> Vec<f64> {
    f.paper
        .per_packing
        .iter()
        .filter_map(|p| c.pick(&p.coefficients).map(|e| e.value))
        .collect()
}

/// What a group fit rests on, for the evidence column.
pub(super) fn describe(scene: &SceneResult, f: &GroupFit) -> String {
    format!(
        "scene {}: N = {}, Δφ = {:.4} (from P_init; {:.4} from Z), r_out/r_in = {:.1}, r_in = {:.2}, {} packings, {} of {} relaxations converged (paper's reading: all of them fitted)",
        scene.scene,
        f.key.n,
        f.dphi,
        f.dphi_z,
        f.ratio,
        f.r_in,
        f.packings,
        f.converged,
        f.relaxations
    )
}

/// The coefficient of estimand `k` in the paper's reading of its group, with what it rests on
/// (and, where the run sampled path variants, how its uncertainty splits: [`path_split`]).
pub(super) fn paper_estimate(
    i: &Input,
    k: usize,
) -> std::result::Result<(Estimate, String), Unmeasured> {
    let (s, f) = i.group(k)?;
    let c = i.coefficient(k)?;
    let e = c.pick(&f.paper.coefficients).ok_or_else(|| {
        format!(
            "{} could not be fitted with an uncertainty: too few converged relaxations (two of its kind in each of at least two packings, to estimate the scatter between packings; {})",
            c.symbol(),
            describe(s, f)
        )
    })?;
    let why = match path_split(&f.paper, f.relaxations, c) {
        Some(split) => format!("{}; {split}", describe(s, f)),
        None => describe(s, f),
    };
    Ok((e, why))
}

/// σ_path of the coefficient estimand `k` reads in its group's paper reading (`None` where the
/// run sampled no path variant of it).
pub(super) fn path_sigma(i: &Input, k: usize) -> Option<f64> {
    let (_, f) = i.group(k).ok()?;
    i.coefficient(k)
        .ok()?
        .pick_path(&f.paper.paths.as_ref()?.sigma)
}

/// How the uncertainty of coefficient `c` of a group's reading `fits` (of `relaxations`
/// relaxations) splits, where path variants were sampled: `σ = max(regression, packings,
/// path)` (the pooled uncertainty of [`crate::experiments::run::PathNoise`]) with each part and
/// what the paths were.
pub(super) fn path_split(fits: &Fits, relaxations: usize, c: Coefficient) -> Option<String> {
    let noise = fits.paths.as_ref()?;
    let split = fits.sigma_split(|x| c.pick(x), |p| c.pick_path(p))?;
    let g = |v: f64| crate::audit::rounding::sig(v, 2);
    Some(format!(
        "σ = max(regression {}, packings {}, path {}) over {} paths ({}; each packing's {} the mean over them): {} of {} relaxations ran again on another path, {} changed outcome",
        g(split.regression),
        split.packings.map_or("n/a".into(), g),
        g(split.path),
        noise.paths.len(),
        noise.paths.join(", "),
        c.symbol(),
        noise.repeated,
        relaxations,
        noise.changed
    ))
}

/// The coefficient the record's first estimand names, as a measurement with the scatter of the
/// packings fitted alone.
pub(super) fn coefficient(i: &Input) -> Outcome {
    let (e, why) = paper_estimate(i, 0)?;
    let (s, f) = i.group(0)?;
    let c = i.coefficient(0)?;
    let each = per_packing_values(f, c);
    measured_over(
        e.value,
        e.stderr,
        format!(
            "{} = {} (packings alone: {}); {why}",
            c.symbol(),
            crate::audit::rounding::pm(e.value, e.stderr),
            each.iter()
                .map(|v| crate::audit::rounding::sig(*v, 3))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        spread_of(s, &each),
    )
    .map(|m| m.with_sigma_path(path_sigma(i, 0)))
}

/// `a/b` with first-order error propagation.
pub(super) fn ratio_of(a: Estimate, b: Estimate) -> Estimate {
    let r = a.value / b.value;
    Estimate {
        value: r,
        stderr: r.abs() * ((a.stderr / a.value).powi(2) + (b.stderr / b.value).powi(2)).sqrt(),
    }
}

/// The path part of `a/b` ([`ratio_of`]) from the path parts `pa`, `pb` of its terms (first
/// order, taken as independent); `None` when neither term was path-sampled.
pub(super) fn ratio_path(
    a: Estimate,
    pa: Option<f64>,
    b: Estimate,
    pb: Option<f64>,
) -> Option<f64> {
    if pa.is_none() && pb.is_none() {
        return None;
    }
    let rel = |p: Option<f64>, e: Estimate| p.unwrap_or(0.0) / e.value;
    Some((a.value / b.value).abs() * rel(pa, a).hypot(rel(pb, b)))
}

/// The path part of `a − b` from the path parts of its terms (taken as independent); `None`
/// when neither term was path-sampled.
pub(super) fn difference_path(pa: Option<f64>, pb: Option<f64>) -> Option<f64> {
    (pa.is_some() || pb.is_some()).then(|| pa.unwrap_or(0.0).hypot(pb.unwrap_or(0.0)))
}

/// The mean of `f` over each packing's rows, packing by packing (by seed).
pub(super) fn packing_means(rows: &[&Row], f: impl Fn(&Row) -> f64) -> Vec<f64> {
    let seeds: std::collections::BTreeSet<u64> = rows.iter().map(|r| r.seed).collect();
    seeds
        .iter()
        .map(|&s| {
            let v: Vec<f64> = rows.iter().filter(|r| r.seed == s).map(|r| f(r)).collect();
            v.iter().sum::<f64>() / v.len() as f64
        })
        .collect()
}

/// [`per_packing_mean`] of the rows of `scene` as a measurement with its scatter.
pub(super) fn packing_mean_measured(
    scene: &SceneResult,
    rows: &[&Row],
    f: impl Fn(&Row) -> f64,
    evidence: impl FnOnce(usize) -> String,
) -> Outcome {
    let means = packing_means(rows, f);
    let (m, se) = mean_se(&means);
    measured_over(m, se, evidence(means.len()), spread_of(scene, &means))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(value: f64) -> Estimate {
        Estimate { value, stderr: 0.0 }
    }

    /// A ratio's path part is its terms' relative path parts in quadrature, times the ratio; a
    /// term without one adds nothing, and no path part at all stays none.
    #[test]
    fn path_parts_propagate_to_first_order() {
        let r = ratio_path(e(3000.0), Some(300.0), e(4000.0), Some(300.0)).unwrap();
        assert!((r - 0.75 * (0.1f64.hypot(0.075))).abs() < 1e-12, "{r}");
        let only = ratio_path(e(3000.0), None, e(-4000.0), Some(400.0)).unwrap();
        assert!((only - 0.075).abs() < 1e-12, "{only}");
        assert_eq!(ratio_path(e(1.0), None, e(2.0), None), None);
        assert_eq!(difference_path(Some(0.3), Some(0.4)), Some(0.5));
        assert_eq!(difference_path(None, Some(0.4)), Some(0.4));
        assert_eq!(difference_path(None, None), None);
    }
}
