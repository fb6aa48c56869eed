//! The measurements of the packing, theory and Fig. 3 claims, and the helpers every claims
//! module shares. Response claims read the fits of the
//! paper's reading ([`crate::experiments::run::Fits`]: every converged relaxation, Eq. 2 as
//! written), whose uncertainty includes the scatter between packings.

use super::claims::{Measured, Spread};
use super::data::{AuditData, SceneFailure, SceneId, Variant, SCALING_DPHI};
use crate::experiments::fit::least_squares;
pub(super) use crate::experiments::fit::mean_se;
use crate::experiments::run::{Coefficients, Estimate, GroupFit, Kind, Row, SceneResult};
use crate::theory::continuum::{
    alpha, alpha1, alpha2, local_slope, moduli, poisson_exact, window_slope, PoissonMode, PowerLaw,
};
use crate::theory::hebraud_lequeux::closed_form::{a_c, chi_tilde, Branch};
use crate::theory::hebraud_lequeux::flow::local_exponent_at;

/// A measurement, or why there is none.
pub type Outcome = std::result::Result<Measured, Unmeasured>;

/// Why a claim has no honest measurement: its verdict is inconclusive and says this.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Unmeasured {
    /// A scene the claim needs is not there.
    #[error(transparent)]
    Scene(#[from] SceneFailure),
    /// The measurement itself could not be made or is not honest here (too few fits, a
    /// theory solver that failed, the quick scenes, …).
    #[error("{0}")]
    Because(String),
}

impl From<&str> for Unmeasured {
    fn from(why: &str) -> Self {
        Unmeasured::Because(why.into())
    }
}

impl From<String> for Unmeasured {
    fn from(why: String) -> Self {
        Unmeasured::Because(why)
    }
}

/// The measurement of one claim.
pub type Measure = fn(&AuditData) -> Outcome;

/// An error as the text of an inconclusive verdict.
pub(super) fn err_text<E: std::fmt::Display>(e: E) -> Unmeasured {
    Unmeasured::Because(e.to_string())
}

/// A value with its uncertainty and evidence.
pub(super) fn measured(value: f64, uncertainty: f64, evidence: String) -> Outcome {
    Ok(Measured {
        value,
        uncertainty,
        evidence,
        spread: None,
    })
}

/// A value resting on packings: with the scatter between them (`spread`).
pub(super) fn measured_over(
    value: f64,
    uncertainty: f64,
    evidence: String,
    spread: Option<Spread>,
) -> Outcome {
    Ok(Measured {
        value,
        uncertainty,
        evidence,
        spread,
    })
}

/// CPU seconds per packing of one group of `scene`: its packings' generation and its
/// relaxations, as this run spent them, shared evenly between the scene's groups.
pub(super) fn cost_per_packing(scene: &SceneResult) -> f64 {
    let seeds: std::collections::BTreeSet<u64> = scene.rows.iter().map(|r| r.seed).collect();
    let shares = (seeds.len() * scene.fits.len()).max(1) as f64;
    (scene.seconds + scene.packing_seconds) / shares
}

/// The scatter of `values`, one per packing of `scene` (`None` below two).
pub(super) fn spread_of(scene: &SceneResult, values: &[f64]) -> Option<Spread> {
    (values.len() >= 2).then(|| Spread {
        sd: mean_se(values).1 * (values.len() as f64).sqrt(),
        packings: values.len(),
        cpu_seconds_per_packing: cost_per_packing(scene),
    })
}

/// `pick` of each packing of `f` fitted alone (the paper's reading).
pub(super) fn per_packing_values(
    f: &GroupFit,
    pick: fn(&Coefficients) -> Option<Estimate>,
) -> Vec<f64> {
    f.paper
        .per_packing
        .iter()
        .filter_map(|p| pick(&p.coefficients).map(|e| e.value))
        .collect()
}

/// Response claims are judged at the paper's sizes only.
pub(super) fn paper_size(d: &AuditData) -> std::result::Result<(), Unmeasured> {
    if d.variant == Variant::Quick {
        Err("measured on the quick scenes (smaller N and ring than the paper's): run `isojam audit` for the paper's sizes".into())
    } else {
        Ok(())
    }
}

