//! The plan of a batch: the scenes' packings and the distinct relaxations they ask for, known
//! before any packing is made, so that a shard of the batch ([`Plan::shard`]) makes only the
//! packings its own relaxations need.

use super::super::engine::Engine;
use super::super::response::ResponseSpec;
use super::super::scene::Scene;
use super::cache::{scene_keys, PackingKey};
use super::Kind;
pub use crate::forcing::Ring;
use crate::minimise::Tolerance;
use crate::packing::Packing;
use crate::units::Degrees;
use crate::IsojamError;
use std::collections::BTreeMap;
use std::path::Path;

/// The scene's rings, in its order.
pub fn rings(sc: &Scene) -> Vec<Ring> {
    if sc.ring.ratio.is_empty() {
        sc.ring.r_in.iter().map(|&r| Ring::RIn(r)).collect()
    } else {
        sc.ring.ratio.iter().map(|&q| Ring::Ratio(q)).collect()
    }
}

/// One relaxation a scene asks for, before its packing is known: the packing (an index of
/// [`Plan::packings`]), the ring as the scene gives it, and the amplitudes in the scene's units
/// (per unit of the packing's pressure when `forcing.per_pressure`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Job {
    pub packing: usize,
    pub ring: Ring,
    pub kind: Kind,
    pub f0: f64,
    pub f2: f64,
    /// Dipole orientation θ0, as scenes give it.
    pub theta0: Degrees,
}

/// A job on its packing: the ring radius, the ratio and the amplitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    pub r_in: f64,
    pub ratio: f64,
    pub f0: f64,
    pub f2: f64,
}

impl Job {
    /// The job on packing `p` of scene `sc`.
    pub fn place(&self, sc: &Scene, p: &Packing) -> Placed {
        let unit = if sc.forcing.per_pressure {
            p.meta.state.pressure
        } else {
            1.0
        };
        let (r_in, ratio) = self.ring.on(p.arena.r_out());
        Placed {
            r_in,
            ratio,
            f0: unit * self.f0,
            f2: unit * self.f2,
        }
    }

    /// The response spec of the job on packing `p` of scene `sc`.
    pub fn spec(&self, sc: &Scene, p: &Packing) -> ResponseSpec {
        let at = self.place(sc, p);
        ResponseSpec {
            theta0: self.theta0.to_radians(),
            ..response_spec(sc, p.meta.spec.law, at.r_in, at.f0, at.f2)
        }
    }
}

/// The response spec of one relaxation of `sc` on a packing of `law`: ring, amplitudes,
/// second shell, edge rule, relative tolerance, method, unloading, the law's FIRE step (its
/// cap `dt_max` at `relax.fire_tmax` times it when set) and the early stop.
pub fn response_spec(
    sc: &Scene,
    law: crate::contact::Law,
    r_in: f64,
    f0: f64,
    f2: f64,
) -> ResponseSpec {
    let mut s = ResponseSpec::new(law, r_in, f0, f2);
    s.r_res = sc.ring.r_res_over_r_in.map(|q| q * r_in);
    s.edge = sc.forcing.edge;
    s.ftol = Tolerance::Relative(sc.relax.ftol);
    s.method = sc.relax.method;
    s.unload = sc.relax.unload;
    s.max_iterations = sc.relax.iteration_limit(s.method);
    s.early_stop = sc.relax.early_stop && sc.relax.count.allows_early_stop();
    if let Some(tmax) = sc.relax.fire_tmax {
        s.fire.dt_max = tmax * s.fire.dt;
    }
    s
}

/// What makes two jobs one relaxation: the same packing, the same relaxation settings (an index
/// of the plan's distinct settings: the spec of the scene without its ring, amplitudes and
/// second shell), the same engine and the same ring, units and amplitudes. The second shell is a measurement,
/// not a different relaxation: jobs that differ only in it run once, measured at every shell
/// asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
struct RelaxationKey {
    packing: usize,
    settings: usize,
    engine: Engine,
    by_ratio: bool,
    per_pressure: bool,
    /// Bits of the ring's number, f0, f2 and θ0.
    numbers: [u64; 4],
}

/// One task of a batch: a distinct relaxation (run with the spec of `scene`, the asker whose
/// spec measures every shell asked for), or a whole quasistatic chain of one scene on one
/// packing and ring.
#[derive(Debug, Clone, PartialEq)]
pub enum Task {
    Single { scene: usize, job: Job },
    Chain { scene: usize, jobs: Vec<Job> },
}

impl Task {
    /// The scene whose settings the task runs with.
    pub fn scene(&self) -> usize {
        match self {
            Task::Single { scene, .. } | Task::Chain { scene, .. } => *scene,
        }
    }

    /// The packing the task runs on.
    pub fn packing(&self) -> usize {
        match self {
            Task::Single { job, .. } => job.packing,
            Task::Chain { jobs, .. } => jobs[0].packing,
        }
    }

    /// Relaxations in the task.
    pub fn relaxations(&self) -> usize {
        match self {
            Task::Single { .. } => 1,
            Task::Chain { jobs, .. } => jobs.len(),
        }
    }
}

