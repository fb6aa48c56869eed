//! Measurements of the Appendix A claims (the scaling sweep and the Fig. 3b packings), the
//! Appendix B formula checks and the Hébraud–Lequeux closed form.

use super::measure::{err_text, mean_se, measured};
use super::record::{Input, Outcome, Unmeasured};
use crate::audit::run::data::{AuditData, SweepModuli, SCALING_DPHI};
use crate::contact::Law;
use crate::theory::continuum::{
    alpha, alpha1, alpha2, alpha_asymptotic_coefficients, local_slope, log_space, moduli,
    poisson_exact, window_slope, PoissonMode, PowerLaw,
};
use crate::theory::hebraud_lequeux::closed_form::{a_c, chi_tilde, psi, Branch};
use crate::theory::hebraud_lequeux::flow::local_exponent_at;

/// Prefactor `A` of `y = A x^e` with the exponent fixed: mean of `ln y − e ln x`.
fn prefactor(points: &[(f64, f64)], e: f64) -> (f64, f64) {
    let logs: Vec<f64> = points.iter().map(|(x, y)| y.ln() - e * x.ln()).collect();
    let (m, se) = mean_se(&logs);
    (m.exp(), m.exp() * se)
}

fn sweep_note(d: &AuditData) -> String {
    format!(
        "{} Hertz packings, N = {}, seeds 1–3, own Δφ = φ − φ_J ∈ {:?} (quench, φ_J by bisection)",
        d.scaling.len(),
        d.scaling_n,
        SCALING_DPHI
    )
}

/// `P = A Δφ^1.5`: the prefactor over the sweep.
pub(super) fn pressure_prefactor(i: &Input) -> Outcome {
    let d = i.data;
    let points: Vec<(f64, f64)> = d.scaling.iter().map(|p| (p.dphi, p.pressure)).collect();
    let (a, se) = prefactor(&points, 1.5);
    measured(
        a,
        se,
        format!("mean of ln P − 1.5 ln Δφ over {}", sweep_note(d)),
    )
}

/// The exponent of `P ∝ Δφ^e` by a log–log fit over the sweep.
pub(super) fn pressure_exponent(i: &Input) -> Outcome {
    let d = i.data;
    let f = crate::experiments::scaling::fit(&d.scaling).map_err(err_text)?;
    measured(
        f.pressure.exponent,
        f.pressure.exponent_stderr,
        format!("log–log fit over {}", sweep_note(d)),
    )
}

/// `Z_nr − 4 = A Δφ^0.5`: the prefactor over the sweep.
pub(super) fn contact_prefactor(i: &Input) -> Outcome {
    let d = i.data;
    let points: Vec<(f64, f64)> = d
        .scaling
        .iter()
        .filter(|p| p.z_nonrattler > 4.0)
        .map(|p| (p.dphi, p.z_nonrattler - 4.0))
        .collect();
    let (a, se) = prefactor(&points, 0.5);
    measured(
        a,
        se,
        format!(
            "mean of ln(Z_nr − 4) − 0.5 ln Δφ over {}; Z = 2(N_dd + N_wall)/N over non-rattlers",
            sweep_note(d)
        ),
    )
}

/// The exponent of `Z_nr − 4 ∝ Δφ^e` by a log–log fit over the sweep.
pub(super) fn contact_exponent(i: &Input) -> Outcome {
    let d = i.data;
    let f = crate::experiments::scaling::fit(&d.scaling).map_err(err_text)?;
    measured(
        f.contacts.exponent,
        f.contacts.exponent_stderr,
        format!("log–log fit of Z_nr − 4 over {}", sweep_note(d)),
    )
}

/// The mean own jamming point φ_J of the sweep.
pub(super) fn phi_c(i: &Input) -> Outcome {
    let d = i.data;
    let phi_j: Vec<f64> = d.scaling.iter().map(|p| p.phi_j).collect();
    let (m, se) = mean_se(&phi_j);
    measured(
        m,
        se,
        format!("mean own jamming point φ_J over {}", sweep_note(d)),
    )
}

