//! The pair loop's lanes: pairs taken `LANES` at a time from the layout ([`blocks`]) and the
//! per-lane sums they add into ([`LaneSums`]), shared by the portable loop
//! ([`super::assembly`]) and the AVX one ([`super::avx`]).

use crate::geometry::PairLayout;

/// Lanes of the pair loop: four pairs at a time, so that the square roots and divisions of
/// independent pairs overlap (and vectorise).
pub(super) const LANES: usize = 4;

/// Per-lane sums of the pair loop: lane `l` sums the pairs `k ≡ l (mod LANES)` in pair order,
/// and the lanes are added in lane order at the end (a fixed order, hence fixed bits).
#[derive(Default)]
pub(super) struct LaneSums {
    pub(super) energy: [f64; LANES],
    pub(super) count: [f64; LANES],
    pub(super) sum_f: [f64; LANES],
    pub(super) virial: [f64; LANES],
}

/// The ids and `[r_i + r_j, R_eff]` of `LANES` pairs.
pub(super) type Block = ([(u32, u32); LANES], [[f64; 2]; LANES]);

/// A full block, borrowed from the layout.
pub(super) type BlockRef<'a> = (&'a [(u32, u32); LANES], &'a [[f64; 2]; LANES]);

/// The pairs of `layout` as full blocks, and the short last block if any, padded with copies
/// of its first pair, with its number of real pairs.
pub(super) fn blocks(
    layout: &PairLayout,
) -> (impl Iterator<Item = BlockRef<'_>>, Option<(Block, usize)>) {
    let (ids, ids_rest) = layout.ids().as_chunks::<LANES>();
    let (radii, radii_rest) = layout.radii().as_chunks::<LANES>();
    let m = ids_rest.len();
    let pad = |l: usize| if l < m { l } else { 0 };
    let last = (m > 0).then(|| {
        let block = (
            std::array::from_fn(|l| ids_rest[pad(l)]),
            std::array::from_fn(|l| radii_rest[pad(l)]),
        );
        (block, m)
    });
    (ids.iter().zip(radii), last)
}