/// A scene's share of the plan: its packings and which task measures each of its jobs (its
/// chains for a quasistatic ramp, whose jobs are the chain's own).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenePlan {
    pub packings: Vec<usize>,
    pub jobs: Vec<(Job, usize)>,
    pub chains: Vec<usize>,
}

/// The plan of a batch of scenes (already variants).
#[derive(Debug)]
pub struct Plan {
    /// Every distinct packing, in the order scenes first ask for them.
    pub packings: Vec<PackingKey>,
    /// Every distinct relaxation, in execution order: the chains first, then the strongest
    /// forcing first (they take longest).
    pub tasks: Vec<Task>,
    /// Per scene, its share (or why the scene cannot run).
    pub scenes: Vec<std::result::Result<ScenePlan, IsojamError>>,
}

impl Plan {
    /// The plan of `scenes` with packings cached under `cache`. A scene that fails validation
    /// has no share; the others plan as usual.
    pub fn of(scenes: &[Scene], cache: &Path) -> Plan {
        let mut plan = Plan {
            packings: Vec::new(),
            tasks: Vec::new(),
            scenes: Vec::new(),
        };
        let mut settings: Vec<ResponseSpec> = Vec::new();
        let mut index: BTreeMap<RelaxationKey, usize> = BTreeMap::new();
        let mut chains: Vec<Task> = Vec::new();
        for (i, sc) in scenes.iter().enumerate() {
            let share = sc.validate().map(|()| {
                let packings = plan.packings_of(i, sc, cache);
                let setting = scene_settings(sc);
                let s = match settings.iter().position(|s| *s == setting) {
                    Some(s) => s,
                    None => {
                        settings.push(setting);
                        settings.len() - 1
                    }
                };
                let mut share = ScenePlan {
                    packings: packings.clone(),
                    jobs: Vec::new(),
                    chains: Vec::new(),
                };
                for job in jobs_of(sc, &packings) {
                    if sc.forcing.ramp {
                        match chains.last_mut() {
                            Some(Task::Chain { scene, jobs })
                                if *scene == i
                                    && jobs[0].packing == job.packing
                                    && jobs[0].ring == job.ring =>
                            {
                                jobs.push(job)
                            }
                            _ => {
                                share.chains.push(chains.len());
                                chains.push(Task::Chain {
                                    scene: i,
                                    jobs: vec![job],
                                })
                            }
                        }
                        continue;
                    }
                    let key = RelaxationKey {
                        packing: job.packing,
                        settings: s,
                        engine: sc.relax.engine,
                        by_ratio: matches!(job.ring, Ring::Ratio(_)),
                        per_pressure: sc.forcing.per_pressure,
                        numbers: [job.ring.given(), job.f0, job.f2, job.theta0.0].map(f64::to_bits),
                    };
                    let k = *index.entry(key).or_insert_with(|| {
                        plan.tasks.push(Task::Single { scene: i, job });
                        plan.tasks.len() - 1
                    });
                    if let Task::Single { scene, .. } = &mut plan.tasks[k] {
                        if sc.ring.r_res_over_r_in.is_some() {
                            *scene = i;
                        }
                    }
                    share.jobs.push((job, k));
                }
                share
            });
            plan.scenes.push(share);
        }
        plan.order(chains);
        plan
    }

    /// Registers the packings of scene `i` and returns their indices.
    fn packings_of(&mut self, i: usize, sc: &Scene, cache: &Path) -> Vec<usize> {
        scene_keys(i, sc, cache)
            .into_iter()
            .map(
                |key| match self.packings.iter().position(|k| k.dir == key.dir) {
                    Some(k) => k,
                    None => {
                        self.packings.push(key);
                        self.packings.len() - 1
                    }
                },
            )
            .collect()
    }

    /// Puts the chains first and the single relaxations strongest first, renumbering every
    /// scene's references to its tasks.
    fn order(&mut self, chains: Vec<Task>) {
        let size = |t: &Task| match t {
            Task::Single { job, .. } => job.f0.abs() + job.f2.abs(),
            Task::Chain { .. } => f64::INFINITY,
        };
        let mut order: Vec<usize> = (0..self.tasks.len()).collect();
        order.sort_by(|&a, &b| size(&self.tasks[b]).total_cmp(&size(&self.tasks[a])));
        let mut new_index = vec![0; self.tasks.len()];
        for (new, &old) in order.iter().enumerate() {
            new_index[old] = chains.len() + new;
        }
        let singles = std::mem::take(&mut self.tasks);
        let mut slots: Vec<Option<Task>> = singles.into_iter().map(Some).collect();
        self.tasks = chains;
        self.tasks
            .extend(order.iter().filter_map(|&old| slots[old].take()));
        for share in self.scenes.iter_mut().flatten() {
            for (_, k) in &mut share.jobs {
                *k = new_index[*k];
            }
        }
    }

