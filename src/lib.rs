//! isojam: a validation and reproduction harness for "Stress Isotropization in Weakly Jammed
//! Granular Packings" (Benoist, Bouzid, Lenz).
//!
//! Layers, each knowing only those below it:
//! [`geometry`] → [`contact`] → [`minimise`] → [`packing`] → [`observables`];
//! beside them [`theory`] (continuum α, Hébraud–Lequeux). Units: see [`units`].

pub mod audit;
pub mod contact;
pub mod decks;
pub mod error;
pub mod experiments;
pub mod forcing;
pub mod geometry;
pub mod io;
pub mod minimise;
pub mod observables;
pub mod packing;
pub mod theory;
pub mod units;

pub use error::{IsojamError, Result};

/// Version string written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