/// Δφ of the Fig. 3b packings by `reading`: mean and standard error over the packings.
fn dphi_of(d: &AuditData, reading: fn(&crate::packing::PackingMeta) -> Option<f64>) -> (f64, f64) {
    let v: Vec<f64> = d.packings.iter().filter_map(reading).collect();
    mean_se(&v)
}

/// Δφ from Z over Δφ from P_init, on the Fig. 3b packings.
pub(super) fn dphi_readings_agree(i: &Input) -> Outcome {
    let d = i.data;
    let ratios: Vec<f64> = d
        .packings
        .iter()
        .filter_map(|m| Some(m.state.dphi_from_z? / m.state.dphi_from_pressure?))
        .collect();
    if ratios.len() < 2 {
        return Err("fewer than two Fig. 3b packings with both readings".into());
    }
    let (m, se) = mean_se(&ratios);
    let (p, _) = dphi_of(d, |m| m.state.dphi_from_pressure);
    let (z, _) = dphi_of(d, |m| m.state.dphi_from_z);
    measured(
        m,
        se,
        format!(
            "Δφ from Z over Δφ from P_init on the {} Fig. 3b packings (N = {}): Δφ_P = {p:.4}, Δφ_Z = {z:.4}",
            ratios.len(),
            d.packings.first().map_or(0, |m| m.spec.n)
        ),
    )
}

/// N of the paper's packings (Fig. 3a caption, Appendix A: "≃ 6700 disks").
const PAPER_N: usize = 6700;

/// r_out of the Fig. 3b packings (N = 6700 at the paper's Δφ), mean over the packings.
pub(super) fn r_out(i: &Input) -> Outcome {
    let d = i.data;
    let n = d.packings.first().map_or(0, |m| m.spec.n);
    if n != PAPER_N {
        return Err(Unmeasured::OtherRun {
            why: format!("this run's Fig. 3b packings have N = {n}, not the paper's ≃ {PAPER_N}"),
            command: "isojam audit",
        });
    }
    let r: Vec<f64> = d.packings.iter().map(|m| m.state.r_out).collect();
    if r.len() < 2 {
        return Err("fewer than two Fig. 3b packings".into());
    }
    let (m, se) = mean_se(&r);
    let dphi: Vec<f64> = d
        .packings
        .iter()
        .filter_map(|m| m.state.dphi_from_pressure)
        .collect();
    measured(
        m,
        se,
        format!(
            "mean r_out = r_a − D/2 of the {} Fig. 3b packings (N = {n}, Δφ from P_init {:.4}): {r:.3?}",
            r.len(),
            mean_se(&dphi).0
        ),
    )
}

/// The moduli of the sweep's packings of contact law `law` (the scaling sweep's for Hertz, its
/// harmonic twin's), or why there are none (at least two Δφ).
fn sweep_moduli(d: &AuditData, law: Law) -> std::result::Result<Vec<&SweepModuli>, Unmeasured> {
    let m: Vec<&SweepModuli> = d.sweep_moduli.iter().filter(|m| m.law == law).collect();
    let mut dphi: Vec<f64> = m.iter().map(|m| m.dphi).collect();
    dphi.sort_by(f64::total_cmp);
    dphi.dedup_by(|a, b| (*a - *b).abs() < 0.2 * *b);
    if dphi.len() < 2 {
        return Err(Unmeasured::from(format!(
            "the moduli were measured on {} {} packings of the sweep, at fewer than two Δφ",
            m.len(),
            law.name()
        )));
    }
    Ok(m)
}

fn moduli_note(m: &[&SweepModuli], d: &AuditData, law: Law) -> String {
    let of = match law {
        Law::Hertz => format!(
            "{} of the {} packings of the scaling sweep ({})",
            m.len(),
            d.scaling.len(),
            sweep_note(d)
        ),
        Law::Harmonic => format!(
            "{} harmonic packings made as the scaling sweep's (the same N, seeds and own Δφ)",
            m.len()
        ),
    };
    format!(
        "this engine's moduli (isojam moduli: affine strain ±1e-5 with the wall layer pinned, κ1, μ1 from five compressions k δφ, δφ = min(0.003, Δφ/6)) on {of}"
    )
}

