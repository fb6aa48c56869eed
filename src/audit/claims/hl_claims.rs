//! Hébraud–Lequeux claims checked with the finite-volume time solver of Eq. 6, a numerical
//! method independent of the supplement's closed form: where the fluid state ends (a_c), and
//! whether the transition is first order (two steady states from two starts), and the
//! yield-stress rheology at unjamming (σ_Y(b) and χ̃(b) of the supplement's critical rheology).
//!
//! Each solver quantity is computed once per process and grid ([`once`]): `hl.a_c_b1` and
//! `hl.a_c_below_half` read one a_c(1), `hl.sigma_y_b1` and `hl.chi_tilde_b1` one rheology fit.
//! The independent steady states of a measurement are solved side by side.
//!
//! The uncertainty of a solver value bounds its own error: the fit's standard error, the model
//! error of its truncated expansion (the change when the next power is fitted too), and the
//! discretisation error by Richardson extrapolation over a grid sequence (n/4, n/2, n nodes per
//! unit stress), added in quadrature; the test below checks it against the closed forms at
//! several grids.

use super::claim::Measured;
use super::measure::err_text;
use super::record::{Outcome, Unmeasured};
use crate::experiments::fit::least_squares;
use crate::theory::hebraud_lequeux::closed_form::a_c;
use crate::theory::hebraud_lequeux::time_solver::{
    solve_steady, Grid, Initial, Options, TimeSolution,
};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// Solver results by `(b, nodes per unit stress)`, kept for the process.
type Cache<T> = OnceLock<Mutex<HashMap<(u64, usize), T>>>;

/// The value `solve()` gives at `(b, n)`, from `cache` when it was computed before. The
/// solver is deterministic, so a cached value is the value a new solve would give.
fn once<T: Clone>(cache: &'static Cache<T>, b: f64, n: usize, solve: impl FnOnce() -> T) -> T {
    let key = (b.to_bits(), n);
    let map = cache.get_or_init(Default::default);
    // a poisoned lock only means another solve panicked; the map itself is still whole
    let lock = || map.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(v) = lock().get(&key) {
        return v.clone();
    }
    let v = solve();
    lock().insert(key, v.clone());
    v
}

/// μγ̇ of the steady states: small enough that a jammed state's Γ (≈ 1.2 μγ̇ here) lies
/// far below a fluid one's.
const GDOT: f64 = 1e-8;

/// A steady state counts as fluid when its Γ exceeds this multiple of μγ̇ (jammed states
/// measured here: Γ = 1.0–1.2 μγ̇; fluid ones at b = 1: Γ ≈ 8.8e-4).
const FLUID_OVER_GDOT: f64 = 100.0;

/// Nodes per unit stress of the default grid.
const FINE: usize = 1000;

/// The steady state reached from `initial` at (a, b, μγ̇) with `n` nodes per unit stress.
fn steady(
    a: f64,
    b: f64,
    gdot: f64,
    initial: Initial,
    n: usize,
) -> std::result::Result<TimeSolution, Unmeasured> {
    let opts = Options {
        initial,
        max_steps: 20_000,
        grid: Grid {
            n_per_unit: n,
            ..Grid::default()
        },
        ..Options::default()
    };
    solve_steady(a, b, gdot, &opts, false).map_err(err_text)
}

/// Γ of the steady state reached from `initial` at (a, b, μγ̇ = [`GDOT`]).
fn gamma(a: f64, b: f64, initial: Initial, n: usize) -> std::result::Result<f64, Unmeasured> {
    steady(a, b, GDOT, initial, n).map(|s| s.gamma)
}

