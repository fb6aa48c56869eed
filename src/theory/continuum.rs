//! Continuum prediction of the isotropization coefficient α (main text Eq. 4, End Matter
//! Appendix B).
//!
//! Chain of formulas, each implemented exactly as printed:
//! * moduli near unjamming, Eq. B2/B4: κ0 = K Δφˢ, κ1 = −s φc/Δφ, μ0 = M Δφᵗ, μ1 = −t φc/Δφ
//!   (these define κ = κ0(1 − κ1 δφ/φc), μ = μ0(1 − μ1 δφ/φc) of Eq. 3, equivalently
//!   κ0(1 + κ1 η_ii) of Eq. B1 with η_ii = −δφ/φc);
//! * Poisson's ratio ν = (κ0 − μ0)/(κ0 + μ0) (Eq. B5, first equality, "exact") or its
//!   linearisation ν = 1 − 2(M/K)Δφ^{t−s} (Eq. B5, second equality);
//! * ρ = (r_out/r_in)²; α1(ρ, ν), α2(ρ, ν), X(ρ, ν) (End Matter, unnumbered);
//! * α = −[(κ1 + 3/2)α1 + (μ1 + 3/2)α2]/μ0 (Eq. 4);
//! * α ∼ α⁽⁰⁾Δφ⁻² + α⁽¹⁾Δφ⁻³ᐟ² (Eqs. B6–B8).

use super::{check_finite, check_open, Result, TheoryError};
use serde::Serialize;

/// Power-law moduli κ = K Δφˢ, μ = M Δφᵗ near unjamming (Eq. B2) and the critical packing
/// fraction φc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLaw {
    /// Bulk-modulus prefactor K (units of the disk stiffness).
    pub k: f64,
    /// Bulk-modulus exponent s.
    pub s: f64,
    /// Shear-modulus prefactor M.
    pub m: f64,
    /// Shear-modulus exponent t.
    pub t: f64,
    /// Critical packing fraction φc.
    pub phi_c: f64,
}

/// φc ≃ 0.84 (Appendix B).
pub const PHI_C: f64 = 0.84;

impl PowerLaw {
    /// Hertzian disks: K = 0.3, s = 0.5, M = 0.2, t = 1 (Appendix B), φc = 0.84.
    pub const HERTZ: PowerLaw = PowerLaw {
        k: 0.3,
        s: 0.5,
        m: 0.2,
        t: 1.0,
        phi_c: PHI_C,
    };
    /// Harmonic disks: K = 0.3, s = 0, M = 0.2, t = 0.5, φc = 0.84.
    pub const HARMONIC: PowerLaw = PowerLaw {
        k: 0.3,
        s: 0.0,
        m: 0.2,
        t: 0.5,
        phi_c: PHI_C,
    };

    /// Validates the law: K, M, φc finite and > 0; s, t finite and ≥ 0; t > s (so that
    /// ν → 1 at unjamming, which the expansion B6–B8 assumes).
    pub fn validate(&self) -> Result<()> {
        check_open("K", self.k, Some(0.0), None)?;
        check_open("M", self.m, Some(0.0), None)?;
        check_open("phi_c", self.phi_c, Some(0.0), Some(1.0))?;
        super::check_closed_lo("s", self.s, 0.0, None)?;
        super::check_closed_lo("t", self.t, 0.0, None)?;
        if self.t <= self.s {
            return Err(TheoryError::invalid(
                "t",
                self.t,
                format!("t > s = {}", self.s),
            ));
        }
        Ok(())
    }
}

impl PowerLaw {
    /// The Appendix B preset of a contact law: [`PowerLaw::HERTZ`] or [`PowerLaw::HARMONIC`].
    pub fn of(law: crate::contact::Law) -> PowerLaw {
        match law {
            crate::contact::Law::Hertz => PowerLaw::HERTZ,
            crate::contact::Law::Harmonic => PowerLaw::HARMONIC,
        }
    }
}

/// Which expression of Poisson's ratio to use (Eq. B5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PoissonMode {
    /// ν = (κ0 − μ0)/(κ0 + μ0).
    #[default]
    Exact,
    /// ν = 1 − 2(M/K)Δφ^{t−s}.
    Linearised,
}

