//! Measurements behind the claims: theory claims exactly, packing claims from a scaling sweep,
//! response claims from the Fig. 3b scene (small by default, paper size with `full`).

use super::claims::Measured;
use crate::contact::Law;
pub(super) use crate::experiments::fit::mean_se;
use crate::experiments::response::{respond, Response, ResponseSpec};
use crate::experiments::run::Kind;
use crate::experiments::run::{
    first_packing, packing_dirs, prepare_packings, rows_csv, run_scene_cached, SceneResult,
};
use crate::experiments::scaling::{sweep, ScalingPoint};
use crate::experiments::scene::Scene;
use crate::experiments::speed_accuracy::{self, Point as SpeedPoint};
use crate::experiments::stability_map::{stability_map, MapSpec, StabilityMap};
use crate::forcing::EdgeRule;
use crate::geometry::Vec2;
use crate::minimise::System;
use crate::packing::Packing;
use crate::packing::{PackingSpec, Target};
use crate::theory::continuum::{alpha, moduli, window_slope, PoissonMode, PowerLaw};
use crate::theory::hebraud_lequeux::closed_form::{a_c, Branch};
use crate::theory::hebraud_lequeux::flow::local_exponent_at;
use crate::Result;
use std::path::Path;

/// What an audit run measured (inputs of the claims, the plots and the findings).
pub struct AuditData {
    /// Hertz packings over Δφ (several seeds).
    pub scaling: Vec<ScalingPoint>,
    /// N of the scaling sweep.
    pub scaling_n: usize,
    /// The Fig. 3b scene.
    pub fig3b: SceneResult,
    /// Whether paper sizes were used.
    pub full: bool,
    /// The largest dipolar forcing of the Fig. 3b scene on its first packing under each
    /// ring-edge rule: (rule, response).
    pub edge_rules: EdgeRuleResponses,
    /// Where each method fails and whether the failure is seen.
    pub stability_map: StabilityMap,
    /// The Fig. S9 quasistatic ramp scene.
    pub s9: Option<SceneResult>,
    /// Figs. S4–S6: dipolar, isotropic and combined sweeps at ratio 2 (`None`: not run, see
    /// `failures`; likewise below).
    pub s4_s6: Option<SceneResult>,
    /// Fig. 4a: sweeps over Δφ at ratio 2.
    pub fig4a: Option<SceneResult>,
    /// Fig. 4b: dipolar sweeps at ratios 2, 4, 8.
    pub fig4b: Option<SceneResult>,
    /// Fig. S7: dipolar sweeps at ratio 2 for several N.
    pub s7: Option<SceneResult>,
    /// Fig. S8: ratio 8 measured at r_res = 4 r_in.
    pub s8: Option<SceneResult>,
    /// Packings that could not be made and scenes that could not run, with the reason; their
    /// claims are inconclusive.
    pub failures: Vec<String>,
    /// Speed against accuracy of α: the committed `reference/speed_accuracy.csv`, rerun with
    /// `full`.
    pub speed_accuracy: Vec<SpeedPoint>,
    /// Fig. 3a: the force chains of the same packing before and after that forcing under the
    /// default edge rule (`None` when the scene has no dipolar forcing or no packing).
    pub force_chains: Option<ForceChains>,
}

/// (edge rule, response) pairs.
pub type EdgeRuleResponses = Vec<(String, Response)>;

/// One disk–disk contact drawn as the segment between the two centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainSegment {
    pub from: Vec2,
    pub to: Vec2,
    /// Contact force magnitude (units of k).
    pub force: f64,
}

/// The disk–disk contacts of a packing before and after a dipolar forcing (Fig. 3a).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceChains {
    /// Wall radius r_a (the arena circle).
    pub arena_radius: f64,
    /// Forcing-ring radius.
    pub r_in: f64,
    /// Dipolar amplitude of the forced state.
    pub f2: f64,
    /// Contacts of the unforced packing.
    pub before: Vec<ChainSegment>,
    /// Contacts of the relaxed forced state.
    pub after: Vec<ChainSegment>,
}