/// A solver measurement on the grid of `n` nodes per unit stress with its discretisation error
/// from a grid sequence (`n/4`, `n/2`, `n`): with `d1 = f(n/2) − f(n/4)` and `d2 = f(n) − f(n/2)`
/// the observed order is `p = log2(d1/d2)` and Richardson's estimate of the error left at `n` is
/// `|d2|/(2^p − 1)`. Where the sequence does not converge monotonically (`d1 d2 ≤ 0`) or its
/// order is below 1, the error is taken as `|d2|` itself, as if first order at best. The error
/// is added in quadrature to the measurement's own uncertainty (fit and model error).
fn with_grid_error_at(
    n: usize,
    f: impl Fn(usize) -> std::result::Result<Measured, Unmeasured> + Sync,
) -> Outcome {
    let (fine, (mid, coarse)) = rayon::join(|| f(n), || rayon::join(|| f(n / 2), || f(n / 4)));
    let (fine, mid, coarse) = (fine?, mid?, coarse?);
    let (d1, d2) = (mid.value - coarse.value, fine.value - mid.value);
    let order = (d1 / d2).abs().log2();
    let grid = if d1 * d2 > 0.0 && order >= 1.0 {
        d2.abs() / (2f64.powf(order) - 1.0)
    } else {
        d2.abs()
    };
    Ok(Measured {
        uncertainty: fine.uncertainty.hypot(grid),
        evidence: format!(
            "{}; discretisation error {grid:.1e} by Richardson over n = {}, {}, {n} ({:.7}, {:.7}, {:.7}; observed order {order:.2})",
            fine.evidence,
            n / 4,
            n / 2,
            coarse.value,
            mid.value,
            fine.value
        ),
        ..fine
    })
}

/// [`with_grid_error_at`] on the default grid.
fn with_grid_error(
    f: impl Fn(usize) -> std::result::Result<Measured, Unmeasured> + Sync,
) -> Outcome {
    with_grid_error_at(FINE, f)
}

/// An intercept with its standard error and the model error of a truncated polynomial: the
/// change of the intercept when the next power is added (`fit` and `next` the two fits).
fn intercept_with_model_error(
    fit: &crate::experiments::fit::LeastSquares,
    next: &crate::experiments::fit::LeastSquares,
) -> (f64, f64, f64) {
    let model = (fit.coef[0] - next.coef[0]).abs();
    (fit.coef[0], fit.stderr[0].hypot(model), model)
}

/// Least squares of the polynomial `y = c0 + c1 x + … + c_d x^d` (coefficients and standard
/// errors in that order).
fn polynomial_fit(
    x: &[f64],
    y: &[f64],
    degree: i32,
) -> std::result::Result<crate::experiments::fit::LeastSquares, Unmeasured> {
    let columns: Vec<Vec<f64>> = (0..=degree)
        .map(|k| x.iter().map(|v| v.powi(k)).collect())
        .collect();
    least_squares(&columns, y).map_err(err_text)
}

/// Least squares of `y = c0 + c1 x + c2 x²`.
fn quadratic_fit(
    x: &[f64],
    y: &[f64],
) -> std::result::Result<crate::experiments::fit::LeastSquares, Unmeasured> {
    polynomial_fit(x, y, 2)
}

/// a_c(b) by the solver: where the fluid branch ends, with its grid error.
pub(super) fn a_c_by_solver(b: f64) -> Outcome {
    with_grid_error(|n| fluid_edge(b, n))
}

/// σ_Y(b) of the rheology at a = a_c(b) by the solver, with its grid error.
pub(super) fn sigma_y_by_solver(b: f64) -> Outcome {
    with_grid_error(|n| rheology_at_unjamming(b, n).map(|r| r.sigma_y))
}

/// χ̃(b) of the rheology at a = a_c(b) by the solver, with its grid error.
pub(super) fn chi_tilde_by_solver(b: f64) -> Outcome {
    with_grid_error(|n| rheology_at_unjamming(b, n).map(|r| r.chi_tilde))
}

/// [`fluid_edge_once`] computed once per `(b, n)`.
fn fluid_edge(b: f64, n: usize) -> Outcome {
    static CACHE: Cache<Outcome> = OnceLock::new();
    once(&CACHE, b, n, || fluid_edge_once(b, n))
}

/// Where the fluid branch ends: fluid steady states (fluidised start) at a ∈ [a_lo, 0.49],
/// x = √(aΓ) of each, and the expansion a = a_c + p x + q x² of the self-consistency in x
/// fitted by least squares; its intercept (± its standard error) is a_c. The window starts at
/// `a_lo` = 0.466, just above the closed form's edge, and all its states are fluid
/// (Γ ≥ 1e-5 ≫ μγ̇), so the rounding of the transition by μγ̇ does not enter.
fn fluid_edge_once(b: f64, n: usize) -> Outcome {
    let a_values = [0.466, 0.47, 0.475, 0.48, 0.485, 0.49];
    let gammas = a_values
        .par_iter()
        .map(|&a| gamma(a, b, Initial::Fluidised, n))
        .collect::<std::result::Result<Vec<f64>, Unmeasured>>()?;
    let mut x = Vec::new();
    for (&a, &g) in a_values.iter().zip(&gammas) {
        if g < FLUID_OVER_GDOT * GDOT {
            return Err(Unmeasured::from(format!(
                "the fluidised start jammed at a = {a}, b = {b} (Γ = {g:.3e})"
            )));
        }
        x.push((a * g).sqrt());
    }
    let fit = quadratic_fit(&x, &a_values)?;
    let (value, uncertainty, model) =
        intercept_with_model_error(&fit, &polynomial_fit(&x, &a_values, 3)?);
    Ok(Measured {
        value,
        uncertainty,
        evidence: format!(
            "time solver of Eq. 6 (implicit, {n} nodes per unit stress), fluidised start, b = {b}, μγ̇ = {GDOT:e}: x = √(aΓ) from {:.4} to {:.4} over a ∈ [{}, {}]; intercept of a = a_c + p x + q x² (least squares, 6 points), model error {model:.1e} (the change with a cubic term)",
            x[0],
            x[x.len() - 1],
            a_values[0],
            a_values[a_values.len() - 1]
        ),
        spread: None,
        sigma_path: None,
    })
}