/// Which modulus of the sweep a claim reads.
#[derive(Debug, Clone, Copy)]
pub(super) enum Modulus {
    /// κ0 (its correction κ1).
    Bulk,
    /// μ0 (its correction μ1).
    Shear,
}

impl Modulus {
    fn linear(self, m: &SweepModuli) -> f64 {
        match self {
            Modulus::Bulk => m.moduli.moduli.kappa0,
            Modulus::Shear => m.moduli.moduli.mu0,
        }
    }

    fn correction(self, m: &SweepModuli) -> f64 {
        match self {
            Modulus::Bulk => m.moduli.moduli.kappa1,
            Modulus::Shear => m.moduli.moduli.mu1,
        }
    }

    fn symbols(self) -> (&'static str, &'static str) {
        match self {
            Modulus::Bulk => ("κ0", "κ1"),
            Modulus::Shear => ("μ0", "μ1"),
        }
    }
}

/// The exponent of `κ0 = K Δφ^s` (or μ0's t) by a log–log fit over the sweep's packings of
/// contact law `law`.
pub(super) fn modulus_exponent(i: &Input, which: Modulus, law: Law) -> Outcome {
    let m = sweep_moduli(i.data, law)?;
    let x: Vec<f64> = m.iter().map(|m| m.dphi).collect();
    let y: Vec<f64> = m.iter().map(|m| which.linear(m)).collect();
    let f = crate::theory::fit::fit_power_law(&x, &y).map_err(err_text)?;
    measured(
        f.exponent,
        f.exponent_stderr,
        format!(
            "log–log fit of {} against Δφ: {}; {}",
            which.symbols().0,
            pairs(&x, &y),
            moduli_note(&m, i.data, law)
        ),
    )
}

/// The prefactor `K` of `κ0 = K Δφ^s` (or `M` of `μ0 = M Δφ^t`) on the sweep's packings of
/// contact law `law`, the exponent fixed at Appendix B's for that law (Hertz s = 1/2, t = 1;
/// harmonic s = 0, t = 1/2).
pub(super) fn modulus_prefactor(i: &Input, which: Modulus, law: Law) -> Outcome {
    let m = sweep_moduli(i.data, law)?;
    let e = match which {
        Modulus::Bulk => PowerLaw::of(law).s,
        Modulus::Shear => PowerLaw::of(law).t,
    };
    let points: Vec<(f64, f64)> = m.iter().map(|m| (m.dphi, which.linear(m))).collect();
    let (a, se) = prefactor(&points, e);
    measured(
        a,
        se,
        format!(
            "mean of ln {} − {e} ln Δφ; {}",
            which.symbols().0,
            moduli_note(&m, i.data, law)
        ),
    )
}

/// The largest of κ1 and μ1 over the sweep's Δφ (each the mean over that Δφ's packings), with
/// its standard error.
pub(super) fn corrections_measured(i: &Input) -> Outcome {
    let m = sweep_moduli(i.data, Law::Hertz)?;
    let mut worst = (f64::NEG_INFINITY, 0.0, "");
    let mut parts = Vec::new();
    for &dphi in &SCALING_DPHI {
        let at: Vec<&SweepModuli> = m
            .iter()
            .copied()
            .filter(|m| (m.dphi / dphi - 1.0).abs() < 0.2)
            .collect();
        for which in [Modulus::Bulk, Modulus::Shear] {
            let v: Vec<f64> = at.iter().map(|m| which.correction(m)).collect();
            if v.len() < 2 {
                continue;
            }
            let (mean, se) = mean_se(&v);
            parts.push(format!(
                "{} = {} at Δφ ≈ {dphi}",
                which.symbols().1,
                crate::audit::rounding::pm(mean, se)
            ));
            if mean > worst.0 {
                worst = (mean, se, which.symbols().1);
            }
        }
    }
    if parts.is_empty() {
        return Err("no Δφ of the sweep with two packings' κ1 and μ1".into());
    }
    measured(
        worst.0,
        worst.1,
        format!(
            "the largest of κ1, μ1 (Eq. 3) over Δφ, each the mean over that Δφ's packings ({} the largest): {}; {}",
            worst.2,
            parts.join(", "),
            moduli_note(&m, i.data, Law::Hertz)
        ),
    )
}

