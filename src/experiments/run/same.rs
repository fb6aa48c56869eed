//! When two end states of one relaxation are the same minimum: P_b and S_b within
//! [`SAME_RELATIVE`] relative or [`SAME_ABSOLUTE`] absolute (`crosscheck`'s classes between
//! engines, the path noise's `changed` between paths).

/// Relative agreement of P_b and S_b within which two end states are one minimum: 1e-3, far
/// above the engines' agreement in a shared minimum (≤ 4e-6 relative on reference set (c),
/// both stopping within 1e-9 of the mean contact force) and far below the differences of two
/// minima a rearrangement apart (2–100× in P_b, issue 34).
pub const SAME_RELATIVE: f64 = 1e-3;

/// Absolute agreement (k) within which a P_b or S_b near zero is the same: 1e-9, well below
/// the smallest responses the scenes fit (|f2| = 1e-5 gives |S_b| ~ 1e-5, |P_b| ~ 1e-7).
pub const SAME_ABSOLUTE: f64 = 1e-9;

/// Whether `a` and `b` agree within [`SAME_RELATIVE`] of the larger or [`SAME_ABSOLUTE`].
pub fn same_values(a: f64, b: f64) -> bool {
    (a - b).abs() <= (SAME_RELATIVE * a.abs().max(b.abs())).max(SAME_ABSOLUTE)
}