/// Linear and first nonlinear elastic parameters (Eq. B4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Moduli {
    pub kappa0: f64,
    pub mu0: f64,
    pub kappa1: f64,
    pub mu1: f64,
}

/// Everything computed on the way to α.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AlphaResult {
    /// α (Eq. 4).
    pub alpha: f64,
    /// α1(ρ, ν).
    pub alpha1: f64,
    /// α2(ρ, ν).
    pub alpha2: f64,
    /// Poisson's ratio used.
    pub nu: f64,
    /// ρ = (r_out/r_in)².
    pub rho: f64,
    /// The moduli entering Eq. 4.
    pub moduli: Moduli,
}

fn check_dphi(dphi: f64) -> Result<f64> {
    check_open("dphi", dphi, Some(0.0), Some(1.0))
}

fn check_rho(rho: f64) -> Result<f64> {
    check_open("rho", rho, Some(1.0), Some(1e6))
}

fn check_nu(nu: f64) -> Result<f64> {
    check_open("nu", nu, Some(-1.0), Some(1.0))
}

/// κ0 = KΔφˢ, κ1 = −sφc/Δφ, μ0 = MΔφᵗ, μ1 = −tφc/Δφ (Eq. B4). Δφ ∈ (0, 1 − φc): a
/// packing fraction φ = φc + Δφ above 1 is not a packing.
pub fn moduli(law: &PowerLaw, dphi: f64) -> Result<Moduli> {
    law.validate()?;
    let dphi = check_dphi(dphi)?;
    if law.phi_c + dphi >= 1.0 {
        return Err(TheoryError::invalid(
            "dphi",
            dphi,
            format!(
                "below 1 − φc = {:.4} (φ = φc + Δφ cannot exceed 1)",
                1.0 - law.phi_c
            ),
        ));
    }
    Ok(Moduli {
        kappa0: law.k * dphi.powf(law.s),
        mu0: law.m * dphi.powf(law.t),
        kappa1: -law.s * law.phi_c / dphi,
        mu1: -law.t * law.phi_c / dphi,
    })
}

/// ν = (κ0 − μ0)/(κ0 + μ0) (Eq. B5, and below Eq. 4). κ0, μ0 > 0, so ν ∈ (−1, 1).
pub fn poisson_exact(kappa0: f64, mu0: f64) -> Result<f64> {
    check_open("kappa0", kappa0, Some(0.0), None)?;
    check_open("mu0", mu0, Some(0.0), None)?;
    check_nu((kappa0 - mu0) / (kappa0 + mu0))
}

/// Linearised Poisson's ratio ν = 1 − 2(M/K)Δφ^{t−s} (Eq. B5, second equality). Errors if the
/// result leaves (−1, 1).
pub fn poisson_linearised(law: &PowerLaw, dphi: f64) -> Result<f64> {
    law.validate()?;
    let dphi = check_dphi(dphi)?;
    check_nu(1.0 - 2.0 * law.m / law.k * dphi.powf(law.t - law.s))
}

/// ρ = (r_out/r_in)² from the radius ratio r_out/r_in > 1.
pub fn rho_from_ratio(ratio: f64) -> Result<f64> {
    check_open("ratio", ratio, Some(1.0), Some(1e3))?;
    Ok(ratio * ratio)
}

/// X = 4ρ/(ρ−1) (3−ν)² [2(3+ν) + (3−ν)(ρ+ρ²)]² (End Matter).
pub fn x_factor(rho: f64, nu: f64) -> Result<f64> {
    let rho = check_rho(rho)?;
    let nu = check_nu(nu)?;
    Ok(x_raw(rho, nu))
}

fn x_raw(rho: f64, nu: f64) -> f64 {
    let br = 2.0 * (3.0 + nu) + (3.0 - nu) * (rho + rho * rho);
    4.0 * rho / (rho - 1.0) * (3.0 - nu).powi(2) * br * br
}

/// Evaluates Σ c_k ν^k (coefficients in increasing powers).
fn poly(c: &[f64], nu: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * nu + ck)
}

