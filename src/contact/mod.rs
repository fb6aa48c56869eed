//! Contact mechanics: force laws (a small scalar trait) and the loop that sums them.

pub mod assembly;
#[cfg(target_arch = "x86_64")]
mod avx;
pub mod law;

pub use assembly::{Contact, ForceField, ForceSummary, WALL};
pub use law::{ContactLaw, Harmonic, Hertz, Law};
