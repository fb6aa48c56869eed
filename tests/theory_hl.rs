//! Integration tests of the Hébraud–Lequeux model: closed form against the independent
//! time-dependent solver, flow curves and Herschel–Bulkley exponents.

use isojam::theory::hebraud_lequeux::{closed_form as cf, flow, time_solver as ts};
use isojam::theory::TheoryError;
use rstest::rstest;

fn sig4(x: f64) -> f64 {
    format!("{x:.3e}").parse().unwrap()
}

fn opts(n: usize) -> ts::Options {
    let mut o = ts::Options::default();
    o.grid.n_per_unit = n;
    o
}

/// The closed-form root nearest to a numerical Γ (the time solver picks the attractor its
/// initial condition flows to).
fn nearest_root(a: f64, b: f64, g: f64, gamma: f64) -> cf::HlState {
    let roots = cf::all_roots(a, b, g).unwrap();
    let r = roots
        .iter()
        .copied()
        .min_by(|x, y| (x - gamma).abs().total_cmp(&(y - gamma).abs()))
        .unwrap();
    let br = if Some(&r) == roots.first() {
        cf::Branch::Jammed
    } else {
        cf::Branch::Fluid
    };
    let s = cf::solve(a, b, g, br).unwrap_or_else(|_| cf::solve_physical(a, b, g).unwrap());
    assert!((s.gamma - r).abs() <= 1e-12 * r, "root bookkeeping");
    s
}

/// Closed form vs time-dependent solver on a grid of (a, b, γ̇): fluid and jammed branches,
/// b = 0 and b > 0, a below/above a_c. Richardson extrapolation of n = 250 and 500 nodes per
/// unit (the scheme is second order, see `time_solver_is_second_order`); the extrapolated
/// error observed is 10⁻⁹–10⁻⁸, so the 10⁻⁶ target of the issue is asserted with margin.
#[rstest]
#[case(1.0, 0.0, 0.1)]
#[case(0.3, 1.0, 0.01)]
#[case(0.8, 0.5, 0.05)]
#[case(0.3, 0.0, 1e-3)]
#[case(0.5, 0.0, 1e-2)]
#[case(2.0, 2.0, 1.0)]
#[case(0.1, 3.0, 0.1)]
#[case(0.6, 4.0, 0.02)]
fn closed_form_matches_time_solver(#[case] a: f64, #[case] b: f64, #[case] g: f64) {
    let (gamma, mean, run) = ts::solve_steady_richardson(a, b, g, &opts(250)).unwrap();
    let c = nearest_root(a, b, g, gamma);
    let eg = (gamma / c.gamma - 1.0).abs();
    let es = ((mean - c.mean_stress) / c.mean_stress.abs()).abs();
    assert!(
        eg < 1e-6 && es < 1e-6,
        "a={a} b={b} g={g}: rel err Gamma {eg:e}, <sigma> {es:e}"
    );
    assert!(run.mass_error < 1e-12);
}

/// Errors at n and 2n nodes per unit shrink by ≈ 4 (second order). Observed ratios are
/// 3.9–4.05; [3.5, 4.5] tolerates the O(h³) remainder at these coarse n.
#[rstest]
#[case(0.3, 1.0, 0.01)]
#[case(1.0, 0.0, 0.1)]
fn time_solver_is_second_order(#[case] a: f64, #[case] b: f64, #[case] g: f64) {
    let c = cf::solve_physical(a, b, g).unwrap();
    let e = |n: usize| {
        let s = ts::solve_steady(a, b, g, &opts(n), false).unwrap();
        (
            (s.gamma - c.gamma) / c.gamma,
            (s.mean_stress - c.mean_stress) / c.mean_stress,
        )
    };
    let (g1, s1) = e(200);
    let (g2, s2) = e(400);
    for (r, what) in [(g1 / g2, "Gamma"), (s1 / s2, "<sigma>")] {
        assert!((3.5..4.5).contains(&r), "{what}: error ratio {r}");
    }
}

/// The numerical profile P_i matches the closed-form density at the nodes (max error relative
/// to max P; O(h²) ≈ 10⁻⁵ at n = 400, asserted < 10⁻⁴).
#[test]
fn profile_matches_closed_form_density() {
    let (a, b, g) = (0.3, 1.0, 0.01);
    let run = ts::solve_steady(a, b, g, &opts(400), true).unwrap();
    let c = cf::solve_physical(a, b, g).unwrap();
    let st = cf::Stationary::new(a * c.gamma, c.y).unwrap();
    let (sig, p) = run.profile.unwrap();
    let pmax = p.iter().cloned().fold(0.0, f64::max);
    let err = sig
        .iter()
        .zip(&p)
        .map(|(&s, &v)| (v - st.density(s)).abs())
        .fold(0.0, f64::max);
    assert!(err / pmax < 1e-4, "max profile error {}", err / pmax);
}

