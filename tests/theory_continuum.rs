//! Integration tests of the continuum prediction (Eq. 4, Appendix B).

use isojam::theory::continuum::{self, PoissonMode, PowerLaw};
use rstest::rstest;

/// Rounds to 4 significant digits for snapshots.
fn sig4(x: f64) -> f64 {
    format!("{x:.3e}").parse().unwrap()
}

const RATIOS: [f64; 5] = [1.3, 2.0, 4.0, 8.0, 10.0];

fn rel_diff(law: &PowerLaw, dphi: f64, rho: f64) -> f64 {
    let exact = continuum::alpha(law, dphi, rho, PoissonMode::Exact)
        .unwrap()
        .alpha;
    let asym = continuum::alpha_asymptotic(law, dphi, rho).unwrap();
    (asym / exact - 1.0).abs()
}

/// The asymptotic form (Eq. B6–B8) approaches Eq. 4 with a relative difference ∝ Δφ: the
/// expansion keeps the Δφ⁻² and Δφ⁻³ᐟ² orders, so the first neglected one, Δφ⁻¹, is a relative
/// O(Δφ) (for Hertz; for harmonic the neglected terms are Δφ^{2(t−s)} = Δφ and
/// (3/2)/|μ1| ∝ Δφ too). The observed order p = Δln(rel. diff.)/Δln Δφ between 10⁻⁸ and
/// 10⁻⁷ differs from 1 by the next correction, a relative O(√Δφ): the snapshot
/// `asymptotic_orders` shows |p − 1| shrinking by ≈ √10 per decade, worst at ratio 2
/// (0.14, 0.067, 0.025 for the decades from 10⁻³ down to 10⁻⁶), so ≲ 0.003 here; rounding in
/// the relative difference (~10⁻¹⁴ against ≳ 10⁻⁹) is negligible. Tolerance 0.02. A wrong
/// α⁽¹⁾ would give p ≈ 1/2, a wrong α⁽⁰⁾ p ≈ 0.
#[rstest]
fn asymptotic_form_converges_like_dphi(
    #[values(1.3, 2.0, 4.0, 8.0, 10.0)] ratio: f64,
    #[values("hertz", "harmonic")] law: &str,
) {
    let law = if law == "hertz" {
        PowerLaw::HERTZ
    } else {
        PowerLaw::HARMONIC
    };
    let rho = ratio * ratio;
    let (d1, d2) = (1e-8, 1e-7);
    let p = (rel_diff(&law, d2, rho) / rel_diff(&law, d1, rho)).ln() / (d2 / d1).ln();
    assert!((p - 1.0).abs() < 0.02, "ratio {ratio}: observed order {p}");
    // And the difference really is small there.
    assert!(rel_diff(&law, d1, rho) < 1e-3);
}

/// Observed convergence orders (for the report), rounded.
#[test]
fn asymptotic_convergence_orders_snapshot() {
    let mut out = Vec::new();
    for (name, law) in [("hertz", PowerLaw::HERTZ), ("harmonic", PowerLaw::HARMONIC)] {
        for ratio in RATIOS {
            let rho = ratio * ratio;
            let orders: Vec<f64> = [1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2]
                .windows(2)
                .map(|w| {
                    sig4(
                        (rel_diff(&law, w[1], rho) / rel_diff(&law, w[0], rho)).ln()
                            / (w[1] / w[0]).ln(),
                    )
                })
                .collect();
            let rd: Vec<f64> = [1e-5, 1e-3, 1e-1]
                .iter()
                .map(|&d| sig4(rel_diff(&law, d, rho)))
                .collect();
            out.push(serde_json::json!({"law": name, "ratio": ratio,
                "orders_1e-8_to_1e-2": orders, "rel_diff_at_1e-5_1e-3_1e-1": rd}));
        }
    }
    insta::assert_json_snapshot!("asymptotic_orders", out);
}