/// Coefficients of X α1/(1−ν²) in powers of ρ (outer) and ν (inner), as printed.
const A1: [[f64; 5]; 5] = [
    [405.0, -108.0, -54.0, 12.0, 1.0],
    [324.0, -180.0, -24.0, -36.0, -4.0],
    [378.0, -288.0, 120.0, 24.0, 6.0],
    [108.0, -180.0, 48.0, 12.0, -4.0],
    [81.0, -108.0, 54.0, -12.0, 1.0],
];

/// Coefficients of X α2 in powers of ρ (outer) and ν (inner), as printed (the ρ¹ row carries
/// the printed overall minus sign).
const A2: [[f64; 7]; 5] = [
    [81.0, -54.0, 351.0, -84.0, -49.0, 10.0, 1.0],
    [0.0, -684.0, 204.0, -120.0, -8.0, -28.0, -4.0],
    [594.0, -900.0, 1122.0, -360.0, 102.0, 12.0, 6.0],
    [216.0, -1116.0, 924.0, -312.0, 16.0, 20.0, -4.0],
    [405.0, -702.0, 567.0, -276.0, 83.0, -14.0, 1.0],
];

fn alpha1_raw(rho: f64, nu: f64) -> f64 {
    let s = A1
        .iter()
        .rev()
        .fold(0.0, |acc, row| acc * rho + poly(row, nu));
    (1.0 - nu * nu) * s / x_raw(rho, nu)
}

fn alpha2_raw(rho: f64, nu: f64) -> f64 {
    let s = A2
        .iter()
        .rev()
        .fold(0.0, |acc, row| acc * rho + poly(row, nu));
    s / x_raw(rho, nu)
}

/// α1(ρ, ν) from X α1/(1−ν²) = Σ (polynomials in ν) ρᵏ, k = 0…4 (End Matter).
pub fn alpha1(rho: f64, nu: f64) -> Result<f64> {
    let rho = check_rho(rho)?;
    let nu = check_nu(nu)?;
    Ok(alpha1_raw(rho, nu))
}

/// α2(ρ, ν) from X α2 = Σ (polynomials in ν) ρᵏ, k = 0…4 (End Matter).
pub fn alpha2(rho: f64, nu: f64) -> Result<f64> {
    let rho = check_rho(rho)?;
    let nu = check_nu(nu)?;
    Ok(alpha2_raw(rho, nu))
}

/// α = −[(κ1 + 3/2)α1 + (μ1 + 3/2)α2]/μ0 (Eq. 4) from moduli measured or computed elsewhere,
/// with ν = (κ0 − μ0)/(κ0 + μ0). κ0, μ0 > 0; κ1, μ1 finite; ρ ∈ (1, 10⁶).
pub fn alpha_from_moduli(
    kappa0: f64,
    mu0: f64,
    kappa1: f64,
    mu1: f64,
    rho: f64,
) -> Result<AlphaResult> {
    let nu = poisson_exact(kappa0, mu0)?;
    alpha_with_nu(
        Moduli {
            kappa0,
            mu0,
            kappa1,
            mu1,
        },
        rho,
        nu,
    )
}

/// Eq. 4 with an explicitly given Poisson's ratio ν ∈ (−1, 1).
pub fn alpha_with_nu(m: Moduli, rho: f64, nu: f64) -> Result<AlphaResult> {
    check_open("mu0", m.mu0, Some(0.0), None)?;
    check_finite("kappa0", m.kappa0)?;
    check_finite("kappa1", m.kappa1)?;
    check_finite("mu1", m.mu1)?;
    let rho = check_rho(rho)?;
    let nu = check_nu(nu)?;
    let a1 = alpha1_raw(rho, nu);
    let a2 = alpha2_raw(rho, nu);
    let alpha = -((m.kappa1 + 1.5) * a1 + (m.mu1 + 1.5) * a2) / m.mu0;
    if !alpha.is_finite() {
        return Err(TheoryError::NonFinite {
            what: "alpha (Eq. 4)".into(),
        });
    }
    Ok(AlphaResult {
        alpha,
        alpha1: a1,
        alpha2: a2,
        nu,
        rho,
        moduli: m,
    })
}

