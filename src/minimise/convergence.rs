//! Convergence criteria shared by every relaxation method, and their typed ends.
//!
//! A state is relaxed when `max_i |F_i| < threshold`, the threshold being absolute or relative
//! to the mean disk–disk contact force of the current state (the default, 1e-9, is the
//! issue's: forces balanced to nine digits of a typical contact force, well below the forcing
//! amplitudes 1e-5–1e-3 of the paper's ring).

use super::system::Evaluation;
pub use super::termination::Termination;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// Force tolerance on `max_i |F_i|`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "lowercase")]
pub enum Tolerance {
    /// Relative to the mean contact force of the current state.
    Relative(f64),
    /// Absolute, in force units.
    Absolute(f64),
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance::Relative(1e-9)
    }
}

impl Tolerance {
    /// The force threshold for a state whose mean contact force is `mean_force`.
    pub fn threshold(self, mean_force: f64) -> f64 {
        match self {
            Tolerance::Relative(r) => r * mean_force,
            Tolerance::Absolute(a) => a,
        }
    }

    /// Checks that the value is finite and > 0 (error names `ftol`).
    pub fn validate(self) -> Result<()> {
        let v = match self {
            Tolerance::Relative(v) | Tolerance::Absolute(v) => v,
        };
        if !(v.is_finite() && v > 0.0) {
            return Err(IsojamError::invalid("ftol", v, "finite and > 0"));
        }
        Ok(())
    }
}

/// Default cadence of [`Criteria::check_every`].
pub const DEFAULT_CHECK_EVERY: usize = 100;

/// When a relaxation stops.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Criteria {
    /// Force tolerance.
    pub tolerance: Tolerance,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Stop as "unjammed" once the energy per disk falls below this (O'Hern et al. 2003 use
    /// 1e-16): the state has no load-bearing network and relaxing further is pointless.
    pub energy_floor: Option<f64>,
    /// Stagnated when neither the best `max|F|` nor the lowest energy has dropped by 0.1 % over
    /// this many iterations (a state that slowly unjams lowers its energy at a steady
    /// `max|F|`; a chattering one lowers neither).
    pub stagnation_window: usize,
    /// Diverged when `max|F|` exceeds this factor times its initial value (an unstable step
    /// grows exponentially and passes any such factor within a few dozen steps).
    pub divergence_factor: f64,
    /// Every this many iterations the relaxers ask the external force whether the relaxation
    /// can still count ([`super::ExternalForce::abandon`]; the ring forcing's early stop). 100
    /// keeps the check off the hot loop: it reads only the forced disks, once per 100 force
    /// evaluations of every disk.
    pub check_every: usize,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            tolerance: Tolerance::default(),
            max_iterations: 2_000_000,
            energy_floor: None,
            stagnation_window: 200_000,
            divergence_factor: 1e6,
            check_every: DEFAULT_CHECK_EVERY,
        }
    }
}

impl Criteria {
    /// Checks ranges.
    pub fn validate(&self) -> Result<()> {
        self.tolerance.validate()?;
        if self.max_iterations == 0 {
            return Err(IsojamError::invalid("max_iterations", 0, ">= 1"));
        }
        if self.stagnation_window == 0 {
            return Err(IsojamError::invalid("stagnation_window", 0, ">= 1"));
        }
        if self.check_every == 0 {
            return Err(IsojamError::invalid("check_every", 0, ">= 1"));
        }
        if self.divergence_factor.is_nan() || self.divergence_factor <= 1.0 {
            return Err(IsojamError::invalid(
                "divergence_factor",
                self.divergence_factor,
                "> 1",
            ));
        }
        Ok(())
    }
}

/// Which relaxer produced a [`Relaxation`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// FIRE 2.0 ([`super::Fire`]).
    Fire,
    /// Damped dynamics ([`super::DampedDynamics`]).
    Damped,
    /// The overdamped flow ([`super::Overdamped`]).
    Overdamped,
}

impl Algorithm {
    /// Name in reports: `fire`, `damped`, `overdamped`.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Fire => "fire",
            Algorithm::Damped => "damped",
            Algorithm::Overdamped => "overdamped",
        }
    }
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The outcome of one relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Relaxation {
    /// The relaxer that ran.
    pub method: Algorithm,
    /// Why it stopped.
    pub termination: Termination,
    /// Iterations done.
    pub iterations: usize,
    /// Final `max|F|`.
    pub max_force: f64,
    /// Final RMS force.
    pub rms_force: f64,
    /// Threshold in force at the end.
    pub threshold: f64,
    /// Final energy.
    pub energy: f64,
    /// Final mean contact force.
    pub mean_contact_force: f64,
}