/// The number of distinct steady states (Γ apart by more than a factor e) reached from a
/// jammed start (uniform on [−1/2, 1/2]) and a fluidised one, at the middle of
/// (a_c(b), 1/2), and the same count at b = 0 for contrast.
pub(super) fn steady_states(b: f64) -> Outcome {
    let count = |b: f64, a: f64| -> std::result::Result<(usize, f64, f64), Unmeasured> {
        let (jammed, fluid) = rayon::join(
            || gamma(a, b, Initial::Uniform(0.5), FINE),
            || gamma(a, b, Initial::Fluidised, FINE),
        );
        let (jammed, fluid) = (jammed?, fluid?);
        let distinct = (fluid / jammed).ln().abs() > 1.0;
        Ok((1 + usize::from(distinct), jammed, fluid))
    };
    let ac = a_c(b).map_err(err_text)?;
    let a = 0.5 * (ac + 0.5);
    let (at_b, at_0) = rayon::join(|| count(b, a), || count(0.0, a));
    let ((n, j, f), (n0, j0, f0)) = (at_b?, at_0?);
    Ok(Measured {
        value: n as f64,
        uncertainty: 0.0,
        evidence: format!(
            "time solver of Eq. 6 at a = {a:.4}, μγ̇ = {GDOT:e}: b = {b}: Γ = {j:.3e} from a jammed start, {f:.3e} from a fluidised one ({n} steady state(s)); b = 0: Γ = {j0:.3e} and {f0:.3e} ({n0})"
        ),
        spread: None,
        sigma_path: None,
    })
}

/// The two coefficients of ⟨σ⟩ = σ_Y + χ̃ √(μγ̇) + c μγ̇ measured at a = a_c(b).
#[derive(Clone)]
struct Rheology {
    sigma_y: Measured,
    chi_tilde: Measured,
}

/// μγ̇ of the rheology fit: s = √(μγ̇) from 1e-3 to 1.6e-2, a factor 2 apart, where the
/// O(μγ̇) term is a small correction the fit carries (c s² ≤ 1.6e-2 · s).
const RHEOLOGY_GDOT: [f64; 5] = [1e-6, 4e-6, 1.6e-5, 6.4e-5, 2.56e-4];

/// Jammed-start steady states at a = a_c(b) (closed form: the point where the fluid branch
/// ends, so the state on the yield-stress branch is the one the supplement expands), mean
/// stress ⟨σ⟩ at each μγ̇ of [`RHEOLOGY_GDOT`], and the least-squares fit
/// ⟨σ⟩ = σ_Y + χ̃ s + c s² in s = √(μγ̇): intercept and slope, with standard errors.
fn rheology_at_unjamming(b: f64, n: usize) -> std::result::Result<Rheology, Unmeasured> {
    static CACHE: Cache<std::result::Result<Rheology, Unmeasured>> = OnceLock::new();
    once(&CACHE, b, n, || rheology_at_unjamming_once(b, n))
}