/// α (Eq. 4) for a power law (Eq. B4) at excess packing fraction Δφ ∈ (0, 1) and ρ ∈ (1, 10⁶).
pub fn alpha(law: &PowerLaw, dphi: f64, rho: f64, mode: PoissonMode) -> Result<AlphaResult> {
    let (m, nu) = moduli_and_nu(law, dphi, mode)?;
    alpha_with_nu(m, rho, nu)
}

/// The moduli of Eq. B4 and ν of `mode` at Δφ.
fn moduli_and_nu(law: &PowerLaw, dphi: f64, mode: PoissonMode) -> Result<(Moduli, f64)> {
    let m = moduli(law, dphi)?;
    let nu = match mode {
        PoissonMode::Exact => poisson_exact(m.kappa0, m.mu0),
        PoissonMode::Linearised => poisson_linearised(law, dphi),
    };
    // ν → 1 as Δφ → 0 (κ0/μ0 ∝ Δφ^{s−t} diverges): name the user's parameter, not ν
    let nu = nu.map_err(|_| {
        TheoryError::invalid(
            "dphi",
            dphi,
            "large enough that Poisson's ratio ν(Δφ) stays below 1 in double precision (κ0/μ0 diverges as Δφ → 0)",
        )
    })?;
    Ok((m, nu))
}

/// Thin-ring limit `lim_{ρ→1} α/(ρ − 1)` of Eq. 4 with ν of `mode`.
///
/// Eq. 4 is defined for ρ > 1 only (ρ = 1 is a typed [`TheoryError::InvalidParameter`] on
/// `rho`), and α → 0 linearly there: at ρ = 1 the bracket of X equals 12 and the printed
/// numerators sum to X α1/(1−ν²) = 144 (3−ν)² and X α2 = 144 (3−ν)²(1−ν)², while X carries
/// 4ρ/(ρ−1), so α1 ≈ (ρ−1)(1−ν²)/4, α2 ≈ (ρ−1)(1−ν)²/4 and
/// `α/(ρ−1) → −[(κ1 + 3/2)(1−ν²) + (μ1 + 3/2)(1−ν)²]/(4 μ0)`.
/// The 1/(ρ−1) of X is a factor, not a difference, so Eq. 4 itself stays accurate down to
/// ρ − 1 ~ 1e-15 (tested against this limit).
pub fn alpha_thin_ring_slope(law: &PowerLaw, dphi: f64, mode: PoissonMode) -> Result<f64> {
    let (m, nu) = moduli_and_nu(law, dphi, mode)?;
    Ok(-((m.kappa1 + 1.5) * (1.0 - nu * nu) + (m.mu1 + 1.5) * (1.0 - nu).powi(2)) / (4.0 * m.mu0))
}

/// Coefficients (α⁽⁰⁾, α⁽¹⁾) of the small-Δφ expansion (Eqs. B7, B8):
/// α⁽⁰⁾ = (φc/M) (ρ−1)³/ρ (4−2ρ+ρ²)/(4+ρ+ρ²)² t,
/// α⁽¹⁾ = (φc/K) (ρ−1)/(ρ(4+ρ+ρ²)³) [6(ρ−1)³(8+4ρ+3ρ²) t + (64+36ρ+81ρ²+16ρ³+18ρ⁴+ρ⁶) s].
pub fn alpha_asymptotic_coefficients(law: &PowerLaw, rho: f64) -> Result<(f64, f64)> {
    law.validate()?;
    let r = check_rho(rho)?;
    let q = 4.0 + r + r * r;
    let a0 = law.phi_c / law.m * (r - 1.0).powi(3) / r * (4.0 - 2.0 * r + r * r) / (q * q) * law.t;
    let a1 = law.phi_c / law.k * (r - 1.0) / (r * q.powi(3))
        * (6.0 * (r - 1.0).powi(3) * (8.0 + 4.0 * r + 3.0 * r * r) * law.t
            + (64.0 + 36.0 * r + 81.0 * r * r + 16.0 * r.powi(3) + 18.0 * r.powi(4) + r.powi(6))
                * law.s);
    Ok((a0, a1))
}

