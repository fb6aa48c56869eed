//! Hébraud–Lequeux model with drift b (main text Eq. 6; supplement "Mean-field elasto-plastic
//! model"):
//!
//! ∂ₜP = −(μγ̇ − b aΓ) ∂_σP + aΓ ∂²_σP − ν(σ)P + Γ δ(σ),  ν(σ) = τ⁻¹ H(|σ| − σc),
//! Γ = ∫ ν(σ) P dσ.
//!
//! Units as in the supplement: μ = 1, σc = 1, τ = 1, so the shear rate enters only as μγ̇ (the
//! functions take it as `gdot`).
//!
//! * [`closed_form`] — the stationary solution, the self-consistency a(x, y), a_c(b), ψ(a),
//!   σ_Y(ψ), χ(ψ), χ̃(b), and the branches of Γ(a, b, γ̇).
//! * [`time_solver`] — an independent finite-volume integration of Eq. 6 to steady state.
//! * [`flow`] — flow curves ⟨σ⟩(γ̇) and Herschel–Bulkley exponents.

pub mod closed_form;
pub mod flow;
pub mod time_solver;

use super::{check_closed_lo, Result, TheoryError};

/// Smallest allowed a (below it the jammed-branch y ≈ ψ(a) ≈ 1/a becomes huge and the closed
/// form loses its meaning for any practical shear rate).
pub const A_MIN: f64 = 1e-3;
/// Largest allowed a.
pub const A_MAX: f64 = 1e3;
/// Largest allowed drift b.
pub const B_MAX: f64 = 100.0;
/// Largest allowed μγ̇.
pub const GDOT_MAX: f64 = 1e4;

/// Validates (a, b, μγ̇): a ∈ [10⁻³, 10³], b ∈ [0, 100], μγ̇ ∈ [0, 10⁴].
pub fn check_params(a: f64, b: f64, gdot: f64) -> Result<()> {
    if !(a.is_finite() && (A_MIN..=A_MAX).contains(&a)) {
        return Err(TheoryError::invalid(
            "a",
            a,
            format!("finite and in [{A_MIN}, {A_MAX}]"),
        ));
    }
    check_b(b)?;
    if !(gdot.is_finite() && (0.0..=GDOT_MAX).contains(&gdot)) {
        return Err(TheoryError::invalid(
            "gdot",
            gdot,
            format!("finite and in [0, {GDOT_MAX}]"),
        ));
    }
    Ok(())
}

/// Validates b ∈ [0, 100].
pub fn check_b(b: f64) -> Result<f64> {
    if b > B_MAX {
        return Err(TheoryError::invalid(
            "b",
            b,
            format!("finite and in [0, {B_MAX}]"),
        ));
    }
    check_closed_lo("b", b, 0.0, None)
        .map_err(|_| TheoryError::invalid("b", b, format!("finite and in [0, {B_MAX}]")))
}
