//! The claim table: one typed record per claim of `reference/paper_claims.toml` — where the
//! report shows it (section, figure, headline), the estimands it reads and its measurement.
//!
//! The paper's data of a claim (value, tolerance, test, source, wording) live in the toml and
//! nowhere else; a record holds only what this code does with the claim. A claim id is spelled
//! here and in the toml, in no other source file: the report's sections, figure links and
//! headline, and the claims `audit --decide` runs a second stage for, are all read from here.
//! Adding a claim is one `[[claim]]` in the toml and one record below (tests check both ways).

use super::estimand::{
    fit, paper, ring, rings, rows, series, At, Coefficient, Estimand, Precision, Reading, Section,
};
use super::measure::coefficient;
use super::record::{Measure, Record};
use super::{fig3_claims as f3, hl_claims as hl, scene_claims as sc, theory_claims as th};
use crate::audit::figure::FigureId;
use crate::audit::run::SceneId;
use crate::experiments::run::Kind;
use crate::forcing::Ring;

use crate::contact::Law::{Harmonic, Hertz};
use th::Modulus::{Bulk, Shear};
use Coefficient::{Alpha, AlphaCombined, Beta, Gamma, B};
use SceneId::{Fig3b, S4S6, S7, S9};

const F3_ALPHA: Estimand = paper(Fig3b, 8.0, Alpha);
const F3_B: Estimand = paper(Fig3b, 8.0, B);
const F3_BETA: Estimand = paper(Fig3b, 8.0, Beta);
const F3_DIPOLAR: Estimand = rows(Fig3b, 8.0, Kind::Dipolar);
const F3_ISOTROPIC: Estimand = rows(Fig3b, 8.0, Kind::Isotropic);
const F3_R_RES_ALPHA: Estimand = fit(Fig3b, At::Ring(Ring::Ratio(8.0)), Reading::AtRRes, Alpha);
const S4_ALPHA: Estimand = paper(S4S6, 2.0, Alpha);
const S4_B: Estimand = paper(S4S6, 2.0, B);
const S4_BETA: Estimand = paper(S4S6, 2.0, Beta);
const S4_COMBINED: Estimand = paper(S4S6, 2.0, AlphaCombined);
const S7_700_ALPHA: Estimand = fit(S7, At::Disks(700), Reading::Paper, Alpha);
const S7_13000_ALPHA: Estimand = fit(S7, At::Disks(13000), Reading::Paper, Alpha);
const S7_6700_ALPHA: Estimand = fit(S7, At::Disks(6700), Reading::Paper, Alpha);
const S4_DIPOLAR: Estimand = rows(S4S6, 2.0, Kind::Dipolar);
const RAMP: Estimand = Estimand {
    scene: S9,
    at: At::Every,
    reading: Reading::Ramp,
    coefficient: None,
};

/// An Appendix A claim on the scaling sweep or the Fig. 3b packings.
const fn packing(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::Packings, m).figure(FigureId::PressureScaling)
}

/// An Appendix B claim: the paper's formulae, no data.
const fn theory(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::Theory, m).figure(FigureId::Fig5)
}

/// An Appendix B input measured on this engine's packings (the scaling sweep's moduli).
const fn moduli(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::Theory, m)
}

/// A Hébraud–Lequeux claim: the closed form or the time solver, no data.
const fn hebraud_lequeux(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::HebraudLequeux, m).figure(FigureId::FigS10a)
}

/// A Fig. 3 claim drawn in `f`.
const fn fig3(id: &'static str, f: FigureId, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::Fig3, m).figure(f).reads(reads)
}

/// A claim of the linear limit or Figs. S4–S6, drawn in Fig. S4.
const fn s4(id: &'static str, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::LinearS4S6, m)
        .figure(FigureId::FigS4)
        .reads(reads)
}

/// A claim of section `s` with no figure of its own.
const fn plain(id: &'static str, s: Section, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, s, m).reads(reads)
}

