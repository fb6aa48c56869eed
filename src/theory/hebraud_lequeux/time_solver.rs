//! Independent time-dependent solver of Eq. 6 by finite volumes (no use of the closed form).
//!
//! Vertex-centred finite volumes on σ ∈ [−L, L]: nodes at σ = 0, ±1 exactly, uniform spacing
//! h = 1/n on [−1, 1], spacing growing geometrically (ratio 1 + g/n, from c₀h up to h_max ∝ 1/n) in the
//! yield regions |σ| > 1. Each node i carries the density P_i; its control volume V_i is
//! bounded by the mid-points between nodes. The balance of node i reads
//!
//! V_i dP_i/dt = −(J_{i+½} − J_{i−½}) − w_i P_i/τ + Γ δ_{i,0},   Γ = Σ_i w_i P_i/τ,
//!
//! where w_i is the part of V_i with |σ| > 1 (the yield sink ν(σ) of Eq. 6), the δ source sits
//! on the node σ = 0, J = 0 at ±L, and the drift–diffusion flux with v = μγ̇ − baΓ, D = aΓ is the
//! Scharfetter–Gummel flux J_{i+½} = (D/h)[B(−vh/D)P_i − B(vh/D)P_{i+1}], B(z) = z/(eᶻ − 1)
//! (pure upwind when D = 0). Total mass is conserved exactly when the Γ of the source equals
//! the discrete yield rate, which the implicit scheme enforces.
//!
//! Time stepping:
//! * [`Scheme::Implicit`] (default): backward Euler, fully implicit in Γ too. For a trial Γ the
//!   linear tridiagonal system is solved; Γ is then found by Brent's method such that the step
//!   conserves mass (equivalently Γ = ΣwP at the new time). The step grows geometrically; a
//!   step is rejected (and halved) if the density becomes negative or non-finite, if Γ cannot
//!   be bracketed, or if Γ changes by more than a set fraction; below `dt_min` the run stops
//!   with [`TheoryError::UnstableStep`].
//! * [`Scheme::Explicit`]: forward Euler with a fixed step, Γ lagged; meant to demonstrate
//!   the instability detection (a step beyond the diffusive CFL limit blows up and is reported
//!   as [`TheoryError::UnstableStep`], never as a number).
//!
//! Steady state is declared when dt ≥ `dt_steady`·(slowest time scale estimate) and the
//! relative changes of Γ, ⟨σ⟩ and of P (L¹) over one step are below `tol`. Otherwise
//! [`TheoryError::NotConverged`] after `max_steps`.

use super::check_params;
use crate::theory::roots::brent;
use crate::theory::{Result, TheoryError};
use serde::Serialize;

/// Mesh parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// Nodes per unit stress on [−1, 1] (h = 1/n).
    pub n_per_unit: usize,
    /// First outer spacing as a fraction of h.
    pub outer_first: f64,
    /// Growth of the outer spacing: ratio 1 + outer_growth/n between neighbours, so that the
    /// whole mesh refines uniformly with n (errors O(n⁻²) everywhere, Richardson-friendly).
    pub outer_growth: f64,
    /// Tail length L − 1 in units of the a-priori bound on the decay length,
    /// λ_max = √a + μγ̇ + b·a (the stationary tails decay as e^{−q|σ|∓1} with 1/q ≤ √D + |v|
    /// and D ≤ a).
    pub tail_lengths: f64,
}

impl Default for Grid {
    fn default() -> Self {
        Grid {
            n_per_unit: 1000,
            outer_first: 0.25,
            outer_growth: 2.0,
            tail_lengths: 40.0,
        }
    }
}

/// Time-stepping scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Scheme {
    /// Backward Euler, implicit in P and Γ, adaptive step.
    Implicit,
    /// Forward Euler with the fixed step `dt0`, Γ lagged.
    Explicit,
}

/// Initial density.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Initial {
    /// Uniform on [−w, w] (w > 0).
    Uniform(f64),
    /// Uniform on [−1, 1] plus a fraction of the mass spread over [1, 2] — starts with Γ > 0.
    Fluidised,
}