impl ForceChains {
    /// The disk–disk contacts of `packing` and of `relaxed` (its state relaxed under the ring
    /// forcing of radius `r_in`, amplitude `f2`); wall contacts are left out.
    pub fn new(packing: &Packing, relaxed: &mut System, r_in: f64, f2: f64) -> ForceChains {
        let segments = |pos: &[Vec2], contacts: Vec<crate::contact::Contact>| {
            contacts
                .into_iter()
                .filter_map(|c| {
                    let j = usize::try_from(c.j).ok()?;
                    Some(ChainSegment {
                        from: pos[c.i],
                        to: pos[j],
                        force: c.force,
                    })
                })
                .collect()
        };
        let after = relaxed.contacts();
        ForceChains {
            arena_radius: packing.arena.radius,
            r_in,
            f2,
            before: segments(&packing.disks.pos, packing.contacts()),
            after: segments(&relaxed.disks.pos, after),
        }
    }
}

/// Δφ of the scaling sweep.
pub const SCALING_DPHI: [f64; 4] = [0.003, 0.01, 0.03, 0.1];

/// Runs the simulations the claims need; `step(label)` reports progress.
pub fn collect(full: bool, out: &Path, step: &(dyn Fn(&str) + Sync)) -> Result<AuditData> {
    let n = if full { 1700 } else { 700 };
    step(&format!(
        "scaling sweep: N = {n}, 3 seeds × {} Δφ",
        SCALING_DPHI.len()
    ));
    let spec = PackingSpec::new(n, Law::Hertz, Target::Dphi(0.01));
    let scaling = sweep(&spec, &[1, 2, 3], &SCALING_DPHI)?;
    // every scene's packings in one parallel batch, shared between scenes (Figs. 3b, 4b,
    // S8 and S9 use the same 1700-disk packings; Figs. 4a and S4–S6 the same 1000-disk ones)
    let names = ["fig3b", "s9", "s4-s6", "fig4a", "fig4b", "s7", "s8"];
    let scenes = names
        .iter()
        .map(|n| Scene::load(n))
        .collect::<Result<Vec<_>>>()?;
    let cache = out.join("packings");
    step(&format!("packings of {} scenes", scenes.len()));
    let failed = prepare_packings(&scenes, full, &cache)?;
    let mut failures: Vec<String> = failed
        .iter()
        .map(|(dir, e)| format!("packing {} could not be made: {e}", dir.display()))
        .collect();
    let mut results = Vec::new();
    for (name, scene) in names.iter().zip(&scenes) {
        let blocked = packing_dirs(scene, full, &cache)
            .into_iter()
            .find(|d| failed.iter().any(|(f, _)| f == d));
        let r = match blocked {
            Some(dir) => Err(format!(
                "scene {name} not run: its packing {} could not be made",
                dir.display()
            )),
            None => {
                step(&format!("scene {name}"));
                run_scene_cached(scene, full, &cache, &|_, _| {})
                    .map_err(|e| format!("scene {name} failed: {e}"))
            }
        };
        match r {
            Ok(r) => {
                crate::io::write_atomic(
                    &out.join(name).join("relaxations.csv"),
                    rows_csv(&r.rows).as_bytes(),
                )?;
                results.push(Some(r));
            }
            Err(e) => {
                failures.push(e);
                results.push(None);
            }
        }
    }
    let mut results = results.into_iter();
    let mut next = || results.next().flatten();
    let fig3b = next().ok_or_else(|| crate::IsojamError::NotConverged {
        what: "the Fig. 3b scene".into(),
        detail: failures.join("; "),
    })?;
    let (s9, s4_s6, fig4a, fig4b, s7, s8) = (next(), next(), next(), next(), next(), next());
    step("ring-edge rules and force chains");
    let (edge_rules, force_chains) = edge_rule_comparison(&scenes[0], full, &cache, &fig3b)?;
    let scene = &scenes[0];
    step("stability map");
    let stability_map = stability_map(&MapSpec::default())?;
    let speed_accuracy = if full {
        step("speed against accuracy (grid rerun)");
        // the grid shares the scenes' packing cache: its N = 1700 and 6700/13000 packings are
        // those of Fig. 3b and S7
        let points = speed_accuracy::run_grid(
            scene,
            &speed_accuracy::default_grid(),
            out,
            &crate::decks::speed::installed_engines(),
            &|_, _| {},
        )?;
        crate::io::write_atomic(
            &out.join("speed_accuracy.csv"),
            speed_accuracy::to_csv(&points).as_bytes(),
        )?;
        points
    } else {
        speed_accuracy::from_csv(
            speed_accuracy::REFERENCE_CSV,
            "reference/speed_accuracy.csv",
        )?
    };
    Ok(AuditData {
        scaling,
        scaling_n: n,
        fig3b,
        full,
        edge_rules,
        stability_map,
        s9,
        s4_s6,
        fig4a,
        fig4b,
        s7,
        s8,
        failures,
        speed_accuracy,
        force_chains,
    })
}

