//! Running scenes: packings (generated or reused), every relaxation (in parallel across
//! independent relaxations, each computed once however many scenes ask for it), and the fits
//! of Eq. 2 per group under each reading, written as `relaxations.csv` and `summary.json`.
//!
//! Readings of the same relaxations ([`Fits`]):
//! * `paper` — the paper's protocol: every relaxation that converged, fitted as Eq. 2 and the
//!   captions write it: dipolar `P_b − P_l = α S_l²`, isotropic `P_b − P_l = β P_l²`, combined
//!   (f0 = f2) `P_b − P_l = α' S_l²`, and `S_b = (1 + B) S_l`. The verdicts use this one.
//! * `odd_term` — the same relaxations with a linear term free (`γ S_l`, `c P_l`): a single
//!   packing's response has a part odd in the forcing that only the disorder average removes.
//! * `elastic` — the paper's model on the relaxations that pass the elastic rule
//!   ([`Response::is_elastic`]: ≥ 95 % of the contacts kept and the stresses return once the
//!   forcing is removed), a reversibility filter the paper does not apply.
//! * `at_r_res` — the paper's reading with σ^b measured at the second shell `r_res` (Fig. S8).

use super::fit::{least_squares, mean_se};
use super::response::{respond, respond_from, Response, ResponseSpec};
use super::scene::Scene;
use crate::geometry::Vec2;
use crate::minimise::{FireParams, Termination, Tolerance};
use crate::observables::ring_response::Tails;
use crate::packing::dphi::DphiConvention;
use crate::packing::{generate, Packing, PackingSpec, Target};
use crate::theory::continuum::{alpha, PoissonMode, PowerLaw};
use crate::{IsojamError, Result};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Kind of forcing of one relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Dipolar,
    Isotropic,
    Combined,
}

/// One relaxation of a scene (a row of `relaxations.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    pub seed: u64,
    pub f0: f64,
    pub f2: f64,
    /// Dipole orientation θ0 (degrees).
    pub theta0: f64,
    pub seconds: f64,
    pub n: usize,
    /// Δφ of the packing under the scene's convention (the paper's: from P_init).
    pub dphi: f64,
    /// Δφ of the packing from its contact number, the paper's second relation.
    pub dphi_z: f64,
    pub r_in: f64,
    pub ratio: f64,
    pub kind: Kind,
    /// Ended with balanced forces and the ring intact ([`Response::converged`]; the paper's
    /// reading: it enters the fits).
    pub converged: bool,
    /// Passes the elastic rule ([`Response::is_elastic`]).
    pub elastic: bool,
    /// What the relaxation measured.
    pub response: Response,
}

/// A relaxation that could not be measured at all (diverged, non-finite, unloading failed):
/// it enters no fit and is counted in the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedRelaxation {
    pub seed: u64,
    pub f0: f64,
    pub f2: f64,
    pub theta0: f64,
    pub r_in: f64,
    pub error: String,
}

/// A fitted coefficient with its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    pub value: f64,
    pub stderr: f64,
}

/// The coefficients of Eq. 2 fitted on one set of rows, each from the rows of its kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Coefficients {
    /// Dipolar `α` of `P_b − P_l = [γ S_l +] α S_l²`.
    pub alpha: Option<Estimate>,
    /// The odd term γ (only with it free).
    pub gamma: Option<Estimate>,
    /// `S_b = (1 + B) S_l` over the dipolar rows.
    pub b: Option<Estimate>,
    /// Isotropic `β` of `P_b − P_l = [c P_l +] β P_l²`.
    pub beta: Option<Estimate>,
    /// The isotropic linear term c (only with it free).
    pub c_iso: Option<Estimate>,
    /// Combined (f0 = f2) `α'` of `P_b − P_l = [γ' S_l +] α' S_l²`.
    pub alpha_combined: Option<Estimate>,
}

/// One packing of a group fitted alone.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackingFit {
    pub seed: u64,
    pub relaxations: usize,
    pub coefficients: Coefficients,
}

/// The fits of one reading of a group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fits {
    /// Relaxations used.
    pub relaxations: usize,
    /// Pooled over the group's packings; α, B, β and α' carry [`pooled_uncertainty`].
    pub coefficients: Coefficients,
    /// The same with the regression's own standard errors.
    pub regression: Coefficients,
    /// Each packing fitted alone.
    pub per_packing: Vec<PackingFit>,
}

