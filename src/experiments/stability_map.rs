//! Stability map: where each method fails, and that the failure is seen.
//!
//! Each scan varies one parameter of one method on cheap inputs (one N = 500 Hertz packing at
//! Δφ = 0.03, a coarse Hébraud–Lequeux mesh, Eq. 4). Every row is classified by what the code
//! itself reports — a [`Termination`], a typed error, the elastic flag — and the result is
//! looked at independently; a row is `detected` unless the method reported success on a result
//! that independent look finds broken (a silent failure). The scans, their criteria and the
//! limits measured on the default map (seed 1):
//!
//! * **FIRE, damped dynamics — time step.** Linear stability of the relaxed packing: the force
//!   tolerance is unreachable on purpose (the start is balanced to max|F| ≈ 8e-13), so a stable
//!   step runs its budget (`stable`) while an unstable one amplifies round-off past the
//!   divergence factor 1e6 within tens of steps (`diverged`). Independent look: final max|F|
//!   above 10× the initial one (a stable run ends below it), or non-finite. Measured: damped
//!   (γ = 0.2, drag in both half-kicks) stable at dt = 1.75, diverged at 1.8; FIRE stable at 2.8, diverged at 2.9 (its
//!   step halving on uphill motion rescues steps beyond the Verlet limit, except when round-off
//!   passes 1e6 within the first `n_delay` = 20 steps, in which dt may not shrink). Harmonic
//!   estimates ([`harmonic_steps`]): Gershgorin bound 1.55 ≤ limit ≤ stiffest-pair 3.12.
//! * **Hébraud–Lequeux explicit scheme — time step** (`Initial::Fluidised`, a = 1, b = 0,
//!   μγ̇ = 0.1, 50 nodes per unit, 5000 steps): `stable` while the run ends
//!   [`TheoryError::NotConverged`] by its budget, a typed [`TheoryError::UnstableStep`] beyond
//!   the limit. Independent look: a returned Γ must match the implicit solver's to 1e-3.
//!   Measured: stable at 6e-5, unstable at 7e-5; the forward-Euler positivity bound is
//!   6.35e-5 at the initial Γ = 0.2 (Γ rises to 0.24, lowering it to 5.6e-5: the bound is
//!   sufficient, not necessary).
//! * **Unjamming — Δφ of the relaxed state.** The packing set to φ_J + Δφ and relaxed by FIRE
//!   with the energy floor 1e-16 per disk (O'Hern et al. 2003): `converged` (jammed),
//!   `unjammed` ([`Termination::EnergyFloor`]) or `marginal` (budget or stagnation). Independent
//!   look: a converged state must keep Z ≥ 4 over non-rattlers (isostatic, wall contacts
//!   counted). Measured: converged down to Δφ = 1e-3 (Z_nr 4.08), marginal within the φ_J
//!   bracket width 1e-4, unjammed (every disk a rattler) at Δφ ≤ −1e-4.
//! * **Generator — target Δφ** below the jamming-point resolution: a typed
//!   [`crate::IsojamError::InvalidParameter`] on `dphi`.
//! * **Ring forcing — f2** (ratio r_out/r_in = 2, f0 = 0): `elastic` or `plastic` by
//!   [`Response::is_elastic`] with [`ELASTIC_MIN_KEPT`]. Independent look: the largest
//!   displacement per unit f2 more than twice that of the smallest f2 (linear response keeps
//!   it constant; it varies by ≤ 1.3× over the elastic rows). Measured: elastic at f2 = 1e-4
//!   (97.7 % of contacts kept), flagged from 3e-4 (with the map's 3e4-iteration budget it
//!   stagnates, chattering, at 94 % kept; given 1e5 iterations it converges at 75.6 % kept,
//!   displacement/f2 ×4.4 — an avalanche either way); 1e-3 keeps 72 %, 3e-3 8 %.
//! * **α of Eq. 4 — r_out/r_in − 1 → 0** (Hertz, exact ν, Δφ of the map): finite and linear
//!   in ρ − 1 ([`alpha_thin_ring_slope`]); r_out/r_in ≤ 1 is a typed
//!   [`TheoryError::InvalidParameter`] on `ratio` (ρ ≤ 1 on `rho`). Independent look:
//!   |α/((ρ−1)·slope) − 1| ≤ ρ − 1 (the first correction is ≈ 0.7 (ρ − 1)), up to 1e-9 rounding.