/// A Fig. S9 claim on the ramp.
const fn s9(id: &'static str, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::S9, m)
        .figure(FigureId::FigS9)
        .reads(reads)
}

/// A Fig. 4 claim drawn in `f`.
const fn fig4(id: &'static str, f: FigureId, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::Fig4, m).figure(f).reads(reads)
}

/// Every claim, in the order of the toml.
pub const RECORDS: &[Record] = &[
    packing("packing.pressure_prefactor", th::pressure_prefactor),
    packing("packing.pressure_exponent", th::pressure_exponent),
    packing("packing.contact_prefactor", th::contact_prefactor),
    packing("packing.contact_exponent", th::contact_exponent),
    packing("packing.phi_c", th::phi_c),
    packing("packing.dphi_readings_agree", th::dphi_readings_agree),
    packing("packing.r_out_n6700", th::r_out),
    theory("theory.kappa1_0.1", |_| th::b4(0.1, true)),
    theory("theory.kappa1_0.01", |_| th::b4(0.01, true)),
    theory("theory.kappa1_0.001", |_| th::b4(0.001, true)),
    theory("theory.mu1_0.1", |_| th::b4(0.1, false)),
    theory("theory.mu1_0.01", |_| th::b4(0.01, false)),
    theory("theory.mu1_0.001", |_| th::b4(0.001, false)),
    theory(
        "theory.moduli_corrections_negative",
        th::corrections_negative,
    ),
    theory("theory.alpha12_positive", th::alpha12_positive),
    theory("theory.fig5_slope_ratio10", |_| th::fig5_slope(10.0)),
    theory("theory.fig5_slope_ratio1.3", |_| th::fig5_slope(1.3)),
    theory("theory.crossover_fixed_ratio", |_| th::crossover(1.3)),
    theory("theory.slope_small_dphi", th::slope_small_dphi),
    theory("theory.one_minus_nu_exponent", th::one_minus_nu_exponent),
    theory("theory.harmonic_exponent", th::harmonic_exponent),
    theory("theory.harmonic_weaker", th::harmonic_weaker),
    moduli("moduli.bulk_exponent", |i| {
        th::modulus_exponent(i, Bulk, Hertz)
    }),
    moduli("moduli.shear_exponent", |i| {
        th::modulus_exponent(i, Shear, Hertz)
    }),
    moduli("moduli.bulk_prefactor", |i| {
        th::modulus_prefactor(i, Bulk, Hertz)
    }),
    moduli("moduli.shear_prefactor", |i| {
        th::modulus_prefactor(i, Shear, Hertz)
    }),
    moduli("moduli.harmonic_bulk_exponent", |i| {
        th::modulus_exponent(i, Bulk, Harmonic)
    }),
    moduli("moduli.harmonic_shear_exponent", |i| {
        th::modulus_exponent(i, Shear, Harmonic)
    }),
    moduli("moduli.harmonic_bulk_prefactor", |i| {
        th::modulus_prefactor(i, Bulk, Harmonic)
    }),
    moduli("moduli.harmonic_shear_prefactor", |i| {
        th::modulus_prefactor(i, Shear, Harmonic)
    }),
    moduli("moduli.corrections_negative", th::corrections_measured),
    moduli("moduli.kappa1_divergence", |i| {
        th::correction_exponent(i, Bulk)
    }),
    moduli("moduli.mu1_divergence", |i| {
        th::correction_exponent(i, Shear)
    }),
    hebraud_lequeux("hl.exponent_b0", th::hl_exponent_b0),
    hebraud_lequeux("hl.exponent_b1", th::hl_exponent_b1),
    hebraud_lequeux("hl.exponent_jammed_b0", th::hl_exponent_jammed_b0),
    hebraud_lequeux("hl.newtonian_above_ac", th::hl_newtonian_above_ac),
    hebraud_lequeux("hl.psi_monotonic", th::psi_monotonic),
    hebraud_lequeux("hl.chi_tilde_diverges", th::chi_tilde_diverges),
    hebraud_lequeux("hl.a_c_b1", |_| hl::a_c_by_solver(1.0)),
    hebraud_lequeux("hl.a_c_below_half", |_| hl::a_c_by_solver(1.0)),
    hebraud_lequeux("hl.first_order_b1", |_| hl::steady_states(1.0)),
    hebraud_lequeux("hl.sigma_y_b1", |_| hl::sigma_y_by_solver(1.0)),
    hebraud_lequeux("hl.chi_tilde_b1", |_| hl::chi_tilde_by_solver(1.0)),
    // the headline is measured to σ(α) ≤ 10 % and σ(B) ≤ 0.1: 2σ then separates the paper's
    // α ≃ 4400 from Fig. S8's 3500 and Eq. 4's reading at ratio 8 within 20 %, and B ≃ 0.7
    // from the isotropic response (B = 0) and from twice the paper's value
    fig3("fig3b.alpha", FigureId::Fig3b, &[F3_ALPHA], coefficient)
        .headline()
        .decide_to(Precision::Relative(0.1)),
    fig3("fig3b.b", FigureId::Fig3b, &[F3_B], coefficient)
        .headline()
        .decide_to(Precision::Absolute(0.1)),
    fig3(
        "fig3b.alpha_positive",
        FigureId::Fig3b,
        &[F3_ALPHA],
        coefficient,
    ),
    fig3("fig3b.b_positive", FigureId::Fig3b, &[F3_B], coefficient),
    fig3(
        "fig3b.dilation_dominates",
        FigureId::Fig3b,
        &[F3_DIPOLAR],
        f3::dilation_dominates,
    )
    .paper_input("fig3b.alpha"),
    fig3(
        "fig3c.anisotropy_falls",
        FigureId::Fig3c,
        &[F3_DIPOLAR],
        f3::anisotropy_falls,
    ),
    fig3(
        "fig3c.s_l_half",
        FigureId::Fig3c,
        &[F3_DIPOLAR],
        f3::s_l_half,
    )
    .headline(),
    fig3(
        "symmetry.offdiag_below_10pct",
        FigureId::Fig3b,
        &[F3_DIPOLAR],
        f3::offdiag_max,
    ),
    fig3(
        "symmetry.offdiag_average_vanishes",
        FigureId::Fig3b,
        &[F3_DIPOLAR],
        f3::offdiag_mean,
    ),
    fig3(
        "symmetry.odd_term_vanishes",
        FigureId::Fig3b,
        &[fit(
            Fig3b,
            At::Ring(Ring::Ratio(8.0)),
            Reading::OddTerm,
            Gamma,
        )],
        f3::odd_term,
    ),
    fig3(
        "eq2.describes_data",
        FigureId::Fig3b,
        &[F3_ALPHA, F3_DIPOLAR],
        f3::describes_data,
    ),
    fig3(
        "eq2.s_b_proportional",
        FigureId::Fig3b,
        &[F3_DIPOLAR],
        f3::s_b_proportional,
    ),
    fig3(
        "eq2.alpha_range_independent",
        FigureId::Fig3bRangeAlpha,
        &[fit(
            Fig3b,
            At::Ring(Ring::Ratio(8.0)),
            Reading::ForcingRange,
            Alpha,
        )],
        f3::alpha_range_independent,
    )
    .decide(),
    fig3(
        "response.s_l_over_f2",
        FigureId::Fig3b,
        &[F3_DIPOLAR],
        f3::geometric_ratio,
    )
    .any_size(),
    fig3(
        "response.p_l_over_f0",
        FigureId::Fig3b,
        &[F3_ISOTROPIC],
        f3::geometric_ratio,
    )
    .any_size(),
    fig3(
        "response.s_l_linear",
        FigureId::Fig3b,
        &[F3_DIPOLAR],
        f3::linearity,
    ),
    fig3(
        "response.p_l_linear",
        FigureId::Fig3b,
        &[F3_ISOTROPIC],
        f3::linearity,
    ),
    fig3(
        "fig3b.theory_own_moduli",
        FigureId::Fig3b,
        &[F3_ALPHA],
        f3::theory_own_moduli,
    ),
    s4(
        "linear.p_b_over_p_l",
        &[rows(S4S6, 2.0, Kind::Isotropic)],
        sc::linear_ratio,
    ),
    s4("s4.alpha", &[S4_ALPHA], coefficient).decide(),
    s4("s4.b", &[S4_B], coefficient).decide(),
    s4(
        "s4.vertical_contractile",
        &[S4_ALPHA, S4_B, S4_DIPOLAR],
        sc::vertical,
    ),
    s4("s5.beta_ratio8", &[F3_BETA], coefficient),
    s4("s5.beta_ratio2", &[S4_BETA], coefficient),
    s4("s5.beta_positive", &[F3_BETA], coefficient),
    s4("s6.alpha_combined", &[S4_COMBINED], coefficient),
    s4(
        "s6.additivity",
        &[S4_COMBINED, S4_ALPHA, S4_BETA],
        sc::additivity,
    ),
    plain(
        "s7.alpha_n700",
        Section::S7,
        &[S7_700_ALPHA, S7_6700_ALPHA],
        sc::alpha_at_n,
    ),
    plain(
        "s7.alpha_n13000",
        Section::S7,
        &[S7_13000_ALPHA, S7_6700_ALPHA],
        sc::alpha_at_n,
    ),
    plain(
        "s7.b_independent",
        Section::S7,
        &[
            fit(S7, At::Disks(700), Reading::Paper, B),
            fit(S7, At::Disks(13000), Reading::Paper, B),
        ],
        sc::b_over_n,
    ),
    plain("s8.alpha", Section::S8, &[F3_R_RES_ALPHA], sc::at_r_res),
    plain(
        "s8.b",
        Section::S8,
        &[fit(Fig3b, At::Ring(Ring::Ratio(8.0)), Reading::AtRRes, B)],
        sc::at_r_res,
    ),
    plain(
        "s8.b_above_anticipated",
        Section::S8,
        &[
            fit(Fig3b, At::Ring(Ring::Ratio(8.0)), Reading::AtRRes, B),
            ring(4.0, B),
        ],
        sc::b_above_anticipated,
    ),
    plain(
        "s8.alpha_below_r_out",
        Section::S8,
        &[F3_R_RES_ALPHA, F3_ALPHA],
        sc::r_res_over_r_out,
    ),
    s9("s9.z_cons_start", &[RAMP], |i| sc::ramp_z_cons(i, true)),
    s9("s9.z_cons_end", &[RAMP], |i| sc::ramp_z_cons(i, false)),
    s9("s9.s_l_at_f2_1e-3", &[RAMP], sc::ramp_s_l),
    s9("s9.s_l_linear", &[RAMP], sc::ramp_linear),
    s9(
        "s9.p_b_follows_alpha",
        &[RAMP, F3_ALPHA],
        sc::ramp_follows_alpha,
    ),
    s9("s9.contacts_conserved", &[RAMP], sc::ramp_contacts_kept),
    s9(
        "s9.p_b_follows_beyond",
        &[RAMP, F3_ALPHA],
        sc::ramp_follows_beyond,
    ),
    s9("s9.displacement_tails", &[RAMP], sc::ramp_tails),
    s9("s9.avalanches_only_large", &[RAMP], sc::ramp_avalanches),
    fig4(
        "fig4a.alpha_slope",
        FigureId::Fig4a,
        &[series(Alpha), S4_ALPHA],
        sc::log_slope,
    )
    .headline(),
    fig4(
        "fig4a.beta_slope",
        FigureId::Fig4a,
        &[series(Beta), S4_BETA],
        sc::log_slope,
    ),
    fig4(
        "fig4a.beta_over_alpha",
        FigureId::Fig4a,
        &[series(Alpha), series(Beta), S4_ALPHA, S4_BETA],
        sc::beta_over_alpha,
    ),
    fig4(
        "fig4a.b_flat",
        FigureId::Fig4a,
        &[series(B), S4_B],
        sc::b_flat,
    ),
    fig4(
        "fig4a.theory_worst",
        FigureId::Fig4a,
        &[series(Alpha), S4_ALPHA],
        sc::theory_extreme,
    )
    .headline(),
    fig4(
        "fig4b.alpha_decreases",
        FigureId::Fig4b,
        &rings(Alpha),
        sc::alpha_decreases,
    ),
    fig4(
        "fig4b.b_heuristic",
        FigureId::Fig4b,
        &rings(B),
        sc::b_heuristic,
    ),
    fig4(
        "fig4b.b_large_small_r_in",
        FigureId::Fig4b,
        &[ring(8.0, B), ring(2.0, B)],
        sc::b_difference,
    ),
    fig4(
        "fig4b.theory_ratio2",
        FigureId::Fig4b,
        &[ring(2.0, Alpha)],
        sc::theory_ratio,
    )
    .decide(),
    fig4(
        "fig4b.theory_ratio4",
        FigureId::Fig4b,
        &[ring(4.0, Alpha)],
        sc::theory_ratio,
    )
    .decide(),
    fig4(
        "fig4b.theory_ratio8",
        FigureId::Fig4b,
        &[ring(8.0, Alpha)],
        sc::theory_ratio,
    )
    .headline()
    .decide(),
];

