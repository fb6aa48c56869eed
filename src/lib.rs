//! isojam: a validation and reproduction harness for "Stress Isotropization in Weakly Jammed
//! Granular Packings" (Benoist, Bouzid, Lenz).
//!
//! Layers, bottom up. A module imports only from layers below its own, never from its own
//! layer's other modules or from above (`tests/layers.rs` reads this list and checks every
//! `crate::` path of `src/`):
//!
//! 0. [`units`] (see there for the units), [`error`]
//! 1. [`io`] (atomic writes, folder locks, CSV and checksums: no format of its own)
//! 2. [`geometry`], [`provenance`] (where each file of `reference/` came from)
//! 3. [`contact`]
//! 4. [`observables`] (pure functions of a state's contacts), [`theory`] (continuum α,
//!    Hébraud–Lequeux)
//! 5. [`minimise`]
//! 6. [`packing`] (generation, the record and the files of a packing)
//! 7. [`forcing`] (the ring forcing and the spec of a ring response)
//! 8. [`decks`] (other engines' inputs and outputs)
//! 9. [`interchange`] (packing files in and out, on top of [`decks`])
//! 10. [`experiments`]
//! 11. [`audit`]

pub mod audit;
pub mod contact;
pub mod decks;
pub mod error;
pub mod experiments;
pub mod forcing;
pub mod geometry;
pub mod interchange;
pub mod io;
pub mod minimise;
pub mod observables;
pub mod packing;
pub mod provenance;
pub mod theory;
pub mod units;

pub use error::{ErrorKind, IsojamError, RecordedError, Result};

/// Version string written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