/// Solver options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Options {
    pub grid: Grid,
    pub scheme: Scheme,
    pub initial: Initial,
    /// First step.
    pub dt0: f64,
    /// Growth factor of accepted implicit steps.
    pub dt_growth: f64,
    /// Smallest implicit step before giving up.
    pub dt_min: f64,
    /// Largest relative change of Γ accepted in one implicit step (once Γ > 0).
    pub max_gamma_change: f64,
    /// Steady state needs dt ≥ dt_steady × max(1, 1/D, 1/|v|).
    pub dt_steady: f64,
    /// Relative tolerance on the per-step changes at steady state.
    pub tol: f64,
    pub max_steps: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            grid: Grid::default(),
            scheme: Scheme::Implicit,
            initial: Initial::Uniform(0.5),
            dt0: 1e-3,
            dt_growth: 1.5,
            dt_min: 1e-9,
            max_gamma_change: 0.5,
            dt_steady: 1e4,
            tol: 1e-10,
            max_steps: 5000,
        }
    }
}

/// Result of a run to steady state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeSolution {
    /// Γ = Σ w_i P_i/τ at the final time.
    pub gamma: f64,
    /// ⟨σ⟩ = Σ V_i σ_i P_i / Σ V_i P_i.
    pub mean_stress: f64,
    /// Final time reached.
    pub t: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected (halved) steps.
    pub rejected: usize,
    /// Number of nodes.
    pub nodes: usize,
    /// Half-width L.
    pub half_width: f64,
    /// |Σ V P − 1|.
    pub mass_error: f64,
    /// Node positions and densities (only if requested).
    #[serde(skip)]
    pub profile: Option<(Vec<f64>, Vec<f64>)>,
}

/// The mesh.
struct Mesh {
    sigma: Vec<f64>,
    /// Control-volume lengths.
    vol: Vec<f64>,
    /// Part of each control volume with |σ| > 1.
    sink: Vec<f64>,
    /// Spacing to the next node (len − 1).
    h: Vec<f64>,
    /// Index of σ = 0.
    i0: usize,
}

fn build_mesh(g: &Grid, tail: f64) -> Mesh {
    let n = g.n_per_unit;
    let h = 1.0 / n as f64;
    // Right outer nodes beyond 1.
    let mut outer = Vec::new();
    let mut s = 1.0;
    let mut dh = h * g.outer_first;
    let h_max = (40.0 * tail / n as f64).max(h);
    while s < 1.0 + tail {
        s += dh;
        outer.push(s);
        dh = (dh * (1.0 + g.outer_growth / n as f64)).min(h_max);
    }
    let mut sigma: Vec<f64> = outer.iter().rev().map(|v| -v).collect();
    for i in 0..=2 * n {
        sigma.push(-1.0 + i as f64 * h);
    }
    // Force exact nodes at 0 and 1 (avoid rounding of i·h).
    let i0 = outer.len() + n;
    sigma[i0] = 0.0;
    sigma[outer.len()] = -1.0;
    sigma[outer.len() + 2 * n] = 1.0;
    sigma.extend(outer.iter().copied());
    let m = sigma.len();
    let hs: Vec<f64> = (0..m - 1).map(|i| sigma[i + 1] - sigma[i]).collect();
    let mut vol = vec![0.0; m];
    let mut sink = vec![0.0; m];
    for i in 0..m {
        let lo = if i == 0 {
            sigma[0]
        } else {
            0.5 * (sigma[i - 1] + sigma[i])
        };
        let hi = if i == m - 1 {
            sigma[m - 1]
        } else {
            0.5 * (sigma[i] + sigma[i + 1])
        };
        vol[i] = hi - lo;
        // Length of [lo, hi] with |σ| > 1.
        sink[i] = (hi.min(-1.0) - lo).max(0.0) + (hi - lo.max(1.0)).max(0.0);
    }
    Mesh {
        sigma,
        vol,
        sink,
        h: hs,
        i0,
    }
}

/// Bernoulli function B(z) = z/(eᶻ − 1), B(0) = 1.
fn bernoulli(z: f64) -> f64 {
    if z.abs() < 1e-8 {
        1.0 - 0.5 * z
    } else if z > 700.0 {
        if z.is_finite() {
            z * (-z).exp()
        } else {
            0.0
        }
    } else {
        z / z.exp_m1()
    }
}

