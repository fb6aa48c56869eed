//! Running a scene: packings (generated or reused), every relaxation (in parallel across
//! independent relaxations), the fits of Eq. 2 per group, written as `relaxations.csv` and
//! `summary.json`.

use super::fit::{least_squares, mean_se};
use super::response::{respond, respond_from, Response, ResponseSpec};
use super::scene::Scene;
use crate::geometry::Vec2;
use crate::minimise::{FireParams, Tolerance};
use crate::packing::dphi::DphiConvention;
use crate::packing::{generate, Packing, PackingSpec, Target};
use crate::theory::continuum::{alpha, PoissonMode, PowerLaw};
use crate::{IsojamError, Result};
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Kind of forcing of one relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Dipolar,
    Isotropic,
    Combined,
}

impl Kind {
    /// Name in `relaxations.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Dipolar => "dipolar",
            Kind::Isotropic => "isotropic",
            Kind::Combined => "combined",
        }
    }
}

/// One relaxation of a scene (a row of `relaxations.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    pub seed: u64,
    pub f0: f64,
    pub f2: f64,
    pub seconds: f64,
    pub n: usize,
    pub dphi: f64,
    pub r_in: f64,
    pub ratio: f64,
    pub kind: Kind,
    /// Converged, kept at least `relax.elastic_min_kept` of the contacts and (with
    /// `relax.unload`) left a stress offset of at most 10 % of its signal once unloaded
    /// ([`Response::is_elastic`]).
    pub elastic: bool,
    /// What the relaxation measured.
    pub response: Response,
}

/// A fitted coefficient with its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    pub value: f64,
    pub stderr: f64,
}

/// The coefficients of one packing of a group fitted alone, as the pooled fits (α, β and
/// α_combined from at least three elastic relaxations of their kind, B from two).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PackingFit {
    pub seed: u64,
    /// Elastic relaxations of the packing, of all kinds.
    pub relaxations: usize,
    pub alpha: Option<Estimate>,
    pub b: Option<Estimate>,
    pub beta: Option<Estimate>,
    pub alpha_combined: Option<Estimate>,
}

/// The fits of a group on every relaxation that converged and kept at least
/// `relax.elastic_min_kept` of its contacts ([`Response::holds_contacts`]), whether or not it
/// returned once unloaded: the paper states no reversibility test, so this is the measurement
/// as its protocol reads, beside the elastic rule's. Uncertainties as [`pooled_uncertainty`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactRuleFit {
    pub relaxations: usize,
    pub alpha: Option<Estimate>,
    pub b: Option<Estimate>,
    pub beta: Option<Estimate>,
}

/// The regression's own standard errors of the pooled coefficients of a [`GroupFit`], which
/// leave out the packing-to-packing scatter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegressionStderr {
    pub alpha: Option<f64>,
    pub b: Option<f64>,
    pub beta: Option<f64>,
    pub alpha_combined: Option<f64>,
}

/// Fits of one group (same N, Δφ and ring).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupFit {
    pub n: usize,
    pub dphi_target: f64,
    /// Mean measured Δφ of the group's packings.
    pub dphi: f64,
    pub r_in: f64,
    pub ratio: f64,
    pub packings: usize,
    pub relaxations: usize,
    pub elastic: usize,
    /// Dipolar: `P_b − P_l = γ S_l + α S_l²`, pooled over the group's packings. The
    /// `stderr` of α, B, β and α_combined is [`pooled_uncertainty`]: the larger of the
    /// regression's (`regression_stderr`) and the packing-to-packing scatter of `per_packing`.
    pub alpha: Option<Estimate>,
    pub gamma: Option<Estimate>,
    /// Dipolar: `S_b = (1 + B) S_l`.
    pub b: Option<Estimate>,
    /// Isotropic: `P_b − P_l = c P_l + β P_l²`.
    pub beta: Option<Estimate>,
    pub c_iso: Option<Estimate>,
    /// Combined (f0 = f2): `P_b − P_l = γ' S_l + α' S_l²`.
    pub alpha_combined: Option<Estimate>,
    /// The regression's standard errors of α, B, β, α_combined.
    pub regression_stderr: RegressionStderr,
    /// Each packing of the group fitted alone.
    pub per_packing: Vec<PackingFit>,
    /// The same fits without the unloading test ([`ContactRuleFit`]).
    pub contact_rule: ContactRuleFit,
    /// Where the anisotropy `|S_b|/(|S_b| + |P_b|)` of the fitted response falls to 1/2:
    /// `S_l = (1 + B)/α` (absent unless α > 0).
    pub s_l_half: Option<f64>,
    /// Eq. 4 with O'Hern's prefactors (Appendix B) at the group's Δφ and ratio.
    pub alpha_theory: Option<f64>,
}