use super::response::{respond, Method, Response, ResponseSpec, ELASTIC_MIN_KEPT};
use crate::contact::{Law, WALL};
use crate::forcing::Ring;
use crate::minimise::Relaxer;
use crate::minimise::{
    Criteria, DampedParams, Fire, FireParams, NoExternal, System, Termination, Tolerance,
};
use crate::observables::NetworkStats;
use crate::packing::dphi::Z_ISOSTATIC;
use crate::packing::JammingSearch;
use crate::packing::{generate, set_packing_fraction, Packing, PackingSpec, Target};
use crate::theory::continuum::{
    alpha, alpha_thin_ring_slope, rho_from_ratio, PoissonMode, PowerLaw,
};
use crate::theory::hebraud_lequeux::time_solver::{
    explicit_step_bound, solve_steady, Grid, Initial, Options, Scheme,
};
use crate::theory::TheoryError;
use crate::Result;
use serde::Serialize;

/// What one row found.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Reached its criterion with a meaningful result (a jammed relaxation, a finite α).
    Converged,
    /// Ran its whole budget without diverging (the time-step probes cannot converge).
    Stable,
    /// [`Termination::Diverged`].
    Diverged,
    /// [`Termination::NonFinite`].
    NonFinite,
    /// [`Termination::EnergyFloor`]: no load-bearing network.
    Unjammed,
    /// Neither converged nor unjammed within the budget (stagnated or iteration limit).
    Marginal,
    /// A response that passed the elastic rule.
    Elastic,
    /// A response that failed the elastic rule.
    PlasticFlagged,
    /// A typed error, as its text.
    Error(String),
}

impl Outcome {
    /// Short name for tables and plots.
    pub fn label(&self) -> &'static str {
        match self {
            Outcome::Converged => "converged",
            Outcome::Stable => "stable",
            Outcome::Diverged => "diverged",
            Outcome::NonFinite => "non-finite",
            Outcome::Unjammed => "unjammed",
            Outcome::Marginal => "marginal",
            Outcome::Elastic => "elastic",
            Outcome::PlasticFlagged => "plastic-flagged",
            Outcome::Error(_) => "typed error",
        }
    }

    /// Whether the method reported a failure (anything but a meaningful or stable result).
    pub fn is_failure(&self) -> bool {
        !matches!(
            self,
            Outcome::Converged | Outcome::Stable | Outcome::Elastic
        )
    }

    /// The outcome a relaxation reports; `unfinished` is what an iteration limit or stagnation
    /// means for the scan (stable for a time-step probe, marginal near unjamming).
    fn of_relaxation(t: Termination, unfinished: Outcome) -> Outcome {
        match t {
            Termination::Converged => Outcome::Converged,
            Termination::EnergyFloor => Outcome::Unjammed,
            Termination::Diverged => Outcome::Diverged,
            Termination::NonFinite => Outcome::NonFinite,
            // the ring's early stop is off in the map's relaxations (`ResponseSpec::new`)
            Termination::MaxIterations
            | Termination::Stagnated
            | Termination::RingFlowed
            | Termination::RingStreaming
            | Termination::StepTooSmall => unfinished,
        }
    }
}

/// One scanned parameter of one method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Scan {
    /// Method name.
    pub method: &'static str,
    /// Parameter name.
    pub parameter: &'static str,
    /// Whether the method fails above (time steps, forcing) or below (Δφ, ratio) its limit.
    pub fails_above: bool,
}

impl Scan {
    /// The scan of `method`'s `parameter`, failing above its limit when `fails_above`.
    pub const fn new(method: &'static str, parameter: &'static str, fails_above: bool) -> Self {
        Scan {
            method,
            parameter,
            fails_above,
        }
    }
}

/// FIRE time step.
pub const FIRE_DT: Scan = Scan::new("fire", "dt", true);
/// Damped-dynamics time step.
pub const DAMPED_DT: Scan = Scan::new("damped", "dt", true);
/// Hébraud–Lequeux explicit time step.
pub const HL_DT: Scan = Scan::new("hebraud_lequeux", "dt", true);
/// Relaxation at φ_J + Δφ.
pub const UNJAMMING: Scan = Scan::new("unjamming", "dphi", false);
/// Generator target Δφ.
pub const GENERATOR: Scan = Scan::new("generate", "dphi", false);
/// Dipolar ring forcing.
pub const RING_F2: Scan = Scan::new("ring_forcing", "f2", true);
/// Eq. 4 towards a thin ring.
pub const ALPHA_RATIO: Scan = Scan::new("alpha", "r_out/r_in - 1", false);