/// Face coefficients (c_l, c_r): J = c_l P_i − c_r P_{i+1}.
fn face(d: f64, v: f64, h: f64) -> (f64, f64) {
    // |Péclet| > 500: the Bernoulli weights are upwind to within e^{−500}.
    if d <= 0.0 || (v * h).abs() > 500.0 * d {
        (v.max(0.0), (-v).max(0.0))
    } else {
        let z = v * h / d;
        (d / h * bernoulli(-z), d / h * bernoulli(z))
    }
}

struct Work {
    lower: Vec<f64>,
    diag: Vec<f64>,
    upper: Vec<f64>,
    rhs: Vec<f64>,
    cprime: Vec<f64>,
    out: Vec<f64>,
}

impl Work {
    fn new(m: usize) -> Work {
        Work {
            lower: vec![0.0; m],
            diag: vec![0.0; m],
            upper: vec![0.0; m],
            rhs: vec![0.0; m],
            cprime: vec![0.0; m],
            out: vec![0.0; m],
        }
    }
}

struct Model {
    a: f64,
    b: f64,
    gdot: f64,
}

impl Model {
    fn dv(&self, gamma: f64) -> (f64, f64) {
        let d = self.a * gamma;
        (d, self.gdot - self.b * d)
    }
}

/// Solves the backward-Euler system for a trial Γ into `w.out`.
fn implicit_solve(mesh: &Mesh, model: &Model, p_old: &[f64], dt: f64, gamma: f64, w: &mut Work) {
    let m = mesh.sigma.len();
    let (d, v) = model.dv(gamma);
    for (i, &po) in p_old.iter().enumerate().take(m) {
        w.diag[i] = mesh.vol[i] / dt + mesh.sink[i];
        w.lower[i] = 0.0;
        w.upper[i] = 0.0;
        w.rhs[i] = mesh.vol[i] / dt * po;
    }
    w.rhs[mesh.i0] += gamma;
    for i in 0..m - 1 {
        let (cl, cr) = face(d, v, mesh.h[i]);
        // J_{i+½} = cl P_i − cr P_{i+1} leaves i, enters i+1.
        w.diag[i] += cl;
        w.upper[i] -= cr;
        w.diag[i + 1] += cr;
        w.lower[i + 1] -= cl;
    }
    // Thomas algorithm (diagonally dominant M-matrix: stable without pivoting).
    w.cprime[0] = w.upper[0] / w.diag[0];
    w.out[0] = w.rhs[0] / w.diag[0];
    for i in 1..m {
        let den = w.diag[i] - w.lower[i] * w.cprime[i - 1];
        w.cprime[i] = w.upper[i] / den;
        w.out[i] = (w.rhs[i] - w.lower[i] * w.out[i - 1]) / den;
    }
    for i in (0..m - 1).rev() {
        w.out[i] -= w.cprime[i] * w.out[i + 1];
    }
}

fn mass(mesh: &Mesh, p: &[f64]) -> f64 {
    mesh.vol.iter().zip(p).map(|(v, p)| v * p).sum()
}

fn yield_rate(mesh: &Mesh, p: &[f64]) -> f64 {
    mesh.sink.iter().zip(p).map(|(s, p)| s * p).sum()
}

fn mean_stress(mesh: &Mesh, p: &[f64]) -> f64 {
    let m1: f64 = mesh
        .vol
        .iter()
        .zip(p)
        .zip(&mesh.sigma)
        .map(|((v, p), s)| v * p * s)
        .sum();
    m1 / mass(mesh, p)
}

fn initial_density(mesh: &Mesh, init: Initial) -> Result<Vec<f64>> {
    let mut p: Vec<f64> = match init {
        Initial::Uniform(wd) => {
            if !(wd.is_finite() && wd > 0.0) {
                return Err(TheoryError::invalid("initial width", wd, "finite and > 0"));
            }
            mesh.sigma
                .iter()
                .map(|s| if s.abs() <= wd { 1.0 } else { 0.0 })
                .collect()
        }
        Initial::Fluidised => mesh
            .sigma
            .iter()
            .map(|s| {
                if s.abs() <= 1.0 {
                    1.0
                } else if (1.0..=2.0).contains(s) {
                    0.5
                } else {
                    0.0
                }
            })
            .collect(),
    };
    let m = mass(mesh, &p);
    if m <= 0.0 {
        return Err(TheoryError::invalid(
            "initial width",
            0.0,
            "wide enough to cover a node",
        ));
    }
    p.iter_mut().for_each(|v| *v /= m);
    Ok(p)
}

