//! Langevin dynamics for thermal annealing (Appendix A: "let the packing relax by thermal
//! annealing", after Schreck et al., PRE 2011): velocity Verlet with drag `−γ v` and white
//! noise of variance `2 γ T/dt` per component, at a temperature that follows a schedule.

use super::damped::{verlet_step, DampedParams, Noise, VerletState};
use super::system::{Evaluation, ExternalForce, System};
use crate::Result;
use rand_chacha::ChaCha8Rng;

/// Langevin parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LangevinParams {
    /// Time step and drag.
    pub dynamics: DampedParams,
    /// Steps at constant temperature.
    pub hold_steps: usize,
    /// Steps of linear cooling to zero temperature after the hold.
    pub cool_steps: usize,
}

/// A Langevin integrator with an explicit, seeded random source.
#[derive(Debug, Clone)]
pub struct Langevin {
    params: LangevinParams,
}

impl Langevin {
    /// Builds the integrator, validating its parameters.
    pub fn new(params: LangevinParams) -> Result<Self> {
        params.dynamics.validate()?;
        Ok(Langevin { params })
    }

    /// Holds `sys` at temperature `temperature` (energy units), then cools it linearly to zero.
    /// Returns the evaluation of the final positions.
    pub fn anneal(
        &self,
        sys: &mut System,
        external: &mut dyn ExternalForce,
        temperature: f64,
        rng: &mut ChaCha8Rng,
    ) -> Evaluation {
        let p = &self.params;
        let mut state = VerletState::at_rest(sys.disks.len());
        let mut e = sys.evaluate(external);
        let total = p.hold_steps + p.cool_steps;
        for step in 0..total {
            let t = if step < p.hold_steps {
                temperature
            } else {
                temperature * (1.0 - (step - p.hold_steps + 1) as f64 / p.cool_steps as f64)
            };
            e = verlet_step(
                sys,
                external,
                &mut state,
                &p.dynamics,
                Some(Noise {
                    temperature: t.max(0.0),
                    rng,
                }),
            );
        }
        e
    }
}