/// Every scan, in report order.
pub const SCANS: [Scan; 7] = [
    FIRE_DT,
    DAMPED_DT,
    HL_DT,
    UNJAMMING,
    GENERATOR,
    RING_F2,
    ALPHA_RATIO,
];

/// One row of the map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapRow {
    pub method: &'static str,
    pub parameter: &'static str,
    pub value: f64,
    pub outcome: Outcome,
    /// False only for a silent failure: success reported on a result the independent look
    /// finds broken.
    pub detected: bool,
    /// The numbers behind the outcome (iterations, max|F|, Z, kept fraction, …).
    pub detail: String,
}

/// What the scans run on and over (defaults: the measured map, ≈ 7 s on one core including the packing).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapSpec {
    /// Packing: N, seed and target Δφ (Hertz, quench).
    pub n: usize,
    pub seed: u64,
    pub dphi: f64,
    pub fire_dt: Vec<f64>,
    pub damped_dt: Vec<f64>,
    /// Drag of the damped scan (the default of [`DampedParams`]).
    pub damped_gamma: f64,
    /// Iterations of a time-step probe.
    pub dt_budget: usize,
    pub hl_dt: Vec<f64>,
    /// Nodes per unit stress of the Hébraud–Lequeux mesh.
    pub hl_nodes: usize,
    /// Steps of an explicit Hébraud–Lequeux run.
    pub hl_budget: usize,
    pub unjam_dphi: Vec<f64>,
    /// Iterations of an unjamming relaxation (Δφ = −1e-4 needs 3e4 to reach the floor).
    pub unjam_budget: usize,
    /// Target Δφ handed to the generator's validation.
    pub generator_dphi: Vec<f64>,
    pub f2: Vec<f64>,
    /// r_out/r_in of the ring forcing.
    pub ring_ratio: f64,
    /// Iterations of a response (stagnation window a third of it).
    pub response_budget: usize,
    /// Values of r_out/r_in − 1 for Eq. 4.
    pub alpha_ratio_excess: Vec<f64>,
}

impl Default for MapSpec {
    fn default() -> Self {
        MapSpec {
            n: 500,
            seed: 1,
            dphi: 0.03,
            fire_dt: vec![0.1, 1.0, 2.0, 2.5, 2.8, 2.9, 3.0, 3.5, 5.0, 10.0],
            damped_dt: vec![0.1, 1.0, 1.5, 1.7, 1.75, 1.8, 1.9, 2.2, 3.0, 5.0],
            damped_gamma: DampedParams::default().gamma,
            dt_budget: 3000,
            hl_dt: vec![1e-5, 3e-5, 5e-5, 6e-5, 7e-5, 8e-5, 1e-4, 1e-3],
            hl_nodes: 50,
            hl_budget: 5000,
            unjam_dphi: vec![0.03, 0.01, 0.003, 0.001, 1e-4, 0.0, -1e-4, -1e-3],
            unjam_budget: 40_000,
            generator_dphi: vec![1e-6],
            f2: vec![1e-6, 1e-5, 1e-4, 3e-4, 1e-3, 3e-3],
            ring_ratio: 2.0,
            response_budget: 30_000,
            alpha_ratio_excess: vec![3.0, 1.0, 0.1, 0.01, 1e-3, 1e-6, 1e-12, 0.0, -0.1],
        }
    }
}

impl MapSpec {
    /// The packing the scans run on.
    pub fn packing_spec(&self) -> PackingSpec {
        let mut spec = PackingSpec::new(self.n, Law::Hertz, Target::Dphi(self.dphi));
        spec.seed = self.seed;
        spec
    }
}

/// Harmonic estimates of the stability limit `2/ω_max` of a velocity-Verlet step on a packing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HarmonicSteps {
    /// `2/ω` of the stiffest contact alone, `ω² = k (1/m_i + 1/m_j)` (`k/m_i` at the wall),
    /// `k = dF/dδ`: an upper estimate of the limit (collective modes are stiffer).
    pub pair: f64,
    /// `2/√(max_i Σ_c k_c (1/m_i + 1/√(m_i m_j)))`: Gershgorin's bound on the mass-weighted
    /// normal-stiffness Hessian, a lower bound of the limit (the tangential terms `f/r`,
    /// ≈ δ/D ~ 1 % of k, are left out).
    pub gershgorin: f64,
}