/// What a group fit rests on, for the evidence column.
pub(super) fn describe(scene: &SceneResult, f: &GroupFit) -> String {
    format!(
        "scene {}: N = {}, Δφ = {:.4} (from P_init; {:.4} from Z), r_out/r_in = {:.1}, r_in = {:.2}, {} packings, {} of {} relaxations converged (paper's reading: all of them fitted)",
        scene.scene,
        f.key.n,
        f.dphi,
        f.dphi_z,
        f.ratio,
        f.r_in,
        f.packings,
        f.converged,
        f.relaxations
    )
}

/// The group of `scene` at r_out/r_in = `ratio` exactly (to 1e-6), or why there is none: a
/// claim never measures at another ring than it names.
pub(super) fn group(scene: &SceneResult, ratio: f64) -> std::result::Result<&GroupFit, Unmeasured> {
    scene
        .fits
        .iter()
        .find(|f| (f.ratio - ratio).abs() <= 1e-6 * ratio)
        .ok_or_else(|| {
            let have: Vec<String> = scene
                .fits
                .iter()
                .map(|f| format!("{:.3}", f.ratio))
                .collect();
            Unmeasured::from(format!(
                "scene {} has no group at r_out/r_in = {ratio} (its groups: {})",
                scene.scene,
                have.join(", ")
            ))
        })
}

/// A coefficient of the paper's reading of the group of `scene` at `ratio`.
pub(super) fn paper_estimate(
    d: &AuditData,
    scene: SceneId,
    ratio: f64,
    name: &str,
    pick: fn(&Coefficients) -> Option<Estimate>,
) -> std::result::Result<(Estimate, String), Unmeasured> {
    paper_size(d)?;
    let s = d.scene(scene)?;
    let f = group(s, ratio)?;
    let e = pick(&f.paper.coefficients).ok_or_else(|| {
        format!(
            "{name} could not be fitted with an uncertainty: too few converged relaxations (two of its kind in each of at least two packings, to estimate the scatter between packings; {})",
            describe(s, f)
        )
    })?;
    Ok((e, describe(s, f)))
}

