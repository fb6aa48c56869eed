//! Closed-form stationary state of Eq. 6 (supplement, "Mean-field elasto-plastic model").
//!
//! With D = aΓ = x², v = μγ̇ − bD = yD (so y = μγ̇/(aΓ) − b, supplement below the
//! self-consistency equation), the stationary Eq. 6 is D P'' − v P' − ν(σ)P + Γδ(σ) = 0. The
//! flux J = vP − DP' is constant on (−1, 0) and (0, 1), equal to −Γ₋ and Γ₊ (the yield rates at
//! σ < −1 and σ > 1, Γ₊ + Γ₋ = Γ); in |σ| > 1 the solution is P ∝ e^{∓q∓(σ∓1)} with
//! q± = S/x ± y/2, S = √(1 + (xy/2)²) (q₊q₋ = 1/D). Continuity of P at −1, 0, 1 fixes
//! g± = Γ±/Γ = A∓/(A₊ + A₋), D·A₊ = Dq₋e^{−y} + φ₁(−y), D·A₋ = Dq₊e^{y} + φ₁(y), and
//! normalisation gives
//!
//! a = D + g₊[Dq₋φ₁(−y) + φ₂(−y)] + g₋[Dq₊φ₁(y) + φ₂(y)],
//!
//! with φ₁(z) = (eᶻ−1)/z, φ₂(z) = (eᶻ−1−z)/z², φ₃(z) = (eᶻ−1−z−z²/2)/z³. This is algebraically
//! the supplement's self-consistency condition (implemented separately as printed in
//! [`self_consistency_a`]; the two are compared in the tests). The mean stress is
//!
//! a⟨σ⟩ = g₊[D + D²q₊ + Dq₋φ₂(−y) + φ₃(−y)] − g₋[D + D²q₋ + Dq₊φ₂(y) + φ₃(y)].
//!
//! Everything is evaluated for |y| (the model is symmetric under σ → −σ, y → −y) with the
//! e^{|y|} factors cancelled analytically, so no overflow for any y and no 0/0 at y = 0.

use super::{check_b, check_params};
use crate::theory::roots::brent;
use crate::theory::{Result, TheoryError};
use serde::Serialize;

/// φ₁(z) = (eᶻ − 1)/z (1 at z = 0).
pub fn phi1(z: f64) -> f64 {
    if z == 0.0 {
        1.0
    } else {
        z.exp_m1() / z
    }
}

/// Series Σ_{k≥0} zᵏ/(k+n)! for |z| ≤ 2 (40 terms: remainder < 2⁴⁰/42! ≈ 10⁻³⁹).
fn phi_series(n: u32, z: f64) -> f64 {
    let mut fact = (1..=n).map(f64::from).product::<f64>();
    let mut term = 1.0 / fact;
    let mut sum = term;
    for k in 1..40u32 {
        fact = f64::from(k + n);
        term *= z / fact;
        sum += term;
    }
    sum
}

/// φ₂(z) = (eᶻ − 1 − z)/z² (1/2 at z = 0; series for |z| < 1).
pub fn phi2(z: f64) -> f64 {
    if z.abs() < 1.0 {
        phi_series(2, z)
    } else {
        (z.exp_m1() - z) / (z * z)
    }
}

/// φ₃(z) = (eᶻ − 1 − z − z²/2)/z³ (1/6 at z = 0; series for |z| < 2).
pub fn phi3(z: f64) -> f64 {
    if z.abs() < 2.0 {
        phi_series(3, z)
    } else {
        (z.exp_m1() - z - 0.5 * z * z) / (z * z * z)
    }
}

/// e^{−y}φₖ(y) for y ≥ 0 without overflow (k = 1, 2, 3).
fn ephi(k: u32, y: f64) -> f64 {
    if y < 30.0 {
        let p = match k {
            1 => phi1(y),
            2 => phi2(y),
            _ => phi3(y),
        };
        (-y).exp() * p
    } else {
        let e = (-y).exp();
        match k {
            1 => (1.0 - e) / y,
            2 => (1.0 - e * (1.0 + y)) / (y * y),
            _ => (1.0 - e * (1.0 + y + 0.5 * y * y)) / (y * y * y),
        }
    }
}