/// The harmonic estimates of `p`'s contacts.
pub fn harmonic_steps(p: &Packing) -> HarmonicSteps {
    let field = p.field();
    let m = &p.disks.mass;
    let mut pair = 0.0f64;
    let mut row = vec![0.0; p.disks.len()];
    for c in p.contacts() {
        let k = p
            .meta
            .spec
            .law
            .stiffness(c.overlap, field.contact_reff(&p.disks, &c));
        let i = c.i;
        if c.j == WALL {
            pair = pair.max(k / m[i]);
            row[i] += k / m[i];
        } else {
            let j = c.j as usize;
            pair = pair.max(k * (1.0 / m[i] + 1.0 / m[j]));
            let cross = k / (m[i] * m[j]).sqrt();
            row[i] += k / m[i] + cross;
            row[j] += k / m[j] + cross;
        }
    }
    let row_max = row.iter().copied().fold(0.0, f64::max);
    HarmonicSteps {
        pair: 2.0 / pair.sqrt(),
        gershgorin: 2.0 / row_max.sqrt(),
    }
}

/// The map: rows of every scan and the estimates they are compared with.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct StabilityMap {
    /// Measured Δφ and N of the packing (0 for an empty map).
    pub packing_dphi: f64,
    pub packing_n: usize,
    /// Harmonic time-step estimates of the packing.
    pub harmonic: Option<HarmonicSteps>,
    /// Forward-Euler positivity bound of the Hébraud–Lequeux scan.
    pub hl_bound: Option<f64>,
    pub rows: Vec<MapRow>,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// The measured limit of one scan: the last healthy value before the first failure, in the
/// scan's direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    pub scan: Scan,
    pub last_ok: Option<MapRow>,
    pub first_failure: Option<MapRow>,
}

impl StabilityMap {
    /// The rows of `scan`, ordered towards failure.
    pub fn rows_of(&self, scan: Scan) -> Vec<&MapRow> {
        let mut rows: Vec<&MapRow> = self
            .rows
            .iter()
            .filter(|r| r.method == scan.method && r.parameter == scan.parameter)
            .collect();
        rows.sort_by(|a, b| a.value.total_cmp(&b.value));
        if !scan.fails_above {
            rows.reverse();
        }
        rows
    }

    /// The limit of every scan.
    pub fn limits(&self) -> Vec<Limit> {
        SCANS
            .iter()
            .map(|&scan| {
                let rows = self.rows_of(scan);
                let k = rows.iter().position(|r| r.outcome.is_failure());
                Limit {
                    scan,
                    first_failure: k.map(|k| rows[k].clone()),
                    last_ok: rows[..k.unwrap_or(rows.len())].last().map(|r| (*r).clone()),
                }
            })
            .collect()
    }
}

/// Generates the packing of `spec` and runs every scan on it.
pub fn stability_map(spec: &MapSpec) -> Result<StabilityMap> {
    let t0 = std::time::Instant::now();
    let packing = generate(&spec.packing_spec(), &mut ())?;
    let mut map = stability_map_on(&packing, spec)?;
    map.seconds = t0.elapsed().as_secs_f64();
    Ok(map)
}

