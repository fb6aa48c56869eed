//! Executing a plan's tasks: each distinct relaxation once, each quasistatic chain as one task,
//! side by side across the cores.

use super::super::engine::Engine;
use super::super::response::{respond_from, respond_sampled, Response, ResponseSpec};
use super::super::scene::Scene;
use super::lammps::{lammps_respond, start_threshold};
use super::plan::{Job, Plan, Task};
use crate::geometry::Vec2;
use crate::packing::Packing;
use crate::RecordedError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What one relaxation gave: its response, or why it could not be measured at all, and its
/// wall-clock seconds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Step {
    pub response: std::result::Result<Response, RecordedError>,
    pub seconds: f64,
}

/// A relaxation on another path from the same start: its membership frozen after `freeze`
/// force evaluations ([`respond_sampled`], the scene's `forcing.path_freezes`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathStep {
    pub freeze: usize,
    pub step: Step,
}

impl PathStep {
    /// The `path` of its row in `relaxations.csv`.
    pub fn name(&self) -> String {
        path_name(self.freeze)
    }
}

/// The `path` of a relaxation frozen after `freeze` evaluations: `frozen-at-2000`.
pub fn path_name(freeze: usize) -> String {
    format!("frozen-at-{freeze}")
}

/// What one task gave: a relaxation, the same with its path variants (those that follow
/// another path: [`PathStep`]), or the steps of a chain in order (a chain stops at its first
/// failure, or after two steps in a row that did not converge).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    Single(Box<Step>),
    Sampled(Box<Step>, Vec<PathStep>),
    Chain(Vec<Step>),
}

impl Outcome {
    /// The relaxation of a single task on the scene's own path (`None` for a chain).
    pub fn own(&self) -> Option<&Step> {
        match self {
            Outcome::Single(s) | Outcome::Sampled(s, _) => Some(s),
            Outcome::Chain(_) => None,
        }
    }

    /// The path variants of a single task that followed another path.
    pub fn paths(&self) -> &[PathStep] {
        match self {
            Outcome::Sampled(_, p) => p,
            _ => &[],
        }
    }
}

/// Runs `tasks` (indices of `plan.tasks`) on `packings` (indexed as `plan.packings`; every
/// packing of the tasks present), in parallel, each by its scene's engine
/// ([`crate::experiments::scene::RelaxTable::engine`]); `progress(done, total)` after each
/// relaxation.
pub fn execute(
    plan: &Plan,
    scenes: &[Scene],
    tasks: &[usize],
    packings: &[Option<Packing>],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<(usize, Outcome)> {
    execute_at(plan, scenes, tasks, packings, &|_| None, progress)
}

/// [`execute`], a single LAMMPS relaxation of task `t` stopping at the absolute threshold
/// `threshold(t)` when given (`crosscheck` passes the one isojam's relaxation of the same task
/// resolved to), else at the one its tolerance resolves to at the start state
/// ([`start_threshold`]). With LAMMPS on R > 1 ranks, R cores per relaxation: the tasks run
/// side by side on `cores / R` threads.
pub fn execute_at(
    plan: &Plan,
    scenes: &[Scene],
    tasks: &[usize],
    packings: &[Option<Packing>],
    threshold: &(dyn Fn(usize) -> Option<f64> + Sync),
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<(usize, Outcome)> {
    let ranks = tasks
        .iter()
        .map(|&t| match scenes[plan.tasks[t].scene()].relax.engine {
            Engine::Lammps { ranks } => ranks,
            Engine::Isojam => 1,
        })
        .max()
        .unwrap_or(1);
    // the tasks on the current thread pool
    let run = || {
        let total: usize = tasks.iter().map(|&t| plan.tasks[t].relaxations()).sum();
        let done = std::sync::atomic::AtomicUsize::new(0);
        let tick = || {
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                total,
            )
        };
        // one task per rayon leaf: a leaf runs its tasks one after another, so under rayon's
        // default split the last leaf keeps one core busy while the others wait
        tasks
            .par_iter()
            .with_max_len(1)
            .map(|&t| {
                let task = &plan.tasks[t];
                let p = packings[task.packing()]
                    .as_ref()
                    .expect("the packings of the executed tasks are given");
                let outcome = match task {
                    Task::Single { scene, job } => {
                        let sc = &scenes[*scene];
                        let outcome = if sampled(sc) {
                            let (step, paths) = single_sampled(sc, p, job);
                            Outcome::Sampled(Box::new(step), paths)
                        } else {
                            Outcome::Single(Box::new(single(sc, p, job, threshold(t))))
                        };
                        tick();
                        outcome
                    }
                    Task::Chain { scene, jobs } => {
                        Outcome::Chain(ramp(&scenes[*scene], jobs, p, &tick))
                    }
                };
                (t, outcome)
            })
            .collect()
    };
    if ranks == 1 {
        return run();
    }
    let threads = (rayon::current_num_threads() / ranks).max(1);
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(run),
        // no pool of fewer threads: the relaxations run on the cores as usual
        Err(_) => run(),
    }
}