/// The supplement's self-consistency condition, as printed:
///
/// a = x²/2 + y⁻¹[1 + x√(1+(xy/2)²)] · (xy/2 + √(1+(xy/2)²) tanh(y/2)) / ((xy/2) tanh(y/2) + √(1+(xy/2)²)).
///
/// The factor y⁻¹(xy/2 + S tanh(y/2)) is evaluated as x/2 + S·tanh(y/2)/y, so y = 0 gives the
/// limit x²/2 + (1+x)²/2 without 0/0. x ≥ 0, y finite.
pub fn self_consistency_a(x: f64, y: f64) -> Result<f64> {
    crate::theory::check_closed_lo("x", x, 0.0, None)?;
    crate::theory::check_finite("y", y)?;
    let h = 0.5 * x * y;
    let s = h.hypot(1.0);
    let t_over_y = if y == 0.0 { 0.5 } else { (0.5 * y).tanh() / y };
    let val = 0.5 * x * x + (1.0 + x * s) * (0.5 * x + s * t_over_y) / (h * (0.5 * y).tanh() + s);
    if val.is_finite() {
        Ok(val)
    } else {
        Err(TheoryError::NonFinite {
            what: format!("self-consistency a(x = {x}, y = {y})"),
        })
    }
}

/// The stationary density P_Γ(σ) of Eq. 6 for given D = aΓ > 0 and y, normalised to unit mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stationary {
    /// D = aΓ.
    pub d: f64,
    /// y = μγ̇/(aΓ) − b.
    pub y: f64,
    /// The value of a at which this P_Γ is self-consistent (∫P_Γ = 1 ⇔ a = this).
    pub a_sc: f64,
    /// ⟨σ⟩ = ∫σP/∫P.
    pub mean_stress: f64,
    /// Fraction of yield events at σ > 1, Γ₊/Γ.
    pub g_plus: f64,
    /// Decay rates q₊ (σ < −1) and q₋ (σ > 1).
    pub q_plus: f64,
    pub q_minus: f64,
}

impl Stationary {
    /// Builds the stationary solution for D > 0 and finite y.
    pub fn new(d: f64, y: f64) -> Result<Stationary> {
        if !(d.is_finite() && d > 0.0) {
            return Err(TheoryError::invalid("D = a*Gamma", d, "finite and > 0"));
        }
        crate::theory::check_finite("y", y)?;
        let yy = y.abs();
        let x = d.sqrt();
        let s = (0.5 * x * yy).hypot(1.0);
        // Orientation with yy ≥ 0: q₊ has no cancellation, q₋ = 1/(D q₊).
        let qp = s / x + 0.5 * yy;
        let qm = 1.0 / (d * qp);
        let em = (-yy).exp();
        let f1m = phi1(-yy); // = e^{−y} φ₁(y)
                             // A₊/A₋ = e^{−y}(Dq₋e^{−y} + φ₁(−y))/(Dq₊ + φ₁(−y)).
        let num = d * qm * em + f1m;
        let den = d * qp + f1m;
        let ratio = em * num / den;
        let gp = 1.0 / (1.0 + ratio);
        let gm = ratio / (1.0 + ratio);
        let r = num / den / (1.0 + ratio); // = g₋ e^{y}
        let a_sc = d + gp * (d * qm * f1m + phi2(-yy)) + r * (d * qp * f1m + ephi(2, yy));
        let m = gp * (d + d * d * qp + d * qm * phi2(-yy) + phi3(-yy))
            - gm * (d + d * d * qm)
            - r * (d * qp * ephi(2, yy) + ephi(3, yy));
        let mean = m / a_sc;
        if !(a_sc.is_finite() && mean.is_finite()) {
            return Err(TheoryError::NonFinite {
                what: format!("stationary state at D = {d:e}, y = {y:e}"),
            });
        }
        let flip = y < 0.0;
        Ok(Stationary {
            d,
            y,
            a_sc,
            mean_stress: if flip { -mean } else { mean },
            g_plus: if flip { gm } else { gp },
            q_plus: if flip { qm } else { qp },
            q_minus: if flip { qp } else { qm },
        })
    }

