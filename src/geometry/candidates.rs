//! The candidate contacts a neighbour search lists ([`Candidates`]), read by the pair layout
//! ([`super::layout`]) and the contact loops.

/// Candidate contacts: disk pairs and disks that may touch the wall.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Candidates {
    /// Pairs `(i, j)` with `i < j`.
    pub pairs: Vec<(u32, u32)>,
    /// Disks that may touch the wall, by id.
    pub wall: Vec<u32>,
}
