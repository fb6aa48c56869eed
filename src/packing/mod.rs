//! Packings: seeded initial states, the jamming-point search, the two generation protocols
//! (quench and thermal annealing), rattlers, the Δφ estimators, the record of a packing and
//! its files.

pub mod anneal;
pub mod dphi;
pub mod files;
pub mod generate;
pub mod initial;
pub mod jamming;
pub mod pressure;
pub mod protocol;
pub mod record;

/// Rattlers are a property of a contact network: see [`crate::observables::rattlers`].
pub use crate::observables::rattlers;
pub use files::{disks_csv, read_disks_csv, read_packing, write_packing};
pub use generate::{
    compress, generate, generate_series, jammed_state, pressure_start, JammedState, PackingSpec,
    Protocol, Target,
};
pub use jamming::{
    brackets, find_jamming_point, packing_fraction, set_packing_fraction, JammingPoint,
    JammingSearch,
};
pub use record::{
    Cost, JammingReadings, Packing, PackingMeta, PackingState, Provenance, RecordSpec, Z_CONVENTION,
};