/// The first packing of the scene under its largest dipolar amplitude with each edge rule,
/// and its force chains before and after that forcing under the default rule.
fn edge_rule_comparison(
    scene: &Scene,
    full: bool,
    cache: &Path,
    result: &SceneResult,
) -> Result<(EdgeRuleResponses, Option<ForceChains>)> {
    let sc = if full { scene.full() } else { scene.clone() };
    let (Some(fit), Some(&f2)) = (
        result.fits.first(),
        sc.forcing.dipolar.iter().max_by(|a, b| a.total_cmp(b)),
    ) else {
        return Ok((Vec::new(), None));
    };
    let Some(packing) = first_packing(scene, full, cache)? else {
        return Ok((Vec::new(), None));
    };
    let mut out = Vec::new();
    let mut chains = None;
    for rule in [EdgeRule::Dynamic, EdgeRule::Frozen, EdgeRule::default()] {
        let mut spec = ResponseSpec::new(fit.r_in, 0.0, f2);
        spec.edge = rule;
        let (r, mut state) = respond(&packing, &spec)?;
        if rule == EdgeRule::default() {
            chains = Some(ForceChains::new(&packing, &mut state.system, fit.r_in, f2));
        }
        out.push((format!("{rule:?}"), r));
    }
    Ok((out, chains))
}

/// An error as the text of an inconclusive verdict.
fn err_text<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Prefactor `A` of `y = A x^e` with the exponent fixed: mean of `ln y − e ln x`.
fn prefactor(points: &[(f64, f64)], e: f64) -> (f64, f64) {
    let logs: Vec<f64> = points.iter().map(|(x, y)| y.ln() - e * x.ln()).collect();
    let (m, se) = mean_se(&logs);
    (m.exp(), m.exp() * se)
}