/// The exponent of `|κ1| ∝ Δφ^e` (or μ1's) by a log–log fit over the sweep's packings.
pub(super) fn correction_exponent(i: &Input, which: Modulus) -> Outcome {
    let m = sweep_moduli(i.data, Law::Hertz)?;
    let x: Vec<f64> = m.iter().map(|m| m.dphi).collect();
    let y: Vec<f64> = m.iter().map(|m| which.correction(m)).collect();
    let name = which.symbols().1;
    if y.iter().any(|v| *v >= 0.0) {
        return Err(Unmeasured::from(format!(
            "{name} ≥ 0 on some packings, no power law of −{name}: {}",
            pairs(&x, &y)
        )));
    }
    let minus: Vec<f64> = y.iter().map(|v| -v).collect();
    let f = crate::theory::fit::fit_power_law(&x, &minus).map_err(err_text)?;
    measured(
        f.exponent,
        f.exponent_stderr,
        format!(
            "log–log fit of −{name} against Δφ ({name} by packing: {}); {}",
            pairs(&x, &y),
            moduli_note(&m, i.data, Law::Hertz)
        ),
    )
}

/// `(x, y)` pairs for the evidence.
fn pairs(x: &[f64], y: &[f64]) -> String {
    x.iter()
        .zip(y)
        .map(|(x, y)| format!("{x:.4} → {y:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Eq. B4's κ1 or μ1 at Δφ (formula check).
pub(super) fn b4(dphi: f64, kappa: bool) -> Outcome {
    let m = moduli(&PowerLaw::HERTZ, dphi).map_err(err_text)?;
    measured(
        if kappa { m.kappa1 } else { m.mu1 },
        0.0,
        format!("Eq. B4 with s = 0.5, t = 1, φ_c = 0.84 at Δφ = {dphi}"),
    )
}

/// The Fig. 5 window slope of Eq. 4 at `ratio` (formula check).
pub(super) fn fig5_slope(ratio: f64) -> Outcome {
    let s = window_slope(
        &PowerLaw::HERTZ,
        1e-3,
        1e-1,
        ratio * ratio,
        PoissonMode::Exact,
    )
    .map_err(err_text)?;
    measured(
        s,
        0.0,
        format!("ln α(0.1)/α(0.001) / ln 100 from Eq. 4 with exact ν, r_out/r_in = {ratio}"),
    )
}

/// Eq. B6's crossover at r_out/r_in = `ratio`: log10 of the Δφ where its terms α⁽⁰⁾Δφ⁻² and
/// α⁽¹⁾Δφ^{−3/2} are equal, (α⁽⁰⁾/α⁽¹⁾)² (Eqs. B7, B8); the evidence gives it at the Fig. 4
/// rings and the largest local slope of Eq. 4 itself at `ratio`.
pub(super) fn crossover(ratio: f64) -> Outcome {
    let at = |r: f64| -> std::result::Result<f64, Unmeasured> {
        let (a0, a1) = alpha_asymptotic_coefficients(&PowerLaw::HERTZ, r * r).map_err(err_text)?;
        Ok((a0 / a1).powi(2))
    };
    let x = at(ratio)?;
    let mut top = f64::NEG_INFINITY;
    for dphi in log_space(1e-6, 0.15, 61) {
        top = top.max(
            local_slope(&PowerLaw::HERTZ, dphi, ratio * ratio, PoissonMode::Exact)
                .map_err(err_text)?,
        );
    }
    let others: Vec<String> = [2.0, 4.0, 8.0]
        .iter()
        .map(|&r| at(r).map(|v| format!("{r}: {v:.2e}")))
        .collect::<std::result::Result<_, _>>()?;
    measured(
        x.log10(),
        0.0,
        format!(
            "log10 (α⁽⁰⁾/α⁽¹⁾)² of Eqs. B7, B8 (K = 0.3, M = 0.2, s = 0.5, t = 1, φ_c = 0.84) at r_out/r_in = {ratio}: Δφ_× = {x:.2e} (at r_out/r_in = {}); Eq. 4 itself (exact ν) at {ratio}: largest local slope over Δφ ∈ [1e-6, 0.15] {top:.3}",
            others.join(", ")
        ),
    )
}

/// ψ(a) of the supplement over a grid of a falling from 1/2 to 1e-3: the smallest increase
/// between neighbours (ψ by Brent's method on a = tanh(ψ/2)/ψ).
pub(super) fn psi_monotonic(_: &Input) -> Outcome {
    // a = 1/2 itself, then 1/2 − δ with δ log-spaced from 1e-9 to 1/2 − 1e-3
    let mut a = vec![0.5];
    a.extend(
        log_space(1e-9, 0.5 - 1e-3, 200)
            .into_iter()
            .map(|d| 0.5 - d),
    );
    let psis: Vec<f64> = a
        .iter()
        .map(|&a| psi(a).map_err(err_text))
        .collect::<std::result::Result<_, _>>()?;
    let step = psis
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let last = a.len() - 1;
    measured(
        step,
        0.0,
        format!(
            "smallest ψ(a_k+1) − ψ(a_k) over {} values of a from 1/2 down to {:.0e}: ψ(1/2) = {}, ψ(1/2 − 1e-9) = {:.2e}, a ψ(a) at a = {:.0e}: {:.4} (→ 1 as ψ → ∞)",
            a.len(),
            a[last],
            psis[0],
            psis[1],
            a[last],
            a[last] * psis[last]
        ),
    )
}

/// α of harmonic over Hertzian contacts at Δφ = 0.01, r_out/r_in = 8.
pub(super) fn harmonic_weaker(_: &Input) -> Outcome {
    let h = alpha(&PowerLaw::HERTZ, 0.01, 64.0, PoissonMode::Exact)
        .map_err(err_text)?
        .alpha;
    let g = alpha(&PowerLaw::HARMONIC, 0.01, 64.0, PoissonMode::Exact)
        .map_err(err_text)?
        .alpha;
    measured(
        g / h,
        0.0,
        format!("α_harmonic = {g:.4e}, α_Hertz = {h:.4e} at Δφ = 0.01, r_out/r_in = 8"),
    )
}

/// The exponent of `1 − ν` over Δφ ∈ [0.001, 0.1].
pub(super) fn one_minus_nu_exponent(_: &Input) -> Outcome {
    let nu = |d: f64| {
        let m = moduli(&PowerLaw::HERTZ, d).map_err(err_text)?;
        poisson_exact(m.kappa0, m.mu0).map_err(err_text)
    };
    let slope = ((1.0 - nu(0.1)?) / (1.0 - nu(0.001)?)).ln() / 100f64.ln();
    measured(
        slope,
        0.0,
        "ln[(1 − ν(0.1))/(1 − ν(0.001))]/ln 100 with ν = (κ0 − μ0)/(κ0 + μ0), κ0 = 0.3 Δφ^0.5, μ0 = 0.2 Δφ (Eq. B5)".into(),
    )
}

/// The small-Δφ slope of Eq. 4 for harmonic contacts.
pub(super) fn harmonic_exponent(_: &Input) -> Outcome {
    let s = local_slope(&PowerLaw::HARMONIC, 1e-6, 64.0, PoissonMode::Exact).map_err(err_text)?;
    measured(
        s,
        0.0,
        "local slope d ln α/d ln Δφ of Eq. 4 for harmonic contacts (s = 0, t = 0.5) at Δφ = 1e-6, r_out/r_in = 8".into(),
    )
}

/// The small-Δφ slope of Eq. 4 for Hertzian contacts at r_out/r_in = 2.
pub(super) fn slope_small_dphi(_: &Input) -> Outcome {
    let s = local_slope(&PowerLaw::HERTZ, 1e-6, 4.0, PoissonMode::Exact).map_err(err_text)?;
    measured(
        s,
        0.0,
        "local slope d ln α/d ln Δφ of Eq. 4 (Hertz) at Δφ = 1e-6, r_out/r_in = 2".into(),
    )
}

/// The smallest α1, α2 of Appendix B over a grid of rings and Poisson ratios.
pub(super) fn alpha12_positive(_: &Input) -> Outcome {
    let mut low = f64::INFINITY;
    for ratio in [1.3, 2.0, 4.0, 8.0, 10.0] {
        for nu in [0.0, 0.5, 0.9, 0.99] {
            let rho = ratio * ratio;
            low = low
                .min(alpha1(rho, nu).map_err(err_text)?)
                .min(alpha2(rho, nu).map_err(err_text)?);
        }
    }
    measured(
        low,
        0.0,
        "smallest of α1, α2 (Appendix B) over r_out/r_in ∈ {1.3, 2, 4, 8, 10}, ν ∈ {0, 0.5, 0.9, 0.99}".into(),
    )
}

/// The largest κ1, μ1 of Eq. B4 over a grid of Δφ.
pub(super) fn corrections_negative(_: &Input) -> Outcome {
    let mut high = f64::NEG_INFINITY;
    for dphi in [1e-3, 1e-2, 0.03, 0.1] {
        let m = moduli(&PowerLaw::HERTZ, dphi).map_err(err_text)?;
        high = high.max(m.kappa1).max(m.mu1);
    }
    measured(
        high,
        0.0,
        "largest of κ1, μ1 (Eq. B4) over Δφ ∈ {1e-3, 1e-2, 0.03, 0.1}".into(),
    )
}

/// The closed form's local flow exponent on the physical branch at (a, b, γ̇).
fn local_exponent(a: f64, b: f64, gdot: f64) -> std::result::Result<f64, Unmeasured> {
    local_exponent_at(a, b, gdot, Branch::physical(a, b).map_err(err_text)?).map_err(err_text)
}

/// The flow exponent at the fluid edge a = 1/2 without memory (b = 0).
pub(super) fn hl_exponent_b0(_: &Input) -> Outcome {
    measured(
        local_exponent(0.5, 0.0, 1e-12)?,
        0.0,
        "local exponent d ln⟨σ⟩/d ln γ̇ of the closed form at a = 1/2, b = 0, γ̇ = 1e-12".into(),
    )
}

/// The closed form's local exponent at a = a_c(1), b = 1.
pub(super) fn hl_exponent_b1(_: &Input) -> Outcome {
    let a = a_c(1.0).map_err(err_text)?;
    measured(
        local_exponent(a, 1.0, 1e-12)?,
        0.0,
        "local exponent of ⟨σ⟩ − σ_Y at a = a_c(1), γ̇ = 1e-12 (closed form)".into(),
    )
}

/// The flow exponent in the jammed state a = 0.3 < 1/2, b = 0.
pub(super) fn hl_exponent_jammed_b0(_: &Input) -> Outcome {
    measured(
        local_exponent(0.3, 0.0, 1e-12)?,
        0.0,
        "local exponent of ⟨σ⟩ − σ_Y at a = 0.3 (jammed, below a_c = 1/2), b = 0, γ̇ = 1e-12 (closed form)".into(),
    )
}

/// The flow exponent above a_c(1) (fluid: Newtonian).
pub(super) fn hl_newtonian_above_ac(_: &Input) -> Outcome {
    // at γ̇ = 1e-6: ⟨σ⟩ − ⟨σ(0)⟩ is then ~1e-6 of ⟨σ(0)⟩, far above double-precision
    // cancellation (at 1e-12 it is 1e-11 of it and the exponent carries 1 % of noise)
    measured(
        local_exponent(0.6, 1.0, 1e-6)?,
        0.0,
        "local exponent d ln(⟨σ⟩ − ⟨σ(0)⟩)/d ln γ̇ at a = 0.6 > a_c(1), b = 1, γ̇ = 1e-6 (closed form)".into(),
    )
}

/// χ̃(0.01)/χ̃(1) of the closed form.
pub(super) fn chi_tilde_diverges(_: &Input) -> Outcome {
    let (small, one) = (
        chi_tilde(0.01).map_err(err_text)?,
        chi_tilde(1.0).map_err(err_text)?,
    );
    measured(
        small / one,
        0.0,
        format!("χ̃(0.01)/χ̃(1) = {small:.4}/{one:.4} (closed form)"),
    )
}
