//! Relaxation: the system the integrators move, convergence criteria with typed ends, FIRE 2.0
//! and damped dynamics (both on forces only: the ring forcing has no potential), and Langevin
//! dynamics for thermal annealing.

pub mod convergence;
pub mod damped;
pub mod fire;
pub mod langevin;
pub mod system;

pub use convergence::{Criteria, Observer, Relaxation, Termination, Tolerance};
pub use damped::{DampedDynamics, DampedParams};
pub use fire::{Fire, FireParams};
pub use langevin::{Langevin, LangevinParams};
pub use system::{Evaluation, ExternalForce, NoExternal, System};
