//! The Hertz pair loop in AVX registers: four pairs per instruction (SSE2, the portable
//! build's width, holds two), for processors that have AVX2.
//!
//! It performs, lane by lane, exactly the IEEE operations of the portable loop
//! ([`super::assembly`]'s `pair_block` with [`super::Hertz`]) in the same order, so its bits are
//! the portable loop's: `dist = sqrt(dx² + dy²)`, `δ = max(r_i + r_j − dist, 0)`,
//! `F = sqrt(R_eff δ) δ`, `g = F/dist`, `U = (0.4 F) δ`, and the same per-lane sums. `vmaxpd`
//! returns its second operand, 0, when `r_i + r_j − dist` is NaN, as `f64::max` does.
//!
//! Register lanes hold the pairs of a block in the order (0, 2, 1, 3), which `vunpcklpd` /
//! `vunpckhpd` give when they turn (x, y) pairs into x and y rows; the sums are put back in
//! pair order at the end.

use super::lanes::{blocks, LaneSums, LANES};
use crate::geometry::{PairLayout, Vec2};
use std::arch::x86_64::*;

/// Sums in register order (0, 2, 1, 3).
struct Acc {
    energy: __m256d,
    count: __m256d,
    sum_f: __m256d,
    virial: __m256d,
}

/// Register lane of pair-order lane `l`.
const REG: [usize; LANES] = [0, 2, 1, 3];

/// Adds the Hertz forces of every pair of `layout` to `forces` and returns their per-lane
/// sums.
///
/// # Safety
/// The processor must have AVX2, and `layout.bound() <= pos.len()`, `layout.bound() <=
/// forces.len()` (every id indexes both).
#[target_feature(enable = "avx2")]
pub(super) unsafe fn hertz_pairs(
    pos: &[Vec2],
    layout: &PairLayout,
    forces: &mut [Vec2],
) -> LaneSums {
    let (full, last) = blocks(layout);
    let zero = _mm256_setzero_pd();
    let mut acc = Acc {
        energy: zero,
        count: zero,
        sum_f: zero,
        virial: zero,
    };
    let one = _mm256_set1_pd(1.0);
    for (ids, radii) in full {
        // SAFETY: forwarded from the caller
        unsafe { block(pos, forces, ids, radii, one, LANES, &mut acc) };
    }
    if let Some(((ids, radii), m)) = last {
        // padded lanes weigh 0
        let w = |l: usize| if l < m { 1.0 } else { 0.0 };
        let w = _mm256_setr_pd(w(0), w(2), w(1), w(3));
        // SAFETY: forwarded from the caller
        unsafe { block(pos, forces, &ids, &radii, w, m, &mut acc) };
    }
    let lanes = |v: __m256d| {
        let mut reg = [0.0; LANES];
        // SAFETY: `reg` holds four f64
        unsafe { _mm256_storeu_pd(reg.as_mut_ptr(), v) };
        std::array::from_fn(|l| reg[REG[l]])
    };
    LaneSums {
        energy: lanes(acc.energy),
        count: lanes(acc.count),
        sum_f: lanes(acc.sum_f),
        virial: lanes(acc.virial),
    }
}

/// One block of four pairs, the first `m` real, with weights `w` in register order.
///
/// # Safety
/// As [`hertz_pairs`].
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn block(
    pos: &[Vec2],
    forces: &mut [Vec2],
    ids: &[(u32, u32); LANES],
    radii: &[[f64; 2]; LANES],
    w: __m256d,
    m: usize,
    acc: &mut Acc,
) {
    // SAFETY: ids are below both lengths (the caller's contract); a Vec2 is two contiguous
    // f64 (x, y), and `radii` eight contiguous f64
    unsafe {
        let at = |i: u32| _mm_loadu_pd(pos.get_unchecked(i as usize).as_ptr());
        let d: [__m128d; LANES] = std::array::from_fn(|l| _mm_sub_pd(at(ids[l].1), at(ids[l].0)));
        let (d01, d23) = (_mm256_set_m128d(d[1], d[0]), _mm256_set_m128d(d[3], d[2]));
        let (dx, dy) = (_mm256_unpacklo_pd(d01, d23), _mm256_unpackhi_pd(d01, d23));
        let r = radii.as_ptr() as *const f64;
        let (r01, r23) = (_mm256_loadu_pd(r), _mm256_loadu_pd(r.add(4)));
        let (sr, re) = (_mm256_unpacklo_pd(r01, r23), _mm256_unpackhi_pd(r01, r23));

        let dist = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)));
        let delta = _mm256_max_pd(_mm256_sub_pd(sr, dist), _mm256_setzero_pd());
        let f = _mm256_mul_pd(_mm256_sqrt_pd(_mm256_mul_pd(re, delta)), delta);
        let g = _mm256_div_pd(f, dist);
        let u = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(0.4), f), delta);
        let wf = _mm256_mul_pd(w, f);
        acc.energy = _mm256_add_pd(acc.energy, _mm256_mul_pd(w, u));
        let touching = _mm256_cmp_pd::<_CMP_GT_OQ>(delta, _mm256_setzero_pd());
        acc.count = _mm256_add_pd(acc.count, _mm256_and_pd(touching, w));
        acc.sum_f = _mm256_add_pd(acc.sum_f, wf);
        acc.virial = _mm256_add_pd(acc.virial, _mm256_mul_pd(wf, dist));

        let (gx, gy) = (_mm256_mul_pd(dx, g), _mm256_mul_pd(dy, g));
        let (f01, f23) = (_mm256_unpacklo_pd(gx, gy), _mm256_unpackhi_pd(gx, gy));
        let fv = [
            _mm256_castpd256_pd128(f01),
            _mm256_extractf128_pd::<1>(f01),
            _mm256_castpd256_pd128(f23),
            _mm256_extractf128_pd::<1>(f23),
        ];
        for l in 0..m {
            let (i, j) = ids[l];
            let fj = forces.get_unchecked_mut(j as usize).as_mut_ptr();
            _mm_storeu_pd(fj, _mm_add_pd(_mm_loadu_pd(fj), fv[l]));
            let fi = forces.get_unchecked_mut(i as usize).as_mut_ptr();
            _mm_storeu_pd(fi, _mm_sub_pd(_mm_loadu_pd(fi), fv[l]));
        }
    }
}
