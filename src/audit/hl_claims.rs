//! Hébraud–Lequeux claims checked with the finite-volume time solver of Eq. 6, a numerical
//! method independent of the supplement's closed form: where the fluid state ends (a_c), and
//! whether the transition is first order (two steady states from two starts), and the
//! yield-stress rheology at unjamming (σ_Y(b) and χ̃(b) of the supplement's critical rheology).
//!
//! The uncertainty of a solver value includes its discretisation error: each is measured on the
//! default grid (n nodes per unit stress) and on one twice as coarse, and with the scheme's
//! O(h²) error the default grid's error is about a third of their difference, added in
//! quadrature to the fit's standard error.

use super::claims::Measured;
use super::measure::{err_text, Measure, Outcome, Unmeasured};
use crate::experiments::fit::least_squares;
use crate::theory::hebraud_lequeux::closed_form::a_c;
use crate::theory::hebraud_lequeux::time_solver::{
    solve_steady, Grid, Initial, Options, TimeSolution,
};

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

/// A solver measurement on the default grid with its discretisation error: `|f(n) − f(n/2)|/3`
/// added in quadrature to the default grid's own standard error.
fn with_grid_error(f: impl Fn(usize) -> std::result::Result<Measured, Unmeasured>) -> Outcome {
    let fine = f(FINE)?;
    let coarse = f(FINE / 2)?;
    let grid = (fine.value - coarse.value).abs() / 3.0;
    Ok(Measured {
        uncertainty: fine.uncertainty.hypot(grid),
        evidence: format!(
            "{}; discretisation error {grid:.1e} from the grid twice as coarse ({:.6})",
            fine.evidence, coarse.value
        ),
        value: fine.value,
    })
}

/// Least squares of `y = c0 + c1 x + c2 x²` (coefficients and standard errors in that order).
fn quadratic_fit(
    x: &[f64],
    y: &[f64],
) -> std::result::Result<crate::experiments::fit::LeastSquares, Unmeasured> {
    least_squares(
        &[
            vec![1.0; x.len()],
            x.to_vec(),
            x.iter().map(|v| v * v).collect(),
        ],
        y,
    )
    .map_err(err_text)
}

/// The registry of the solver claims.
pub(super) fn claims() -> Vec<(&'static str, Measure)> {
    vec![
        ("hl.a_c_b1", |_| with_grid_error(|n| fluid_edge(1.0, n))),
        ("hl.a_c_below_half", |_| {
            with_grid_error(|n| fluid_edge(1.0, n))
        }),
        ("hl.first_order_b1", |_| steady_states(1.0)),
        ("hl.sigma_y_b1", |_| {
            with_grid_error(|n| rheology_at_unjamming(1.0, n).map(|r| r.sigma_y))
        }),
        ("hl.chi_tilde_b1", |_| {
            with_grid_error(|n| rheology_at_unjamming(1.0, n).map(|r| r.chi_tilde))
        }),
    ]
}

/// Where the fluid branch ends: fluid steady states (fluidised start) at a ∈ [a_lo, 0.49],
/// x = √(aΓ) of each, and the expansion a = a_c + p x + q x² of the self-consistency in x
/// fitted by least squares; its intercept (± its standard error) is a_c. The window starts at
/// `a_lo` = 0.466, just above the closed form's edge, and all its states are fluid
/// (Γ ≥ 1e-5 ≫ μγ̇), so the rounding of the transition by μγ̇ does not enter.
fn fluid_edge(b: f64, n: usize) -> Outcome {
    let a_values = [0.466, 0.47, 0.475, 0.48, 0.485, 0.49];
    let mut x = Vec::new();
    for &a in &a_values {
        let g = gamma(a, b, Initial::Fluidised, n)?;
        if g < FLUID_OVER_GDOT * GDOT {
            return Err(Unmeasured::from(format!(
                "the fluidised start jammed at a = {a}, b = {b} (Γ = {g:.3e})"
            )));
        }
        x.push((a * g).sqrt());
    }
    let fit = quadratic_fit(&x, &a_values)?;
    Ok(Measured {
        value: fit.coef[0],
        uncertainty: fit.stderr[0],
        evidence: format!(
            "time solver of Eq. 6 (implicit, {n} nodes per unit stress), fluidised start, b = {b}, μγ̇ = {GDOT:e}: x = √(aΓ) from {:.4} to {:.4} over a ∈ [{}, {}]; intercept of a = a_c + p x + q x² (least squares, 6 points)",
            x[0],
            x[x.len() - 1],
            a_values[0],
            a_values[a_values.len() - 1]
        ),
    })
}