    /// Normalised density P(σ)/1 at σ (for comparisons with the numerical profile). Uses the
    /// piecewise form written in the module documentation (unit mass, so Γ = D/a_sc).
    pub fn density(&self, sigma: f64) -> f64 {
        let d = self.d;
        let y = self.y;
        let gamma = d / self.a_sc;
        let gp = self.g_plus;
        let gm = 1.0 - gp;
        let (qp, qm) = (self.q_plus, self.q_minus);
        // E(u) = (1 − e^{yu})/y, regular at y = 0.
        let e_fun = |u: f64| -> f64 { -u * phi1(y * u) };
        let p = if sigma >= 1.0 {
            qm * gp * (-qm * (sigma - 1.0)).exp()
        } else if sigma <= -1.0 {
            qp * gm * (qp * (sigma + 1.0)).exp()
        } else if sigma >= 0.0 {
            qm * gp * (y * (sigma - 1.0)).exp() + gp * e_fun(sigma - 1.0) / d
        } else {
            qp * gm * (y * (sigma + 1.0)).exp() - gm * e_fun(sigma + 1.0) / d
        };
        gamma * p
    }
}

/// a_c(b) = tanh(b/2)/b (supplement), 1/2 at b = 0. b ∈ [0, 100].
pub fn a_c(b: f64) -> Result<f64> {
    let b = check_b(b)?;
    Ok(if b == 0.0 { 0.5 } else { (0.5 * b).tanh() / b })
}

/// 1/2 − tanh(ψ/2)/ψ, accurate for small ψ (series in z = ψ/2 below z = 0.05, truncation
/// < 10⁻¹⁵ relative).
fn half_minus_f(psi: f64) -> f64 {
    let z = 0.5 * psi;
    if z < 0.05 {
        let z2 = z * z;
        0.5 * z2
            * (1.0 / 3.0
                + z2 * (-2.0 / 15.0
                    + z2 * (17.0 / 315.0 + z2 * (-62.0 / 2835.0 + z2 * 1382.0 / 155_925.0))))
    } else {
        0.5 * (1.0 - z.tanh() / z)
    }
}

/// ψ(a) > 0 defined by a = tanh(ψ/2)/ψ (supplement), for a ∈ (0, 1/2); ψ(1/2) = 0.
/// Solved by Brent's method on 1/2 − tanh(ψ/2)/ψ = 1/2 − a over [0, 1/a].
pub fn psi(a: f64) -> Result<f64> {
    if !(a.is_finite() && a > 0.0 && a <= 0.5) {
        return Err(TheoryError::invalid(
            "a",
            a,
            "finite and in (0, 1/2] (psi(a) exists only there)",
        ));
    }
    if a == 0.5 {
        return Ok(0.0);
    }
    let target = 0.5 - a;
    brent(
        |p| half_minus_f(p) - target,
        0.0,
        1.0 / a,
        0.0,
        4.0 * f64::EPSILON,
        200,
    )
}

/// Yield stress σ_Y(ψ) = ½coth(ψ/2) − 1/ψ (supplement, Eq. yield_stress_susceptibility);
/// series ψ/12 − ψ³/720 + ψ⁵/30240 − ψ⁷/1209600 for ψ < 0.1. ψ ≥ 0 (σ_Y(0) = 0).
pub fn sigma_y(psi: f64) -> Result<f64> {
    crate::theory::check_closed_lo("psi", psi, 0.0, None)?;
    if psi < 0.1 {
        let p2 = psi * psi;
        Ok(psi * (1.0 / 12.0 + p2 * (-1.0 / 720.0 + p2 * (1.0 / 30240.0 - p2 / 1_209_600.0))))
    } else if psi > 40.0 {
        Ok(0.5 - 1.0 / psi + (-psi).exp() / (1.0 - (-psi).exp()))
    } else {
        Ok(0.5 / (0.5 * psi).tanh() - 1.0 / psi)
    }
}

/// Susceptibility χ(ψ) = 1/ψ + (5 + cosh ψ − 3ψ coth(ψ/2))/(2(sinh ψ − ψ)) (supplement).
/// ψ > 0 (χ ∼ 1/ψ diverges at 0); series 1/ψ + 3ψ/20 − 11ψ³/2800 for ψ < 10⁻², where the
/// direct form loses ≳ 10⁻⁸ of its second term to cancellation.
pub fn chi(psi: f64) -> Result<f64> {
    crate::theory::check_open("psi", psi, Some(0.0), None)?;
    if psi < 1e-2 {
        return Ok(1.0 / psi + 3.0 * psi / 20.0 - 11.0 * psi.powi(3) / 2800.0);
    }
    if psi > 600.0 {
        // cosh/sinh dominate: the second term tends to 1/2·(1 + O(ψe^{−ψ})).
        return Ok(1.0 / psi + 0.5);
    }
    let num = 5.0 + psi.cosh() - 3.0 * psi / (0.5 * psi).tanh();
    Ok(1.0 / psi + num / (2.0 * (psi.sinh() - psi)))
}