/// [`rheology_at_unjamming`] solved.
fn rheology_at_unjamming_once(b: f64, n: usize) -> std::result::Result<Rheology, Unmeasured> {
    let a = a_c(b).map_err(err_text)?;
    let stress = RHEOLOGY_GDOT
        .par_iter()
        .map(|&g| steady(a, b, g, Initial::Uniform(0.5), n).map(|s| s.mean_stress))
        .collect::<std::result::Result<Vec<f64>, Unmeasured>>()?;
    let s: Vec<f64> = RHEOLOGY_GDOT.iter().map(|g| g.sqrt()).collect();
    let fit = quadratic_fit(&s, &stress)?;
    let next = polynomial_fit(&s, &stress, 3)?;
    let (sigma_y, sigma_y_error, _) = intercept_with_model_error(&fit, &next);
    let chi_model = (fit.coef[1] - next.coef[1]).abs();
    let evidence = format!(
        "time solver of Eq. 6 (implicit, {n} nodes per unit stress), jammed start, a = a_c({b}) = {a:.6}: ⟨σ⟩ = {:.6} … {:.6} at μγ̇ = {:e} … {:e}; fit ⟨σ⟩ = σ_Y + χ̃ √(μγ̇) + c μγ̇ (least squares, {} points): σ_Y = {:.5} ± {:.1e}, χ̃ = {:.4} ± {:.1e}, c = {:.3}; model errors (the change with a cubic term) {:.1e} and {chi_model:.1e}",
        stress[0],
        stress[stress.len() - 1],
        RHEOLOGY_GDOT[0],
        RHEOLOGY_GDOT[RHEOLOGY_GDOT.len() - 1],
        stress.len(),
        fit.coef[0],
        fit.stderr[0],
        fit.coef[1],
        fit.stderr[1],
        fit.coef[2],
        (fit.coef[0] - next.coef[0]).abs(),
    );
    Ok(Rheology {
        sigma_y: Measured {
            value: sigma_y,
            uncertainty: sigma_y_error,
            evidence: evidence.clone(),
            spread: None,
            sigma_path: None,
        },
        chi_tilde: Measured {
            value: fit.coef[1],
            uncertainty: fit.stderr[1].hypot(chi_model),
            evidence,
            spread: None,
            sigma_path: None,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::hebraud_lequeux::closed_form::{chi_tilde, sigma_y};

    /// The stated σ of each solver claim bounds its actual error against the closed form
    /// (|m − exact| ≤ 2σ) on a sequence of grids: the regression test of the audit that called
    /// the paper's a_c(1) = tanh(1/2) "not reproduced" (0.462162 ± 9.6e-6 against 0.462117: a
    /// bias of 5 stated σ, the truncated expansion's error left out of σ).
    #[rstest::rstest]
    #[case(400)]
    #[case(FINE)]
    fn solver_sigma_bounds_its_error_against_the_closed_form(#[case] n: usize) {
        type Solve = fn(usize) -> std::result::Result<Measured, Unmeasured>;
        let cases: [(&str, f64, Solve); 3] = [
            ("a_c", a_c(1.0).unwrap(), |n| fluid_edge(1.0, n)),
            ("σ_Y", sigma_y(1.0).unwrap(), |n| {
                rheology_at_unjamming(1.0, n).map(|r| r.sigma_y)
            }),
            ("χ̃", chi_tilde(1.0).unwrap(), |n| {
                rheology_at_unjamming(1.0, n).map(|r| r.chi_tilde)
            }),
        ];
        for (name, exact, solve) in cases {
            let m = with_grid_error_at(n, solve).unwrap();
            println!(
                "n = {n}: {name} = {:.7} ± {:.1e} (exact {exact:.7})",
                m.value, m.uncertainty
            );
            assert!(
                (m.value - exact).abs() <= 2.0 * m.uncertainty,
                "{name} at n = {n}: {m:?}"
            );
        }
    }

    /// A cached solver value is the solve's own, bit for bit, and is what a second claim
    /// reading the same quantity gets (the solves inside run side by side on the pool).
    #[test]
    fn a_cached_solve_is_the_solve() {
        let n = 200;
        let first = fluid_edge(1.0, n).unwrap();
        assert_eq!(first, fluid_edge_once(1.0, n).unwrap());
        assert_eq!(first, fluid_edge(1.0, n).unwrap());
        let r = rheology_at_unjamming(1.0, n).unwrap();
        let fresh = rheology_at_unjamming_once(1.0, n).unwrap();
        assert_eq!(r.sigma_y, fresh.sigma_y);
        assert_eq!(r.chi_tilde, fresh.chi_tilde);
    }

    /// Two coexisting steady states inside (a_c(1), 1/2): the first-order transition.
    #[test]
    fn time_solver_finds_coexistence() {
        let states = steady_states(1.0).unwrap();
        println!("{}", states.evidence);
        assert_eq!(states.value, 2.0, "{states:?}");
    }
}