/// The asymptotic form α⁽⁰⁾Δφ^{−(1+t)} + α⁽¹⁾Δφ^{−(1+s)}.
///
/// For the Hertz law (s = 1/2, t = 1) this is exactly the printed Eq. B6,
/// α⁽⁰⁾Δφ⁻² + α⁽¹⁾Δφ⁻³ᐟ². The paper derives B6–B8 "approximating s to 0.5 and t to 1"; the
/// exponents −(1+t), −(1+s) are what the same expansion of Eq. 4 gives for general (s, t)
/// (μ0⁻¹μ1 ∝ Δφ^{−1−t}, and 1−ν ∝ Δφ^{t−s} multiplies it), so for Hertz nothing changes and for
/// the harmonic preset the expansion stays consistent.
pub fn alpha_asymptotic(law: &PowerLaw, dphi: f64, rho: f64) -> Result<f64> {
    let dphi = check_dphi(dphi)?;
    let (a0, a1) = alpha_asymptotic_coefficients(law, rho)?;
    Ok(a0 * dphi.powf(-(1.0 + law.t)) + a1 * dphi.powf(-(1.0 + law.s)))
}

/// Local slope d ln α / d ln Δφ of Eq. 4, by a central difference in ln Δφ with step
/// h = 10⁻⁴ (truncation error ~h²·|d³lnα/d(lnΔφ)³|/6 ≲ 10⁻⁸, rounding ~ε/h ~ 10⁻¹²).
/// Requires α > 0 at Δφ·e^{±h}.
pub fn local_slope(law: &PowerLaw, dphi: f64, rho: f64, mode: PoissonMode) -> Result<f64> {
    let dphi = check_dphi(dphi)?;
    let h: f64 = 1e-4;
    let ap = alpha(law, dphi * h.exp(), rho, mode)?.alpha;
    let am = alpha(law, dphi * (-h).exp(), rho, mode)?.alpha;
    if ap <= 0.0 || am <= 0.0 {
        return Err(TheoryError::NoSolution {
            detail: format!("alpha is not positive near dphi = {dphi}, no log slope"),
        });
    }
    Ok((ap.ln() - am.ln()) / (2.0 * h))
}

/// Overall slope ln(α(Δφ_max)/α(Δφ_min)) / ln(Δφ_max/Δφ_min) over a window.
pub fn window_slope(
    law: &PowerLaw,
    dphi_min: f64,
    dphi_max: f64,
    rho: f64,
    mode: PoissonMode,
) -> Result<f64> {
    check_window(dphi_min, dphi_max)?;
    let a = alpha(law, dphi_min, rho, mode)?.alpha;
    let b = alpha(law, dphi_max, rho, mode)?.alpha;
    if a <= 0.0 || b <= 0.0 {
        return Err(TheoryError::NoSolution {
            detail: "alpha is not positive at the window ends, no log slope".into(),
        });
    }
    Ok((b / a).ln() / (dphi_max / dphi_min).ln())
}

fn check_window(dphi_min: f64, dphi_max: f64) -> Result<()> {
    check_dphi(dphi_min)
        .map_err(|_| TheoryError::invalid("dphi_min", dphi_min, "finite and in (0, 1)"))?;
    check_dphi(dphi_max)
        .map_err(|_| TheoryError::invalid("dphi_max", dphi_max, "finite and in (0, 1)"))?;
    if dphi_max <= dphi_min {
        return Err(TheoryError::invalid(
            "dphi_max",
            dphi_max,
            format!("greater than dphi_min = {dphi_min}"),
        ));
    }
    Ok(())
}

/// One row of the α table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AlphaRow {
    /// r_out/r_in.
    pub ratio: f64,
    pub dphi: f64,
    /// Eq. 4.
    pub alpha: f64,
    /// Eq. B6 (see [`alpha_asymptotic`]).
    pub alpha_asymptotic: f64,
    /// d ln α / d ln Δφ.
    pub local_slope: f64,
    pub nu: f64,
    pub alpha1: f64,
    pub alpha2: f64,
}

/// Log-spaced grid of `points` ≥ 2 values from `lo` to `hi` inclusive.
pub fn log_space(lo: f64, hi: f64, points: usize) -> Vec<f64> {
    let (l, h) = (lo.ln(), hi.ln());
    (0..points)
        .map(|i| {
            if i == 0 {
                lo
            } else if i + 1 == points {
                hi
            } else {
                (l + (h - l) * i as f64 / (points - 1) as f64).exp()
            }
        })
        .collect()
}

