//! The start states a crosscheck's engines share and each engine's relaxations of them
//! ([`Starts`], [`Relaxed`]); the folder's face pairs and classifies them (`Starts::pairs`), so
//! this file names nothing of the face.

use crate::experiments::run::{
    assemble, distinct_seeds, execute_at, make_packings, Outcome, Packings, Plan, ScenePlan,
    SceneResult, Step,
};
use crate::experiments::scene::Scene;
use crate::packing::Packing;
use crate::{IsojamError, Result};
use std::path::{Path, PathBuf};

/// The start states the engines of a crosscheck share: the plan of isojam's scene (every
/// engine's scene relaxes the same tasks: they differ only in how they relax) and its packings.
pub struct Starts {
    pub(super) plan: Plan,
    pub(super) share: ScenePlan,
    pub(super) have: Vec<Option<Packing>>,
    cache: PathBuf,
    quick: bool,
}

/// One engine's relaxations of the shared start states: the outcomes, each task's step, and the
/// CPU seconds of the process while they ran ([`process_cpu_seconds`]).
pub struct Relaxed {
    pub(super) outcomes: Vec<(usize, Outcome)>,
    pub(super) steps: Vec<Option<Step>>,
    pub cpu_seconds: Option<f64>,
}

impl Relaxed {
    /// The absolute force threshold task `t`'s relaxation resolved its tolerance to, when it
    /// was measured (what the LAMMPS side of a crosscheck stops at).
    pub fn threshold(&self, t: usize) -> Option<f64> {
        self.steps[t]
            .as_ref()
            .and_then(|s| s.response.as_ref().ok())
            .map(|r| r.relaxation.threshold)
    }
}

impl Starts {
    /// The start states of `isojam` (a scene already its variant; packings under `cache`, made
    /// when missing); a quasistatic ramp is refused.
    pub fn of(isojam: &Scene, quick: bool, cache: &Path) -> Result<Starts> {
        if isojam.forcing.ramp {
            return Err(IsojamError::invalid(
                "forcing.ramp",
                true,
                "false for crosscheck (a ramp's steps start from each engine's own previous state, so the pairs would not share a start state)",
            ));
        }
        let plan = Plan::of(std::slice::from_ref(isojam), cache);
        let share = match &plan.scenes[0] {
            Ok(s) => s.clone(),
            Err(e) => {
                return Err(IsojamError::Scene {
                    scene: isojam.name.clone(),
                    key: None,
                    message: e.to_string(),
                })
            }
        };
        let all: Vec<usize> = (0..plan.packings.len()).collect();
        let packings = Packings::made(make_packings(
            std::slice::from_ref(isojam),
            &plan.packings,
            &all,
        ));
        if let Some((dir, why)) = packings.failures(&plan).next() {
            return Err(IsojamError::PackingUnavailable {
                dir: dir.to_path_buf(),
                why: why.to_string(),
            });
        }
        distinct_seeds(isojam, &share, &plan.packings, &packings.have)?;
        Ok(Starts {
            have: packings.have,
            plan,
            share,
            cache: cache.to_path_buf(),
            quick,
        })
    }

    /// The relaxations of every start state (the plan's distinct ones).
    pub fn relaxations(&self) -> usize {
        self.plan.tasks.iter().map(|t| t.relaxations()).sum()
    }

    /// The contact law of the start states (the first packing's; a scene has one law).
    pub fn law(&self) -> crate::contact::Law {
        self.have
            .iter()
            .flatten()
            .next()
            .map_or(crate::contact::Law::Hertz, |p| p.meta.spec.law)
    }

    /// Every relaxation of the start states by scene `sc` (a LAMMPS one of task `t` stopping at
    /// `threshold(t)` when given), with `progress(done, total)`.
    pub fn relax(
        &self,
        sc: &Scene,
        threshold: &(dyn Fn(usize) -> Option<f64> + Sync),
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Relaxed {
        let tasks: Vec<usize> = (0..self.plan.tasks.len()).collect();
        let cpu0 = process_cpu_seconds();
        let scenes = std::slice::from_ref(sc);
        let outcomes = execute_at(&self.plan, scenes, &tasks, &self.have, threshold, progress);
        let cpu_seconds = cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
        let mut steps: Vec<Option<Step>> = vec![None; self.plan.tasks.len()];
        for (t, o) in &outcomes {
            if let Outcome::Single(s) = o {
                steps[*t] = Some((**s).clone());
            }
        }
        Relaxed {
            outcomes,
            steps,
            cpu_seconds,
        }
    }

    /// Scene `sc`'s run of the start states from its relaxations: rows, failures and fits.
    pub fn result(&self, sc: &Scene, r: Relaxed) -> Result<SceneResult> {
        let mut out = assemble(
            Plan::of(std::slice::from_ref(sc), &self.cache),
            std::slice::from_ref(sc),
            Packings::read(self.have.clone()),
            r.outcomes,
        )
        .remove(0)?;
        out.quick = self.quick;
        Ok(out)
    }
}

/// CPU seconds used so far by this process: its threads and its waited-for children
/// (`utime + stime + cutime + cstime` of `/proc/self/stat`, in the kernel's clock ticks of
/// 1/100 s, `USER_HZ` on Linux); `None` where there is no such file.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // the fields after the command name (which may hold spaces) in parentheses; utime is the
    // 14th field of the line, the 12th after the name
    let rest = &stat[stat.rfind(')')? + 1..];
    let ticks: Option<Vec<f64>> = rest
        .split_whitespace()
        .skip(11)
        .take(4)
        .map(|f| f.parse().ok())
        .collect();
    let ticks = ticks.filter(|t| t.len() == 4)?;
    Some(ticks.iter().sum::<f64>() / 100.0)
}
