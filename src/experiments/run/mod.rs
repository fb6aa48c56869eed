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

mod cache;
mod execute;
mod fit;
mod lammps;
mod plan;
mod rows;
mod same;

pub use cache::{first_packing, make_packings, packing_dirs, prepare_packings, PackingKey, Source};
pub use execute::{execute, execute_at, Outcome, Step};
pub use fit::{
    group_fits, group_fits_sampled, paper_alpha, paper_b, paper_fits, pooled_uncertainty,
    Coefficients, Estimate, Fits, GroupFit, GroupKey, PackingFit, PathNoise, PathSigma, SigmaSplit,
};
pub use lammps::{lammps_respond, start_threshold, termination_of};
pub use plan::{response_spec, rings, Job, Placed, Plan, Ring, ScenePlan, Task};
pub use rows::{outcome_row, path_row, rows_csv, RelaxationTime};
pub use same::{same_values, SAME_ABSOLUTE, SAME_RELATIVE};

use super::engine::Engine;
use super::response::Response;
use super::scene::Scene;
use crate::packing::Packing;
use crate::units::Degrees;
use crate::{IsojamError, Result};
use serde::Serialize;
use std::path::Path;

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
    /// Dipole orientation θ0 (`response.theta0` is the same angle in radians).
    pub theta0: Degrees,
    pub seconds: f64,
    pub n: usize,
    /// Δφ of the packing under the scene's convention (the paper's: from P_init).
    pub dphi: f64,
    /// Δφ of the packing from its contact number, the paper's second relation.
    pub dphi_z: f64,
    pub r_in: f64,
    pub ratio: f64,
    /// The ring as the scene gives it (what groups the row: [`GroupKey::ring`]).
    #[serde(skip)]
    pub ring: Ring,
    pub kind: Kind,
    /// Ended with balanced forces and the ring intact ([`Response::converged`]; the paper's
    /// reading: it enters the fits).
    pub converged: bool,
    /// Passes the elastic rule ([`Response::is_elastic`]).
    pub elastic: bool,
    /// What the relaxation measured.
    pub response: Response,
    /// The engine that relaxed it (the scene's, [`crate::experiments::scene::RelaxTable::engine`]).
    pub engine: Engine,
    /// The relaxation path it followed: [`DEFAULT_PATH`] (the scene's own path) or a path
    /// variant's name ([`execute::path_name`], `forcing.path_freezes`).
    pub path: String,
}

/// The `path` of a relaxation on the scene's own path.
pub const DEFAULT_PATH: &str = "default";

/// A relaxation that could not be measured at all (diverged, non-finite, unloading failed):
/// it enters no fit and is counted in the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedRelaxation {
    pub seed: u64,
    pub f0: f64,
    pub f2: f64,
    pub theta0: Degrees,
    pub r_in: f64,
    pub error: crate::RecordedError,
}

/// The result of a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneResult {
    pub scene: String,
    pub quick: bool,
    pub rows: Vec<Row>,
    pub failed: Vec<FailedRelaxation>,
    /// The same relaxations on the scene's path variants (`forcing.path_freezes`), only those
    /// that followed another path; `rows` are on the scene's own path.
    pub path_rows: Vec<Row>,
    pub fits: Vec<GroupFit>,
    /// Seconds of the relaxations this scene asked for (shared ones counted in each).
    pub seconds: f64,
    /// Sum of the generation seconds of the scene's packings, as recorded when each was
    /// generated (also when it was read back from the cache).
    pub packing_seconds: f64,
}

impl SceneResult {
    /// Every relaxation it ran: the scene's own path, then its path variants
    /// (`relaxations.csv`'s rows, told apart by `path`).
    pub fn all_rows(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().chain(&self.path_rows)
    }

