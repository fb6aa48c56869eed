//! isojam: a validation and reproduction harness for "Stress Isotropization in Weakly Jammed
//! Granular Packings" (Benoist, Bouzid, Lenz).
//!
//! Layers, each knowing only those below it:
//! [`geometry`] → [`contact`] → [`observables`] (pure functions of a state's contacts) →
//! [`minimise`] → [`packing`] → [`forcing`] → [`experiments`] → [`audit`]; beside them
//! [`theory`] (continuum α, Hébraud–Lequeux), [`decks`] (other engines' inputs and outputs),
//! [`interchange`] (packing files in and out, on top of [`decks`]) and [`provenance`] (where each
//! file of `reference/` came from). Units: see [`units`].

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

pub use error::{IsojamError, Result};

/// Version string written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