/// The number of distinct steady states (Γ apart by more than a factor e) reached from a
/// jammed start (uniform on [−1/2, 1/2]) and a fluidised one, at the middle of
/// (a_c(b), 1/2), and the same count at b = 0 for contrast.
fn steady_states(b: f64) -> Outcome {
    let count = |b: f64, a: f64| -> std::result::Result<(usize, f64, f64), Unmeasured> {
        let jammed = gamma(a, b, Initial::Uniform(0.5), FINE)?;
        let fluid = gamma(a, b, Initial::Fluidised, FINE)?;
        let distinct = (fluid / jammed).ln().abs() > 1.0;
        Ok((1 + usize::from(distinct), jammed, fluid))
    };
    let ac = a_c(b).map_err(err_text)?;
    let a = 0.5 * (ac + 0.5);
    let (n, j, f) = count(b, a)?;
    let (n0, j0, f0) = count(0.0, a)?;
    Ok(Measured {
        value: n as f64,
        uncertainty: 0.0,
        evidence: format!(
            "time solver of Eq. 6 at a = {a:.4}, μγ̇ = {GDOT:e}: b = {b}: Γ = {j:.3e} from a jammed start, {f:.3e} from a fluidised one ({n} steady state(s)); b = 0: Γ = {j0:.3e} and {f0:.3e} ({n0})"
        ),
    })
}

/// The two coefficients of ⟨σ⟩ = σ_Y + χ̃ √(μγ̇) + c μγ̇ measured at a = a_c(b).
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
    let a = a_c(b).map_err(err_text)?;
    let stress = RHEOLOGY_GDOT
        .iter()
        .map(|&g| steady(a, b, g, Initial::Uniform(0.5), n).map(|s| s.mean_stress))
        .collect::<std::result::Result<Vec<f64>, Unmeasured>>()?;
    let s: Vec<f64> = RHEOLOGY_GDOT.iter().map(|g| g.sqrt()).collect();
    let fit = quadratic_fit(&s, &stress)?;
    let evidence = format!(
        "time solver of Eq. 6 (implicit, {n} nodes per unit stress), jammed start, a = a_c({b}) = {a:.6}: ⟨σ⟩ = {:.6} … {:.6} at μγ̇ = {:e} … {:e}; fit ⟨σ⟩ = σ_Y + χ̃ √(μγ̇) + c μγ̇ (least squares, {} points): σ_Y = {:.5} ± {:.1e}, χ̃ = {:.4} ± {:.1e}, c = {:.3}",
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
    );
    Ok(Rheology {
        sigma_y: Measured {
            value: fit.coef[0],
            uncertainty: fit.stderr[0],
            evidence: evidence.clone(),
        },
        chi_tilde: Measured {
            value: fit.coef[1],
            uncertainty: fit.stderr[1],
            evidence,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The time solver finds the closed form's a_c(1) = tanh(1/2) within the claim's
    /// tolerance, and two coexisting steady states inside (a_c(1), 1/2).
    #[test]
    fn time_solver_finds_a_c_and_coexistence() {
        let edge = fluid_edge(1.0, FINE).unwrap();
        println!(
            "{} → {:.6} ± {:.1e}",
            edge.evidence, edge.value, edge.uncertainty
        );
        assert!((edge.value - 0.5f64.tanh()).abs() < 1e-4, "{edge:?}");
        let states = steady_states(1.0).unwrap();
        println!("{}", states.evidence);
        assert_eq!(states.value, 2.0, "{states:?}");
    }

    /// The time solver's rheology at unjamming (b = 1) against the closed forms σ_Y(1) and
    /// χ̃(1), within the claims' tolerances.
    #[test]
    fn time_solver_rheology_matches_sigma_y_and_chi_tilde() {
        use crate::theory::hebraud_lequeux::closed_form::{chi_tilde, sigma_y};
        let r = rheology_at_unjamming(1.0, FINE).unwrap();
        println!("{}", r.sigma_y.evidence);
        let (sy, ct) = (sigma_y(1.0).unwrap(), chi_tilde(1.0).unwrap());
        println!("closed form: σ_Y = {sy:.6}, χ̃ = {ct:.5}");
        assert!(
            (r.sigma_y.value - sy).abs() < 1e-4,
            "σ_Y {:?}",
            r.sigma_y.value
        );
        assert!(
            (r.chi_tilde.value - ct).abs() < 0.02 * ct,
            "χ̃ {:?}",
            r.chi_tilde.value
        );
    }
}