    /// This result with `more` (the same scene on further packings) joined in: rows and
    /// failures after this one's, fits refitted on all rows with `sc` (the scene on every
    /// packing of both), seconds summed. Joined in seed order, the rows, and so the fits, are
    /// those of one run on all the packings.
    pub fn joined(self, more: SceneResult, sc: &Scene) -> Result<SceneResult> {
        let mut rows = self.rows;
        rows.extend(more.rows);
        let mut path_rows = self.path_rows;
        path_rows.extend(more.path_rows);
        let mut failed = self.failed;
        failed.extend(more.failed);
        Ok(SceneResult {
            fits: fit::group_fits_sampled(sc, &rows, &path_rows)?,
            rows,
            path_rows,
            failed,
            seconds: self.seconds + more.seconds,
            packing_seconds: self.packing_seconds + more.packing_seconds,
            ..self
        })
    }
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
    let plan = Plan::of(scenes, cache);
    let all: Vec<usize> = (0..plan.packings.len()).collect();
    let packings = Packings::made(cache::make_packings(scenes, &plan.packings, &all));
    // a scene whose packings share a seed fails (in `assemble`) before any of its relaxations
    let refused: Vec<bool> = plan
        .scenes
        .iter()
        .zip(scenes)
        .map(|(s, sc)| {
            s.as_ref().is_ok_and(|share| {
                distinct_seeds(sc, share, &plan.packings, &packings.have).is_err()
            })
        })
        .collect();
    let tasks: Vec<usize> = (0..plan.tasks.len())
        .filter(|&t| packings.have[plan.tasks[t].packing()].is_some())
        .filter(|&t| !refused[plan.tasks[t].scene()])
        .collect();
    let outcomes = execute(&plan, scenes, &tasks, &packings.have, progress);
    assemble(plan, scenes, packings, outcomes)
}

/// The packings of a plan as a batch has them: each one there, or why not.
pub struct Packings {
    /// Indexed as [`Plan::packings`]; `None` where the packing is not had.
    pub have: Vec<Option<Packing>>,
    /// Why a packing is not had (the first scene asking gets the error itself).
    why: Vec<Option<(String, Option<IsojamError>)>>,
}

impl Packings {
    /// From what [`make_packings`] gave.
    pub fn made(made: Vec<Option<Result<Packing>>>) -> Packings {
        let mut out = Packings {
            have: Vec::new(),
            why: Vec::new(),
        };
        for p in made {
            match p {
                Some(Ok(p)) => {
                    out.have.push(Some(p));
                    out.why.push(None);
                }
                Some(Err(e)) => {
                    out.have.push(None);
                    out.why.push(Some((e.to_string(), Some(e))));
                }
                None => {
                    out.have.push(None);
                    out.why.push(None);
                }
            }
        }
        out
    }

    /// The packings that could not be made, with their folder and why.
    pub fn failures<'a>(&'a self, plan: &'a Plan) -> impl Iterator<Item = (&'a Path, &'a str)> {
        self.why
            .iter()
            .zip(&plan.packings)
            .filter_map(|(w, k)| w.as_ref().map(|(why, _)| (k.dir.as_path(), why.as_str())))
    }

    /// Packings read back (a merge of shards): `have` indexed as the plan's packings.
    pub fn read(have: Vec<Option<Packing>>) -> Packings {
        let why = have.iter().map(|_| None).collect();
        Packings { have, why }
    }

    /// The error of scene-facing packing `k` (at `dir`) that is not had.
    fn error(&mut self, k: usize, dir: &Path) -> IsojamError {
        match self.why.get_mut(k).and_then(|w| w.as_mut()) {
            Some((_, first @ Some(_))) => first.take().expect("checked"),
            Some((why, None)) => IsojamError::PackingUnavailable {
                dir: dir.to_path_buf(),
                why: why.clone(),
            },
            None => IsojamError::PackingUnavailable {
                dir: dir.to_path_buf(),
                why: "not in any shard given".into(),
            },
        }
    }
}