fn validate(opts: &Options) -> Result<()> {
    let g = &opts.grid;
    if !(10..=1_000_000).contains(&g.n_per_unit) {
        return Err(TheoryError::invalid(
            "n_per_unit",
            g.n_per_unit as f64,
            "an integer in [10, 1000000]",
        ));
    }
    crate::theory::check_open("outer_first", g.outer_first, Some(0.0), Some(10.0))?;
    crate::theory::check_open("outer_growth", g.outer_growth, Some(0.0), Some(100.0))?;
    crate::theory::check_open("tail_lengths", g.tail_lengths, Some(1.0), Some(1e3))?;
    crate::theory::check_open("dt0", opts.dt0, Some(0.0), None)?;
    crate::theory::check_open("dt_growth", opts.dt_growth, Some(1.0), Some(100.0))?;
    crate::theory::check_open("dt_min", opts.dt_min, Some(0.0), None)?;
    crate::theory::check_open("max_gamma_change", opts.max_gamma_change, Some(0.0), None)?;
    crate::theory::check_open("dt_steady", opts.dt_steady, Some(0.0), None)?;
    crate::theory::check_open("tol", opts.tol, Some(0.0), Some(1.0))?;
    Ok(())
}

/// The validated mesh, model and normalised initial density of a run.
fn setup(a: f64, b: f64, gdot: f64, opts: &Options) -> Result<(Mesh, Model, Vec<f64>)> {
    check_params(a, b, gdot)?;
    // at γ̇ = 0 the steady state is reached only as t → ∞ (the fluidity decays, nothing drives it)
    if gdot <= 0.0 {
        return Err(TheoryError::invalid(
            "gdot",
            gdot,
            "> 0 for the time solver (at rest the relaxation to the steady state never ends; use `theory hl` for γ̇ = 0)",
        ));
    }
    validate(opts)?;
    let tail = opts.grid.tail_lengths * (a.sqrt() + gdot + b * a);
    let mesh = build_mesh(&opts.grid, tail);
    let p = initial_density(&mesh, opts.initial)?;
    Ok((mesh, Model { a, b, gdot }, p))
}

/// Forward-Euler positivity bound at yield rate Γ: node i keeps `P_i ≥ 0` whatever its
/// neighbours when `dt ≤ V_i/(c_out,i + w_i)`, `c_out,i` the coefficients with which `P_i`
/// leaves through its two faces and `w_i` its sink; the bound is the minimum over nodes. It is
/// sufficient, not necessary (the checkerboard mode of diffusion first grows at about twice
/// it on a uniform mesh), and set by the smallest control volume, the first outer one of
/// length ≈ (1 + outer_first) h/2.
fn positivity_bound(mesh: &Mesh, model: &Model, gamma: f64) -> f64 {
    let (d, v) = model.dv(gamma);
    let mut out = mesh.sink.clone();
    for (i, &h) in mesh.h.iter().enumerate() {
        let (cl, cr) = face(d, v, h);
        out[i] += cl;
        out[i + 1] += cr;
    }
    mesh.vol
        .iter()
        .zip(&out)
        .filter(|(_, &o)| o > 0.0)
        .map(|(v, o)| v / o)
        .fold(f64::INFINITY, f64::min)
}

/// The forward-Euler positivity bound on the step of [`Scheme::Explicit`] for the mesh and
/// initial density of `opts` (at their yield rate Γ; Γ changes as the run proceeds, which is
/// why [`Scheme::Explicit`] also checks every step). With `Initial::Fluidised`, a = 1, b = 0,
/// μγ̇ = 0.1 and 50 nodes per unit it is 6.35e-5; the run is measured stable at dt = 6e-5 and
/// reported [`TheoryError::UnstableStep`] at 7e-5 (`experiments::stability_map`).
pub fn explicit_step_bound(a: f64, b: f64, gdot: f64, opts: &Options) -> Result<f64> {
    let (mesh, model, p) = setup(a, b, gdot, opts)?;
    Ok(positivity_bound(&mesh, &model, yield_rate(&mesh, &p)))
}