/// [`paper_estimate`] as a measurement, with the scatter of the packings fitted alone.
pub(super) fn coefficient(
    d: &AuditData,
    scene: SceneId,
    ratio: f64,
    name: &str,
    pick: fn(&Coefficients) -> Option<Estimate>,
) -> Outcome {
    let (e, why) = paper_estimate(d, scene, ratio, name, pick)?;
    let s = d.scene(scene)?;
    let each = per_packing_values(group(s, ratio)?, pick);
    measured_over(
        e.value,
        e.stderr,
        format!(
            "{name} = {} (packings alone: {}); {why}",
            super::rounding::pm(e.value, e.stderr),
            each.iter()
                .map(|v| super::rounding::sig(*v, 3))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        spread_of(s, &each),
    )
}

/// `a/b` with first-order error propagation.
pub(super) fn ratio_of(a: Estimate, b: Estimate) -> Estimate {
    let r = a.value / b.value;
    Estimate {
        value: r,
        stderr: r.abs() * ((a.stderr / a.value).powi(2) + (b.stderr / b.value).powi(2)).sqrt(),
    }
}

/// The converged rows of `kind` of a scene at the ratio nearest `ratio`.
pub(super) fn converged_rows(
    scene: &SceneResult,
    ratio: f64,
    kind: Kind,
) -> std::result::Result<Vec<&Row>, Unmeasured> {
    let f = group(scene, ratio)?;
    let rows: Vec<&Row> = scene
        .rows
        .iter()
        .filter(|r| r.kind == kind && r.converged && (r.ratio - f.ratio).abs() < 1e-6 * f.ratio)
        .collect();
    if rows.is_empty() {
        return Err(Unmeasured::from(format!(
            "no converged {kind:?} relaxation in scene {} at r_out/r_in = {:.1}",
            scene.scene, f.ratio
        )));
    }
    Ok(rows)
}

/// Mean and standard error of `f` over the packings, each packing's mean taken first (the
/// packings are the independent samples).
pub(super) fn per_packing_mean(rows: &[&Row], f: impl Fn(&Row) -> f64) -> (f64, f64, usize) {
    let means = packing_means(rows, f);
    let (m, se) = mean_se(&means);
    (m, se, means.len())
}

/// The mean of `f` over each packing's rows, packing by packing (by seed).
pub(super) fn packing_means(rows: &[&Row], f: impl Fn(&Row) -> f64) -> Vec<f64> {
    let seeds: std::collections::BTreeSet<u64> = rows.iter().map(|r| r.seed).collect();
    seeds
        .iter()
        .map(|&s| {
            let v: Vec<f64> = rows.iter().filter(|r| r.seed == s).map(|r| f(r)).collect();
            v.iter().sum::<f64>() / v.len() as f64
        })
        .collect()
}

/// [`per_packing_mean`] of the rows of `scene` as a measurement with its scatter.
pub(super) fn packing_mean_measured(
    scene: &SceneResult,
    rows: &[&Row],
    f: impl Fn(&Row) -> f64,
    evidence: impl FnOnce(usize) -> String,
) -> Outcome {
    let means = packing_means(rows, f);
    let (m, se) = mean_se(&means);
    measured_over(m, se, evidence(means.len()), spread_of(scene, &means))
}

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

fn pressure_points(d: &AuditData) -> Vec<(f64, f64)> {
    d.scaling.iter().map(|p| (p.dphi, p.pressure)).collect()
}

fn contact_points(d: &AuditData) -> Vec<(f64, f64)> {
    d.scaling
        .iter()
        .filter(|p| p.z_nonrattler > 4.0)
        .map(|p| (p.dphi, p.z_nonrattler - 4.0))
        .collect()
}

/// Eq. B4's κ1 or μ1 at Δφ (formula check).
fn b4(dphi: f64, kappa: bool) -> Outcome {
    let m = moduli(&PowerLaw::HERTZ, dphi).map_err(err_text)?;
    measured(
        if kappa { m.kappa1 } else { m.mu1 },
        0.0,
        format!("Eq. B4 with s = 0.5, t = 1, φ_c = 0.84 at Δφ = {dphi}"),
    )
}

/// The Fig. 5 window slope of Eq. 4 at `ratio` (formula check).
fn fig5_slope(ratio: f64) -> Outcome {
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

/// Δφ of the Fig. 3b packings by `reading`: mean and standard error over the packings.
fn dphi_of(d: &AuditData, reading: fn(&crate::packing::PackingMeta) -> Option<f64>) -> (f64, f64) {
    let v: Vec<f64> = d.packings.iter().filter_map(reading).collect();
    mean_se(&v)
}

/// The registry of this module's claims.
pub(super) fn claims() -> Vec<(&'static str, Measure)> {
    vec![
        ("packing.pressure_prefactor", |d| {
            let (a, se) = prefactor(&pressure_points(d), 1.5);
            measured(
                a,
                se,
                format!("mean of ln P − 1.5 ln Δφ over {}", sweep_note(d)),
            )
        }),
        ("packing.pressure_exponent", |d| {
            let f = crate::experiments::scaling::fit(&d.scaling).map_err(err_text)?;
            measured(
                f.pressure.exponent,
                f.pressure.exponent_stderr,
                format!("log–log fit over {}", sweep_note(d)),
            )
        }),
        ("packing.contact_prefactor", |d| {
            let (a, se) = prefactor(&contact_points(d), 0.5);
            measured(a, se, format!("mean of ln(Z_nr − 4) − 0.5 ln Δφ over {}; Z = 2(N_dd + N_wall)/N over non-rattlers", sweep_note(d)))
        }),
        ("packing.contact_exponent", |d| {
            let f = crate::experiments::scaling::fit(&d.scaling).map_err(err_text)?;
            measured(
                f.contacts.exponent,
                f.contacts.exponent_stderr,
                format!("log–log fit of Z_nr − 4 over {}", sweep_note(d)),
            )
        }),
        ("packing.phi_c", |d| {
            let mut phi_j: Vec<f64> = Vec::new();
            for p in &d.scaling {
                phi_j.push(p.phi_j);
            }
            let (m, se) = mean_se(&phi_j);
            measured(
                m,
                se,
                format!("mean own jamming point φ_J over {}", sweep_note(d)),
            )
        }),
        ("packing.dphi_readings_agree", |d| {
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
        }),
        ("theory.kappa1_0.1", |_| b4(0.1, true)),
        ("theory.kappa1_0.01", |_| b4(0.01, true)),
        ("theory.kappa1_0.001", |_| b4(0.001, true)),
        ("theory.mu1_0.1", |_| b4(0.1, false)),
        ("theory.mu1_0.01", |_| b4(0.01, false)),
        ("theory.mu1_0.001", |_| b4(0.001, false)),
        ("theory.fig5_slope_ratio10", |_| fig5_slope(10.0)),
        ("theory.fig5_slope_ratio1.3", |_| fig5_slope(1.3)),
        ("theory.harmonic_weaker", |_| {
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
        }),
        ("theory.one_minus_nu_exponent", |_| {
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
        }),
        ("theory.harmonic_exponent", |_| {
            let s = local_slope(&PowerLaw::HARMONIC, 1e-6, 64.0, PoissonMode::Exact)
                .map_err(err_text)?;
            measured(
                s,
                0.0,
                "local slope d ln α/d ln Δφ of Eq. 4 for harmonic contacts (s = 0, t = 0.5) at Δφ = 1e-6, r_out/r_in = 8".into(),
            )
        }),
        ("theory.slope_small_dphi", |_| {
            let s =
                local_slope(&PowerLaw::HERTZ, 1e-6, 4.0, PoissonMode::Exact).map_err(err_text)?;
            measured(
                s,
                0.0,
                "local slope d ln α/d ln Δφ of Eq. 4 (Hertz) at Δφ = 1e-6, r_out/r_in = 2".into(),
            )
        }),
        ("theory.alpha12_positive", |_| {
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
        }),
        ("theory.moduli_corrections_negative", |_| {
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
        }),
        ("hl.exponent_b0", |_| {
            let e = local_exponent_at(
                0.5,
                0.0,
                1e-12,
                Branch::physical(0.5, 0.0).map_err(err_text)?,
            )
            .map_err(err_text)?;
            measured(
                e,
                0.0,
                "local exponent d ln⟨σ⟩/d ln γ̇ of the closed form at a = 1/2, b = 0, γ̇ = 1e-12"
                    .into(),
            )
        }),
        ("hl.exponent_b1", |_| {
            let a = a_c(1.0).map_err(err_text)?;
            let e = local_exponent_at(a, 1.0, 1e-12, Branch::physical(a, 1.0).map_err(err_text)?)
                .map_err(err_text)?;
            measured(
                e,
                0.0,
                "local exponent of ⟨σ⟩ − σ_Y at a = a_c(1), γ̇ = 1e-12 (closed form)".into(),
            )
        }),
        ("hl.exponent_jammed_b0", |_| {
            let e = local_exponent_at(
                0.3,
                0.0,
                1e-12,
                Branch::physical(0.3, 0.0).map_err(err_text)?,
            )
            .map_err(err_text)?;
            measured(
                e,
                0.0,
                "local exponent of ⟨σ⟩ − σ_Y at a = 0.3 (jammed, below a_c = 1/2), b = 0, γ̇ = 1e-12 (closed form)".into(),
            )
        }),
        ("hl.newtonian_above_ac", |_| {
            // at γ̇ = 1e-6: ⟨σ⟩ − ⟨σ(0)⟩ is then ~1e-6 of ⟨σ(0)⟩, far above double-precision
            // cancellation (at 1e-12 it is 1e-11 of it and the exponent carries 1 % of noise)
            let e = local_exponent_at(
                0.6,
                1.0,
                1e-6,
                Branch::physical(0.6, 1.0).map_err(err_text)?,
            )
            .map_err(err_text)?;
            measured(
                e,
                0.0,
                "local exponent d ln(⟨σ⟩ − ⟨σ(0)⟩)/d ln γ̇ at a = 0.6 > a_c(1), b = 1, γ̇ = 1e-6 (closed form)".into(),
            )
        }),
        ("hl.chi_tilde_diverges", |_| {
            let (small, one) = (
                chi_tilde(0.01).map_err(err_text)?,
                chi_tilde(1.0).map_err(err_text)?,
            );
            measured(
                small / one,
                0.0,
                format!("χ̃(0.01)/χ̃(1) = {small:.4}/{one:.4} (closed form)"),
            )
        }),
        ("fig3b.alpha", |d| {
            coefficient(d, SceneId::Fig3b, 8.0, "α", |c| c.alpha)
        }),
        ("fig3b.b", |d| {
            coefficient(d, SceneId::Fig3b, 8.0, "B", |c| c.b)
        }),
        ("fig3b.alpha_positive", |d| {
            coefficient(d, SceneId::Fig3b, 8.0, "α", |c| c.alpha)
        }),
        ("fig3b.b_positive", |d| {
            coefficient(d, SceneId::Fig3b, 8.0, "B", |c| c.b)
        }),
        ("fig3b.dilation_dominates", dilation_dominates),
        ("fig3c.anisotropy_falls", anisotropy_falls),
        ("fig3c.s_l_half", |d| {
            let (a, why) = paper_estimate(d, SceneId::Fig3b, 8.0, "α", |c| c.alpha)?;
            let (b, _) = paper_estimate(d, SceneId::Fig3b, 8.0, "B", |c| c.b)?;
            let one_b = Estimate {
                value: 1.0 + b.value,
                stderr: b.stderr,
            };
            let s = ratio_of(one_b, a);
            let scene = d.scene(SceneId::Fig3b)?;
            let each: Vec<f64> = group(scene, 8.0)?
                .paper
                .per_packing
                .iter()
                .filter_map(|p| {
                    let (a, b) = (p.coefficients.alpha?, p.coefficients.b?);
                    Some((1.0 + b.value) / a.value)
                })
                .collect();
            measured_over(
                s.value,
                s.stderr,
                format!(
                    "(1 + B)/α of the paper's fit (α = {:.0}, B = {:.2}); {why}",
                    a.value, b.value
                ),
                spread_of(scene, &each),
            )
        }),
        ("symmetry.offdiag_below_10pct", |d| {
            paper_size(d)?;
            let s = d.scene(SceneId::Fig3b)?;
            let rows = converged_rows(s, 8.0, Kind::Dipolar)?;
            let max = rows
                .iter()
                .map(|r| r.response.stress.offdiag_ratio)
                .fold(0.0, f64::max);
            let (m, _, _) = per_packing_mean(&rows, |r| r.response.stress.offdiag_ratio);
            measured(
                max,
                0.0,
                format!(
                    "largest (|σ12| + |σ21|)/(|σ11| + |σ22|) of σ^b over {} converged dipolar relaxations (mean {m:.3}); {}",
                    rows.len(),
                    describe(s, group(s, 8.0)?)
                ),
            )
        }),
        ("symmetry.offdiag_average_vanishes", |d| {
            paper_size(d)?;
            let s = d.scene(SceneId::Fig3b)?;
            let rows = converged_rows(s, 8.0, Kind::Dipolar)?;
            packing_mean_measured(
                s,
                &rows,
                |r| {
                    r.response.stress.q_b
                        / r.response.stress.s_b.abs().max(r.response.stress.p_b.abs())
                },
                |k| {
                    format!(
                    "off-diagonal Q_b of σ^b over the larger of |P_b|, |S_b|, averaged over {} converged dipolar relaxations (both signs, all orientations), packing by packing (SE over {k} packings)",
                    rows.len()
                )
                },
            )
        }),
        ("symmetry.odd_term_vanishes", |d| {
            paper_size(d)?;
            let s = d.scene(SceneId::Fig3b)?;
            let f = group(s, 8.0)?;
            let g = f
                .odd_term
                .coefficients
                .gamma
                .ok_or("the odd term γ could not be fitted")?;
            let spread = f
                .odd_term
                .per_packing
                .iter()
                .filter_map(|p| p.coefficients.gamma)
                .map(|e| e.value)
                .collect::<Vec<_>>();
            let (_, se) = mean_se(&spread);
            measured_over(
                g.value,
                g.stderr.max(se),
                format!(
                    "γ of P_b − P_l = γ S_l + α S_l² pooled over both signs and every orientation (each packing alone: {spread:.3?}); {}",
                    describe(s, f)
                ),
                spread_of(s, &spread),
            )
        }),
        ("eq2.describes_data", describes_data),
        ("eq2.alpha_range_independent", alpha_range_independent),
        ("response.s_l_over_f2", |d| {
            geometric_ratio(d, Kind::Dipolar)
        }),
        ("response.p_l_over_f0", |d| {
            geometric_ratio(d, Kind::Isotropic)
        }),
        ("response.s_l_linear", |d| linearity(d, Kind::Dipolar)),
        ("response.p_l_linear", |d| linearity(d, Kind::Isotropic)),
        ("fig3b.theory_own_moduli", |d| {
            paper_size(d)?;
            let own = d
                .own_moduli_alpha
                .ok_or("this engine's moduli could not be measured on the first Fig. 3b packing")?;
            let (a, why) = paper_estimate(d, SceneId::Fig3b, 8.0, "α", |c| c.alpha)?;
            let r = Estimate {
                value: a.value / own.alpha,
                stderr: a.stderr / own.alpha,
            };
            let scene = d.scene(SceneId::Fig3b)?;
            let each: Vec<f64> = per_packing_values(group(scene, 8.0)?, |c| c.alpha)
                .iter()
                .map(|v| v / own.alpha)
                .collect();
            measured_over(
                r.value,
                r.stderr,
                format!(
                    "α_fit / α of Eq. 4 from this engine's measured κ0, μ0, κ1, μ1 (packing seed {}, r_out/r_in = {}: {:.0}); {why}",
                    own.seed, own.ratio, own.alpha
                ),
                spread_of(scene, &each),
            )
        }),
    ]
}

/// Under dipolar forcing, `P_b > |S_b|` once `|S_l| ≳ 1/α` (the paper's α ≃ 4400): the
/// fraction of the converged relaxations beyond `2/4400` in which it holds (binomial error).
fn dilation_dominates(d: &AuditData) -> Outcome {
    paper_size(d)?;
    let s = d.scene(SceneId::Fig3b)?;
    let rows = converged_rows(s, 8.0, Kind::Dipolar)?;
    let beyond: Vec<&&Row> = rows
        .iter()
        .filter(|r| r.response.stress.s_l.abs() > 2.0 / 4400.0)
        .collect();
    if beyond.is_empty() {
        return Err(Unmeasured::from(format!(
            "no converged dipolar relaxation with |S_l| > 2/4400 = {:.1e} (the largest converged |S_l| is {:.1e})",
            2.0 / 4400.0,
            rows.iter().map(|r| r.response.stress.s_l.abs()).fold(0.0, f64::max)
        )));
    }
    let n = beyond.len() as f64;
    let k = beyond
        .iter()
        .filter(|r| r.response.stress.p_b > r.response.stress.s_b.abs())
        .count() as f64;
    let p = k / n;
    measured(
        p,
        (p * (1.0 - p) / n).sqrt(),
        format!(
            "{k} of {n} converged dipolar relaxations with |S_l| > 2/α = 4.5e-4 have P_b > |S_b|"
        ),
    )
}

/// Fig. 3c: the slope of the anisotropy `|S_b|/(|S_b| + |P_b|)` against `log10 |S_l|` over the
/// converged dipolar relaxations (least squares; its standard error).
fn anisotropy_falls(d: &AuditData) -> Outcome {
    paper_size(d)?;
    let s = d.scene(SceneId::Fig3b)?;
    let rows = converged_rows(s, 8.0, Kind::Dipolar)?;
    let x: Vec<f64> = rows
        .iter()
        .map(|r| r.response.stress.s_l.abs().log10())
        .collect();
    let y: Vec<f64> = rows
        .iter()
        .map(|r| {
            let (p, q) = (r.response.stress.p_b.abs(), r.response.stress.s_b.abs());
            q / (p + q)
        })
        .collect();
    let ones = vec![1.0; x.len()];
    let f = least_squares(&[ones, x], &y).map_err(err_text)?;
    measured(
        f.coef[1],
        f.stderr[1],
        format!(
            "slope of |S_b|/(|S_b| + |P_b|) against log10 |S_l| over {} converged dipolar relaxations; {}",
            rows.len(),
            describe(s, group(s, 8.0)?)
        ),
    )
}

/// Eq. 2 "describes our data well even where the nonlinear terms are comparable to or larger
/// than the linear ones": the share of the variance of `P_b − P_l` that `α S_l²` explains
/// over the converged dipolar relaxations with `α |S_l| ≥ 1`, packing by packing.
fn describes_data(d: &AuditData) -> Outcome {
    let (a, why) = paper_estimate(d, SceneId::Fig3b, 8.0, "α", |c| c.alpha)?;
    let s = d.scene(SceneId::Fig3b)?;
    let rows = converged_rows(s, 8.0, Kind::Dipolar)?;
    let strong: Vec<&Row> = rows
        .iter()
        .copied()
        .filter(|r| a.value * r.response.stress.s_l.abs() >= 1.0)
        .collect();
    let mut seeds: Vec<u64> = strong.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let r2: Vec<f64> = seeds
        .iter()
        .filter_map(|&seed| {
            let own: Vec<&Row> = strong.iter().copied().filter(|r| r.seed == seed).collect();
            let y: Vec<f64> = own
                .iter()
                .map(|r| r.response.stress.p_b - r.response.stress.p_l)
                .collect();
            if y.len() < 3 {
                return None;
            }
            let mean = y.iter().sum::<f64>() / y.len() as f64;
            let tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
            let res: f64 = own
                .iter()
                .zip(&y)
                .map(|(r, v)| (v - a.value * r.response.stress.s_l.powi(2)).powi(2))
                .sum();
            (tot > 0.0).then(|| 1.0 - res / tot)
        })
        .collect();
    if r2.len() < 2 {
        return Err(Unmeasured::from(format!(
            "fewer than two packings with three converged relaxations where α |S_l| ≥ 1 ({} such relaxations); {why}",
            strong.len()
        )));
    }
    let (m, se) = mean_se(&r2);
    measured_over(
        m,
        se,
        format!(
            "R² of P_b − P_l = α S_l² (α = {:.0} pooled) over the {} converged dipolar relaxations with α |S_l| ≥ 1, per packing {r2:.3?}; {why}",
            a.value,
            strong.len()
        ),
        spread_of(s, &r2),
    )
}

/// `S_l/((D N_l/A_l) f2)` or `P_l/((D N_l/A_l) f0)` (supplement): one by the geometry of the
/// ring, a formula check, averaged over the converged relaxations of Fig. 3b at the smallest
/// amplitude (where the ring has not moved).
fn geometric_ratio(d: &AuditData, kind: Kind) -> Outcome {
    let s = d.scene(SceneId::Fig3b)?;
    let amp = |r: &Row| r.f0.abs().max(r.f2.abs());
    let smallest = s
        .rows
        .iter()
        .filter(|r| r.kind == kind)
        .map(amp)
        .fold(f64::INFINITY, f64::min);
    let v: Vec<f64> = s
        .rows
        .iter()
        .filter(|r| {
            r.kind == kind && r.converged && amp(r) == smallest && r.response.stress.n_l > 0
        })
        .map(|r| {
            let dn_a = r.response.stress.n_l as f64 / (std::f64::consts::TAU * r.r_in);
            match kind {
                Kind::Isotropic => r.response.stress.p_l / (dn_a * r.f0),
                _ => r.response.stress.s_l / (dn_a * r.f2),
            }
        })
        .collect();
    if v.len() < 2 {
        return Err(Unmeasured::from(format!(
            "fewer than two {kind:?} relaxations"
        )));
    }
    let (m, se) = mean_se(&v);
    measured(
        m,
        se,
        format!(
            "mean over {} converged {kind:?} relaxations of the Fig. 3b scene at the smallest amplitude {smallest:e} of the local stress over (D N_l/A_l) × amplitude",
            v.len()
        ),
    )
}

/// `S_l ∝ f2` (`P_l ∝ f0`) for `f ≲ P_init` (Appendix A): `S_l/f2` at the largest converged
/// amplitude up to P_init over `S_l/f2` at the smallest, per packing, averaged.
fn linearity(d: &AuditData, kind: Kind) -> Outcome {
    paper_size(d)?;
    let s = d.scene(SceneId::Fig3b)?;
    let rows = converged_rows(s, 8.0, kind)?;
    let p_init = d
        .packings
        .iter()
        .map(|m| m.state.pressure)
        .fold(f64::INFINITY, f64::min);
    let amp = |r: &Row| if kind == Kind::Isotropic { r.f0 } else { r.f2 };
    let per = |r: &Row| {
        if kind == Kind::Isotropic {
            r.response.stress.p_l / r.f0
        } else {
            r.response.stress.s_l / r.f2
        }
    };
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let mut ratios = Vec::new();
    let mut top = 0.0f64;
    for &seed in &seeds {
        let own: Vec<&&Row> = rows
            .iter()
            .filter(|r| r.seed == seed && amp(r).abs() <= p_init)
            .collect();
        let lo = own
            .iter()
            .min_by(|a, b| amp(a).abs().total_cmp(&amp(b).abs()));
        let hi = own
            .iter()
            .max_by(|a, b| amp(a).abs().total_cmp(&amp(b).abs()));
        if let (Some(lo), Some(hi)) = (lo, hi) {
            if amp(hi).abs() > 2.0 * amp(lo).abs() {
                ratios.push(per(hi) / per(lo));
                top = top.max(amp(hi).abs());
            }
        }
    }
    if ratios.len() < 2 {
        return Err(
            "fewer than two packings with converged relaxations over a factor 2 in amplitude"
                .into(),
        );
    }
    let (m, se) = mean_se(&ratios);
    measured_over(
        m,
        se,
        format!(
            "local stress per unit amplitude at the largest converged amplitude ≤ P_init (up to {top:.1e}) over that at the smallest, per packing {ratios:.3?}"
        ),
        spread_of(s, &ratios),
    )
}

/// α fitted up to the largest forcing over α up to the smallest forcing that resolves it
/// ([`crate::experiments::forcing_range`]), on Fig. 3b's converged dipolar relaxations; the
/// evidence lists the whole ladder beside Eq. 4's small-forcing α.
fn alpha_range_independent(d: &AuditData) -> Outcome {
    paper_size(d)?;
    let s = d.scene(SceneId::Fig3b)?;
    let f = group(s, 8.0)?;
    let rungs = crate::experiments::forcing_range::ladder(s, f);
    let (r, each, low, top) =
        crate::experiments::forcing_range::range_ratio(&rungs).ok_or_else(|| {
            Unmeasured::from(format!(
                "fewer than two forcing ranges with a resolved α (α ≥ 2σ); {}",
                describe(s, f)
            ))
        })?;
    let ladder: Vec<String> = rungs
        .iter()
        .map(|g| {
            format!(
                "|f2| ≤ {:.0e} (S_max = {:.1e}, {} relaxations): {}",
                g.amplitude,
                g.s_max,
                g.fits.relaxations,
                g.alpha()
                    .map_or("n/a".into(), |a| super::rounding::pm(a.value, a.stderr))
            )
        })
        .collect();
    measured_over(
        r.value,
        r.stderr,
        format!(
            "α up to |f2| = {:.0e} over α up to {:.0e}; ladder {}; Eq. 4 (the small-forcing limit of a weakly nonlinear expansion) at this Δφ and ring: {}; {}",
            top.amplitude,
            low.amplitude,
            ladder.join("; "),
            f.alpha_theory.map_or("n/a".into(), |t| format!("{t:.0}")),
            describe(s, f)
        ),
        spread_of(s, &each),
    )
}
