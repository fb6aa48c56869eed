//! Packings in and out of other programs: LAMMPS data files and dumps become packing folders
//! ([`import`]), a packing becomes a LAMMPS dump or an extended-XYZ file with its per-disk
//! observables ([`export`]) for OVITO, LAMMPS `read_dump` or a script.
//!
//! Floats are written in Rust's shortest round-trip form and read with Rust's parser, so an
//! export read back by [`import`] gives the same disks bit for bit.

pub mod export;
pub mod import;

pub use export::{export, ExportFormat, PerDisk};
pub use import::{import, ImportSource, ImportSpec};

pub use crate::decks::lammps::{packing_tag, PACKING_TAG};