/// Integrates Eq. 6 from `opts.initial` to steady state for (a, b, μγ̇) (μ = σc = τ = 1).
/// `keep_profile` returns the final (σ_i, P_i).
pub fn solve_steady(
    a: f64,
    b: f64,
    gdot: f64,
    opts: &Options,
    keep_profile: bool,
) -> Result<TimeSolution> {
    let (mesh, model, mut p) = setup(a, b, gdot, opts)?;
    let res = match opts.scheme {
        Scheme::Implicit => run_implicit(&mesh, &model, &mut p, opts)?,
        Scheme::Explicit => run_explicit(&mesh, &model, &mut p, opts)?,
    };
    let (t, steps, rejected) = res;
    Ok(TimeSolution {
        gamma: yield_rate(&mesh, &p),
        mean_stress: mean_stress(&mesh, &p),
        t,
        steps,
        rejected,
        nodes: mesh.sigma.len(),
        half_width: mesh.sigma[mesh.sigma.len() - 1],
        mass_error: (mass(&mesh, &p) - 1.0).abs(),
        profile: keep_profile.then(|| (mesh.sigma.clone(), p.clone())),
    })
}

/// Absolute allowance added to the relative Γ-change limit (so that the first yield events,
/// starting from Γ ≈ 0, are not rejected forever).
const GAMMA_JUMP_FLOOR: f64 = 1e-6;

/// Implicit steps are capped at this multiple of the steady-state step criterion.
const DT_CAP_FACTOR: f64 = 100.0;

fn rel_change(new: f64, old: f64) -> f64 {
    let s = new.abs().max(old.abs());
    if s == 0.0 {
        0.0
    } else {
        (new - old).abs() / s
    }
}

