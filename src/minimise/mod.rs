//! Relaxation: the system the integrators move, convergence criteria with typed ends, FIRE 2.0,
//! damped dynamics and the overdamped flow (all on forces only: the ring forcing has no
//! potential), and Langevin dynamics for thermal annealing.

pub mod convergence;
pub mod damped;
pub mod fire;
pub mod langevin;
pub mod overdamped;
pub mod system;
pub mod termination;

pub use convergence::{Algorithm, Criteria, Observer, Relaxation, Termination, Tolerance};
pub use damped::{DampedDynamics, DampedParams};
pub use fire::{Fire, FireParams};
pub use langevin::{Langevin, LangevinParams};
pub use overdamped::{Overdamped, OverdampedParams, OverdampedStats};
pub use system::{Evaluation, ExternalForce, NoExternal, System};

/// A method that moves a system to force balance under external forces: FIRE, damped
/// dynamics and the overdamped flow. It always returns the state reached, with a typed [`Termination`] saying how it
/// ended ([`Relaxation::into_result`] turns a failed end into an error).
pub trait Relaxer {
    /// Relaxes `sys` from rest under `external`, reporting each step to `observer`.
    fn relax(
        &self,
        sys: &mut System,
        external: &mut dyn ExternalForce,
        observer: &mut dyn Observer,
    ) -> Relaxation;
}