/// χ̃(b) = χ(b)/√(2b) (supplement, Eq. critical_rheology). b ∈ (0, 100]; diverges as
/// b^{−3/2}/√2 for b → 0⁺, so b = 0 is an error.
pub fn chi_tilde(b: f64) -> Result<f64> {
    check_b(b)?;
    if b == 0.0 {
        return Err(TheoryError::invalid(
            "b",
            b,
            "in (0, 100] (chi_tilde diverges as b -> 0+)",
        ));
    }
    Ok(chi(b)? / (2.0 * b).sqrt())
}

/// Which solution of the self-consistency condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Branch {
    /// The solution continuously connected to the γ̇ = 0 fluid state (Γ > 0 at γ̇ = 0); exists
    /// for a > a_c(b). The largest-Γ root.
    Fluid,
    /// The yield-stress solution with Γ → 0 and y → ψ(a) as γ̇ → 0⁺; exists for a < 1/2 (and at
    /// the critical point a = a_c(0) = 1/2). The smallest-Γ root.
    Jammed,
}

impl Branch {
    /// The branch the supplement selects: fluid for a > a_c(b), jammed otherwise.
    pub fn physical(a: f64, b: f64) -> Result<Branch> {
        Ok(if a > a_c(b)? {
            Branch::Fluid
        } else {
            Branch::Jammed
        })
    }

    /// "fluid" or "jammed".
    pub fn name(self) -> &'static str {
        match self {
            Branch::Fluid => "fluid",
            Branch::Jammed => "jammed",
        }
    }
}

/// A steady state of Eq. 6.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HlState {
    pub a: f64,
    pub b: f64,
    /// μγ̇.
    pub gdot: f64,
    /// Γ, the plastic rate.
    pub gamma: f64,
    /// ⟨σ⟩.
    pub mean_stress: f64,
    /// x = √(aΓ).
    pub x: f64,
    /// y = μγ̇/(aΓ) − b (for Γ = 0 on the jammed branch: the limit ψ(a)).
    pub y: f64,
    pub branch: Branch,
    /// Number of roots found (1 unless the branches coexist).
    pub n_roots: usize,
}

/// Points of the ln D scan that locates roots before Brent refinement.
const SCAN_POINTS: usize = 160;

/// All roots Γ of a_sc(x(Γ), y(Γ)) = a for given (a, b, μγ̇), ascending. A log-spaced scan of
/// D = aΓ over (D_lo, a] (a_sc ≥ D, so no root has D > a) detects sign changes, each refined by
/// Brent's method to relative 10⁻¹⁴ in D. Roots closer than the scan spacing (≈ 0.2 in ln D)
/// can be missed (only near the saddle-node ends of a coexistence window).
pub fn all_roots(a: f64, b: f64, gdot: f64) -> Result<Vec<f64>> {
    check_params(a, b, gdot)?;
    let f = |ln_d: f64| -> f64 {
        let d = ln_d.exp();
        let y = gdot / d - b;
        match Stationary::new(d, y) {
            Ok(s) => s.a_sc - a,
            Err(_) => f64::NAN,
        }
    };
    let ln_hi = a.ln();
    // Lower end: for γ̇ > 0 start where y ≈ 10³ and decrease until a_sc < a; for γ̇ = 0
    // (y = −b fixed) start at D = 10⁻³⁰ a.
    let mut ln_lo = if gdot > 0.0 {
        (gdot / (b + 1e3)).ln().min(ln_hi - 1.0)
    } else {
        ln_hi - 69.0
    };
    if gdot > 0.0 {
        let mut tries = 0;
        while f(ln_lo) >= 0.0 {
            ln_lo -= 2.3;
            tries += 1;
            if tries > 60 {
                return Err(TheoryError::NoSolution {
                    detail: format!("could not bracket Gamma for a = {a}, b = {b}, gdot = {gdot}"),
                });
            }
        }
    }
    let n = SCAN_POINTS;
    let mut roots = Vec::new();
    let mut prev_u = ln_lo;
    let mut prev_f = f(ln_lo);
    for i in 1..=n {
        let u = ln_lo + (ln_hi - ln_lo) * i as f64 / n as f64;
        let fu = f(u);
        if fu.is_nan() || prev_f.is_nan() {
            return Err(TheoryError::NonFinite {
                what: format!("self-consistency scan at D = {:e}", u.exp()),
            });
        }
        if prev_f == 0.0 {
            roots.push(prev_u.exp() / a);
        } else if prev_f.signum() != fu.signum() && fu != 0.0 {
            let r = brent(f, prev_u, u, 1e-14, 0.0, 200)?;
            roots.push(r.exp() / a);
        }
        prev_u = u;
        prev_f = fu;
    }
    if prev_f == 0.0 {
        roots.push(prev_u.exp() / a);
    }
    Ok(roots)
}

