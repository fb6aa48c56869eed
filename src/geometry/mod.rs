//! Geometry: disks, the circular arena and the neighbour search.

pub mod arena;
pub mod candidates;
pub mod disks;
pub mod layout;
pub mod neighbours;

pub use arena::{Arena, WallCurvature};
pub use candidates::Candidates;
pub use disks::{Disks, Vec2};
pub use layout::PairLayout;
pub use neighbours::{brute_force_candidates, brute_force_pairs, VerletList};