/// The record of claim `id`.
pub fn record(id: &str) -> Option<&'static Record> {
    RECORDS.iter().find(|r| r.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::claims::{parse_claims, CLAIMS_TOML};
    use crate::experiments::run::rings;
    use crate::experiments::scene::Scene;

    /// Every toml claim has exactly one record and every record a toml claim.
    #[test]
    fn the_table_and_the_toml_hold_the_same_claims() {
        let claims = parse_claims(CLAIMS_TOML).unwrap();
        for c in &claims {
            let n = RECORDS.iter().filter(|r| r.id == c.id).count();
            assert_eq!(n, 1, "`{}` has {n} records in the claim table", c.id);
        }
        for r in RECORDS {
            assert!(
                claims.iter().any(|c| c.id == r.id),
                "record `{}` has no claim in paper_claims.toml",
                r.id
            );
            if let Some(input) = r.paper_input {
                assert!(
                    claims.iter().any(|c| c.id == input),
                    "`{}` takes the paper value of `{input}`, which is no claim",
                    r.id
                );
            }
        }
    }

    /// Every estimand a record reads exists in the shipped scenes: its scene has the ring or
    /// the size it names (moving Fig. 3b to another ring fails here, not in a verdict).
    #[test]
    fn every_estimand_names_a_group_its_scene_has() {
        for r in RECORDS {
            for e in r.reads {
                let scene = Scene::load(e.scene.name()).unwrap();
                match e.at {
                    At::Ring(ring) => assert!(
                        rings(&scene).contains(&ring),
                        "`{}` reads {} at {ring}; the scene has {:?}",
                        r.id,
                        e.scene,
                        scene.ring.ratio
                    ),
                    At::Disks(n) => assert!(
                        scene.packing.n.contains(&n),
                        "`{}` reads {} at N = {n}; the scene has {:?}",
                        r.id,
                        e.scene,
                        scene.packing.n
                    ),
                    At::Every => {}
                }
                let fitted = matches!(
                    e.reading,
                    Reading::Paper | Reading::OddTerm | Reading::AtRRes | Reading::ForcingRange
                );
                assert_eq!(
                    fitted,
                    e.coefficient.is_some(),
                    "`{}`: a fit's reading names its coefficient, a relaxations' one none",
                    r.id
                );
            }
            assert!(
                !r.any_size || !r.reads.is_empty(),
                "`{}`: only a claim on scenes has a size to be judged at",
                r.id
            );
        }
    }
}