/// Refuses a scene on its own packing folders (`packing.folders`; its `share` of a plan whose
/// packings are `keys`, had as `have`) two of whose packings of one N have the same seed (e.g.
/// imported without `--seed`): the fits of a group tell its packings apart by seed. A scene
/// that makes its packings has distinct seeds by its table; packings not had are not looked at.
pub fn distinct_seeds(
    sc: &Scene,
    share: &ScenePlan,
    keys: &[PackingKey],
    have: &[Option<Packing>],
) -> Result<()> {
    if sc.packing.folders.is_empty() {
        return Ok(());
    }
    let mut seen: std::collections::BTreeMap<(usize, u64), &Path> =
        std::collections::BTreeMap::new();
    for &k in &share.packings {
        let (dir, Some(p)) = (keys[k].dir.as_path(), &have[k]) else {
            continue;
        };
        let seed = p.meta.spec.seed;
        match seen.insert((p.meta.spec.n, seed), dir) {
            Some(other) if other != dir => {
                return Err(IsojamError::invalid(
                    "packing.folders",
                    format!("{} and {} (both seed {seed})", other.display(), dir.display()),
                    "packings of distinct seeds: the fits tell packings apart by seed (give each its own, e.g. `isojam import --seed`)",
                ))
            }
            _ => {}
        }
    }
    Ok(())
}

/// Each scene's result from the outcomes of the plan's tasks: its rows in its own order, its
/// failures and its fits. A scene whose packings are not all had, or some of whose tasks have
/// no outcome (a shard missing from a merge), fails alone.
pub fn assemble(
    plan: Plan,
    scenes: &[Scene],
    mut packings: Packings,
    outcomes: Vec<(usize, Outcome)>,
) -> Vec<Result<SceneResult>> {
    let mut by_task: Vec<Option<Outcome>> = vec![None; plan.tasks.len()];
    for (t, o) in outcomes {
        by_task[t] = Some(o);
    }
    let keys = &plan.packings;
    let tasks = &plan.tasks;
    plan.scenes
        .into_iter()
        .zip(scenes)
        .map(|(share, sc)| {
            let share = share?;
            if let Some(&k) = share.packings.iter().find(|&&k| packings.have[k].is_none()) {
                return Err(packings.error(k, &keys[k].dir));
            }
            distinct_seeds(sc, &share, keys, &packings.have)?;
            let have = &packings.have;
            let p = |k: usize| have[k].as_ref().expect("checked above");
            let mut rows = Vec::new();
            let mut path_rows = Vec::new();
            let mut failed = Vec::new();
            let mut missing = 0;
            let mut file = |job: &Job, step: &Step| match outcome_row(sc, p(job.packing), job, step)
            {
                Ok(r) => rows.push(r),
                Err(f) => failed.push(f),
            };
            for (job, t) in &share.jobs {
                match by_task[*t].as_ref().and_then(Outcome::own) {
                    Some(step) => file(job, step),
                    None => missing += 1,
                }
            }
            for &t in &share.chains {
                match (&tasks[t], &by_task[t]) {
                    (Task::Chain { jobs, .. }, Some(Outcome::Chain(steps))) => {
                        jobs.iter().zip(steps).for_each(|(j, s)| file(j, s))
                    }
                    _ => missing += 1,
                }
            }
            for (job, t) in &share.jobs {
                for v in by_task[*t].iter().flat_map(Outcome::paths) {
                    match path_row(sc, p(job.packing), job, v) {
                        Ok(r) => path_rows.push(r),
                        Err(f) => failed.push(f),
                    }
                }
            }
            if missing > 0 {
                return Err(IsojamError::MissingOutcomes {
                    scene: sc.name.clone(),
                    missing,
                });
            }
            let fits = fit::group_fits_sampled(sc, &rows, &path_rows)?;
            let seconds = rows
                .iter()
                .chain(&path_rows)
                .map(|r| r.seconds)
                .sum::<f64>();
            let mut seen = std::collections::BTreeSet::new();
            let packing_seconds = share
                .packings
                .iter()
                .filter(|k| seen.insert(**k))
                .map(|&k| p(k).meta.cost.seconds)
                .sum();
            Ok(SceneResult {
                scene: sc.name.clone(),
                quick: false,
                rows,
                failed,
                path_rows,
                fits,
                seconds,
                packing_seconds,
            })
        })
        .collect()
}