/// Stationary state (Γ, ⟨σ⟩, x, y) on `branch` for (a, b, μγ̇) (a ∈ [10⁻³, 10³], b ∈ [0, 100],
/// μγ̇ ∈ [0, 10⁴]). At γ̇ = 0 the jammed branch returns its γ̇ → 0⁺ limit: Γ = 0, y = ψ(a),
/// ⟨σ⟩ = σ_Y(ψ(a)). Errors: [`TheoryError::NoSolution`] if the branch does not exist
/// (fluid needs a > a_c(b); jammed needs a < 1/2 or the critical point b = 0, a = 1/2).
pub fn solve(a: f64, b: f64, gdot: f64, branch: Branch) -> Result<HlState> {
    check_params(a, b, gdot)?;
    let ac = a_c(b)?;
    match branch {
        Branch::Fluid if a <= ac => {
            return Err(TheoryError::NoSolution {
                detail: format!("the fluid branch needs a > a_c(b) = {ac} (a = {a}, b = {b})"),
            })
        }
        Branch::Jammed if !(a < 0.5 || a <= ac) => {
            return Err(TheoryError::NoSolution {
                detail: format!(
                    "the jammed branch needs a < 1/2 or a <= a_c(b) = {ac} (a = {a}, b = {b})"
                ),
            })
        }
        _ => {}
    }
    if gdot == 0.0 && branch == Branch::Jammed {
        let p = psi(a.min(0.5))?;
        return Ok(HlState {
            a,
            b,
            gdot,
            gamma: 0.0,
            mean_stress: sigma_y(p)?,
            x: 0.0,
            y: p,
            branch,
            n_roots: 0,
        });
    }
    let roots = all_roots(a, b, gdot)?;
    let gamma = match branch {
        Branch::Fluid => roots.last(),
        Branch::Jammed => roots.first(),
    }
    .copied()
    .ok_or_else(|| TheoryError::NoSolution {
        detail: format!(
            "no root of the self-consistency condition for a = {a}, b = {b}, gdot = {gdot}"
        ),
    })?;
    state_at(a, b, gdot, gamma, branch, roots.len())
}

/// Stationary state on the branch the supplement selects ([`Branch::physical`]).
pub fn solve_physical(a: f64, b: f64, gdot: f64) -> Result<HlState> {
    solve(a, b, gdot, Branch::physical(a, b)?)
}

fn state_at(
    a: f64,
    b: f64,
    gdot: f64,
    gamma: f64,
    branch: Branch,
    n_roots: usize,
) -> Result<HlState> {
    let d = a * gamma;
    let y = gdot / d - b;
    let s = Stationary::new(d, y)?;
    Ok(HlState {
        a,
        b,
        gdot,
        gamma,
        mean_stress: s.mean_stress,
        x: d.sqrt(),
        y,
        branch,
        n_roots,
    })
}

/// Critical quantities at a = a_c(b) (supplement Eq. critical_rheology, ψ(a_c) = b).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Critical {
    pub b: f64,
    /// a_c(b).
    pub a_c: f64,
    /// σ_Y(b).
    pub sigma_y: f64,
    /// χ̃(b); `None` at b = 0 where it diverges.
    pub chi_tilde: Option<f64>,
}