/// The measurement of claim `id`, or the reason there is none.
pub fn measure(id: &str, d: &AuditData) -> std::result::Result<Measured, String> {
    let hertz = PowerLaw::HERTZ;
    let pz: Vec<(f64, f64)> = d.scaling.iter().map(|p| (p.dphi, p.pressure)).collect();
    let zz: Vec<(f64, f64)> = d
        .scaling
        .iter()
        .filter(|p| p.z_nonrattler > 4.0)
        .map(|p| (p.dphi, p.z_nonrattler - 4.0))
        .collect();
    let sweep_note = format!(
        "{} Hertz packings, N = {}, seeds 1–3, Δφ ∈ {:?} (quench, φ_J re-searched after compression)",
        d.scaling.len(),
        d.scaling_n,
        SCALING_DPHI
    );
    let fit = || crate::experiments::scaling::fit(&d.scaling).map_err(err_text);
    let f3 = d.fig3b.fits.first();
    let small = |what: &str| -> std::result::Result<(), String> {
        if d.full {
            Ok(())
        } else {
            let r_in = f3.map_or(0.0, |f| f.r_in);
            Err(format!(
                "{what} measured on the small default scene (N = 1700, r_in = {r_in:.2}) differs from the paper's condition (N ≈ 6700, r_in ≈ 5.5); run `isojam audit --full`"
            ))
        }
    };
    Ok(match id {
        "packing.pressure_prefactor" => {
            let (a, se) = prefactor(&pz, 1.5);
            Measured {
                value: a,
                uncertainty: se,
                evidence: format!("mean of ln P − 1.5 ln Δφ over {sweep_note}"),
            }
        }
        "packing.pressure_exponent" => {
            let f = fit()?;
            Measured {
                value: f.pressure.exponent,
                uncertainty: f.pressure.exponent_stderr,
                evidence: format!("log–log fit over {sweep_note}"),
            }
        }
        "packing.contact_prefactor" => {
            let (a, se) = prefactor(&zz, 0.5);
            Measured { value: a, uncertainty: se, evidence: format!("mean of ln(Z_nr − 4) − 0.5 ln Δφ over {sweep_note}; Z = 2(N_dd + N_wall)/N over non-rattlers") }
        }
        "packing.contact_exponent" => {
            let f = fit()?;
            Measured {
                value: f.contacts.exponent,
                uncertainty: f.contacts.exponent_stderr,
                evidence: format!("log–log fit of Z_nr − 4 over {sweep_note}"),
            }
        }
        "theory.kappa1_0.1" | "theory.kappa1_0.001" | "theory.mu1_0.1" | "theory.mu1_0.001" => {
            let dphi = if id.ends_with("0.1") { 0.1 } else { 0.001 };
            let m = moduli(&hertz, dphi).map_err(err_text)?;
            let v = if id.contains("kappa") {
                m.kappa1
            } else {
                m.mu1
            };
            Measured {
                value: v,
                uncertainty: 0.0,
                evidence: format!("Eq. B4 with s = 0.5, t = 1, φ_c = 0.84 at Δφ = {dphi}"),
            }
        }
        "theory.fig5_slope_ratio10" | "theory.fig5_slope_ratio1.3" => {
            let ratio: f64 = if id.ends_with("10") { 10.0 } else { 1.3 };
            let s = window_slope(&hertz, 1e-3, 1e-1, ratio * ratio, PoissonMode::Exact)
                .map_err(err_text)?;
            Measured {
                value: s,
                uncertainty: 0.0,
                evidence: format!(
                    "ln α(0.1)/α(0.001) / ln 100 from Eq. 4 with exact ν, r_out/r_in = {ratio}"
                ),
            }
        }
        "theory.harmonic_weaker" => {
            let h = alpha(&hertz, 0.01, 64.0, PoissonMode::Exact)
                .map_err(err_text)?
                .alpha;
            let g = alpha(&PowerLaw::HARMONIC, 0.01, 64.0, PoissonMode::Exact)
                .map_err(err_text)?
                .alpha;
            Measured {
                value: g / h,
                uncertainty: 0.0,
                evidence: format!(
                    "α_harmonic = {g:.4e}, α_Hertz = {h:.4e} at Δφ = 0.01, r_out/r_in = 8"
                ),
            }
        }
        "hl.exponent_b0" => {
            let e = local_exponent_at(
                0.5,
                0.0,
                1e-12,
                Branch::physical(0.5, 0.0).map_err(err_text)?,
            )
            .map_err(err_text)?;
            Measured {
                value: e,
                uncertainty: 0.0,
                evidence:
                    "local exponent d ln⟨σ⟩/d ln γ̇ of the closed form at a = 1/2, b = 0, γ̇ = 1e-12"
                        .into(),
            }
        }
        "hl.exponent_b1" => {
            let a = a_c(1.0).map_err(err_text)?;
            let e = local_exponent_at(a, 1.0, 1e-12, Branch::physical(a, 1.0).map_err(err_text)?)
                .map_err(err_text)?;
            Measured {
                value: e,
                uncertainty: 0.0,
                evidence: "local exponent of ⟨σ⟩ − σ_Y at a = a_c(1), γ̇ = 1e-12 (closed form)"
                    .into(),
            }
        }
        "response.alpha_fig3b" | "response.b_fig3b" => {
            let is_alpha = id == "response.alpha_fig3b";
            let name = if is_alpha { "α" } else { "B" };
            let e = f3
                .and_then(|f| if is_alpha { f.alpha } else { f.b })
                .ok_or("no elastic dipolar relaxations to fit")?;
            small(&format!("{name} = {:.3e} ± {:.1e}", e.value, e.stderr))?;
            Measured {
                value: e.value,
                uncertainty: e.stderr,
                evidence: fig3b_note(d),
            }
        }
        "s9.z_cons_end" | "s9.displacement_tails" => {
            let sc = d.s9.as_ref().ok_or("the Fig. S9 scene was not run")?;
            let note = sc.fits.first().map_or(String::new(), |f| {
                format!(
                    "Fig. S9 ramp: N = {}, Δφ = {:.4}, r_out/r_in = {:.1}, r_in = {:.2}, {} packing(s), each step from the previous state",
                    f.n, f.dphi, f.ratio, f.r_in, f.packings
                )
            });
            let nearest = |f2: f64| {
                sc.rows
                    .iter()
                    .min_by(|a, b| (a.f2.abs() - f2).abs().total_cmp(&(b.f2.abs() - f2).abs()))
            };
            if id == "s9.z_cons_end" {
                let (first, last) = (sc.rows.first(), sc.rows.last());
                let (Some(first), Some(last)) = (first, last) else {
                    return Err("no ramp steps".into());
                };
                Measured {
                    value: last.response.z_cons,
                    uncertainty: 0.0,
                    evidence: format!(
                        "{note}; Z_cons = {:.2} at |f2| = {:.1e}, {:.2} at |f2| = {:.1e} (one packing: no error bar)",
                        first.response.z_cons,
                        first.f2.abs(),
                        last.response.z_cons,
                        last.f2.abs()
                    ),
                }
            } else {
                let mut parts = Vec::new();
                let mut matched = 0;
                for (f2, paper) in [(1e-3, "gaussian-like"), (2e-3, "exponential")] {
                    let row = nearest(f2).ok_or("no ramp steps")?;
                    let t = row
                        .response
                        .displacement_tails
                        .ok_or("no displacement distribution")?;
                    matched += usize::from(t.verdict == paper);
                    parts.push(format!(
                        "|f2| = {:.1e}: {} (KS to Gaussian {:.3}, to Laplace {:.3}; kurtosis {:.2})",
                        row.f2.abs(),
                        t.verdict,
                        t.ks_gaussian,
                        t.ks_laplace,
                        row.response.displacement_kurtosis
                    ));
                }
                Measured {
                    value: matched as f64 / 2.0,
                    uncertainty: 0.0,
                    evidence: format!("{note}; {}", parts.join("; ")),
                }
            }
        }
        "response.offdiag_below_10pct" => {
            let el: Vec<f64> = d
                .fig3b
                .rows
                .iter()
                .filter(|r| r.elastic && r.kind == Kind::Dipolar)
                .map(|r| r.response.offdiag_ratio)
                .collect();
            if el.is_empty() {
                return Err("no elastic relaxations".into());
            }
            let max = el.iter().cloned().fold(0.0, f64::max);
            let (m, _) = mean_se(&el);
            Measured {
                value: max,
                uncertainty: 0.0,
                evidence: format!(
                    "largest of {} elastic dipolar relaxations (mean {m:.3}); {}",
                    el.len(),
                    fig3b_note(d)
                ),
            }
        }
        "response.s_l_over_f2" => {
            let v: Vec<f64> = d
                .fig3b
                .rows
                .iter()
                .filter(|r| r.f2 != 0.0 && r.response.n_l > 0)
                .map(|r| {
                    r.response.s_l
                        / (r.response.n_l as f64 / (std::f64::consts::TAU * r.r_in) * r.f2)
                })
                .collect();
            if v.len() < 2 {
                return Err("no dipolar relaxations".into());
            }
            let (m, se) = mean_se(&v);
            Measured {
                value: m,
                uncertainty: se,
                evidence: format!(
                    "mean over {} dipolar relaxations of S_l/((D N_l/A_l) f2); {}",
                    v.len(),
                    fig3b_note(d)
                ),
            }
        }
        other => {
            return super::scene_claims::measure(other, d)
                .or_else(|| super::hl_claims::measure(other))
                .unwrap_or_else(|| Err(format!("no measurement is implemented for `{other}` yet")))
        }
    })
}

fn fig3b_note(d: &AuditData) -> String {
    match d.fig3b.fits.first() {
        Some(f) => format!(
            "Fig. 3b scene: N = {}, Δφ = {:.4}, r_out/r_in = {:.1}, r_in = {:.2}, {} packings, {} of {} relaxations elastic, α(theory, O'Hern) = {}",
            f.n,
            f.dphi,
            f.ratio,
            f.r_in,
            f.packings,
            f.elastic,
            f.relaxations,
            f.alpha_theory.map_or("n/a".into(), |a| format!("{a:.0}"))
        ),
        None => "Fig. 3b scene: no fit".into(),
    }
}