impl Relaxation {
    /// `Ok` for a successful end, else a typed [`IsojamError::NotRelaxed`].
    pub fn into_result(self) -> Result<Relaxation> {
        if self.termination.is_success() {
            Ok(self)
        } else {
            Err(IsojamError::NotRelaxed {
                method: self.method.name(),
                reason: self.termination.name(),
                iterations: self.iterations,
                max_force: self.max_force,
                threshold: self.threshold,
            })
        }
    }
}

/// Observes a relaxation (progress bars, logs, trajectories) without living in the solver.
pub trait Observer {
    /// Called after every force evaluation of iteration `iter` with time step `dt`.
    fn observe(&mut self, _iter: usize, _eval: &Evaluation, _dt: f64) {}
}

impl Observer for () {}

/// Applies [`Criteria`] to successive evaluations.
#[derive(Debug, Clone)]
pub(crate) struct Monitor {
    criteria: Criteria,
    n: usize,
    initial: f64,
    best: f64,
    best_energy: f64,
    best_iter: usize,
}

impl Monitor {
    /// Evaluates the start state and checks it: the monitor and that evaluation, or the
    /// finished relaxation when the start state already ends it.
    pub(crate) fn start(
        method: Algorithm,
        criteria: Criteria,
        sys: &mut super::system::System,
        external: &mut dyn super::system::ExternalForce,
    ) -> std::result::Result<(Monitor, Evaluation), Relaxation> {
        let e = sys.evaluate(external);
        let mut monitor = Monitor::new(criteria, sys.disks.len(), &e);
        match monitor.check(0, &e) {
            Some(t) => Err(monitor.finish(method, t, 0, &e)),
            None => Ok((monitor, e)),
        }
    }

    pub(crate) fn new(criteria: Criteria, n: usize, first: &Evaluation) -> Self {
        Monitor {
            criteria,
            n: n.max(1),
            initial: first.max_force.max(f64::MIN_POSITIVE),
            best: first.max_force,
            best_energy: first.summary.energy,
            best_iter: 0,
        }
    }

    /// The end reached at iteration `iter`, if any.
    pub(crate) fn check(&mut self, iter: usize, e: &Evaluation) -> Option<Termination> {
        if !e.max_force.is_finite() || !e.summary.energy.is_finite() {
            return Some(Termination::NonFinite);
        }
        let threshold = self.threshold(e);
        if e.max_force < threshold {
            return Some(Termination::Converged);
        }
        if let Some(floor) = self.criteria.energy_floor {
            if e.summary.energy / (self.n as f64) < floor {
                return Some(Termination::EnergyFloor);
            }
        }
        if e.max_force > self.criteria.divergence_factor * self.initial {
            return Some(Termination::Diverged);
        }
        let better_force = e.max_force < 0.999 * self.best;
        let better_energy = e.summary.energy < self.best_energy - 1e-3 * self.best_energy.abs();
        if better_force || better_energy {
            self.best = self.best.min(e.max_force);
            self.best_energy = self.best_energy.min(e.summary.energy);
            self.best_iter = iter;
        } else if iter - self.best_iter > self.criteria.stagnation_window {
            return Some(Termination::Stagnated);
        }
        if iter >= self.criteria.max_iterations {
            return Some(Termination::MaxIterations);
        }
        None
    }

    /// The end reached after step `iter` of a relaxation: [`Monitor::check`]'s, else, every
    /// `check_every` iterations, the one `external` calls for at positions `pos`
    /// ([`super::system::ExternalForce::abandon`], the ring's early stop).
    pub(crate) fn check_step(
        &mut self,
        iter: usize,
        e: &Evaluation,
        external: &mut dyn super::system::ExternalForce,
        pos: &[crate::geometry::Vec2],
    ) -> Option<Termination> {
        self.check(iter, e).or_else(|| {
            iter.is_multiple_of(self.criteria.check_every)
                .then(|| external.abandon(pos))
                .flatten()
        })
    }

    pub(crate) fn threshold(&self, e: &Evaluation) -> f64 {
        self.criteria
            .tolerance
            .threshold(e.summary.mean_contact_force())
    }

    pub(crate) fn finish(
        &self,
        method: Algorithm,
        termination: Termination,
        iterations: usize,
        e: &Evaluation,
    ) -> Relaxation {
        Relaxation {
            method,
            termination,
            iterations,
            max_force: e.max_force,
            rms_force: e.rms_force,
            threshold: self.threshold(e),
            energy: e.summary.energy,
            mean_contact_force: e.summary.mean_contact_force(),
        }
    }
}