/// a_c(b), σ_Y(ψ = b), χ̃(b).
pub fn critical(b: f64) -> Result<Critical> {
    let ac = a_c(b)?;
    Ok(Critical {
        b,
        a_c: ac,
        sigma_y: sigma_y(b)?,
        chi_tilde: if b == 0.0 { None } else { Some(chi_tilde(b)?) },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use rstest::rstest;

    /// The paper's self-consistency (as printed) equals the normalisation derived here from the
    /// piecewise solution. Both are O(1) sums of positive terms evaluated in double precision;
    /// 1e-12 relative leaves room for the ~10⁻¹⁴ rounding of either.
    #[rstest]
    fn printed_self_consistency_matches_derivation(
        #[values(1e-4, 0.05, 0.3, 1.0, 3.0)] x: f64,
        #[values(-20.0, -2.0, -0.3, -1e-9, 0.0, 1e-9, 0.7, 5.0, 40.0)] y: f64,
    ) {
        let printed = self_consistency_a(x, y).unwrap();
        let derived = Stationary::new(x * x, y).unwrap().a_sc;
        assert_relative_eq!(printed, derived, max_relative = 1e-12);
    }

    #[test]
    fn self_consistency_limits() {
        // x → 0 at y = −b: a_c(b); y = 0: x²/2 + (1+x)²/2.
        for b in [0.1, 1.0, 4.0] {
            assert_relative_eq!(
                self_consistency_a(0.0, -b).unwrap(),
                a_c(b).unwrap(),
                max_relative = 1e-14
            );
            assert_relative_eq!(
                Stationary::new(1e-24, -b).unwrap().a_sc,
                a_c(b).unwrap(),
                max_relative = 1e-10
            );
        }
        let x = 0.4;
        assert_relative_eq!(
            self_consistency_a(x, 0.0).unwrap(),
            0.5 * x * x + 0.5 * (1.0 + x) * (1.0 + x),
            max_relative = 1e-15
        );
        assert!(self_consistency_a(-1.0, 0.0).is_err());
        assert!(self_consistency_a(1.0, f64::NAN).is_err());
    }

    /// ∫P = 1 and ∫σP = ⟨σ⟩ of the piecewise density, by composite Simpson quadrature on each
    /// smooth piece (error ≲ 10⁻¹⁰ with 4000 intervals per piece for these decay lengths).
    #[rstest]
    #[case(0.3, 0.8)]
    #[case(0.3, -1.5)]
    #[case(1.5, 0.0)]
    #[case(0.02, 3.0)]
    fn density_integrates_to_stationary_moments(#[case] d: f64, #[case] y: f64) {
        let s = Stationary::new(d, y).unwrap();
        let tail = 40.0 / s.q_plus.min(s.q_minus);
        let pieces = [
            (-1.0 - tail, -1.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (1.0, 1.0 + tail),
        ];
        let (mut m0, mut m1) = (0.0, 0.0);
        for (lo, hi) in pieces {
            let n = 4000;
            let h = (hi - lo) / n as f64;
            for i in 0..=n {
                let sg = lo + i as f64 * h;
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                // Evaluate just inside the piece (density is continuous anyway).
                let p = s.density(sg.clamp(lo + 1e-15, hi - 1e-15));
                m0 += w * h / 3.0 * p;
                m1 += w * h / 3.0 * p * sg;
            }
        }
        assert_relative_eq!(m0, 1.0, max_relative = 1e-9);
        assert_relative_eq!(m1, s.mean_stress, epsilon = 1e-9);
        // Continuity at σ = 0 and ±1.
        for s0 in [-1.0, 0.0, 1.0] {
            assert_relative_eq!(
                s.density(s0 - 1e-13),
                s.density(s0 + 1e-13),
                max_relative = 1e-9
            );
        }
    }

    #[test]
    fn symmetry_under_sigma_reversal() {
        let p = Stationary::new(0.2, 1.3).unwrap();
        let m = Stationary::new(0.2, -1.3).unwrap();
        assert_relative_eq!(p.a_sc, m.a_sc, max_relative = 1e-14);
        assert_relative_eq!(p.mean_stress, -m.mean_stress, max_relative = 1e-14);
        assert!(Stationary::new(0.2, 0.0).unwrap().mean_stress.abs() < 1e-15);
    }

    #[test]
    fn phi_functions_continuous_across_switch() {
        // Series and direct forms at the switch points: the direct forms lose ≲ 10 ulp to
        // cancellation there, hence 1e-14.
        for z in [1.0f64, -1.0] {
            assert_relative_eq!(
                phi_series(2, z),
                (z.exp_m1() - z) / (z * z),
                max_relative = 1e-14
            );
        }
        for z in [2.0f64, -2.0] {
            assert_relative_eq!(
                phi_series(3, z),
                (z.exp_m1() - z - 0.5 * z * z) / (z * z * z),
                max_relative = 1e-14
            );
        }
        assert_relative_eq!(phi2(1.0), std::f64::consts::E - 2.0, max_relative = 1e-15);
        assert_eq!(phi1(0.0), 1.0);
        assert_eq!(phi2(0.0), 0.5);
        assert_relative_eq!(phi3(0.0), 1.0 / 6.0, max_relative = 1e-15);
        let y: f64 = 30.0;
        assert_relative_eq!(ephi(2, y), (-y).exp() * phi2(y), max_relative = 1e-14);
        assert_relative_eq!(ephi(3, y), (-y).exp() * phi3(y), max_relative = 1e-14);
    }

    #[test]
    fn a_c_and_psi() {
        assert_eq!(a_c(0.0).unwrap(), 0.5);
        assert_relative_eq!(a_c(1e-8).unwrap(), 0.5, max_relative = 1e-15);
        assert_relative_eq!(a_c(2.0).unwrap(), 1f64.tanh() / 2.0, max_relative = 1e-15);
        // ψ(a_c(b)) = b (supplement: a = a_c ⇒ ψ = b).
        // Conditioning: a = 1/2 − b²/24 + …, so the rounding of a (≈ 5.6e-17) moves ψ by a
        // relative ≈ 6ε/b²: 7e-8 at b = 1e-4, < 1e-12 for b ≥ 0.05.
        for (b, tol) in [
            (1e-4, 3e-7),
            (0.05, 1e-11),
            (0.5, 1e-12),
            (2.0, 1e-12),
            (10.0, 1e-12),
            (60.0, 1e-12),
        ] {
            let p = psi(a_c(b).unwrap()).unwrap();
            assert_relative_eq!(p, b, max_relative = tol);
        }
        assert_eq!(psi(0.5).unwrap(), 0.0);
        assert!(psi(0.6).is_err());
        assert!(psi(0.0).is_err());
        assert!(a_c(-1.0).is_err());
        assert!(a_c(f64::NAN).is_err());
    }

    #[test]
    fn sigma_y_and_chi_series_match_direct_forms() {
        // At the switch points the series and the direct forms agree to their combined error
        // (series truncation ≲ 10⁻¹⁴, cancellation in the direct form ≲ 10⁻¹¹ at ψ = 0.1).
        let direct_sy = |p: f64| 0.5 / (0.5 * p).tanh() - 1.0 / p;
        assert_relative_eq!(
            sigma_y(0.1 - 1e-13).unwrap(),
            direct_sy(0.1),
            max_relative = 1e-10
        );
        let direct_chi = |p: f64| {
            1.0 / p + (5.0 + p.cosh() - 3.0 * p / (0.5 * p).tanh()) / (2.0 * (p.sinh() - p))
        };
        assert_relative_eq!(chi(0.01).unwrap(), direct_chi(0.01), max_relative = 1e-10);
        assert_eq!(sigma_y(0.0).unwrap(), 0.0);
        // Large ψ: σ_Y → 1/2, χ → 1/2.
        assert_relative_eq!(
            sigma_y(500.0).unwrap(),
            0.5 - 1.0 / 500.0,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            chi(700.0).unwrap(),
            direct_chi(300.0) + 1.0 / 700.0 - 1.0 / 300.0,
            max_relative = 1e-9
        );
        assert!(chi(0.0).is_err());
        assert!(chi_tilde(0.0).is_err());
        assert_relative_eq!(
            chi_tilde(2.0).unwrap(),
            chi(2.0).unwrap() / 2.0,
            max_relative = 1e-15
        );
    }

    /// γ̇ → 0⁺ on the jammed branch: x → √(μγ̇/(b+ψ)), y → ψ, and
    /// (⟨σ⟩ − σ_Y(ψ))/√(μγ̇) → χ(ψ)/√(b+ψ) (supplement). The paper states the remainders are
    /// O(μγ̇), i.e. a relative O(√γ̇) correction; we check the deviation shrinks by ≈ 10 (within
    /// 25 %) when γ̇ drops by 100, i.e. the paper's asymptotics and this closed form agree.
    #[rstest]
    #[case(0.3, 0.0)]
    #[case(0.3, 1.0)]
    #[case(0.1, 2.0)]
    #[case(0.35, 0.5)]
    fn jammed_asymptotics_match_supplement(#[case] a: f64, #[case] b: f64) {
        let p = psi(a).unwrap();
        let slope = chi(p).unwrap() / (b + p).sqrt();
        let sy = sigma_y(p).unwrap();
        let dev = |g: f64| {
            let s = solve(a, b, g, Branch::Jammed).unwrap();
            (
                (s.mean_stress - sy) / g.sqrt() - slope,
                s.x / (g / (b + p)).sqrt() - 1.0,
                s.y - p,
            )
        };
        let (d1, x1, y1) = dev(1e-8);
        let (d2, x2, y2) = dev(1e-10);
        assert!(d1.abs() < 1e-2 * slope.abs() && x1.abs() < 1e-2 && y1.abs() < 1e-2 * p.max(1.0));
        let r = d1 / d2;
        assert!((7.5..12.5).contains(&r), "mean-stress deviation ratio {r}");
        let rx = x1 / x2;
        assert!((7.5..12.5).contains(&rx), "x deviation ratio {rx}");
        let ry = y1 / y2;
        assert!((7.5..12.5).contains(&ry), "y deviation ratio {ry}");
    }

    #[test]
    fn branches_and_errors() {
        // Fluid at γ̇ = 0 for a > a_c: y = −b exactly.
        let s = solve(0.8, 1.0, 0.0, Branch::Fluid).unwrap();
        assert!(s.gamma > 0.0);
        assert_relative_eq!(s.y, -1.0, max_relative = 1e-12);
        assert_relative_eq!(
            Stationary::new(s.x * s.x, -1.0).unwrap().a_sc,
            0.8,
            max_relative = 1e-12
        );
        assert!(
            s.mean_stress < 0.0,
            "drift b > 0 at rest pushes stresses negative"
        );
        // b = 0 at rest: symmetric, ⟨σ⟩ = 0.
        let s0 = solve(0.8, 0.0, 0.0, Branch::Fluid).unwrap();
        assert!(s0.mean_stress.abs() < 1e-15, "{}", s0.mean_stress);
        assert!(solve(0.3, 1.0, 0.1, Branch::Fluid).is_err());
        assert!(solve(0.6, 1.0, 0.1, Branch::Jammed).is_err());
        let j = solve(0.3, 1.0, 0.0, Branch::Jammed).unwrap();
        assert_eq!(j.gamma, 0.0);
        assert_relative_eq!(
            j.mean_stress,
            sigma_y(psi(0.3).unwrap()).unwrap(),
            max_relative = 1e-15
        );
        assert!(matches!(
            solve(f64::NAN, 1.0, 0.1, Branch::Fluid),
            Err(TheoryError::InvalidParameter { name: "a", .. })
        ));
        assert!(matches!(
            solve(0.3, -1.0, 0.1, Branch::Jammed),
            Err(TheoryError::InvalidParameter { name: "b", .. })
        ));
        assert!(matches!(
            solve(0.3, 1.0, -0.1, Branch::Jammed),
            Err(TheoryError::InvalidParameter { name: "gdot", .. })
        ));
    }

    /// Coexistence for a_c(b) < a < 1/2, b > 0 (first-order transition): at small γ̇ three roots,
    /// the fluid (largest Γ) near its γ̇ = 0 value and the jammed one with y ≈ ψ(a).
    #[test]
    fn coexistence_window_has_three_roots() {
        let (a, b) = (0.47, 1.0);
        assert!(a > a_c(b).unwrap() && a < 0.5);
        let roots = all_roots(a, b, 1e-9).unwrap();
        assert_eq!(roots.len(), 3, "{roots:?}");
        let f0 = solve(a, b, 0.0, Branch::Fluid).unwrap().gamma;
        assert_relative_eq!(roots[2], f0, max_relative = 1e-3);
        let j = solve(a, b, 1e-9, Branch::Jammed).unwrap();
        assert_relative_eq!(j.y, psi(a).unwrap(), max_relative = 1e-2);
    }

    #[test]
    fn critical_values() {
        let c = critical(0.0).unwrap();
        assert_eq!((c.a_c, c.sigma_y, c.chi_tilde), (0.5, 0.0, None));
        let c = critical(1.0).unwrap();
        assert_relative_eq!(c.a_c, (0.5f64).tanh(), max_relative = 1e-15);
        assert!(c.sigma_y > 0.0 && c.chi_tilde.unwrap() > 0.0);
    }
}