/// One relaxation of `spec` on `p` from positions `start` by scene `sc`'s engine (a LAMMPS
/// one to the absolute `threshold` when given): the response and the end positions.
fn relax(
    sc: &Scene,
    p: &Packing,
    start: &[Vec2],
    spec: &ResponseSpec,
    threshold: Option<f64>,
) -> crate::Result<(Response, Vec<Vec2>)> {
    match sc.relax.engine {
        Engine::Isojam => respond_from(p, start, spec).map(|(r, st)| (r, st.system.disks.pos)),
        Engine::Lammps { ranks } => {
            let threshold = threshold.unwrap_or_else(|| start_threshold(p, start, spec));
            lammps_respond(p, start, spec, threshold, ranks)
        }
    }
}

/// One relaxation from the packing's own state.
fn single(sc: &Scene, p: &Packing, job: &Job, threshold: Option<f64>) -> Step {
    let t0 = std::time::Instant::now();
    let response = relax(sc, p, &p.disks.pos, &job.spec(sc, p), threshold)
        .map(|(r, _)| r)
        .map_err(|e| RecordedError::from(&e));
    Step {
        response,
        seconds: t0.elapsed().as_secs_f64(),
    }
}

/// Whether the single relaxations of `sc` sample path variants: it names freeze counts and
/// isojam relaxes it (a LAMMPS deck keeps one path).
fn sampled(sc: &Scene) -> bool {
    !sc.forcing.path_freezes.is_empty() && sc.relax.engine == Engine::Isojam
}

/// One relaxation from the packing's own state with its path variants
/// ([`respond_sampled`]): a variant's seconds are its own, from its snapshot on.
fn single_sampled(sc: &Scene, p: &Packing, job: &Job) -> (Step, Vec<PathStep>) {
    let t0 = std::time::Instant::now();
    match respond_sampled(p, &job.spec(sc, p), &sc.forcing.path_freezes) {
        Ok((own, paths)) => {
            let variants: Vec<PathStep> = paths
                .into_iter()
                .map(|v| PathStep {
                    freeze: v.freeze,
                    step: Step {
                        response: v.response.map_err(|e| RecordedError::from(&e)),
                        seconds: v.seconds,
                    },
                })
                .collect();
            let seconds =
                t0.elapsed().as_secs_f64() - variants.iter().map(|v| v.step.seconds).sum::<f64>();
            (
                Step {
                    response: Ok(own),
                    seconds,
                },
                variants,
            )
        }
        Err(e) => (
            Step {
                response: Err(RecordedError::from(&e)),
                seconds: t0.elapsed().as_secs_f64(),
            },
            Vec::new(),
        ),
    }
}

/// One quasistatic ramp: the dipolar amplitudes of `chain` in order on one packing and ring,
/// each relaxation from the last state (converged or not: the ramp is one trajectory), with
/// the scene's early stop ([`crate::experiments::response::ResponseSpec::early_stop`]). A step ended early starts the next
/// from its unrelaxed state; that changes no step that counts as long as no step counts after
/// one that does not (in the default audit none did: every ramp's counting steps come first,
/// then one or two that do not and the ramp's end; claims.csv compared with `--no-early-stop`).
fn ramp(sc: &Scene, chain: &[Job], p: &Packing, tick: &(dyn Fn() + Sync)) -> Vec<Step> {
    let mut state: Vec<Vec2> = p.disks.pos.clone();
    let mut steps: Vec<Step> = Vec::new();
    for (k, j) in chain.iter().enumerate() {
        // two steps in a row without a converged state: the ramp has left the regime where
        // its states mean anything (no claim rests on an unrelaxed state), stop it
        let unconverged = |s: &Step| !matches!(&s.response, Ok(r) if sc.relax.count.counts(r));
        if steps.len() >= 2 && steps[steps.len() - 2..].iter().all(unconverged) {
            (k..chain.len()).for_each(|_| tick());
            break;
        }
        let t0 = std::time::Instant::now();
        let spec = j.spec(sc, p);
        let got = relax(sc, p, &state, &spec, None);
        tick();
        let seconds = t0.elapsed().as_secs_f64();
        match got {
            Ok((r, end)) => {
                state = end;
                steps.push(Step {
                    response: Ok(r),
                    seconds,
                });
            }
            Err(e) => {
                steps.push(Step {
                    response: Err(RecordedError::from(&e)),
                    seconds,
                });
                break;
            }
        }
    }
    steps
}