fn run_implicit(
    mesh: &Mesh,
    model: &Model,
    p: &mut [f64],
    opts: &Options,
) -> Result<(f64, usize, usize)> {
    let m = mesh.sigma.len();
    let mut w = Work::new(m);
    let mut gamma = yield_rate(mesh, p);
    let mut sig = mean_stress(mesh, p);
    let mut t = 0.0;
    let mut dt = opts.dt0;
    let mut rejected = 0;
    for step in 1..=opts.max_steps {
        let m_old = mass(mesh, p);
        let p_old = p.to_vec();
        // Γ such that the step conserves mass: r(Γ) = m(Γ) − m_old with r(0) ≤ 0 (no source).
        // This form is well conditioned for large dt. When r(0) rounds to ≥ 0 (Γ ≈ 0, no mass
        // in the yield region yet) the equivalent form R(Γ) = ΣwP(Γ) − Γ, exactly ≥ 0 at Γ = 0,
        // is used instead (then dt is small and R is well conditioned).
        let eval_mass = |g: f64, w: &mut Work| -> f64 {
            implicit_solve(mesh, model, &p_old, dt, g, w);
            mass(mesh, &w.out) - m_old
        };
        let eval_yield = |g: f64, w: &mut Work| -> f64 {
            implicit_solve(mesh, model, &p_old, dt, g, w);
            yield_rate(mesh, &w.out) - g
        };
        let outcome = (|| -> std::result::Result<f64, String> {
            let use_mass = eval_mass(0.0, &mut w) < 0.0;
            // f increasing in Γ for the mass form, decreasing for the yield form.
            let f = |g: f64, w: &mut Work| -> f64 {
                if use_mass {
                    eval_mass(g, w)
                } else {
                    -eval_yield(g, w)
                }
            };
            if !use_mass && eval_yield(0.0, &mut w) <= 0.0 {
                return Ok(0.0);
            }
            // Bracket: lo = Γ/2 if valid, else 0 (f(0) ≤ 0 by construction); hi from 2Γ upwards.
            let mut lo = if gamma > 0.0 && f(0.5 * gamma, &mut w) <= 0.0 {
                0.5 * gamma
            } else {
                0.0
            };
            let mut hi = if gamma > 0.0 { 2.0 * gamma } else { 1e-3 };
            let mut k = 0;
            loop {
                let r_hi = f(hi, &mut w);
                if !r_hi.is_finite() {
                    return Err("non-finite residual while bracketing Gamma".into());
                }
                if r_hi >= 0.0 {
                    break;
                }
                lo = hi;
                hi = (4.0 * hi).max(1e-6);
                k += 1;
                if k > 100 {
                    return Err("could not bracket Gamma from above".into());
                }
            }
            brent(|g| f(g, &mut w), lo, hi, 1e-15 * hi, 1e-14, 300).map_err(|e| e.to_string())
        })();
        let reject = |why: String, dt: &mut f64, rejected: &mut usize| -> Result<()> {
            *rejected += 1;
            *dt *= 0.5;
            if *dt < opts.dt_min {
                return Err(TheoryError::UnstableStep {
                    t,
                    dt: *dt * 2.0,
                    detail: why,
                });
            }
            Ok(())
        };
        let g_new = match outcome {
            Ok(g) => g,
            Err(why) => {
                reject(why, &mut dt, &mut rejected)?;
                continue;
            }
        };
        implicit_solve(mesh, model, &p_old, dt, g_new, &mut w);
        let pmax = w.out.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        if w.out.iter().any(|v| !v.is_finite()) || w.out.iter().any(|&v| v < -1e-12 * pmax) {
            reject(
                "negative or non-finite density".into(),
                &mut dt,
                &mut rejected,
            )?;
            continue;
        }
        if (g_new - gamma).abs() > opts.max_gamma_change * gamma + GAMMA_JUMP_FLOOR {
            reject(
                format!("Gamma jumped from {gamma:e} to {g_new:e}"),
                &mut dt,
                &mut rejected,
            )?;
            continue;
        }
        // Accept.
        let dp: f64 = mesh
            .vol
            .iter()
            .zip(&w.out)
            .zip(&p_old)
            .map(|((v, a), b)| v * (a - b).abs())
            .sum();
        p.copy_from_slice(&w.out);
        // The step conserves mass up to the Brent tolerance; remove the accumulated round-off.
        let m_new = mass(mesh, p);
        p.iter_mut().for_each(|x| *x /= m_new);
        t += dt;
        let g_disc = yield_rate(mesh, p);
        let sig_new = mean_stress(mesh, p);
        let (d, v) = model.dv(g_disc);
        let slow = 1f64
            .max(if d > 0.0 { 1.0 / d } else { f64::INFINITY })
            .max(if v != 0.0 { 1.0 / v.abs() } else { 1.0 });
        let small = rel_change(g_disc, gamma) < opts.tol
            && (sig_new - sig).abs() < opts.tol * sig_new.abs().max(1e-3)
            && dp < opts.tol;
        gamma = g_disc;
        sig = sig_new;
        if small && dt >= opts.dt_steady * slow {
            return Ok((t, step, rejected));
        }
        dt = (dt * opts.dt_growth).min(DT_CAP_FACTOR * opts.dt_steady * slow);
    }
    Err(TheoryError::NotConverged {
        what: "implicit time integration of Eq. 6",
        iterations: opts.max_steps,
        detail: format!("t = {t:e}, dt = {dt:e}, Gamma = {gamma:e}"),
    })
}

fn run_explicit(
    mesh: &Mesh,
    model: &Model,
    p: &mut [f64],
    opts: &Options,
) -> Result<(f64, usize, usize)> {
    let m = mesh.sigma.len();
    let dt = opts.dt0;
    let mut t = 0.0;
    let mut gamma = yield_rate(mesh, p);
    let mut sig = mean_stress(mesh, p);
    let mut dpdt = vec![0.0; m];
    for step in 1..=opts.max_steps {
        let (d, v) = model.dv(gamma);
        dpdt.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..m - 1 {
            let (cl, cr) = face(d, v, mesh.h[i]);
            let j = cl * p[i] - cr * p[i + 1];
            dpdt[i] -= j;
            dpdt[i + 1] += j;
        }
        dpdt[mesh.i0] += gamma;
        let mut dp = 0.0;
        for i in 0..m {
            let rate = (dpdt[i] - mesh.sink[i] * p[i]) / mesh.vol[i];
            p[i] += dt * rate;
            dp += mesh.vol[i] * (dt * rate).abs();
        }
        t += dt;
        let pmax = p.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        if p.iter().any(|v| !v.is_finite()) || p.iter().any(|&v| v < -1e-9 * pmax) {
            return Err(TheoryError::UnstableStep {
                t,
                dt,
                detail: format!(
                    "explicit step produced a negative or non-finite density (step beyond the stability limit; forward-Euler positivity bound at the last Gamma = {gamma:e}: {:e})",
                    positivity_bound(mesh, model, gamma)
                ),
            });
        }
        let g_new = yield_rate(mesh, p);
        let s_new = mean_stress(mesh, p);
        let small = rel_change(g_new, gamma) < opts.tol * dt
            && (s_new - sig).abs() < opts.tol * dt
            && dp < opts.tol * dt;
        gamma = g_new;
        sig = s_new;
        if small {
            return Ok((t, step, 0));
        }
    }
    Err(TheoryError::NotConverged {
        what: "explicit time integration of Eq. 6",
        iterations: opts.max_steps,
        detail: format!("t = {t:e}, Gamma = {gamma:e}"),
    })
}

