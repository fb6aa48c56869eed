//! The per-pair data a force evaluation reads, derived once from a candidate list and rebuilt
//! with it: each pair's disk ids, `r_i + r_j` and `R_eff = r_i r_j/(r_i + r_j)` (a division
//! per pair and step saved), as parallel arrays read front to back, and the bound of the ids
//! (checked once per evaluation instead of at every access).

use super::candidates::Candidates;
use super::Disks;

/// Arrays derived from a [`Candidates`] list and the disks' radii, in pair order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PairLayout {
    /// `(i, j)` of each pair (a copy of the candidates' pairs).
    ids: Vec<(u32, u32)>,
    /// `[r_i + r_j, R_eff]` of each pair.
    radii: Vec<[f64; 2]>,
    /// One more than the largest id in `ids` (0 when there are no pairs).
    bound: usize,
}

impl PairLayout {
    /// The layout of `near` for `disks`.
    pub fn new(near: &Candidates, disks: &Disks) -> Self {
        let mut layout = PairLayout::default();
        layout.rebuild(near, disks);
        layout
    }

    /// Rebuilds in place (keeps the allocations).
    pub fn rebuild(&mut self, near: &Candidates, disks: &Disks) {
        let r = &disks.radius;
        self.ids.clear();
        self.ids.extend_from_slice(&near.pairs);
        self.radii.clear();
        self.radii.extend(near.pairs.iter().map(|&(i, j)| {
            let (a, b) = (r[i as usize], r[j as usize]);
            [a + b, a * b / (a + b)]
        }));
        self.bound = near
            .pairs
            .iter()
            .map(|&(i, j)| i.max(j) as usize + 1)
            .max()
            .unwrap_or(0);
    }

    /// `(i, j)` of each pair, in pair order.
    pub fn ids(&self) -> &[(u32, u32)] {
        &self.ids
    }

    /// `[r_i + r_j, R_eff]` of each pair, in pair order.
    pub fn radii(&self) -> &[[f64; 2]] {
        &self.radii
    }

    /// One more than the largest disk id of any pair: every id indexes a slice at least this
    /// long.
    pub fn bound(&self) -> usize {
        self.bound
    }
}