    /// The tasks of shard `k` of `n` (1-based `k`): every n-th task of the execution order from
    /// the k-th, so that each shard gets a like share of the long and the short ones.
    pub fn shard(&self, k: usize, n: usize) -> Vec<usize> {
        (0..self.tasks.len()).filter(|i| i % n == k - 1).collect()
    }

    /// The packings `tasks` run on, in the plan's order.
    pub fn packings_for(&self, tasks: &[usize]) -> Vec<usize> {
        let set: std::collections::BTreeSet<usize> =
            tasks.iter().map(|&t| self.tasks[t].packing()).collect();
        set.into_iter().collect()
    }
}

/// The relaxation settings of a scene: its spec without ring, amplitudes and second shell.
fn scene_settings(sc: &Scene) -> ResponseSpec {
    ResponseSpec {
        r_res: None,
        ..response_spec(sc, sc.packing.law, 0.0, 0.0, 0.0)
    }
}

/// The relaxations a scene asks for on its packings `ks`, in the scene's order: per packing,
/// ring and sign, the dipolar and combined amplitudes at every orientation, then the isotropic
/// ones.
fn jobs_of(sc: &Scene, ks: &[usize]) -> Vec<Job> {
    let signs: &[f64] = if sc.forcing.positive_only {
        &[1.0]
    } else {
        &[1.0, -1.0]
    };
    let mut jobs = Vec::new();
    for &packing in ks {
        for ring in rings(sc) {
            for &s in signs {
                let mut push = |kind, f0: f64, f2: f64, theta0: Degrees| {
                    jobs.push(Job {
                        packing,
                        ring,
                        kind,
                        f0,
                        f2,
                        theta0,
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
                    push(Kind::Isotropic, s * a, 0.0, Degrees(0.0));
                }
            }
        }
    }
    jobs
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenes() -> Vec<Scene> {
        ["fig3b", "s4-s6", "s9"]
            .iter()
            .map(|n| Scene::load(n).unwrap().variant(true))
            .collect()
    }

    #[test]
    fn shards_partition_the_tasks() {
        let plan = Plan::of(&scenes(), Path::new("cache"));
        assert!(plan.tasks.len() > 10);
        for n in 1..=5 {
            let mut all: Vec<usize> = (1..=n).flat_map(|k| plan.shard(k, n)).collect();
            all.sort_unstable();
            assert_eq!(all, (0..plan.tasks.len()).collect::<Vec<_>>(), "{n} shards");
            for k in 1..=n {
                let tasks = plan.shard(k, n);
                let packings = plan.packings_for(&tasks);
                assert!(tasks
                    .iter()
                    .all(|&t| packings.contains(&plan.tasks[t].packing())));
            }
        }
    }

    #[test]
    fn a_relaxation_two_scenes_ask_for_is_one_task() {
        let once = Plan::of(&scenes()[..1], Path::new("cache"));
        let twice = Plan::of(
            &[scenes()[0].clone(), scenes()[0].clone()],
            Path::new("cache"),
        );
        assert_eq!(once.tasks.len(), twice.tasks.len());
        let (a, b) = match (&twice.scenes[0], &twice.scenes[1]) {
            (Ok(a), Ok(b)) => (a, b),
            _ => panic!("both scenes plan"),
        };
        assert_eq!(a.jobs, b.jobs);
    }

    /// `relax.fire_tmax` sets FIRE's cap to that multiple of the law's initial step in the
    /// spec a relaxation runs with; absent, the spec keeps the law's defaults.
    #[test]
    fn fire_tmax_reaches_the_spec() {
        use crate::contact::Law;
        use crate::minimise::FireParams;
        let mut sc = scenes()[0].clone();
        for law in [Law::Hertz, Law::Harmonic] {
            assert_eq!(
                response_spec(&sc, law, 5.0, 0.0, 1e-4).fire,
                FireParams::for_law(law)
            );
        }
        sc.relax.fire_tmax = Some(2.5);
        sc.validate().unwrap();
        for law in [Law::Hertz, Law::Harmonic] {
            let fire = response_spec(&sc, law, 5.0, 0.0, 1e-4).fire;
            let dt = FireParams::default_dt(law);
            assert_eq!((fire.dt, fire.dt_max), (dt, 2.5 * dt));
            assert_eq!(
                FireParams {
                    dt_max: 10.0 * dt,
                    ..fire
                },
                FireParams::for_law(law)
            );
        }
    }

    #[test]
    fn chains_come_first_and_singles_strongest_first() {
        let plan = Plan::of(&scenes(), Path::new("cache"));
        let chains = plan
            .tasks
            .iter()
            .take_while(|t| matches!(t, Task::Chain { .. }))
            .count();
        assert!(chains > 0);
        let sizes: Vec<f64> = plan.tasks[chains..]
            .iter()
            .map(|t| match t {
                Task::Single { job, .. } => job.f0.abs() + job.f2.abs(),
                Task::Chain { .. } => panic!("a chain after the singles"),
            })
            .collect();
        assert!(sizes.windows(2).all(|w| w[0] >= w[1]));
    }
}