/// Local slopes d ln α/d ln Δφ over [10⁻³, 10⁻¹] and the overall slope of the window, per
/// ratio. The paper's Fig. 5 caption says −2 at ratio 10 and −1.5 at ratio 1.3; these are the
/// formula's values, recorded, not forced.
#[test]
fn local_slopes_snapshot() {
    let law = PowerLaw::HERTZ;
    let mut out = Vec::new();
    for ratio in RATIOS {
        let rho = ratio * ratio;
        let grid = continuum::log_space(1e-3, 1e-1, 9);
        let slopes: Vec<f64> = grid
            .iter()
            .map(|&d| sig4(continuum::local_slope(&law, d, rho, PoissonMode::Exact).unwrap()))
            .collect();
        let window = continuum::window_slope(&law, 1e-3, 1e-1, rho, PoissonMode::Exact).unwrap();
        let lin = continuum::window_slope(&law, 1e-3, 1e-1, rho, PoissonMode::Linearised).unwrap();
        out.push(
            serde_json::json!({"ratio": ratio, "window_slope": sig4(window),
            "window_slope_linearised_nu": sig4(lin), "local_slopes_at_9_log_points": slopes}),
        );
    }
    insta::assert_json_snapshot!("local_slopes_hertz", out);
}

/// The local slope is the derivative of ln α: compare with a wide finite difference of the
/// table itself (step ratio 1.01, truncation ~10⁻⁵·|d²|, so 1e-3 is safe and still
/// discriminating against a sign or factor error).
#[test]
fn local_slope_matches_table_differences() {
    let law = PowerLaw::HERTZ;
    for ratio in RATIOS {
        let rho = ratio * ratio;
        for d in [2e-3, 2e-2, 8e-2] {
            let h = 1.01f64;
            let a = continuum::alpha(&law, d * h, rho, PoissonMode::Exact)
                .unwrap()
                .alpha;
            let b = continuum::alpha(&law, d / h, rho, PoissonMode::Exact)
                .unwrap()
                .alpha;
            let fd = (a / b).ln() / (h * h).ln();
            let s = continuum::local_slope(&law, d, rho, PoissonMode::Exact).unwrap();
            assert!((fd - s).abs() < 1e-3, "{ratio} {d}: {fd} vs {s}");
        }
    }
}

/// The α table of `law` at `points` Δφ, rounded to four significant digits (with ν when
/// `with_nu`).
fn rounded_table(law: &PowerLaw, points: usize, with_nu: bool) -> Vec<serde_json::Value> {
    continuum::alpha_table(law, &RATIOS, 1e-3, 1e-1, points, PoissonMode::Exact)
        .unwrap()
        .iter()
        .map(|r| {
            let mut row = vec![
                serde_json::json!(r.ratio),
                serde_json::json!(sig4(r.dphi)),
                serde_json::json!(sig4(r.alpha)),
                serde_json::json!(sig4(r.alpha_asymptotic)),
                serde_json::json!(sig4(r.local_slope)),
            ];
            if with_nu {
                row.push(serde_json::json!(sig4(r.nu)));
            }
            serde_json::Value::Array(row)
        })
        .collect()
}

/// Rounded α table (what `alpha-table` writes), snapshotted so any change is reviewed.
#[test]
fn alpha_table_snapshot() {
    insta::assert_json_snapshot!(
        "alpha_table_hertz",
        rounded_table(&PowerLaw::HERTZ, 9, true)
    );
    insta::assert_json_snapshot!(
        "alpha_table_harmonic",
        rounded_table(&PowerLaw::HARMONIC, 5, false)
    );
}

/// α > 0 across the table, and α grows as Δφ decreases (local slope < 0).
#[test]
fn alpha_positive_and_divergent() {
    let rows = continuum::alpha_table(
        &PowerLaw::HERTZ,
        &RATIOS,
        1e-3,
        1e-1,
        25,
        PoissonMode::Exact,
    )
    .unwrap();
    assert_eq!(rows.len(), 125);
    assert!(rows
        .iter()
        .all(|r| r.alpha > 0.0 && r.local_slope < 0.0 && r.alpha_asymptotic > 0.0));
}

/// Measured moduli go through the same Eq. 4.
#[test]
fn measured_moduli_entry_point() {
    let r = continuum::alpha_from_moduli(0.05, 0.004, -30.0, -70.0, 16.0).unwrap();
    let nu = (0.05 - 0.004) / (0.05 + 0.004);
    assert!((r.nu - nu).abs() < 1e-15);
    let expect = -((-30.0 + 1.5) * r.alpha1 + (-70.0 + 1.5) * r.alpha2) / 0.004;
    assert!((r.alpha - expect).abs() < 1e-12 * expect.abs());
    assert!(continuum::alpha_from_moduli(0.05, 0.004, -30.0, -70.0, 1.0).is_err());
    assert!(continuum::alpha_from_moduli(-0.05, 0.004, -30.0, -70.0, 4.0).is_err());
}
