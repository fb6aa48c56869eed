//! Comparing isojam's contacts with an engine's.

use crate::contact::WALL;
use crate::packing::Packing;
use serde::Serialize;
use std::collections::BTreeMap;

/// One disk–disk contact as another engine reports it (0-based ids).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EngineContact {
    pub i: usize,
    pub j: usize,
    pub dist: f64,
    pub force: f64,
}

/// How two contact lists agree.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactComparison {
    pub isojam: usize,
    pub engine: usize,
    pub common: usize,
    /// Largest `|F_isojam − F_engine| / F_isojam` over common contacts.
    pub max_relative_error: f64,
    /// Largest `|ℓ_isojam − ℓ_engine|` (centre distance).
    pub max_distance_error: f64,
}

/// Compares the disk–disk contacts of `packing` computed by isojam with `engine`'s.
pub fn compare_contacts(packing: &Packing, engine: &[EngineContact]) -> ContactComparison {
    let ours: BTreeMap<(usize, usize), (f64, f64)> = packing
        .contacts()
        .into_iter()
        .filter(|c| c.j != WALL)
        .map(|c| {
            let j = c.j as usize;
            let dist = packing.disks.radius[c.i] + packing.disks.radius[j] - c.overlap;
            ((c.i.min(j), c.i.max(j)), (c.force, dist))
        })
        .collect();
    let (mut common, mut rel, mut dd) = (0, 0.0f64, 0.0f64);
    for e in engine {
        if let Some(&(f, d)) = ours.get(&(e.i.min(e.j), e.i.max(e.j))) {
            common += 1;
            rel = rel.max((f - e.force).abs() / f);
            dd = dd.max((d - e.dist).abs());
        }
    }
    ContactComparison {
        isojam: ours.len(),
        engine: engine.len(),
        common,
        max_relative_error: rel,
        max_distance_error: dd,
    }
}
