//! Observables: pure functions of a state (contacts, stresses, network statistics).

pub mod network;
pub mod rattlers;
pub mod ring_response;
pub mod ring_stress;
pub mod rotation;
pub mod stress;

pub use network::{conserved_contacts, load_bearing, NetworkStats};
pub use rattlers::rattlers;
pub use stress::{per_disk_stress, pressure, wall_pressure, WallTerm};
