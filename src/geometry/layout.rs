//! The per-pair constants a force evaluation reads, derived once from a candidate list and
//! rebuilt with it: each pair's `r_i + r_j` and `R_eff = r_i r_j/(r_i + r_j)` (a division per
//! pair and step saved).

use super::{Candidates, Disks};

/// Arrays derived from a [`Candidates`] list and the disks' radii.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PairLayout {
    /// `(r_i + r_j, R_eff)` of each pair, in pair order.
    radii: Vec<(f64, f64)>,
}

impl PairLayout {
    /// The layout of `near` for `disks`.
    pub fn new(near: &Candidates, disks: &Disks) -> Self {
        let mut layout = PairLayout::default();
        layout.rebuild(near, disks);
        layout
    }

    /// Rebuilds in place (keeps the allocation).
    pub fn rebuild(&mut self, near: &Candidates, disks: &Disks) {
        let r = &disks.radius;
        self.radii.clear();
        self.radii.extend(near.pairs.iter().map(|&(i, j)| {
            let (a, b) = (r[i as usize], r[j as usize]);
            (a + b, a * b / (a + b))
        }));
    }

    /// `(r_i + r_j, R_eff)` of each pair, in pair order.
    pub fn radii(&self) -> &[(f64, f64)] {
        &self.radii
    }
}
