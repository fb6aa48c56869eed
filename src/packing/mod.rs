//! Packings: seeded initial states, the jamming-point search, the two generation protocols
//! (quench and thermal annealing), rattlers and the Δφ estimators.

pub mod anneal;
pub mod dphi;
pub mod generate;
pub mod initial;
pub mod jamming;
pub mod pressure;

/// Rattlers are a property of a contact network: see [`crate::observables::rattlers`].
pub use crate::observables::rattlers;
pub use generate::{
    compress, generate, generate_series, jammed_state, pressure_start, JammedState, Packing,
    PackingMeta, PackingSpec, Protocol, Target,
};
pub use jamming::{
    brackets, find_jamming_point, packing_fraction, set_packing_fraction, JammingPoint,
    JammingSearch,
};
