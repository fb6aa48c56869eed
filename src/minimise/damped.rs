//! Damped molecular dynamics: velocity Verlet with a viscous drag `−γ v` (LAMMPS
//! `fix nve` + `fix viscous γ`, the drag evaluated with the half-step velocity as LAMMPS does),
//! stopped by the same criteria as FIRE on the conservative plus external force (not the drag).

use super::convergence::{Algorithm, Criteria, Monitor, Observer, Relaxation};
use super::system::{Evaluation, ExternalForce, System};
use super::Relaxer;
use crate::geometry::Vec2;
use crate::{IsojamError, Result};
use rand::Rng;
use rand_distr::StandardNormal;
use serde::Serialize;

/// Damped-dynamics parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DampedParams {
    /// Time step (units of `sqrt(m/k)`); 0.1, well inside the stability limit `2/ω_max`
    /// of weakly compressed Hertz contacts.
    pub dt: f64,
    /// Drag coefficient γ (force per velocity); 0.2 is near critical damping `2 m ω` of a
    /// typical contact at Δφ ≈ 0.01–0.03.
    pub gamma: f64,
}

impl Default for DampedParams {
    fn default() -> Self {
        DampedParams {
            dt: 0.1,
            gamma: 0.2,
        }
    }
}

impl DampedParams {
    /// Checks ranges.
    pub fn validate(&self) -> Result<()> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(IsojamError::invalid("dt", self.dt, "finite and > 0"));
        }
        if !(self.gamma.is_finite() && self.gamma >= 0.0) {
            return Err(IsojamError::invalid("gamma", self.gamma, "finite and >= 0"));
        }
        Ok(())
    }
}

/// Thermal noise of a Langevin step: temperature and the random source.
pub(crate) struct Noise<'a, R: Rng> {
    pub temperature: f64,
    pub rng: &'a mut R,
}

/// Velocities and the last non-conservative force (drag, noise) of a damped or Langevin run.
///
/// LAMMPS adds `fix viscous`/`fix langevin` forces to the force array in `post_force`, so
/// both half-kicks of the next velocity-Verlet step see them; keeping them here reproduces
/// that (regression: LIGGGHTS's `nve/sphere` + `viscous` drifted from isojam by 4e-5 D in 10
/// steps while the first half-kick left the drag out).
pub(crate) struct VerletState {
    pub v: Vec<Vec2>,
    extra: Vec<Vec2>,
}

impl VerletState {
    /// At rest: no drag yet.
    pub fn at_rest(n: usize) -> Self {
        VerletState {
            v: vec![Vec2::zeros(); n],
            extra: vec![Vec2::zeros(); n],
        }
    }
}

/// One velocity-Verlet step with drag (and optional Langevin noise of variance
/// `2 γ T / dt` per component), as LAMMPS `fix nve` + `fix viscous` (or `fix langevin`):
/// half-kick with the total force of the last step, drift, new conservative forces, drag and
/// noise from the half-step velocity, half-kick. `sys.forces` must hold the conservative
/// forces of the current positions; returns the evaluation at the new positions.
#[allow(clippy::needless_range_loop)] // parallel arrays: v, extra, positions, forces, masses
pub(crate) fn verlet_step<R: Rng>(
    sys: &mut System,
    external: &mut dyn ExternalForce,
    state: &mut VerletState,
    p: &DampedParams,
    noise: Option<Noise<'_, R>>,
) -> Evaluation {
    let dt = p.dt;
    let VerletState { v, extra } = state;
    for i in 0..v.len() {
        v[i] += (sys.forces[i] + extra[i]) * (0.5 * dt / sys.disks.mass[i]);
        sys.disks.pos[i] += v[i] * dt;
    }
    let e = sys.evaluate(external);
    let mut noise = noise.map(|n| ((2.0 * p.gamma * n.temperature / dt).sqrt(), n.rng));
    for i in 0..v.len() {
        extra[i] = -v[i] * p.gamma;
        if let Some((amp, rng)) = noise.as_mut() {
            let xi = Vec2::new(rng.sample(StandardNormal), rng.sample(StandardNormal));
            extra[i] += xi * *amp;
        }
        v[i] += (sys.forces[i] + extra[i]) * (0.5 * dt / sys.disks.mass[i]);
    }
    e
}

/// A validated damped-dynamics relaxer.
#[derive(Debug, Clone, Copy)]
pub struct DampedDynamics {
    params: DampedParams,
    criteria: Criteria,
}

impl DampedDynamics {
    /// Builds the relaxer, validating parameters and criteria.
    pub fn new(params: DampedParams, criteria: Criteria) -> Result<Self> {
        params.validate()?;
        criteria.validate()?;
        Ok(DampedDynamics { params, criteria })
    }
}

impl Relaxer for DampedDynamics {
    /// Relaxes `sys` from rest under `external` forces.
    fn relax(
        &self,
        sys: &mut System,
        external: &mut dyn ExternalForce,
        observer: &mut dyn Observer,
    ) -> Relaxation {
        let mut state = VerletState::at_rest(sys.disks.len());
        let (mut monitor, _) = match Monitor::start(Algorithm::Damped, self.criteria, sys, external)
        {
            Ok(started) => started,
            Err(done) => return done,
        };
        for iter in 1.. {
            let e = verlet_step::<rand_chacha::ChaCha8Rng>(
                sys,
                external,
                &mut state,
                &self.params,
                None,
            );
            observer.observe(iter, &e, self.params.dt);
            if let Some(t) = monitor.check_step(iter, &e, external, &sys.disks.pos) {
                return monitor.finish(Algorithm::Damped, t, iter, &e);
            }
        }
        unreachable!("the iteration limit ends the loop")
    }
}