/// The α table: for each ratio r_out/r_in, `points` log-spaced Δφ in [dphi_min, dphi_max].
pub fn alpha_table(
    law: &PowerLaw,
    ratios: &[f64],
    dphi_min: f64,
    dphi_max: f64,
    points: usize,
    mode: PoissonMode,
) -> Result<Vec<AlphaRow>> {
    check_window(dphi_min, dphi_max)?;
    if !(2..=100_000).contains(&points) {
        return Err(TheoryError::invalid(
            "points",
            points as f64,
            "an integer in [2, 100000]",
        ));
    }
    if ratios.is_empty() {
        return Err(TheoryError::InvalidParameter {
            name: "ratios",
            value: "[]".into(),
            allowed: "at least one ratio > 1".into(),
        });
    }
    let mut rows = Vec::with_capacity(ratios.len() * points);
    for &ratio in ratios {
        let rho = rho_from_ratio(ratio)?;
        for dphi in log_space(dphi_min, dphi_max, points) {
            let r = alpha(law, dphi, rho, mode)?;
            rows.push(AlphaRow {
                ratio,
                dphi,
                alpha: r.alpha,
                alpha_asymptotic: alpha_asymptotic(law, dphi, rho)?,
                local_slope: local_slope(law, dphi, rho, mode)?,
                nu: r.nu,
                alpha1: r.alpha1,
                alpha2: r.alpha2,
            });
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use rstest::rstest;

    #[test]
    fn moduli_follow_b4() {
        let m = moduli(&PowerLaw::HERTZ, 0.01).unwrap();
        assert_relative_eq!(m.kappa0, 0.3 * 0.1, max_relative = 1e-14);
        assert_relative_eq!(m.mu0, 0.2 * 0.01, max_relative = 1e-14);
        assert_relative_eq!(m.kappa1, -0.5 * 84.0, max_relative = 1e-14);
        assert_relative_eq!(m.mu1, -84.0, max_relative = 1e-14);
        let h = moduli(&PowerLaw::HARMONIC, 0.04).unwrap();
        assert_eq!(h.kappa1, 0.0);
        assert_relative_eq!(h.mu0, 0.2 * 0.2, max_relative = 1e-14);
    }

    /// Eq. 3 and Eq. B1 describe the same moduli: κ0(1 − κ1δφ/φc) = κ0(1 + κ1η_ii) with
    /// η_ii = −δφ/φc, and both equal K(Δφ+δφ)ˢ to first order in δφ (checked by a finite
    /// difference: the O(δφ²) remainder at δφ = 10⁻⁷Δφ is ≲ 10⁻¹⁴ relative, hence 1e-6 on the
    /// derivative is a loose but discriminating bound).
    #[test]
    fn first_order_moduli_match_power_law_derivative() {
        let law = PowerLaw::HERTZ;
        let dphi = 0.02;
        let dd = 1e-7 * dphi;
        let m = moduli(&law, dphi).unwrap();
        let k_plus = law.k * (dphi + dd).powf(law.s);
        let slope_fd = (k_plus - m.kappa0) / dd;
        let slope_eq3 = -m.kappa0 * m.kappa1 / law.phi_c;
        assert_relative_eq!(slope_fd, slope_eq3, max_relative = 1e-6);
        let mu_plus = law.m * (dphi + dd).powf(law.t);
        assert_relative_eq!(
            (mu_plus - m.mu0) / dd,
            -m.mu0 * m.mu1 / law.phi_c,
            max_relative = 1e-6
        );
    }

    #[test]
    fn poisson_exact_and_linearised() {
        let m = moduli(&PowerLaw::HERTZ, 1e-3).unwrap();
        let nu = poisson_exact(m.kappa0, m.mu0).unwrap();
        let lin = poisson_linearised(&PowerLaw::HERTZ, 1e-3).unwrap();
        // 1−ν = 2r/(1+r), r = μ0/κ0; the linearisation drops the O(r²) term.
        let r = m.mu0 / m.kappa0;
        assert_relative_eq!(1.0 - nu, 2.0 * r / (1.0 + r), max_relative = 1e-12);
        assert_relative_eq!(1.0 - lin, 2.0 * r, max_relative = 1e-12);
    }

    /// At ν = 1 the printed polynomials must reduce to the ρ-dependence of α⁽⁰⁾ (Eq. B7):
    /// α2(ρ, 1) = (ρ−1)³(4−2ρ+ρ²)/(ρ(4+ρ+ρ²)²) and α1(ρ, 1) = 0. ν = 1 is outside the allowed
    /// range of the public functions, so the raw functions are used.
    #[rstest]
    fn alpha2_at_nu_one_matches_b7(#[values(1.69, 4.0, 16.0, 64.0, 100.0)] rho: f64) {
        let expect = (rho - 1.0).powi(3) * (4.0 - 2.0 * rho + rho * rho)
            / (rho * (4.0 + rho + rho * rho).powi(2));
        assert_relative_eq!(alpha2_raw(rho, 1.0), expect, max_relative = 1e-12);
        assert_eq!(alpha1_raw(rho, 1.0), 0.0);
    }

    #[rstest]
    fn alpha1_alpha2_positive_on_grid(
        #[values(1.0001, 1.1, 1.69, 4.0, 16.0, 64.0, 100.0, 1e4)] rho: f64,
        #[values(-0.999, -0.5, 0.0, 0.3, 0.7, 0.9, 0.99, 0.9999)] nu: f64,
    ) {
        assert!(alpha1(rho, nu).unwrap() > 0.0, "alpha1({rho},{nu})");
        assert!(alpha2(rho, nu).unwrap() > 0.0, "alpha2({rho},{nu})");
        assert!(x_factor(rho, nu).unwrap() > 0.0);
    }

    #[test]
    fn alpha_from_moduli_matches_law() {
        let m = moduli(&PowerLaw::HERTZ, 0.03).unwrap();
        let a = alpha(&PowerLaw::HERTZ, 0.03, 9.0, PoissonMode::Exact).unwrap();
        let b = alpha_from_moduli(m.kappa0, m.mu0, m.kappa1, m.mu1, 9.0).unwrap();
        assert_eq!(a, b);
        assert!(a.alpha > 0.0);
        let direct = -((m.kappa1 + 1.5) * a.alpha1 + (m.mu1 + 1.5) * a.alpha2) / m.mu0;
        assert_relative_eq!(a.alpha, direct, max_relative = 1e-15);
    }

    #[rstest]
    #[case::rho_one(0.01, 1.0)]
    #[case::rho_below(0.01, 0.5)]
    #[case::rho_nan(0.01, f64::NAN)]
    #[case::dphi_zero(0.0, 4.0)]
    #[case::dphi_negative(-0.1, 4.0)]
    #[case::dphi_inf(f64::INFINITY, 4.0)]
    fn invalid_inputs_are_errors(#[case] dphi: f64, #[case] rho: f64) {
        let e = alpha(&PowerLaw::HERTZ, dphi, rho, PoissonMode::Exact).unwrap_err();
        assert!(matches!(e, TheoryError::InvalidParameter { .. }), "{e}");
    }

    #[test]
    fn nu_out_of_range_is_error() {
        assert!(alpha1(4.0, 1.0).is_err());
        assert!(alpha2(4.0, -1.0).is_err());
        assert!(alpha2(4.0, f64::NAN).is_err());
        // Linearised ν leaves (−1, 1) with a stiff shear law: the error names the user's Δφ
        let law = PowerLaw {
            m: 100.0 * PowerLaw::HERTZ.k,
            ..PowerLaw::HERTZ
        };
        assert!(matches!(
            alpha(&law, 0.1, 4.0, PoissonMode::Linearised),
            Err(TheoryError::InvalidParameter { name: "dphi", .. })
        ));
        assert!(alpha_from_moduli(0.1, 0.0, -1.0, -1.0, 4.0).is_err());
        assert!(alpha_from_moduli(0.1, 0.1, f64::NAN, -1.0, 4.0).is_err());
    }

    #[test]
    fn log_space_endpoints() {
        let v = log_space(1e-3, 1e-1, 3);
        assert_eq!(v[0], 1e-3);
        assert_eq!(v[2], 1e-1);
        assert_relative_eq!(v[1], 1e-2, max_relative = 1e-14);
    }
}