/// In the coexistence window (a_c(b) < a < 1/2) the time solver settles on a stable root,
/// never on the middle one, and different initial conditions may select different ones.
#[test]
fn time_solver_picks_stable_roots_in_coexistence_window() {
    let (a, b, g) = (0.47, 1.0, 1e-3);
    let roots = cf::all_roots(a, b, g).unwrap();
    for init in [ts::Initial::Uniform(0.5), ts::Initial::Fluidised] {
        let o = ts::Options {
            initial: init,
            ..opts(250)
        };
        let s = ts::solve_steady(a, b, g, &o, false).unwrap();
        let i = roots
            .iter()
            .enumerate()
            .min_by(|x, y| (x.1 - s.gamma).abs().total_cmp(&(y.1 - s.gamma).abs()))
            .unwrap()
            .0;
        assert!(
            (s.gamma / roots[i] - 1.0).abs() < 1e-3,
            "{init:?}: {} vs {roots:?}",
            s.gamma
        );
        if roots.len() == 3 {
            assert_ne!(i, 1, "settled on the unstable middle root");
        }
    }
}

#[test]
fn typed_errors_not_numbers() {
    let o = ts::Options {
        scheme: ts::Scheme::Explicit,
        dt0: 1e-2,
        initial: ts::Initial::Fluidised,
        ..opts(100)
    };
    assert!(matches!(
        ts::solve_steady(1.0, 0.0, 0.1, &o, false),
        Err(TheoryError::UnstableStep { .. })
    ));
    let o = ts::Options {
        max_steps: 5,
        ..opts(100)
    };
    assert!(matches!(
        ts::solve_steady(1.0, 0.0, 0.1, &o, false),
        Err(TheoryError::NotConverged { .. })
    ));
    assert!(matches!(
        ts::solve_steady(f64::NAN, 0.0, 0.1, &opts(100), false),
        Err(TheoryError::InvalidParameter { .. })
    ));
}

/// A small explicit run under the CFL limit converges to the same state (slow, so coarse).
#[test]
fn explicit_scheme_below_cfl_agrees() {
    let (a, b, g) = (1.0, 0.0, 0.5);
    let o = ts::Options {
        scheme: ts::Scheme::Explicit,
        dt0: 2e-5,
        tol: 1e-8,
        max_steps: 2_000_000,
        initial: ts::Initial::Fluidised,
        grid: ts::Grid {
            n_per_unit: 40,
            tail_lengths: 15.0,
            ..ts::Grid::default()
        },
        ..ts::Options::default()
    };
    let ex = ts::solve_steady(a, b, g, &o, false).unwrap();
    let im = ts::solve_steady(
        a,
        b,
        g,
        &ts::Options {
            scheme: ts::Scheme::Implicit,
            dt0: 1e-3,
            tol: 1e-10,
            max_steps: 5000,
            ..o
        },
        false,
    )
    .unwrap();
    assert!(
        (ex.gamma / im.gamma - 1.0).abs() < 1e-5,
        "{} vs {}",
        ex.gamma,
        im.gamma
    );
}

/// Local Herschel–Bulkley exponents d ln(⟨σ⟩ − σ_Y)/d ln γ̇ at γ̇ = 10⁻ᵏ for the two cases of
/// the issue, snapshotted: b = 0 at a = 1/2 and b > 0 at a = a_c(b).
#[test]
fn hb_exponent_convergence_snapshot() {
    let mut out = Vec::new();
    for b in [0.0, 0.5, 1.0, 2.0, 4.0] {
        let a = cf::a_c(b).unwrap();
        let br = cf::Branch::physical(a, b).unwrap();
        let ex: Vec<f64> = (1..=12)
            .map(|k| sig4(flow::local_exponent_at(a, b, 10f64.powi(-k), br).unwrap()))
            .collect();
        out.push(serde_json::json!({"b": b, "a": sig4(a), "branch": br.name(), "local_exponent_gdot_1e-1_to_1e-12": ex}));
    }
    insta::assert_json_snapshot!("hb_local_exponents", out);
}

/// b = 0, a = 1/2: the exponent tends to 1/5 (paper: ⟨σ⟩ ∝ γ̇^{1/5}); the deviation shrinks
/// monotonically as γ̇ → 0, roughly ∝ γ̇^{0.4} (factor ≈ 2.5 per decade).
#[test]
fn hl_b0_critical_exponent() {
    let dev: Vec<f64> = (4..=12)
        .map(|k| {
            (flow::local_exponent_at(0.5, 0.0, 10f64.powi(-k), cf::Branch::Jammed).unwrap() - 0.2)
                .abs()
        })
        .collect();
    assert!(dev.windows(2).all(|w| w[1] < w[0]), "{dev:?}");
    assert!(dev[dev.len() - 1] < 1e-4, "{dev:?}");
}