/// Richardson extrapolation of two runs at n and 2n nodes per unit, assuming an O(h²) leading
/// error: f ≈ (4 f(h/2) − f(h))/3. Returns (Γ, ⟨σ⟩, fine run).
pub fn solve_steady_richardson(
    a: f64,
    b: f64,
    gdot: f64,
    opts: &Options,
) -> Result<(f64, f64, TimeSolution)> {
    let coarse = solve_steady(a, b, gdot, opts, false)?;
    let mut fine_opts = *opts;
    fine_opts.grid.n_per_unit *= 2;
    let fine = solve_steady(a, b, gdot, &fine_opts, false)?;
    let g = (4.0 * fine.gamma - coarse.gamma) / 3.0;
    let s = (4.0 * fine.mean_stress - coarse.mean_stress) / 3.0;
    Ok((g, s, fine))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesh_has_exact_nodes_and_consistent_volumes() {
        let mesh = build_mesh(&Grid::default(), 5.0);
        assert_eq!(mesh.sigma[mesh.i0], 0.0);
        assert!(mesh.sigma.contains(&1.0) && mesh.sigma.contains(&-1.0));
        let total: f64 = mesh.vol.iter().sum();
        let l = mesh.sigma[mesh.sigma.len() - 1];
        assert!((total - 2.0 * l).abs() < 1e-10);
        let sink: f64 = mesh.sink.iter().sum();
        assert!((sink - 2.0 * (l - 1.0)).abs() < 1e-10);
        assert!(mesh.h.iter().all(|&h| h > 0.0));
    }

    #[test]
    fn bernoulli_limits() {
        assert_eq!(bernoulli(0.0), 1.0);
        assert!((bernoulli(1e-9) - (1e-9 / (1e-9f64).exp_m1())).abs() < 1e-15);
        assert!(bernoulli(800.0) >= 0.0 && bernoulli(-800.0) > 799.0);
        let (cl, cr) = face(0.0, 2.0, 0.1);
        assert_eq!((cl, cr), (2.0, 0.0));
    }

    #[test]
    fn explicit_beyond_cfl_is_reported_unstable() {
        let opts = Options {
            scheme: Scheme::Explicit,
            dt0: 1e-2,
            grid: Grid {
                n_per_unit: 200,
                ..Grid::default()
            },
            initial: Initial::Fluidised,
            max_steps: 10_000,
            ..Options::default()
        };
        let e = solve_steady(1.0, 0.0, 0.1, &opts, false).unwrap_err();
        assert!(matches!(e, TheoryError::UnstableStep { .. }), "{e}");
    }

    #[test]
    fn too_few_steps_is_not_converged() {
        let opts = Options {
            max_steps: 3,
            grid: Grid {
                n_per_unit: 50,
                ..Grid::default()
            },
            ..Options::default()
        };
        let e = solve_steady(1.0, 0.0, 0.1, &opts, false).unwrap_err();
        assert!(matches!(e, TheoryError::NotConverged { .. }), "{e}");
    }

    #[test]
    fn rejects_bad_options() {
        let mut o = Options::default();
        o.grid.outer_growth = 0.0;
        assert!(solve_steady(1.0, 0.0, 0.1, &o, false).is_err());
        let o = Options {
            dt0: f64::NAN,
            ..Options::default()
        };
        assert!(solve_steady(1.0, 0.0, 0.1, &o, false).is_err());
    }
}