/// The result of a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneResult {
    pub scene: String,
    pub full: bool,
    pub rows: Vec<Row>,
    pub fits: Vec<GroupFit>,
    pub seconds: f64,
    /// Sum of the generation seconds of the scene's packings, as recorded when each was
    /// generated (also when it was read back from the cache).
    pub packing_seconds: f64,
}

/// One relaxation to run.
#[derive(Debug, Clone, Copy)]
struct Job {
    packing: usize,
    r_in: f64,
    ratio: f64,
    kind: Kind,
    f0: f64,
    f2: f64,
}

/// Runs `scene` (its `[full]` variant when `full`), caching packings under
/// `out/packings/`; `progress(done, total)` is called as relaxations finish.
pub fn run_scene(
    scene: &Scene,
    full: bool,
    out: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SceneResult> {
    run_scene_cached(scene, full, &out.join("packings"), progress)
}

/// The `(N, Δφ, seed)` of every packing a scene (already in its full or small variant) uses.
fn packing_keys(sc: &Scene) -> Vec<(usize, f64, u64)> {
    let mut keys = Vec::new();
    for &n in &sc.packing.n {
        for &d in &sc.packing.dphi {
            for &seed in &sc.packing.seeds {
                keys.push((n, d, seed));
            }
        }
    }
    keys
}

/// Generates every packing that `scenes` need (or finds it under `cache`) in one parallel
/// batch, so that packings shared between scenes are made once and the batch keeps every core
/// busy. A packing that cannot be made does not stop the others: the failures come back as
/// (cache folder, error) pairs, and a scene using one of those folders should not be run.
pub fn prepare_packings(
    scenes: &[Scene],
    full: bool,
    cache: &Path,
) -> Result<Vec<(PathBuf, String)>> {
    let mut jobs: Vec<(Scene, usize, f64, u64)> = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for scene in scenes {
        let sc = if full { scene.full() } else { scene.clone() };
        sc.validate()?;
        for (n, d, seed) in packing_keys(&sc) {
            if seen.insert(packing_dir(&sc, n, d, seed, cache)) {
                jobs.push((sc.clone(), n, d, seed));
            }
        }
    }
    Ok(jobs
        .par_iter()
        .filter_map(|(sc, n, d, seed)| {
            packing_for(sc, *n, *d, *seed, cache)
                .err()
                .map(|e| (packing_dir(sc, *n, *d, *seed, cache), e.to_string()))
        })
        .collect())
}

/// The cache folders of every packing a scene uses.
pub fn packing_dirs(scene: &Scene, full: bool, cache: &Path) -> Vec<PathBuf> {
    let sc = if full { scene.full() } else { scene.clone() };
    packing_keys(&sc)
        .into_iter()
        .map(|(n, d, seed)| packing_dir(&sc, n, d, seed, cache))
        .collect()
}

/// The packing of a scene's first `(N, Δφ, seed)` from `cache` (generated when missing);
/// `None` for a scene without packings.
pub fn first_packing(scene: &Scene, full: bool, cache: &Path) -> Result<Option<Packing>> {
    let sc = if full { scene.full() } else { scene.clone() };
    packing_keys(&sc)
        .first()
        .map(|&(n, d, seed)| packing_for(&sc, n, d, seed, cache))
        .transpose()
}

/// [`run_scene`] with the packings read from (or written to) `cache`; the scene writes
/// nothing else.
pub fn run_scene_cached(
    scene: &Scene,
    full: bool,
    cache: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SceneResult> {
    let start = std::time::Instant::now();
    let sc = if full { scene.full() } else { scene.clone() };
    sc.validate()?;
    let packings: Vec<Packing> = packing_keys(&sc)
        .par_iter()
        .map(|&(n, d, seed)| packing_for(&sc, n, d, seed, cache))
        .collect::<Result<_>>()?;
    // jobs
    let mut jobs = Vec::new();
    let signs: &[f64] = if sc.forcing.positive_only {
        &[1.0]
    } else {
        &[1.0, -1.0]
    };
    for (k, p) in packings.iter().enumerate() {
        let r_out = p.arena.r_out();
        let unit = if sc.forcing.per_pressure {
            p.meta.pressure
        } else {
            1.0
        };
        for (r_in, ratio) in rings(&sc, r_out) {
            for &sign in signs {
                let s = sign * unit;
                for &a in &sc.forcing.dipolar {
                    jobs.push(Job {
                        packing: k,
                        r_in,
                        ratio,
                        kind: Kind::Dipolar,
                        f0: 0.0,
                        f2: s * a,
                    });
                }
                for &a in &sc.forcing.isotropic {
                    jobs.push(Job {
                        packing: k,
                        r_in,
                        ratio,
                        kind: Kind::Isotropic,
                        f0: s * a,
                        f2: 0.0,
                    });
                }
                for &a in &sc.forcing.combined {
                    jobs.push(Job {
                        packing: k,
                        r_in,
                        ratio,
                        kind: Kind::Combined,
                        f0: s * a,
                        f2: s * a,
                    });
                }
            }
        }
    }
    let total = jobs.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let spec_of = |j: &Job| response_spec(&sc, packings[j.packing].meta.law, j.r_in, j.f0, j.f2);
    let tick = || {
        progress(
            done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
            total,
        )
    };
    let rows: Vec<Row> = if sc.forcing.ramp {
        // quasistatic: per packing and ring, dipolar amplitudes in order from the last state
        let mut chains: Vec<Vec<Job>> = Vec::new();
        for j in &jobs {
            match chains.last_mut() {
                Some(c) if c[0].packing == j.packing && c[0].r_in == j.r_in => c.push(*j),
                _ => chains.push(vec![*j]),
            }
        }
        let per_chain: Vec<Result<Vec<Row>>> = chains
            .par_iter()
            .map(|chain| {
                let p = &packings[chain[0].packing];
                let mut state: Vec<Vec2> = p.disks.pos.clone();
                let mut out = Vec::new();
                for j in chain {
                    let t0 = std::time::Instant::now();
                    let (r, st) = respond_from(p, &state, &spec_of(j)?)?;
                    state = st.system.disks.pos.clone();
                    out.push(row(&sc, p, j, r, t0.elapsed().as_secs_f64()));
                    tick();
                }
                Ok(out)
            })
            .collect();
        let mut rows = Vec::new();
        for c in per_chain {
            rows.extend(c?);
        }
        rows
    } else {
        jobs.par_iter()
            .map(|j| {
                let p = &packings[j.packing];
                let t0 = std::time::Instant::now();
                let (r, _) = respond(p, &spec_of(j)?)?;
                tick();
                Ok(row(&sc, p, j, r, t0.elapsed().as_secs_f64()))
            })
            .collect::<Result<_>>()?
    };
    let fits = group_fits(&sc, &rows)?;
    Ok(SceneResult {
        scene: sc.name.clone(),
        full,
        rows,
        fits,
        seconds: start.elapsed().as_secs_f64(),
        packing_seconds: packings.iter().map(|p| p.meta.seconds).sum(),
    })
}

/// The response spec of one relaxation of `sc` (already in its full or small variant) on a
/// packing of `law`: ring, amplitudes, measurement radius, edge rule, relative tolerance,
/// method, unloading, and the law's FIRE step.
pub fn response_spec(
    sc: &Scene,
    law: crate::contact::Law,
    r_in: f64,
    f0: f64,
    f2: f64,
) -> Result<ResponseSpec> {
    let mut s = ResponseSpec::new(r_in, f0, f2);
    s.r_res = sc.ring.r_res_over_r_in.map(|q| q * r_in);
    s.edge = sc.edge()?;
    s.ftol = Tolerance::Relative(sc.relax.ftol);
    s.method = sc.method()?;
    s.unload = sc.relax.unload;
    s.fire = FireParams::with_dt(FireParams::default_dt(law));
    Ok(s)
}

/// The scene's rings in an arena of measurement radius `r_out`, as `(r_in, r_out/r_in)`: by
/// ratio when the scene gives ratios, else by r_in.
pub fn rings(sc: &Scene, r_out: f64) -> Vec<(f64, f64)> {
    if sc.ring.ratio.is_empty() {
        sc.ring.r_in.iter().map(|&r| (r, r_out / r)).collect()
    } else {
        sc.ring.ratio.iter().map(|&q| (r_out / q, q)).collect()
    }
}

/// The dipolar fit of Eq. 2 with the single-packing odd term: `P_b − P_l = γ S_l + α S_l²`
/// by least squares on `(S_l, P_b − P_l)` pairs; `(γ, α)`, or `None` when under-determined.
pub fn gamma_alpha_fit(s_l: &[f64], dp: &[f64]) -> Option<(Estimate, Estimate)> {
    let f = least_squares(&[s_l.to_vec(), s_l.iter().map(|v| v * v).collect()], dp).ok()?;
    Some((
        estimate(f.coef[0], f.stderr[0]),
        estimate(f.coef[1], f.stderr[1]),
    ))
}

fn row(sc: &Scene, p: &Packing, j: &Job, r: Response, seconds: f64) -> Row {
    Row {
        seed: p.meta.seed,
        f0: j.f0,
        f2: j.f2,
        seconds,
        n: p.meta.n,
        dphi: p
            .meta
            .dphi_as(sc.packing.dphi_convention)
            .unwrap_or(f64::NAN),
        r_in: j.r_in,
        ratio: j.ratio,
        kind: j.kind,
        elastic: r.is_elastic(sc.relax.elastic_min_kept),
        response: r,
    }
}

/// Where the packing of `(n, dphi, seed)` of a scene is cached.
fn packing_dir(sc: &Scene, n: usize, dphi: f64, seed: u64, cache: &Path) -> PathBuf {
    cache.join(format!(
        "{}_{}_{}_n{n}_dphi{dphi}_seed{seed}",
        sc.packing.law.name(),
        sc.packing.protocol.name(),
        sc.packing.dphi_convention.name()
    ))
}

/// The packing of `(n, dphi, seed)`: read from `cache` when it is there and matches, else
/// generated and written there.
fn packing_for(sc: &Scene, n: usize, dphi: f64, seed: u64, cache: &Path) -> Result<Packing> {
    let dir = packing_dir(sc, n, dphi, seed, cache);
    let target = match sc.packing.dphi_convention {
        DphiConvention::OwnJammingPoint => Target::Dphi(dphi),
        _ => Target::Pressure(crate::packing::dphi::pressure_for(sc.packing.law, dphi)?),
    };
    if let Ok(p) = crate::io::read_packing(&dir) {
        let m = &p.meta;
        if m.n == n
            && m.seed == seed
            && m.law == sc.packing.law
            && m.protocol == sc.packing.protocol
            && m.wall == sc.packing.wall
            && m.target == Some(target)
        {
            return Ok(p);
        }
    }
    let mut spec = PackingSpec::new(n, sc.packing.law, target);
    spec.seed = seed;
    spec.protocol = sc.packing.protocol;
    spec.wall = sc.packing.wall;
    let t0 = std::time::Instant::now();
    let mut p = generate(&spec, &mut ())?;
    p.meta.seconds = t0.elapsed().as_secs_f64();
    crate::io::write_packing(&dir, &p)?;
    Ok(p)
}

fn estimate(v: f64, se: f64) -> Estimate {
    Estimate {
        value: v,
        stderr: se,
    }
}

/// The uncertainty of a pooled coefficient: the larger of its regression standard error and
/// the standard error of the mean of the same coefficient fitted on each packing alone
/// (`SD/√k` over the k ≥ 2 packings that could be fitted). The regression's error treats every
/// relaxation as independent; relaxations of one packing share its disorder, so the scatter
/// between packings (the paper's Fig. 4 error bars: the spread across three simulations) is
/// the larger part on every scene measured (2–5× on the default scenes). A group of
/// `packings` ≥ 2 in which fewer than two packings could be fitted alone has no estimate of
/// that scatter, so its pooled coefficient is not reported (`None`): at paper sizes such a fit
/// rested on three relaxations of two packings. A single packing keeps the regression's error.
pub fn pooled_uncertainty(
    pooled: Estimate,
    per_packing: &[Estimate],
    packings: usize,
) -> Option<Estimate> {
    match per_packing.len() {
        k if k >= 2 => {
            let values: Vec<f64> = per_packing.iter().map(|e| e.value).collect();
            Some(estimate(
                pooled.value,
                pooled.stderr.max(mean_se(&values).1),
            ))
        }
        _ if packings <= 1 => Some(pooled),
        _ => None,
    }
}

/// The fits of Eq. 2 on one set of relaxations of a group, pooled (α, B, β and α_combined
/// with [`pooled_uncertainty`]) and packing by packing.
struct PooledFits {
    coef: Coefficients,
    regression_stderr: RegressionStderr,
    per_packing: Vec<PackingFit>,
}

/// The coefficients of Eq. 2 fitted on one set of rows, each from the rows of its kind.
struct Coefficients {
    alpha: Option<Estimate>,
    gamma: Option<Estimate>,
    b: Option<Estimate>,
    beta: Option<Estimate>,
    c_iso: Option<Estimate>,
    alpha_combined: Option<Estimate>,
}

fn coefficients(rows: &[&Row]) -> Coefficients {
    let of = |k: Kind| -> Vec<&Row> { rows.iter().copied().filter(|r| r.kind == k).collect() };
    let quad = |rs: &[&Row], x: fn(&Row) -> f64| -> Option<(Estimate, Estimate)> {
        let xs: Vec<f64> = rs.iter().map(|r| x(r)).collect();
        let y: Vec<f64> = rs.iter().map(|r| r.response.p_b - r.response.p_l).collect();
        gamma_alpha_fit(&xs, &y)
    };
    let dip = of(Kind::Dipolar);
    let (gamma, alpha) = quad(&dip, |r| r.response.s_l).unzip();
    let (c_iso, beta) = quad(&of(Kind::Isotropic), |r| r.response.p_l).unzip();
    let alpha_combined = quad(&of(Kind::Combined), |r| r.response.s_l).map(|x| x.1);
    let b = (dip.len() >= 2)
        .then(|| {
            least_squares(
                &[dip.iter().map(|r| r.response.s_l).collect()],
                &dip.iter().map(|r| r.response.s_b).collect::<Vec<_>>(),
            )
            .ok()
        })
        .flatten()
        .map(|f| estimate(f.coef[0] - 1.0, f.stderr[0]));
    Coefficients {
        alpha,
        gamma,
        b,
        beta,
        c_iso,
        alpha_combined,
    }
}

/// Pooled fits of `rows` with [`pooled_uncertainty`], and each of `packings` fitted alone.
fn pooled_fits(rows: &[&Row], packings: &std::collections::BTreeSet<u64>) -> PooledFits {
    let Coefficients {
        alpha,
        gamma,
        b,
        beta,
        c_iso,
        alpha_combined,
    } = coefficients(rows);
    let per_packing: Vec<PackingFit> = packings
        .iter()
        .map(|&seed| {
            let own: Vec<&Row> = rows.iter().copied().filter(|r| r.seed == seed).collect();
            let c = coefficients(&own);
            PackingFit {
                seed,
                relaxations: own.len(),
                alpha: c.alpha,
                b: c.b,
                beta: c.beta,
                alpha_combined: c.alpha_combined,
            }
        })
        .collect();
    let pooled = |e: Option<Estimate>, pick: fn(&PackingFit) -> Option<Estimate>| {
        let each: Vec<Estimate> = per_packing.iter().filter_map(pick).collect();
        e.and_then(|e| pooled_uncertainty(e, &each, packings.len()))
    };
    PooledFits {
        coef: Coefficients {
            alpha: pooled(alpha, |p| p.alpha),
            gamma,
            b: pooled(b, |p| p.b),
            beta: pooled(beta, |p| p.beta),
            c_iso,
            alpha_combined: pooled(alpha_combined, |p| p.alpha_combined),
        },
        regression_stderr: RegressionStderr {
            alpha: alpha.map(|e| e.stderr),
            b: b.map(|e| e.stderr),
            beta: beta.map(|e| e.stderr),
            alpha_combined: alpha_combined.map(|e| e.stderr),
        },
        per_packing,
    }
}

/// Fits of Eq. 2 per group on the elastic relaxations.
fn group_fits(sc: &Scene, rows: &[Row]) -> Result<Vec<GroupFit>> {
    // the scene's Δφ nearest to each row's measured Δφ: rows of one packing set share it
    let target = |r: &Row| {
        sc.packing
            .dphi
            .iter()
            .cloned()
            .min_by(|a, b| (a - r.dphi).abs().total_cmp(&(b - r.dphi).abs()))
            .unwrap_or(r.dphi)
    };
    let same = |a: &(usize, f64, f64), b: &(usize, f64, f64)| {
        a.0 == b.0 && a.1 == b.1 && (a.2 - b.2).abs() < 1e-9 * b.2
    };
    // the ring as the scene gives it: a ratio (exact for every packing, r_in varies with r_out)
    // or an r_in (exact, the ratio varies); keying on the other one would split a group into
    // one group per packing
    let ring = |r: &Row| {
        if sc.ring.ratio.is_empty() {
            r.r_in
        } else {
            r.ratio
        }
    };
    let keys: Vec<(usize, f64, f64)> = rows.iter().map(|r| (r.n, target(r), ring(r))).collect();
    let mut groups: Vec<(usize, f64, f64)> = Vec::new();
    for k in &keys {
        if !groups.iter().any(|g| same(g, k)) {
            groups.push(*k);
        }
    }
    let mut out = Vec::new();
    for group in groups {
        let (n, dphi_t, _) = group;
        let g: Vec<&Row> = rows
            .iter()
            .zip(&keys)
            .filter(|(_, k)| same(k, &group))
            .map(|(r, _)| r)
            .collect();
        let el: Vec<&Row> = g.iter().copied().filter(|r| r.elastic).collect();
        let packings: std::collections::BTreeSet<u64> = g.iter().map(|r| r.seed).collect();
        let e = pooled_fits(&el, &packings);
        let held: Vec<&Row> = g
            .iter()
            .copied()
            .filter(|r| r.response.holds_contacts(sc.relax.elastic_min_kept))
            .collect();
        let contact = pooled_fits(&held, &packings);
        let contact_rule = ContactRuleFit {
            relaxations: held.len(),
            alpha: contact.coef.alpha,
            b: contact.coef.b,
            beta: contact.coef.beta,
        };
        let s_l_half = match (e.coef.alpha, e.coef.b) {
            (Some(a), Some(b)) if a.value > 0.0 => Some((1.0 + b.value) / a.value),
            _ => None,
        };
        let dphi = g.iter().map(|r| r.dphi).sum::<f64>() / g.len() as f64;
        let ratio = g.iter().map(|r| r.ratio).sum::<f64>() / g.len() as f64;
        let law = match sc.packing.law {
            crate::contact::Law::Hertz => PowerLaw::HERTZ,
            crate::contact::Law::Harmonic => PowerLaw::HARMONIC,
        };
        let alpha_theory = alpha(&law, dphi, ratio * ratio, PoissonMode::Exact)
            .ok()
            .map(|a| a.alpha);
        out.push(GroupFit {
            n,
            dphi_target: dphi_t,
            dphi,
            r_in: g.iter().map(|r| r.r_in).sum::<f64>() / g.len() as f64,
            ratio,
            packings: packings.len(),
            relaxations: g.len(),
            elastic: el.len(),
            alpha: e.coef.alpha,
            gamma: e.coef.gamma,
            b: e.coef.b,
            beta: e.coef.beta,
            c_iso: e.coef.c_iso,
            alpha_combined: e.coef.alpha_combined,
            regression_stderr: e.regression_stderr,
            per_packing: e.per_packing,
            contact_rule,
            s_l_half,
            alpha_theory,
        });
    }
    if out.is_empty() {
        return Err(IsojamError::invalid(
            "forcing",
            "no relaxations",
            "at least one",
        ));
    }
    Ok(out)
}

/// `relaxations.csv`: the columns first, then the scene's context.
pub fn rows_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "seed,f0,f2,p_l,s_l,p_b,s_b,offdiag_ratio,n_l,z_cons,iterations,max_force,seconds,\
         n,dphi,r_in,ratio,kind,kept_fraction,termination,rotation,elastic,max_displacement,\
         displacement_kurtosis,displacement_tails,ks_gaussian,ks_laplace,residual_displacement,\
         residual_p_b,residual_s_b\n",
    );
    for r in rows {
        let q = &r.response;
        s.push_str(&format!(
            "{},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{},{:?},{},{:?},{:.3},{},{:?},{:?},{:?},{},{:?},{},{:?},{},{:?},{:?},{},{},{},{},{},{}\n",
            r.seed, r.f0, r.f2, q.p_l, q.s_l, q.p_b, q.s_b, q.offdiag_ratio, q.n_l, q.z_cons,
            q.iterations, q.max_force, r.seconds, r.n, r.dphi, r.r_in, r.ratio, r.kind.name(),
            q.kept_fraction, q.termination, q.rotation, r.elastic, q.max_displacement,
            q.displacement_kurtosis,
            q.displacement_tails.map_or("", |t| t.verdict),
            q.displacement_tails.map_or(String::new(), |t| format!("{:?}", t.ks_gaussian)),
            q.displacement_tails.map_or(String::new(), |t| format!("{:?}", t.ks_laplace)),
            q.residual_displacement.map_or(String::new(), |d| format!("{d:?}")),
            q.residual_p_b.map_or(String::new(), |d| format!("{d:?}")),
            q.residual_s_b.map_or(String::new(), |d| format!("{d:?}")),
        ));
    }
    s
}