/// What groups a scene's relaxations: N, the scene's Δφ, and the ring as the scene gives it (a
/// ratio, exact for every packing, or an r_in).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GroupKey {
    pub n: usize,
    pub dphi_target: f64,
    pub ring: f64,
}

/// Fits of one group (same N, Δφ and ring).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupFit {
    pub key: GroupKey,
    /// Mean Δφ of the group's packings under the scene's convention and from Z.
    pub dphi: f64,
    pub dphi_z: f64,
    pub r_in: f64,
    pub ratio: f64,
    pub packings: usize,
    pub relaxations: usize,
    pub converged: usize,
    pub elastic: usize,
    pub paper: Fits,
    pub odd_term: Fits,
    pub elastic_subset: Fits,
    pub at_r_res: Option<Fits>,
    /// Where the anisotropy `|S_b|/(|S_b| + |P_b|)` of the paper's fitted response falls to
    /// 1/2: `S_l = (1 + B)/α` (absent unless α > 0).
    pub s_l_half: Option<f64>,
    /// Eq. 4 with O'Hern's prefactors (Appendix B) at the group's Δφ and ratio, and at its Δφ
    /// from Z.
    pub alpha_theory: Option<f64>,
    pub alpha_theory_z: Option<f64>,
}

/// The result of a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneResult {
    pub scene: String,
    pub quick: bool,
    pub rows: Vec<Row>,
    pub failed: Vec<FailedRelaxation>,
    pub fits: Vec<GroupFit>,
    /// Seconds of the relaxations this scene asked for (shared ones counted in each).
    pub seconds: f64,
    /// Sum of the generation seconds of the scene's packings, as recorded when each was
    /// generated (also when it was read back from the cache).
    pub packing_seconds: f64,
}

/// One relaxation a scene asks for.
#[derive(Debug, Clone, Copy)]
struct Job {
    packing: usize,
    r_in: f64,
    ratio: f64,
    kind: Kind,
    f0: f64,
    f2: f64,
    theta0_deg: f64,
}

/// The `(N, Δφ, seed)` of every packing a scene (already a variant) uses.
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

/// Generates every packing that `scenes` (already variants) need, or finds it under `cache`,
/// in one parallel batch. A packing that cannot be made does not stop the others: the failures
/// come back as (cache folder, error) pairs.
pub fn prepare_packings(scenes: &[Scene], cache: &Path) -> Result<Vec<(PathBuf, String)>> {
    let mut jobs: Vec<(&Scene, usize, f64, u64)> = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for sc in scenes {
        sc.validate()?;
        for (n, d, seed) in packing_keys(sc) {
            if seen.insert(packing_dir(sc, n, d, seed, cache)) {
                jobs.push((sc, n, d, seed));
            }
        }
    }
    // largest first: the batch ends sooner when the long jobs start early
    jobs.sort_by_key(|j| std::cmp::Reverse(j.1));
    Ok(jobs
        .par_iter()
        .filter_map(|(sc, n, d, seed)| {
            packing_for(sc, *n, *d, *seed, cache)
                .err()
                .map(|e| (packing_dir(sc, *n, *d, *seed, cache), e.to_string()))
        })
        .collect())
}

/// The cache folders of every packing a scene (a variant) uses.
pub fn packing_dirs(sc: &Scene, cache: &Path) -> Vec<PathBuf> {
    packing_keys(sc)
        .into_iter()
        .map(|(n, d, seed)| packing_dir(sc, n, d, seed, cache))
        .collect()
}

/// The packing of a scene's first `(N, Δφ, seed)` from `cache` (generated when missing).
pub fn first_packing(sc: &Scene, cache: &Path) -> Result<Option<Packing>> {
    packing_keys(sc)
        .first()
        .map(|&(n, d, seed)| packing_for(sc, n, d, seed, cache))
        .transpose()
}

