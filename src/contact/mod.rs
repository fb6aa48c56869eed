//! Contact mechanics: force laws (a small scalar trait) and the loop that sums them.

pub mod assembly;
pub mod law;

pub use assembly::{Contact, ForceField, ForceSummary, WALL};
pub use law::{ContactLaw, Harmonic, Hertz, Law};