/// Runs every scan of `spec` on `packing`.
pub fn stability_map_on(packing: &Packing, spec: &MapSpec) -> Result<StabilityMap> {
    let t0 = std::time::Instant::now();
    let hl = hl_options(spec, 1e-3);
    let mut rows = dt_scan(FIRE_DT, packing, &spec.fire_dt, spec.dt_budget, |dt| {
        (Method::Fire, FireParams::with_dt(dt))
    });
    rows.extend(dt_scan(
        DAMPED_DT,
        packing,
        &spec.damped_dt,
        spec.dt_budget,
        |dt| {
            let params = DampedParams {
                dt,
                gamma: spec.damped_gamma,
            };
            (Method::Damped(params), FireParams::default())
        },
    ));
    rows.extend(hl_scan(spec)?);
    rows.extend(unjamming_scan(packing, spec));
    rows.extend(scan(GENERATOR, &spec.generator_dphi, |d| {
        // the user's path: the spec's own resolution follows from its target
        match PackingSpec::new(spec.n, Law::Hertz, Target::Dphi(d)).validate() {
            Ok(()) => (Outcome::Converged, false, "accepted by validation".into()),
            Err(e) => (Outcome::Error(e.to_string()), false, String::new()),
        }
    }));
    rows.extend(ring_scan(packing, spec)?);
    rows.extend(alpha_scan(spec)?);
    Ok(StabilityMap {
        packing_dphi: packing.meta.jamming_reference()?.1,
        packing_n: packing.meta.spec.n,
        harmonic: Some(harmonic_steps(packing)),
        hl_bound: Some(explicit_step_bound(HL_A, HL_B, HL_GDOT, &hl)?),
        rows,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Rows of `scan` over `values`; `probe(value)` returns (outcome, independently broken,
/// detail).
fn scan(
    scan: Scan,
    values: &[f64],
    mut probe: impl FnMut(f64) -> (Outcome, bool, String),
) -> Vec<MapRow> {
    values
        .iter()
        .map(|&value| {
            let (outcome, broken, detail) = probe(value);
            MapRow {
                method: scan.method,
                parameter: scan.parameter,
                value,
                detected: outcome.is_failure() || !broken,
                outcome,
                detail,
            }
        })
        .collect()
}

/// A stable probe ends below its initial max|F|; 10× above it is growth, not noise.
const GROWTH_FACTOR: f64 = 10.0;

/// Time-step probes of one relaxation method on the relaxed `packing`.
fn dt_scan(
    s: Scan,
    packing: &Packing,
    dts: &[f64],
    budget: usize,
    method_at: impl Fn(f64) -> (Method, FireParams),
) -> Vec<MapRow> {
    let criteria = Criteria {
        // unreachable on purpose: only stability is probed (see the module doc)
        tolerance: Tolerance::Absolute(f64::MIN_POSITIVE),
        max_iterations: budget,
        ..Criteria::default()
    };
    scan(s, dts, |dt| {
        let mut sys = System::new(packing.field(), packing.disks.clone());
        let initial = sys.evaluate(&mut NoExternal).max_force;
        let (method, fire) = method_at(dt);
        let relaxed = method
            .relaxer(fire, criteria)
            .map(|r| r.relax(&mut sys, &mut NoExternal, &mut ()));
        match relaxed {
            Ok(r) => (
                Outcome::of_relaxation(r.termination, Outcome::Stable),
                !(r.max_force.is_finite() && r.max_force <= GROWTH_FACTOR * initial),
                format!(
                    "{} after {} iterations, max|F| {:.1e} → {:.1e}",
                    r.termination.name(),
                    r.iterations,
                    initial,
                    r.max_force
                ),
            ),
            Err(e) => (Outcome::Error(e.to_string()), false, String::new()),
        }
    })
}

/// Hébraud–Lequeux parameters of the scan: a = 1, b = 0, μγ̇ = 0.1.
const HL_A: f64 = 1.0;
const HL_B: f64 = 0.0;
const HL_GDOT: f64 = 0.1;

fn hl_options(spec: &MapSpec, dt: f64) -> Options {
    Options {
        scheme: Scheme::Explicit,
        dt0: dt,
        grid: Grid {
            n_per_unit: spec.hl_nodes,
            ..Grid::default()
        },
        initial: Initial::Fluidised,
        max_steps: spec.hl_budget,
        ..Options::default()
    }
}

/// Agreement of an explicit Γ with the implicit one on the same mesh (the schemes differ by
/// their time discretisation only, which vanishes at steady state; 1e-3 is generous).
const HL_AGREEMENT: f64 = 1e-3;

fn hl_scan(spec: &MapSpec) -> Result<Vec<MapRow>> {
    let implicit = Options {
        scheme: Scheme::Implicit,
        max_steps: Options::default().max_steps,
        ..hl_options(spec, Options::default().dt0)
    };
    let reference = solve_steady(HL_A, HL_B, HL_GDOT, &implicit, false)?.gamma;
    Ok(scan(HL_DT, &spec.hl_dt, |dt| {
        match solve_steady(HL_A, HL_B, HL_GDOT, &hl_options(spec, dt), false) {
            Ok(sol) => (
                Outcome::Converged,
                (sol.gamma - reference).abs() > HL_AGREEMENT * reference,
                format!("Γ = {:.6} (implicit {reference:.6})", sol.gamma),
            ),
            Err(TheoryError::NotConverged { detail, .. }) => (
                Outcome::Stable,
                false,
                format!("budget of {} steps reached: {detail}", spec.hl_budget),
            ),
            Err(e) => (Outcome::Error(e.to_string()), false, String::new()),
        }
    }))
}

/// Energy per disk below which a state is unjammed (O'Hern et al. 2003, as the jamming search).
const ENERGY_FLOOR: f64 = 1e-16;

fn unjamming_scan(packing: &Packing, spec: &MapSpec) -> Vec<MapRow> {
    let criteria = Criteria {
        // the jamming search's probe tolerance: forces balanced to 1e-6 of the mean contact force
        tolerance: Tolerance::Relative(JammingSearch::default().probe_tolerance),
        max_iterations: spec.unjam_budget,
        energy_floor: Some(ENERGY_FLOOR),
        stagnation_window: spec.unjam_budget / 2,
        ..Criteria::default()
    };
    scan(UNJAMMING, &spec.unjam_dphi, |d| {
        let mut sys = System::new(packing.field(), packing.disks.clone());
        let relaxed = packing
            .meta
            .jamming_reference()
            .and_then(|(phi_j, _)| set_packing_fraction(&mut sys, phi_j + d))
            .and_then(|()| {
                Ok(Fire::new(FireParams::default(), criteria)?.relax(
                    &mut sys,
                    &mut NoExternal,
                    &mut (),
                ))
            });
        match relaxed {
            Ok(r) => {
                let stats = NetworkStats::of(sys.disks.len(), &sys.contacts());
                (
                    Outcome::of_relaxation(r.termination, Outcome::Marginal),
                    stats.z_nonrattler < Z_ISOSTATIC,
                    format!(
                        "{} after {} iterations, E/N {:.1e}, Z_nr {:.3}, {} rattlers",
                        r.termination.name(),
                        r.iterations,
                        r.energy / sys.disks.len() as f64,
                        stats.z_nonrattler,
                        stats.n_rattlers
                    ),
                )
            }
            Err(e) => (Outcome::Error(e.to_string()), false, String::new()),
        }
    })
}

/// Displacement per unit f2 more than this multiple of the smallest f2's is non-smooth.
const AVALANCHE_JUMP: f64 = 2.0;

fn ring_scan(packing: &Packing, spec: &MapSpec) -> Result<Vec<MapRow>> {
    let r_in = Ring::Ratio(spec.ring_ratio).r_in(packing.arena.r_out());
    let respond_at = |f2: f64| -> Result<Response> {
        let mut s = ResponseSpec::new(packing.meta.spec.law, r_in, 0.0, f2);
        s.max_iterations = spec.response_budget;
        s.stagnation_window = spec.response_budget / 3;
        Ok(respond(packing, &s)?.0)
    };
    let smallest = spec.f2.iter().copied().fold(f64::INFINITY, f64::min);
    let linear = if smallest.is_finite() {
        let r = respond_at(smallest)?;
        r.displacement.max_displacement / smallest
    } else {
        0.0
    };
    Ok(scan(RING_F2, &spec.f2, |f2| {
        match respond_at(f2) {
        Ok(r) => (
            if r.is_elastic(ELASTIC_MIN_KEPT) {
                Outcome::Elastic
            } else {
                Outcome::PlasticFlagged
            },
            r.displacement.max_displacement / f2 > AVALANCHE_JUMP * linear,
            format!(
                "{} after {} iterations, kept {:.3}, Z_cons {:.3}, max displacement/f2 {:.0}, {} chattering",
                r.relaxation.termination,
                r.relaxation.iterations,
                r.displacement.kept_fraction,
                r.displacement.z_cons,
                r.displacement.max_displacement / f2,
                r.chattering.len()
            ),
        ),
        Err(e) => (Outcome::Error(e.to_string()), false, String::new()),
    }
    }))
}

/// Rounding allowance of the thin-ring check.
const THIN_RING_ROUNDING: f64 = 1e-9;

fn alpha_scan(spec: &MapSpec) -> Result<Vec<MapRow>> {
    let law = PowerLaw::HERTZ;
    let slope = alpha_thin_ring_slope(&law, spec.dphi, PoissonMode::Exact)?;
    Ok(scan(ALPHA_RATIO, &spec.alpha_ratio_excess, |x| {
        let a =
            rho_from_ratio(1.0 + x).and_then(|rho| alpha(&law, spec.dphi, rho, PoissonMode::Exact));
        match a {
            Ok(a) => {
                let rel = a.alpha / ((a.rho - 1.0) * slope) - 1.0;
                (
                    Outcome::Converged,
                    rel.is_nan() || rel.abs() > a.rho - 1.0 + THIN_RING_ROUNDING,
                    format!("α = {:.4e}, α/((ρ−1)·{slope:.1}) − 1 = {rel:.2e}", a.alpha),
                )
            }
            Err(e) => (Outcome::Error(e.to_string()), false, String::new()),
        }
    }))
}
