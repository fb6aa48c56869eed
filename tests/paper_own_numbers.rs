//! Every claim of reference/paper_claims.toml read on the paper's own numbers (issue 35): its
//! fits (α ≃ 4400, B ≃ 0.7, α ≃ 910, …), its captions' ranges and setup (≃ 6700 disks in
//! r_out ≃ 44), Eq. 4 with its K, M, s, t. Each claim's reading must pass on them, judged by
//! the claim's own test with no measurement error, unless the claim is marked
//! `paper_inconsistent` — and a marked claim must fail on them (a stale marking fails too). A
//! claim added without an entry below fails, so no reading enters the audit unchecked against
//! the paper itself. Where the paper gives no numbers for a reading, the entry says why.

use isojam::audit::claims::record::measure;
use isojam::audit::{
    parse_claims, record, AuditData, Claim, ClaimTest, Measured, Spread, Variant, Verdict,
    CLAIMS_TOML,
};
use isojam::theory::continuum::{alpha, PoissonMode, PowerLaw};
use std::collections::BTreeMap;

/// How a claim reads on the paper's own numbers.
enum Own {
    /// The claim's value is a number the paper prints, read as printed.
    Printed,
    /// The claim's estimand computed from the paper's own numbers, and from which.
    Value(f64, String),
    /// A formula claim: the paper's own formula, as the audit evaluates it.
    Formula,
    /// The paper gives no numbers for this reading: why.
    NotGiven(&'static str),
}

/// The paper's value of claim `id` (the toml's).
fn p(claims: &[Claim], id: &str) -> f64 {
    claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
        .paper_value
}

/// The paper's number density of disks: ≃ 6700 disks in the arena r_a = r_out + D/2 with
/// r_out ≃ 44 (Fig. 3a caption), per D². Eq. S2's S_l/f2 for the ring.
fn paper_density() -> f64 {
    6700.0 / (std::f64::consts::PI * 44.5f64.powi(2))
}

/// r_out of 6700 disks at φ = φ_c + Δφ = 0.84 + 0.03, equal numbers of diameters in the ratio
/// 1.4 with mean 1 (main text), in an arena r_a = r_out + D/2 (Appendix A).
fn paper_r_out() -> f64 {
    let (small, large) = (2.0 / 2.4, 2.8 / 2.4);
    let mean_area = std::f64::consts::PI / 8.0 * (small * small + large * large);
    (6700.0 * mean_area / (std::f64::consts::PI * 0.87)).sqrt() - 0.5
}

/// Eq. 4 at the paper's Δφ ≃ 0.03 and ring `ratio`, with its own K, M, s, t.
fn eq4(ratio: f64) -> f64 {
    alpha(&PowerLaw::HERTZ, 0.03, ratio * ratio, PoissonMode::Exact)
        .unwrap()
        .alpha
}

/// Eq. 2 with the paper's fit (α, B): the fitted vertical response at S_l.
fn vertical(a: f64, b: f64, s_l: f64) -> f64 {
    a * s_l * s_l - (1.0 + b) * s_l
}

/// The supplement's χ(ψ) and χ̃(b) = χ(b)/√(2b), as printed.
fn chi_tilde(b: f64) -> f64 {
    let chi = 1.0 / b + (5.0 + b.cosh() - 3.0 * b / (b / 2.0).tanh()) / (2.0 * (b.sinh() - b));
    chi / (2.0 * b).sqrt()
}

/// Every claim's reading on the paper's own numbers.
fn own(id: &str, c: &[Claim]) -> Own {
    use Own::*;
    let v = |x: f64, from: &str| Value(x, from.to_string());
    match id {
        "packing.pressure_prefactor"
        | "packing.pressure_exponent"
        | "packing.contact_prefactor"
        | "packing.contact_exponent"
        | "packing.phi_c"
        | "hl.first_order_b1"
        | "fig3b.alpha"
        | "fig3b.b"
        | "s4.alpha"
        | "s4.b"
        | "s5.beta_ratio8"
        | "s5.beta_ratio2"
        | "s6.alpha_combined"
        | "s8.alpha"
        | "s8.b"
        | "s9.z_cons_start"
        | "s9.z_cons_end"
        | "fig4a.alpha_slope"
        | "fig4a.beta_slope" => Printed,
        "moduli.bulk_exponent"
        | "moduli.shear_exponent"
        | "moduli.bulk_prefactor"
        | "moduli.shear_prefactor"
        | "moduli.kappa1_divergence"
        | "moduli.mu1_divergence"
        | "moduli.harmonic_bulk_exponent"
        | "moduli.harmonic_shear_exponent"
        | "moduli.harmonic_bulk_prefactor"
        | "moduli.harmonic_shear_prefactor" => Printed,
        "moduli.corrections_negative" => {
            // Eq. B4 at the sweep's largest Δφ, 0.1, where κ1 = −s φc/Δφ is the largest
            let law = PowerLaw::HERTZ;
            v(
                -law.s.min(law.t) * law.phi_c / 0.1,
                "Eq. B4's κ1 = −s φc/Δφ at Δφ = 0.1",
            )
        }
        "packing.dphi_readings_agree" => NotGiven(
            "the paper prints neither P_init nor Z_init of its packings, only the Δφ ≃ 0.03 it reads from them",
        ),
        "packing.r_out_n6700" => v(
            paper_r_out(),
            "6700 disks of the 1:1.4 mix at φ = 0.87 in r_a = r_out + 1/2",
        ),
        id if id.starts_with("theory.")
            || matches!(
                id,
                "hl.exponent_b0"
                    | "hl.exponent_b1"
                    | "hl.exponent_jammed_b0"
                    | "hl.newtonian_above_ac"
                    | "hl.chi_tilde_diverges"
                    | "hl.psi_monotonic"
            ) =>
        {
            Formula
        }
        "hl.a_c_b1" | "hl.a_c_below_half" => v(0.5f64.tanh(), "a_c(1) = tanh(1/2)"),
        "hl.sigma_y_b1" => v(0.5 / 0.5f64.tanh() - 1.0, "σ_Y(1) = ½ coth(1/2) − 1"),
        "hl.chi_tilde_b1" => v(chi_tilde(1.0), "χ̃(1) = χ(1)/√2"),
        "fig3b.alpha_positive" => v(p(c, "fig3b.alpha"), "α ≃ 4400"),
        "fig3b.b_positive" => v(p(c, "fig3b.b"), "B ≃ 0.7"),
        "fig3b.dilation_dominates" => {
            // on the fit every relaxation beyond 2/α has P_b/S_b = α S_l/(1 + B) ≥ 2/(1 + B)
            let b = p(c, "fig3b.b");
            v(
                f64::from(u8::from(2.0 / (1.0 + b) > 1.0)),
                "Eq. 2 with α ≃ 4400, B ≃ 0.7 beyond S_l = 2/α",
            )
        }
        "fig3c.anisotropy_falls" => v(
            // A = (1 + B)/((1 + B) + α S_l) falls: dA/dlog10 S_l = −ln 10 A(1 − A), at A = 1/2
            -std::f64::consts::LN_10 / 4.0,
            "the slope of the fit's anisotropy at its crossing",
        ),
        "fig3c.s_l_half" => v(
            (1.0 + p(c, "fig3b.b")) / p(c, "fig3b.alpha"),
            "(1 + B)/α of Fig. 3b's fit",
        ),
        "symmetry.offdiag_below_10pct" | "symmetry.offdiag_average_vanishes" => NotGiven(
            "the paper states the bound and the symmetry, and prints no off-diagonal value",
        ),
        "symmetry.odd_term_vanishes" => v(0.0, "Eq. 2 as written has no odd term"),
        "eq2.describes_data" => NotGiven("the paper prints no residual of its fits"),
        "eq2.s_b_proportional" => v(1.0, "Fig. 3b's fit S_b = (1 + B) S_l, a line"),
        "eq2.alpha_range_independent" => NotGiven("the paper fits one forcing range"),
        "response.s_l_over_f2" | "response.p_l_over_f0" => {
            v(1.0, "Eq. S2 is the paper's own approximation of Eq. A2")
        }
        "response.s_l_linear" | "response.p_l_linear" => NotGiven(
            "the paper shows S_l against f2 only along the ramp (s9.s_l_linear) and prints no P_l(f0)",
        ),
        "fig3b.theory_own_moduli" => NotGiven("this engine's own moduli, not the paper's"),
        "linear.p_b_over_p_l" => v(1.0, "Eq. 2 and Fig. S5's fit keep P_l's coefficient at 1"),
        "s4.vertical_contractile" => {
            // the top of the range as the paper prints it (0.75e-3) and as Eq. S2 with its own
            // setup gives it (1.08e-3 at |f2| = 1e-3): the larger response of the two
            let (a, b) = (p(c, "s4.alpha"), p(c, "s4.b"));
            v(
                vertical(a, b, 0.75e-3).max(vertical(a, b, 1e-3 * paper_density())),
                "α S_l² − (1 + B) S_l with α ≃ 910, B ≃ 0.04 at S_l = 0.75e-3 and 1.08e-3",
            )
        }
        "s5.beta_positive" => v(
            p(c, "s5.beta_ratio8").min(p(c, "s5.beta_ratio2")),
            "β ≃ 260 and 140",
        ),
        "s6.additivity" => v(
            p(c, "s6.alpha_combined") / (p(c, "s4.alpha") + p(c, "s5.beta_ratio2")),
            "1200/(910 + 140)",
        ),
        "s7.alpha_n700" | "s7.alpha_n13000" => {
            v(1.0, "Fig. S7 overlays Fig. S4's fits on every N")
        }
        "s7.b_independent" => v(0.0, "Fig. S7 overlays Fig. S4's fits on every N"),
        "s8.b_above_anticipated" => v(
            // Fig. 4b's B at ratio 4 lies below its 0.7 at ratio 8: the difference is at least
            p(c, "s8.b") - p(c, "fig3b.b"),
            "B ≃ 1 at r_res minus an upper bound on B(4), Fig. 3b's 0.7",
        ),
        "s8.alpha_below_r_out" => v(p(c, "s8.alpha") / p(c, "fig3b.alpha"), "3500/4400"),
        "s9.s_l_at_f2_1e-3" => v(
            1e-3 * paper_density(),
            "Eq. S2 with ≃ 6700 disks in r_out ≃ 44 at |f2| = 1e-3",
        ),
        "s9.s_l_linear" => v(1.0, "Fig. S9b's linear fit"),
        "s9.p_b_follows_alpha" => v(1.0, "Fig. S9c overlays Fig. 3b's fit"),
        "s9.contacts_conserved" => v(
            p(c, "s9.z_cons_end") / p(c, "s9.z_cons_start"),
            "Fig. S9a: Z_cons from 4.5 to 4",
        ),
        "s9.p_b_follows_beyond" => NotGiven("the paper prints no coefficient beyond |f2| = 1e-3"),
        "s9.displacement_tails" | "s9.avalanches_only_large" => {
            v(1.0, "Fig. S9d as its caption reads it")
        }
        "fig4a.beta_over_alpha" => v(
            p(c, "s5.beta_ratio2") / p(c, "s4.alpha"),
            "β ≃ 140 over α ≃ 910 at Fig. 4a's ring and Δφ ≃ 0.03",
        ),
        "fig4a.b_flat" => NotGiven("the inset's values are not printed"),
        "fig4a.theory_worst" | "fig4b.theory_ratio2" => v(
            p(c, "s4.alpha") / eq4(2.0),
            "α ≃ 910 over Eq. 4 at Δφ = 0.03, r_out/r_in = 2 (the one Fig. 4a point printed)",
        ),
        "fig4b.theory_ratio8" => v(
            p(c, "fig3b.alpha") / eq4(8.0),
            "α ≃ 4400 over Eq. 4 at Δφ = 0.03, r_out/r_in = 8",
        ),
        "fig4b.theory_ratio4" => NotGiven("α at r_out/r_in = 4 is not printed"),
        "fig4b.alpha_decreases" => v(
            (p(c, "fig3b.alpha") / p(c, "s4.alpha")).ln() / 4f64.ln(),
            "ln α against ln(r_out/r_in) through 910 at 2 and 4400 at 8",
        ),
        "fig4b.b_heuristic" => {
            // the least-squares slope through the origin of B on r_out/r_in − 1, equal weights
            let (b2, b8) = (p(c, "s4.b"), p(c, "fig3b.b"));
            v(
                (b2 * 1.0 + b8 * 7.0) / (1.0 + 49.0),
                "B ≃ 0.04 at 2 and 0.7 at 8 against r_out/r_in − 1",
            )
        }
        "fig4b.b_large_small_r_in" => v(p(c, "fig3b.b") - p(c, "s4.b"), "0.7 − 0.04"),
        other => panic!(
            "claim `{other}` has no entry in tests/paper_own_numbers.rs: read it on the paper's own numbers (or say why the paper gives none)"
        ),
    }
}

/// Whether `m` passes `c`'s test without measurement error (the marking aside); a sampled claim
/// then asks the paper's own number to round to its printed value.
fn passes(c: &Claim, m: Measured) -> bool {
    let m = Measured {
        spread: (c.test == ClaimTest::Sampled).then_some(Spread {
            sd: 0.0,
            packings: 3,
            cpu_seconds_per_packing: 0.0,
        }),
        ..m
    };
    matches!(c.judge_engine(&m).verdict, Verdict::Reproduced)
}

#[test]
fn every_claim_reads_on_the_papers_own_numbers_or_is_marked() {
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let data = AuditData::of_scenes(Variant::Paper, BTreeMap::new(), Vec::new(), Vec::new());
    let mut wrong = Vec::new();
    for c in &claims {
        let exact = |value: f64, evidence: String| Measured {
            value,
            uncertainty: 0.0,
            evidence,
            spread: None,
            sigma_path: None,
        };
        let (consistent, shown) = match own(&c.id, &claims) {
            Own::Printed => (Some(true), format!("{} as printed", c.paper_value)),
            Own::Value(x, from) => (
                Some(passes(c, exact(x, from.clone()))),
                format!("{x:.4} ({from})"),
            ),
            Own::Formula => {
                let r = record(&c.id).unwrap_or_else(|| panic!("no record of {}", c.id));
                let m = measure(r, &data, &claims)
                    .unwrap_or_else(|e| panic!("{}: the paper's formula failed: {e}", c.id));
                let x = m.value;
                (Some(passes(c, m)), format!("{x:.4} (the paper's formula)"))
            }
            Own::NotGiven(why) => (None, format!("not given: {why}")),
        };
        let marked = c.paper_inconsistent.is_some();
        println!(
            "{:34} {:14} {}",
            c.id,
            match (consistent, marked) {
                (Some(true), _) => "consistent",
                (Some(false), _) => "inconsistent",
                (None, _) => "—",
            },
            shown
        );
        match (consistent, marked) {
            (Some(true), false) | (Some(false), true) | (None, false) => {}
            (Some(false), false) => wrong.push(format!(
                "`{}` fails on the paper's own numbers ({shown}): mend its reading, or mark it `paper_inconsistent` with how",
                c.id
            )),
            (Some(true), true) => wrong.push(format!(
                "`{}` is marked paper_inconsistent but passes on the paper's own numbers ({shown})",
                c.id
            )),
            (None, true) => wrong.push(format!(
                "`{}` is marked paper_inconsistent, but its entry gives no paper numbers to show it",
                c.id
            )),
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