/// Runs `scene` (its `[quick]` variant when `quick`), caching packings under
/// `out/packings/`.
pub fn run_scene(
    scene: &Scene,
    quick: bool,
    out: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SceneResult> {
    run_scene_cached(scene, quick, &out.join("packings"), progress)
}

/// [`run_scene`] with the packings under `cache`.
pub fn run_scene_cached(
    scene: &Scene,
    quick: bool,
    cache: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SceneResult> {
    let mut all = run_scenes(&[scene.variant(quick)], cache, progress);
    let mut r = all.pop().expect("one scene in, one result out")?;
    r.quick = quick;
    Ok(r)
}

/// The relaxations of every scene of `scenes` (variants) in one parallel batch, each distinct
/// relaxation (same packing, ring, amplitudes, orientation and relaxation settings) computed
/// once; then each scene's rows and fits. A scene whose packings cannot be had fails alone.
pub fn run_scenes(
    scenes: &[Scene],
    cache: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Result<SceneResult>> {
    // packings of every scene, each read or made once
    let mut packings: Vec<Packing> = Vec::new();
    let mut packing_index: BTreeMap<PathBuf, usize> = BTreeMap::new();
    let mut scene_packings: Vec<Result<Vec<usize>>> = Vec::new();
    for sc in scenes {
        let got = sc.validate().and_then(|()| {
            packing_keys(sc)
                .into_iter()
                .map(|(n, d, seed)| {
                    let dir = packing_dir(sc, n, d, seed, cache);
                    if let Some(&k) = packing_index.get(&dir) {
                        return Ok(k);
                    }
                    let p = packing_for(sc, n, d, seed, cache)?;
                    packings.push(p);
                    packing_index.insert(dir, packings.len() - 1);
                    Ok(packings.len() - 1)
                })
                .collect::<Result<Vec<usize>>>()
        });
        scene_packings.push(got);
    }
    // every scene's jobs and the distinct relaxations behind them
    let mut unique: Vec<(usize, ResponseSpec)> = Vec::new();
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    let mut scene_jobs: Vec<Result<Vec<(Job, usize)>>> = Vec::new();
    for (sc, ks) in scenes.iter().zip(&scene_packings) {
        let jobs = ks.as_ref().map_err(clone_err).and_then(|ks| {
            if sc.forcing.ramp {
                return Ok(Vec::new());
            }
            jobs_of(sc, ks, &packings)?
                .into_iter()
                .map(|j| {
                    let spec = job_spec(sc, &packings[j.packing], &j)?;
                    // the second shell is a measurement, not a different relaxation: jobs that
                    // differ only in it run once, measured at every shell asked for
                    let key = format!(
                        "{}|{:?}",
                        j.packing,
                        ResponseSpec {
                            r_res: None,
                            ..spec
                        }
                    );
                    let k = *index.entry(key).or_insert_with(|| {
                        unique.push((j.packing, spec));
                        unique.len() - 1
                    });
                    if spec.r_res.is_some() {
                        unique[k].1.r_res = spec.r_res;
                    }
                    Ok((j, k))
                })
                .collect()
        });
        scene_jobs.push(jobs);
    }
    // quasistatic ramps: one chain per packing and ring, each a single task of the batch
    let mut chains: Vec<(usize, Vec<Job>)> = Vec::new();
    for (i, (sc, ks)) in scenes.iter().zip(&scene_packings).enumerate() {
        if let (true, Ok(ks)) = (sc.forcing.ramp, ks) {
            for j in jobs_of(sc, ks, &packings).unwrap_or_default() {
                match chains.last_mut() {
                    Some((c, js))
                        if *c == i && js[0].packing == j.packing && js[0].r_in == j.r_in =>
                    {
                        js.push(j)
                    }
                    _ => chains.push((i, vec![j])),
                }
            }
        }
    }
    let total = unique.len() + chains.iter().map(|(_, c)| c.len()).sum::<usize>();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        progress(
            done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
            total,
        )
    };
    // the chains first, then the strongest forcing first: they take longest
    let mut order: Vec<usize> = (0..unique.len()).collect();
    order.sort_by(|&a, &b| {
        let size = |k: usize| unique[k].1.f0.abs() + unique[k].1.f2.abs();
        size(b).total_cmp(&size(a))
    });
    let tasks: Vec<Task> = (0..chains.len())
        .map(Task::Chain)
        .chain(order.into_iter().map(Task::Single))
        .collect();
    let done_tasks: Vec<Done> = tasks
        .par_iter()
        .map(|t| match *t {
            Task::Single(k) => {
                let (p, spec) = &unique[k];
                let t0 = std::time::Instant::now();
                let r = respond(&packings[*p], spec)
                    .map(|(r, _)| r)
                    .map_err(|e| e.to_string());
                tick();
                Done::Single(k, Box::new(r), t0.elapsed().as_secs_f64())
            }
            Task::Chain(c) => {
                let (i, jobs) = &chains[c];
                Done::Chain(*i, ramp(&scenes[*i], jobs, &packings, &tick))
            }
        })
        .collect();
    let mut outcomes: Vec<Option<(std::result::Result<Response, String>, f64)>> =
        vec![None; unique.len()];
    let mut ramps: Vec<(Vec<Row>, Vec<FailedRelaxation>)> = vec![Default::default(); scenes.len()];
    for d in done_tasks {
        match d {
            Done::Single(k, r, s) => outcomes[k] = Some((*r, s)),
            Done::Chain(i, (rows, failed)) => {
                ramps[i].0.extend(rows);
                ramps[i].1.extend(failed);
            }
        }
    }
    scenes
        .iter()
        .zip(scene_packings)
        .zip(scene_jobs)
        .zip(ramps)
        .map(|(((sc, ks), jobs), ramp)| {
            let ks = ks?;
            let (rows, failed) = if sc.forcing.ramp {
                ramp
            } else {
                let mut rows = Vec::new();
                let mut failed = Vec::new();
                for (j, k) in jobs? {
                    let p = &packings[j.packing];
                    match outcomes[k].as_ref().expect("every job ran") {
                        (Ok(r), s) => rows.push(row(sc, p, &j, r.clone(), *s)),
                        (Err(e), _) => failed.push(failure(p, &j, e.clone())),
                    }
                }
                (rows, failed)
            };
            let fits = group_fits(sc, &rows)?;
            let seconds = rows.iter().map(|r| r.seconds).sum::<f64>();
            let mut seen = std::collections::BTreeSet::new();
            let packing_seconds = ks
                .iter()
                .filter(|k| seen.insert(**k))
                .map(|&k| packings[k].meta.seconds)
                .sum();
            Ok(SceneResult {
                scene: sc.name.clone(),
                quick: false,
                rows,
                failed,
                fits,
                seconds,
                packing_seconds,
            })
        })
        .collect()
}

/// One task of a scene batch: a distinct relaxation, or a whole quasistatic chain.
enum Task {
    Single(usize),
    Chain(usize),
}

/// What a task gave.
enum Done {
    Single(usize, Box<std::result::Result<Response, String>>, f64),
    Chain(usize, (Vec<Row>, Vec<FailedRelaxation>)),
}

fn clone_err(e: &IsojamError) -> IsojamError {
    IsojamError::NotConverged {
        what: "scene".into(),
        detail: e.to_string(),
    }
}

/// The relaxations a scene asks for on its packings `ks`.
fn jobs_of(sc: &Scene, ks: &[usize], packings: &[Packing]) -> Result<Vec<Job>> {
    let signs: &[f64] = if sc.forcing.positive_only {
        &[1.0]
    } else {
        &[1.0, -1.0]
    };
    let mut jobs = Vec::new();
    for &k in ks {
        let p = &packings[k];
        let unit = if sc.forcing.per_pressure {
            p.meta.pressure
        } else {
            1.0
        };
        for (r_in, ratio) in rings(sc, p.arena.r_out()) {
            for &sign in signs {
                let s = sign * unit;
                let mut push = |kind, f0: f64, f2: f64, theta0_deg: f64| {
                    jobs.push(Job {
                        packing: k,
                        r_in,
                        ratio,
                        kind,
                        f0,
                        f2,
                        theta0_deg,
                    })
                };
                for &theta in &sc.forcing.orientations {
                    for &a in &sc.forcing.dipolar {
                        push(Kind::Dipolar, 0.0, s * a, theta);
                    }
                    for &a in &sc.forcing.combined {
                        push(Kind::Combined, s * a, s * a, theta);
                    }
                }
                for &a in &sc.forcing.isotropic {
                    push(Kind::Isotropic, s * a, 0.0, 0.0);
                }
            }
        }
    }
    Ok(jobs)
}

fn job_spec(sc: &Scene, p: &Packing, j: &Job) -> Result<ResponseSpec> {
    let mut s = response_spec(sc, p.meta.law, j.r_in, j.f0, j.f2)?;
    s.theta0 = j.theta0_deg.to_radians();
    Ok(s)
}

/// One quasistatic ramp: the dipolar amplitudes of `chain` in order on one packing and ring,
/// each relaxation from the last state (converged or not: the ramp is one trajectory), without
/// the early stop ([`ResponseSpec::early_stop`]).
fn ramp(
    sc: &Scene,
    chain: &[Job],
    packings: &[Packing],
    tick: &(dyn Fn() + Sync),
) -> (Vec<Row>, Vec<FailedRelaxation>) {
    let p = &packings[chain[0].packing];
    let mut state: Vec<Vec2> = p.disks.pos.clone();
    let (mut rows, mut failed) = (Vec::new(), Vec::new());
    for (k, j) in chain.iter().enumerate() {
        // two steps in a row without a converged state: the ramp has left the regime where
        // its states mean anything (no claim rests on an unrelaxed state), stop it
        if rows.len() >= 2 && rows[rows.len() - 2..].iter().all(|r: &Row| !r.converged) {
            (k..chain.len()).for_each(|_| tick());
            break;
        }
        let t0 = std::time::Instant::now();
        // each step starts from the last one's final state, so a step stopped early would
        // change every later step: the early stop stays off in a ramp (at most two steps that
        // do not count run to their end before the ramp stops)
        let got = job_spec(sc, p, j).and_then(|spec| {
            let spec = ResponseSpec {
                early_stop: false,
                ..spec
            };
            respond_from(p, &state, &spec)
        });
        tick();
        match got {
            Ok((r, st)) => {
                state = st.system.disks.pos;
                rows.push(row(sc, p, j, r, t0.elapsed().as_secs_f64()));
            }
            Err(e) => {
                failed.push(failure(p, j, e.to_string()));
                break;
            }
        }
    }
    (rows, failed)
}

/// The response spec of one relaxation of `sc` on a packing of `law`: ring, amplitudes,
/// second shell, edge rule, relative tolerance, method, unloading, the law's FIRE step and the
/// early stop.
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
    s.max_iterations = sc.relax.iteration_limit(s.method);
    s.early_stop = sc.relax.early_stop;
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

fn row(sc: &Scene, p: &Packing, j: &Job, r: Response, seconds: f64) -> Row {
    Row {
        seed: p.meta.seed,
        f0: j.f0,
        f2: j.f2,
        theta0: j.theta0_deg,
        seconds,
        n: p.meta.n,
        dphi: p
            .meta
            .dphi_as(sc.packing.dphi_convention)
            .unwrap_or(f64::NAN),
        dphi_z: p.meta.dphi_from_z.unwrap_or(f64::NAN),
        r_in: j.r_in,
        ratio: j.ratio,
        kind: j.kind,
        converged: r.converged(),
        elastic: r.is_elastic(sc.relax.elastic_min_kept),
        response: r,
    }
}

fn failure(p: &Packing, j: &Job, error: String) -> FailedRelaxation {
    FailedRelaxation {
        seed: p.meta.seed,
        f0: j.f0,
        f2: j.f2,
        theta0: j.theta0_deg,
        r_in: j.r_in,
        error,
    }
}

/// Where the packing of `(n, dphi, seed)` of a scene is cached.
fn packing_dir(sc: &Scene, n: usize, dphi: f64, seed: u64, cache: &Path) -> PathBuf {
    let schedule = sc.packing.anneal.map_or(String::new(), |a| {
        format!("_c{}h{}k{}", a.cycles, a.hold_steps, a.cool_steps)
    });
    cache.join(format!(
        "{}_{}{schedule}_{}_n{n}_dphi{dphi}_seed{seed}",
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
    if let Some(a) = sc.packing.anneal {
        spec.anneal.cycles = a.cycles;
        spec.anneal.hold_steps = a.hold_steps;
        spec.anneal.cool_steps = a.cool_steps;
    }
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
/// usually the larger part. A group of `packings` ≥ 2 in which fewer than two packings could be
/// fitted alone has no estimate of that scatter, so its pooled coefficient is not reported
/// (`None`). A single packing keeps the regression's error.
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

/// Which response a fit reads.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shell {
    Boundary,
    Res,
}

/// `(P_b, S_b)` of a row at `shell`.
fn shell_stress(r: &Row, shell: Shell) -> Option<(f64, f64)> {
    match shell {
        Shell::Boundary => Some((r.response.stress.p_b, r.response.stress.s_b)),
        Shell::Res => Some((r.response.stress.p_b_res?, r.response.stress.s_b_res?)),
    }
}

/// Least squares of `y` on `x²` (and `x` when `odd`): `(linear term, quadratic term)`.
fn quadratic(x: &[f64], y: &[f64], odd: bool) -> Option<(Option<Estimate>, Estimate)> {
    let sq: Vec<f64> = x.iter().map(|v| v * v).collect();
    if odd {
        let f = least_squares(&[x.to_vec(), sq], y).ok()?;
        Some((
            Some(estimate(f.coef[0], f.stderr[0])),
            estimate(f.coef[1], f.stderr[1]),
        ))
    } else {
        let f = least_squares(&[sq], y).ok()?;
        Some((None, estimate(f.coef[0], f.stderr[0])))
    }
}

/// The paper's dipolar fit `P_b − P_l = α S_l²` on `(S_l, P_b − P_l)` pairs (`None` when
/// under-determined).
pub fn paper_alpha(s_l: &[f64], dp: &[f64]) -> Option<Estimate> {
    quadratic(s_l, dp, false).map(|x| x.1)
}

/// Eq. 2 on one set of rows, each coefficient from the rows of its kind.
fn coefficients(rows: &[&Row], odd: bool, shell: Shell) -> Coefficients {
    let data = |k: Kind, x: fn(&Row) -> f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut out = (Vec::new(), Vec::new(), Vec::new());
        for r in rows.iter().filter(|r| r.kind == k) {
            if let Some((p_b, s_b)) = shell_stress(r, shell) {
                out.0.push(x(r));
                out.1.push(p_b - r.response.stress.p_l);
                out.2.push(s_b);
            }
        }
        out
    };
    let (s_l, dp, s_b) = data(Kind::Dipolar, |r| r.response.stress.s_l);
    let (gamma, alpha) = quadratic(&s_l, &dp, odd).unzip();
    let b = least_squares(std::slice::from_ref(&s_l), &s_b)
        .ok()
        .map(|f| estimate(f.coef[0] - 1.0, f.stderr[0]));
    let (p_l, dp_iso, _) = data(Kind::Isotropic, |r| r.response.stress.p_l);
    let (c_iso, beta) = quadratic(&p_l, &dp_iso, odd).unzip();
    let (s_c, dp_c, _) = data(Kind::Combined, |r| r.response.stress.s_l);
    let alpha_combined = quadratic(&s_c, &dp_c, odd).map(|x| x.1);
    Coefficients {
        alpha,
        gamma: gamma.flatten(),
        b,
        beta,
        c_iso: c_iso.flatten(),
        alpha_combined,
    }
}

/// Pooled fits of `rows` with [`pooled_uncertainty`], and each of `seeds` fitted alone.
fn fits(rows: &[&Row], seeds: &std::collections::BTreeSet<u64>, odd: bool, shell: Shell) -> Fits {
    let regression = coefficients(rows, odd, shell);
    let per_packing: Vec<PackingFit> = seeds
        .iter()
        .map(|&seed| {
            let own: Vec<&Row> = rows.iter().copied().filter(|r| r.seed == seed).collect();
            PackingFit {
                seed,
                relaxations: own.len(),
                coefficients: coefficients(&own, odd, shell),
            }
        })
        .collect();
    let pooled = |e: Option<Estimate>, pick: fn(&Coefficients) -> Option<Estimate>| {
        let each: Vec<Estimate> = per_packing
            .iter()
            .filter_map(|p| pick(&p.coefficients))
            .collect();
        e.and_then(|e| pooled_uncertainty(e, &each, seeds.len()))
    };
    Fits {
        relaxations: rows.len(),
        coefficients: Coefficients {
            alpha: pooled(regression.alpha, |c| c.alpha),
            b: pooled(regression.b, |c| c.b),
            beta: pooled(regression.beta, |c| c.beta),
            alpha_combined: pooled(regression.alpha_combined, |c| c.alpha_combined),
            ..regression
        },
        regression,
        per_packing,
    }
}

/// The group of a row: N, the scene's Δφ nearest its measured Δφ, and the ring as the scene
/// gives it.
fn group_key(sc: &Scene, r: &Row) -> GroupKey {
    let dphi_target = sc
        .packing
        .dphi
        .iter()
        .cloned()
        .min_by(|a, b| (a - r.dphi).abs().total_cmp(&(b - r.dphi).abs()))
        .unwrap_or(r.dphi);
    GroupKey {
        n: r.n,
        dphi_target,
        ring: if sc.ring.ratio.is_empty() {
            r.r_in
        } else {
            r.ratio
        },
    }
}

impl GroupKey {
    fn same(&self, o: &GroupKey) -> bool {
        self.n == o.n
            && self.dphi_target == o.dphi_target
            && (self.ring - o.ring).abs() < 1e-9 * o.ring
    }
}

/// Fits of Eq. 2 per group, under every reading.
fn group_fits(sc: &Scene, rows: &[Row]) -> Result<Vec<GroupFit>> {
    let keys: Vec<GroupKey> = rows.iter().map(|r| group_key(sc, r)).collect();
    let mut groups: Vec<GroupKey> = Vec::new();
    for k in &keys {
        if !groups.iter().any(|g| g.same(k)) {
            groups.push(*k);
        }
    }
    let law = match sc.packing.law {
        crate::contact::Law::Hertz => PowerLaw::HERTZ,
        crate::contact::Law::Harmonic => PowerLaw::HARMONIC,
    };
    let mut out = Vec::new();
    for key in groups {
        let g: Vec<&Row> = rows
            .iter()
            .zip(&keys)
            .filter(|(_, k)| k.same(&key))
            .map(|(r, _)| r)
            .collect();
        let seeds: std::collections::BTreeSet<u64> = g.iter().map(|r| r.seed).collect();
        let converged: Vec<&Row> = g.iter().copied().filter(|r| r.converged).collect();
        let elastic: Vec<&Row> = g.iter().copied().filter(|r| r.elastic).collect();
        let paper = fits(&converged, &seeds, false, Shell::Boundary);
        let at_r_res = sc
            .ring
            .r_res_over_r_in
            .map(|_| fits(&converged, &seeds, false, Shell::Res));
        let s_l_half = match (paper.coefficients.alpha, paper.coefficients.b) {
            (Some(a), Some(b)) if a.value > 0.0 => Some((1.0 + b.value) / a.value),
            _ => None,
        };
        let mean = |f: fn(&Row) -> f64| g.iter().map(|r| f(r)).sum::<f64>() / g.len() as f64;
        let (dphi, dphi_z, ratio) = (mean(|r| r.dphi), mean(|r| r.dphi_z), mean(|r| r.ratio));
        let theory = |d: f64| {
            alpha(&law, d, ratio * ratio, PoissonMode::Exact)
                .ok()
                .map(|a| a.alpha)
        };
        out.push(GroupFit {
            key,
            dphi,
            dphi_z,
            r_in: mean(|r| r.r_in),
            ratio,
            packings: seeds.len(),
            relaxations: g.len(),
            converged: converged.len(),
            elastic: elastic.len(),
            odd_term: fits(&converged, &seeds, true, Shell::Boundary),
            elastic_subset: fits(&elastic, &seeds, false, Shell::Boundary),
            paper,
            at_r_res,
            s_l_half,
            alpha_theory: theory(dphi),
            alpha_theory_z: theory(dphi_z),
        });
    }
    Ok(out)
}

/// One row of `relaxations.csv`: the columns first, then the scene's context (serde
/// writes them in this order).
#[derive(Debug, Serialize)]
struct CsvRow {
    seed: u64,
    f0: f64,
    f2: f64,
    p_l: f64,
    s_l: f64,
    p_b: f64,
    s_b: f64,
    offdiag_ratio: f64,
    n_l: usize,
    z_cons: f64,
    iterations: usize,
    max_force: f64,
    seconds: f64,
    n: usize,
    dphi: f64,
    r_in: f64,
    ratio: f64,
    kind: Kind,
    kept_fraction: f64,
    termination: Termination,
    rotation: f64,
    elastic: bool,
    max_displacement: f64,
    displacement_kurtosis: f64,
    displacement_tails: Option<Tails>,
    ks_gaussian: Option<f64>,
    ks_laplace: Option<f64>,
    residual_displacement: Option<f64>,
    residual_p_b: Option<f64>,
    residual_s_b: Option<f64>,
    theta0: f64,
    dphi_z: f64,
    converged: bool,
    p_b_res: Option<f64>,
    s_b_res: Option<f64>,
}

/// `relaxations.csv`.
pub fn rows_csv(rows: &[Row]) -> Result<String> {
    let records: Vec<CsvRow> = rows
        .iter()
        .map(|r| {
            let q = &r.response;
            CsvRow {
                seed: r.seed,
                f0: r.f0,
                f2: r.f2,
                p_l: q.stress.p_l,
                s_l: q.stress.s_l,
                p_b: q.stress.p_b,
                s_b: q.stress.s_b,
                offdiag_ratio: q.stress.offdiag_ratio,
                n_l: q.stress.n_l,
                z_cons: q.displacement.z_cons,
                iterations: q.relaxation.iterations,
                max_force: q.relaxation.max_force,
                seconds: r.seconds,
                n: r.n,
                dphi: r.dphi,
                r_in: r.r_in,
                ratio: r.ratio,
                kind: r.kind,
                kept_fraction: q.displacement.kept_fraction,
                termination: q.relaxation.termination,
                rotation: q.displacement.rotation,
                elastic: r.elastic,
                max_displacement: q.displacement.max_displacement,
                displacement_kurtosis: q.displacement.displacement_kurtosis,
                displacement_tails: q.displacement.displacement_tails.map(|t| t.verdict),
                ks_gaussian: q.displacement.displacement_tails.map(|t| t.ks_gaussian),
                ks_laplace: q.displacement.displacement_tails.map(|t| t.ks_laplace),
                residual_displacement: q.unloading.residual_displacement,
                residual_p_b: q.unloading.residual_p_b,
                residual_s_b: q.unloading.residual_s_b,
                theta0: r.theta0,
                dphi_z: r.dphi_z,
                converged: r.converged,
                p_b_res: q.stress.p_b_res,
                s_b_res: q.stress.s_b_res,
            }
        })
        .collect();
    crate::io::csv_string(&records)
}

/// The paper's reading of `rows` (Eq. 2 as written on every row given): pooled over `seeds`
/// with [`pooled_uncertainty`], and each packing alone.
pub fn paper_fits(rows: &[&Row], seeds: &std::collections::BTreeSet<u64>) -> Fits {
    fits(rows, seeds, false, Shell::Boundary)
}

/// Where the relaxation seconds of a run went: over its distinct relaxations (one shared by
/// several scenes counted once), the seconds of those that count ([`Row::converged`]: they
/// enter the fits) and of those that do not, by [`Termination`].
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct RelaxationTime {
    /// Distinct relaxations.
    pub relaxations: usize,
    /// Their seconds (summed over relaxations run side by side: CPU seconds).
    pub seconds: f64,
    /// Relaxations that do not count and their seconds.
    pub not_counting: usize,
    pub not_counting_seconds: f64,
    /// `(termination, relaxations, seconds)`, by termination name; a converged relaxation
    /// whose ring flowed is listed as `converged` and counted as not counting.
    pub by_termination: Vec<(String, usize, f64)>,
}

impl RelaxationTime {
    /// Of `rows` (of one or several scenes): rows with the same packing, ring, amplitudes,
    /// orientation and seconds are one relaxation shared by several scenes.
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a Row>) -> RelaxationTime {
        let mut seen = std::collections::BTreeSet::new();
        let mut by: BTreeMap<&'static str, (usize, f64)> = BTreeMap::new();
        let mut t = RelaxationTime::default();
        for r in rows {
            let key = (
                r.seed,
                r.n,
                [r.r_in, r.f0, r.f2, r.theta0, r.seconds, r.dphi].map(f64::to_bits),
            );
            if !seen.insert(key) {
                continue;
            }
            t.relaxations += 1;
            t.seconds += r.seconds;
            if !r.converged {
                t.not_counting += 1;
                t.not_counting_seconds += r.seconds;
            }
            let e = by
                .entry(r.response.relaxation.termination.name())
                .or_default();
            e.0 += 1;
            e.1 += r.seconds;
        }
        t.by_termination = by
            .into_iter()
            .map(|(k, (n, s))| (k.to_string(), n, s))
            .collect();
        t
    }

    /// Fraction of the seconds spent on relaxations that do not count (0 without any).
    pub fn not_counting_fraction(&self) -> f64 {
        if self.seconds > 0.0 {
            self.not_counting_seconds / self.seconds
        } else {
            0.0
        }
    }
}

impl std::fmt::Display for RelaxationTime {
    /// One line: `relaxation time: 192 distinct, 799.0 s; 411.0 s (51.4 %) on 80 that do not
    /// count; by termination: converged 150 (500.0 s), ...`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "relaxation time: {} distinct, {:.1} s; {:.1} s ({:.1} %) on {} that do not count; by termination:",
            self.relaxations,
            self.seconds,
            self.not_counting_seconds,
            100.0 * self.not_counting_fraction(),
            self.not_counting
        )?;
        for (k, n, s) in &self.by_termination {
            write!(f, " {k} {n} ({s:.1} s)")?;
        }
        Ok(())
    }
}