/// b > 0 at a = a_c(b): exponent → 1/2 (paper Eq. 7) with deviation ∝ γ̇^{1/2} (the O(μγ̇)
/// remainder of the supplement's expansion), i.e. factor ≈ √10 per decade at small γ̇.
/// (At b ≈ 2 the coefficient of that remainder nearly vanishes — the local exponent crosses
/// 1/2 around γ̇ ~ 10⁻⁴, see the snapshot — so the ratio test uses b = 1 and 4 and b = 2 is
/// only checked for closeness.)
#[test]
fn hl_b2_critical_exponent_close_to_half() {
    let a = cf::a_c(2.0).unwrap();
    for k in 5..=12 {
        let e = flow::local_exponent_at(a, 2.0, 10f64.powi(-k), cf::Branch::Jammed).unwrap();
        assert!((e - 0.5).abs() < 2e-4, "{k}: {e}");
    }
}

#[rstest]
fn hl_bpos_critical_exponent(#[values(1.0, 4.0)] b: f64) {
    let a = cf::a_c(b).unwrap();
    let d = |g: f64| flow::local_exponent_at(a, b, g, cf::Branch::Jammed).unwrap() - 0.5;
    let (d1, d2) = (d(1e-9), d(1e-11));
    assert!(d1.abs() < 2e-3 && d2.abs() < 2e-4, "{d1} {d2}");
    let r = d1 / d2;
    assert!(
        (7.0..14.0).contains(&r),
        "deviation ratio over two decades {r}"
    );
}

/// The closed-form amplitude at a_c matches the supplement's χ̃(b): (⟨σ⟩ − σ_Y(b))/√γ̇ → χ̃(b).
#[rstest]
fn critical_amplitude_is_chi_tilde(#[values(0.5, 1.0, 3.0)] b: f64) {
    let a = cf::a_c(b).unwrap();
    let g = 1e-12;
    let s = cf::solve(a, b, g, cf::Branch::Jammed).unwrap();
    let amp = (s.mean_stress - cf::sigma_y(b).unwrap()) / g.sqrt();
    let ct = cf::chi_tilde(b).unwrap();
    // O(√γ̇) relative remainder with an O(χ̃)-sized coefficient: 1e-4 is generous.
    assert!((amp / ct - 1.0).abs() < 1e-4, "{amp} vs {ct}");
}

/// A rounded HL flow curve (jammed, a = 0.3, b = 1) and its fit, snapshotted.
#[test]
fn flow_curve_snapshot() {
    let c = flow::flow_curve(0.3, 1.0, 1e-6, 1e-1, 11, None, None).unwrap();
    let rows: Vec<_> = c
        .points
        .iter()
        .map(|p| {
            serde_json::json!([
                sig4(p.gdot),
                sig4(p.gamma),
                sig4(p.mean_stress),
                sig4(p.excess_stress),
                sig4(p.local_exponent)
            ])
        })
        .collect();
    insta::assert_json_snapshot!(
        "flow_curve_a0.3_b1",
        serde_json::json!({
        "sigma_ref": sig4(c.sigma_ref), "fit_exponent": sig4(c.fit.exponent), "rows": rows})
    );
}

/// Slow: the default resolution (n = 1000) without and with Richardson on the same grid.
#[test]
#[ignore]
fn default_resolution_agreement() {
    for (a, b, g) in [
        (1.0, 0.0, 0.1),
        (0.3, 1.0, 0.01),
        (0.8, 0.5, 0.05),
        (0.3, 0.0, 1e-3),
        (0.5, 0.0, 1e-2),
        (2.0, 2.0, 1.0),
        (0.1, 3.0, 0.1),
        (0.6, 4.0, 0.02),
    ] {
        let c = cf::solve_physical(a, b, g).unwrap();
        let s = ts::solve_steady(a, b, g, &ts::Options::default(), false).unwrap();
        let mut half = ts::Options::default();
        half.grid.n_per_unit /= 2;
        let (rg, rs, _) = ts::solve_steady_richardson(a, b, g, &half).unwrap();
        println!(
            "a={a} b={b} g={g}: n=1000 raw {:.2e} {:.2e}; Richardson(500,1000) {:.2e} {:.2e}",
            (s.gamma / c.gamma - 1.0).abs(),
            ((s.mean_stress - c.mean_stress) / c.mean_stress).abs(),
            (rg / c.gamma - 1.0).abs(),
            ((rs - c.mean_stress) / c.mean_stress).abs()
        );
        assert!(
            (rg / c.gamma - 1.0).abs() < 1e-7
                && ((rs - c.mean_stress) / c.mean_stress).abs() < 1e-7
        );
        assert!((s.gamma / c.gamma - 1.0).abs() < 5e-6);
    }
}
