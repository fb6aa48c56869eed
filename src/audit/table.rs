//! The claim table: one typed record per claim of `reference/paper_claims.toml` — where the
//! report shows it (section, figure, headline), the estimands it reads and its measurement.
//!
//! The paper's data of a claim (value, tolerance, test, source, wording) live in the toml and
//! nowhere else; a record holds only what this code does with the claim. A claim id is spelled
//! here and in the toml, in no other source file: the report's sections, figure links and
//! headline, and the claims `audit --decide` runs a second stage for, are all read from here.
//! Adding a claim is one `[[claim]]` in the toml and one record below (tests check both ways).

use super::data::{SceneId, FIG4B_RINGS};
use super::figures::{self, Figure};
use super::measure::{coefficient, Input, Outcome};
use super::{fig3_claims as f3, hl_claims as hl, scene_claims as sc, theory_claims as th};
use crate::experiments::run::{Coefficients, Estimate, Kind};

/// The measurement of one claim, from the data and its record's estimands.
pub type Measure = fn(&Input) -> Outcome;

/// The report's sections, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Section {
    Packings,
    Fig3,
    LinearS4S6,
    S7,
    S8,
    S9,
    Fig4,
    Theory,
    HebraudLequeux,
}

impl Section {
    /// Every section in report order.
    pub const ALL: [Section; 9] = [
        Section::Packings,
        Section::Fig3,
        Section::LinearS4S6,
        Section::S7,
        Section::S8,
        Section::S9,
        Section::Fig4,
        Section::Theory,
        Section::HebraudLequeux,
    ];

    /// The section's heading.
    pub fn title(self) -> &'static str {
        match self {
            Section::Packings => "Appendix A: packings",
            Section::Fig3 => "Fig. 3: dipolar forcing at r_out/r_in = 8",
            Section::LinearS4S6 => "Linear limit and Figs. S4–S6 (r_out/r_in = 2)",
            Section::S7 => "Fig. S7: system size",
            Section::S8 => "Fig. S8: measurement radius",
            Section::S9 => "Fig. S9: quasistatic ramp",
            Section::Fig4 => "Fig. 4: Δφ and r_in",
            Section::Theory => "Appendix B and Fig. 5: theory",
            Section::HebraudLequeux => "Hébraud–Lequeux (Eq. 6, Fig. S10)",
        }
    }
}

/// A coefficient of Eq. 2 and its extensions, as a group's fits hold it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coefficient {
    /// Dipolar α of `P_b − P_l = α S_l²`.
    Alpha,
    /// B of `S_b = (1 + B) S_l`.
    B,
    /// Isotropic β of `P_b − P_l = β P_l²`.
    Beta,
    /// Combined α' (f0 = f2).
    AlphaCombined,
    /// The odd term γ of `P_b − P_l = γ S_l + α S_l²`.
    Gamma,
}

impl Coefficient {
    /// The coefficient in `c`.
    pub fn pick(self, c: &Coefficients) -> Option<Estimate> {
        match self {
            Coefficient::Alpha => c.alpha,
            Coefficient::B => c.b,
            Coefficient::Beta => c.beta,
            Coefficient::AlphaCombined => c.alpha_combined,
            Coefficient::Gamma => c.gamma,
        }
    }

    /// Its symbol in the evidence.
    pub fn symbol(self) -> &'static str {
        match self {
            Coefficient::Alpha => "α",
            Coefficient::B => "B",
            Coefficient::Beta => "β",
            Coefficient::AlphaCombined => "α'",
            Coefficient::Gamma => "γ",
        }
    }
}

/// Which reading of a group's relaxations a claim takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// The paper's fit: every converged relaxation, Eq. 2 as written.
    Paper,
    /// The fit with the odd linear term free.
    OddTerm,
    /// The paper's fit with σ^b measured at r_res = 4 r_in (Fig. S8).
    AtRRes,
    /// The paper's fit over a ladder of forcing ranges.
    ForcingRange,
    /// The converged relaxations of one kind themselves.
    Relaxations(Kind),
    /// The quasistatic ramp's steps (Fig. S9), each from the previous state.
    Ramp,
}

/// The group of a scene a claim reads: an exact key; a group the scene lacks leaves the claim
/// inconclusive with the groups it has, never measured at a neighbouring one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum At {
    /// The group at r_out/r_in = this ratio (to 1e-6).
    Ring(f64),
    /// The group of this many disks.
    Disks(usize),
    /// Every group of the scene (a series over Δφ, or a ramp).
    Every,
}

/// What a claim reads: a scene, a group of it, a reading, a coefficient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimand {
    pub scene: SceneId,
    pub at: At,
    pub reading: Reading,
    pub coefficient: Option<Coefficient>,
}

/// The paper's fit of coefficient `c` at ring `ratio` of `scene`.
const fn paper(scene: SceneId, ratio: f64, c: Coefficient) -> Estimand {
    fit(scene, At::Ring(ratio), Reading::Paper, c)
}

/// Coefficient `c` of reading `reading` of the group `at` of `scene`.
const fn fit(scene: SceneId, at: At, reading: Reading, c: Coefficient) -> Estimand {
    Estimand {
        scene,
        at,
        reading,
        coefficient: Some(c),
    }
}

/// The converged relaxations of `kind` at ring `ratio` of `scene`.
const fn rows(scene: SceneId, ratio: f64, kind: Kind) -> Estimand {
    Estimand {
        scene,
        at: At::Ring(ratio),
        reading: Reading::Relaxations(kind),
        coefficient: None,
    }
}

/// The paper's fit of `c` at the Fig. 4b ring `ratio`, read from the scene [`FIG4B_RINGS`]
/// names for it (a ratio it lacks does not compile).
const fn ring(ratio: f64, c: Coefficient) -> Estimand {
    let mut k = 0;
    while k < FIG4B_RINGS.len() {
        if FIG4B_RINGS[k].0 == ratio {
            return paper(FIG4B_RINGS[k].1, ratio, c);
        }
        k += 1;
    }
    panic!("Fig. 4b has no such ring")
}

/// Every Fig. 4b ring's fit of `c`, in the order of [`FIG4B_RINGS`].
const fn rings(c: Coefficient) -> [Estimand; 3] {
    [
        ring(FIG4B_RINGS[0].0, c),
        ring(FIG4B_RINGS[1].0, c),
        ring(FIG4B_RINGS[2].0, c),
    ]
}

use Coefficient::{Alpha, AlphaCombined, Beta, Gamma, B};
use SceneId::{Fig3b, Fig4a, S4S6, S7, S9};

const F3_ALPHA: Estimand = paper(Fig3b, 8.0, Alpha);
const F3_B: Estimand = paper(Fig3b, 8.0, B);
const F3_BETA: Estimand = paper(Fig3b, 8.0, Beta);
const F3_DIPOLAR: Estimand = rows(Fig3b, 8.0, Kind::Dipolar);
const F3_ISOTROPIC: Estimand = rows(Fig3b, 8.0, Kind::Isotropic);
const F3_R_RES_ALPHA: Estimand = fit(Fig3b, At::Ring(8.0), Reading::AtRRes, Alpha);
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

/// Coefficient `c` over the Fig. 4a series: every group of the Fig. 4a scene; the series'
/// records also read Fig. S4's fit, its point at Δφ ≃ 0.03 ([`super::data::FIG4A_SHARED`]).
const fn series(c: Coefficient) -> Estimand {
    fit(Fig4a, At::Every, Reading::Paper, c)
}

/// A standard uncertainty to reach: relative to the measured value, or absolute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Precision {
    Relative(f64),
    Absolute(f64),
}

impl Precision {
    /// The σ wanted for a measured `value`.
    pub fn sigma(self, value: f64) -> f64 {
        match self {
            Precision::Relative(r) => r * value.abs(),
            Precision::Absolute(a) => a,
        }
    }
}

/// One claim's record.
#[derive(Debug, Clone, Copy)]
pub struct Record {
    /// The claim's id in `reference/paper_claims.toml`.
    pub id: &'static str,
    pub section: Section,
    /// The figure that draws it (the report links its row there).
    pub figure: Option<Figure>,
    /// One of the claims the report opens with.
    pub headline: bool,
    /// One of the claims `audit --decide` runs a second stage for.
    pub decide: bool,
    /// The precision the second stage is sized to reach on this claim, beside deciding it.
    pub precision: Option<Precision>,
    /// Judged at any scene size (a formula check on the relaxations); otherwise a claim that
    /// reads scenes is inconclusive on the quick ones.
    pub any_size: bool,
    /// The estimands it reads, in the order its measurement takes them.
    pub reads: &'static [Estimand],
    /// A claim whose paper value this measurement takes as an input (from the toml).
    pub paper_input: Option<&'static str>,
    pub measure: Measure,
}

impl Record {
    const fn new(id: &'static str, section: Section, measure: Measure) -> Record {
        Record {
            id,
            section,
            figure: None,
            headline: false,
            decide: false,
            precision: None,
            any_size: false,
            reads: &[],
            paper_input: None,
            measure,
        }
    }

    const fn figure(mut self, f: Figure) -> Record {
        self.figure = Some(f);
        self
    }

    const fn reads(mut self, reads: &'static [Estimand]) -> Record {
        self.reads = reads;
        self
    }

    const fn headline(mut self) -> Record {
        self.headline = true;
        self
    }

    const fn decide(mut self) -> Record {
        self.decide = true;
        self
    }

    /// A decide claim whose second stage is also sized to measure it to `precision`.
    const fn decide_to(mut self, precision: Precision) -> Record {
        self.decide = true;
        self.precision = Some(precision);
        self
    }

    const fn any_size(mut self) -> Record {
        self.any_size = true;
        self
    }

    const fn paper_input(mut self, id: &'static str) -> Record {
        self.paper_input = Some(id);
        self
    }
}

/// An Appendix A claim on the scaling sweep or the Fig. 3b packings.
const fn packing(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::Packings, m).figure(figures::PRESSURE_SCALING)
}

/// An Appendix B claim: the paper's formulae, no data.
const fn theory(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::Theory, m).figure(figures::FIG5)
}

/// An Appendix B input measured on this engine's packings (the scaling sweep's moduli).
const fn moduli(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::Theory, m)
}

/// A Hébraud–Lequeux claim: the closed form or the time solver, no data.
const fn hebraud_lequeux(id: &'static str, m: Measure) -> Record {
    Record::new(id, Section::HebraudLequeux, m).figure(figures::FIG_S10A)
}

/// A Fig. 3 claim drawn in `f`.
const fn fig3(id: &'static str, f: Figure, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::Fig3, m).figure(f).reads(reads)
}

/// A claim of the linear limit or Figs. S4–S6, drawn in Fig. S4.
const fn s4(id: &'static str, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::LinearS4S6, m)
        .figure(figures::FIG_S4)
        .reads(reads)
}

/// A claim of section `s` with no figure of its own.
const fn plain(id: &'static str, s: Section, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, s, m).reads(reads)
}

/// A Fig. S9 claim on the ramp.
const fn s9(id: &'static str, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::S9, m)
        .figure(figures::FIG_S9)
        .reads(reads)
}

/// A Fig. 4 claim drawn in `f`.
const fn fig4(id: &'static str, f: Figure, reads: &'static [Estimand], m: Measure) -> Record {
    Record::new(id, Section::Fig4, m).figure(f).reads(reads)
}

use figures::{FIG3B, FIG3B_RANGE_ALPHA, FIG3C, FIG4A, FIG4B};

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
        th::modulus_exponent(i, th::Modulus::Bulk)
    }),
    moduli("moduli.shear_exponent", |i| {
        th::modulus_exponent(i, th::Modulus::Shear)
    }),
    moduli("moduli.bulk_prefactor", |i| {
        th::modulus_prefactor(i, th::Modulus::Bulk)
    }),
    moduli("moduli.shear_prefactor", |i| {
        th::modulus_prefactor(i, th::Modulus::Shear)
    }),
    moduli("moduli.corrections_negative", th::corrections_measured),
    moduli("moduli.kappa1_divergence", |i| {
        th::correction_exponent(i, th::Modulus::Bulk)
    }),
    moduli("moduli.mu1_divergence", |i| {
        th::correction_exponent(i, th::Modulus::Shear)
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
    fig3("fig3b.alpha", FIG3B, &[F3_ALPHA], coefficient)
        .headline()
        .decide_to(Precision::Relative(0.1)),
    fig3("fig3b.b", FIG3B, &[F3_B], coefficient)
        .headline()
        .decide_to(Precision::Absolute(0.1)),
    fig3("fig3b.alpha_positive", FIG3B, &[F3_ALPHA], coefficient),
    fig3("fig3b.b_positive", FIG3B, &[F3_B], coefficient),
    fig3(
        "fig3b.dilation_dominates",
        FIG3B,
        &[F3_DIPOLAR],
        f3::dilation_dominates,
    )
    .paper_input("fig3b.alpha"),
    fig3(
        "fig3c.anisotropy_falls",
        FIG3C,
        &[F3_DIPOLAR],
        f3::anisotropy_falls,
    ),
    fig3("fig3c.s_l_half", FIG3C, &[F3_DIPOLAR], f3::s_l_half).headline(),
    fig3(
        "symmetry.offdiag_below_10pct",
        FIG3B,
        &[F3_DIPOLAR],
        f3::offdiag_max,
    ),
    fig3(
        "symmetry.offdiag_average_vanishes",
        FIG3B,
        &[F3_DIPOLAR],
        f3::offdiag_mean,
    ),
    fig3(
        "symmetry.odd_term_vanishes",
        FIG3B,
        &[fit(Fig3b, At::Ring(8.0), Reading::OddTerm, Gamma)],
        f3::odd_term,
    ),
    fig3(
        "eq2.describes_data",
        FIG3B,
        &[F3_ALPHA, F3_DIPOLAR],
        f3::describes_data,
    ),
    fig3(
        "eq2.s_b_proportional",
        FIG3B,
        &[F3_DIPOLAR],
        f3::s_b_proportional,
    ),
    fig3(
        "eq2.alpha_range_independent",
        FIG3B_RANGE_ALPHA,
        &[fit(Fig3b, At::Ring(8.0), Reading::ForcingRange, Alpha)],
        f3::alpha_range_independent,
    )
    .decide(),
    fig3(
        "response.s_l_over_f2",
        FIG3B,
        &[F3_DIPOLAR],
        f3::geometric_ratio,
    )
    .any_size(),
    fig3(
        "response.p_l_over_f0",
        FIG3B,
        &[F3_ISOTROPIC],
        f3::geometric_ratio,
    )
    .any_size(),
    fig3("response.s_l_linear", FIG3B, &[F3_DIPOLAR], f3::linearity),
    fig3("response.p_l_linear", FIG3B, &[F3_ISOTROPIC], f3::linearity),
    fig3(
        "fig3b.theory_own_moduli",
        FIG3B,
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
        &[fit(Fig3b, At::Ring(8.0), Reading::AtRRes, B)],
        sc::at_r_res,
    ),
    plain(
        "s8.b_above_anticipated",
        Section::S8,
        &[fit(Fig3b, At::Ring(8.0), Reading::AtRRes, B), ring(4.0, B)],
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
        FIG4A,
        &[series(Alpha), S4_ALPHA],
        sc::log_slope,
    )
    .headline(),
    fig4(
        "fig4a.beta_slope",
        FIG4A,
        &[series(Beta), S4_BETA],
        sc::log_slope,
    ),
    fig4(
        "fig4a.beta_over_alpha",
        FIG4A,
        &[series(Alpha), series(Beta), S4_ALPHA, S4_BETA],
        sc::beta_over_alpha,
    ),
    fig4("fig4a.b_flat", FIG4A, &[series(B), S4_B], sc::b_flat),
    fig4(
        "fig4a.theory_worst",
        FIG4A,
        &[series(Alpha), S4_ALPHA],
        sc::theory_extreme,
    )
    .headline(),
    fig4(
        "fig4b.alpha_decreases",
        FIG4B,
        &rings(Alpha),
        sc::alpha_decreases,
    ),
    fig4("fig4b.b_heuristic", FIG4B, &rings(B), sc::b_heuristic),
    fig4(
        "fig4b.b_large_small_r_in",
        FIG4B,
        &[ring(8.0, B), ring(2.0, B)],
        sc::b_difference,
    ),
    fig4(
        "fig4b.theory_ratio2",
        FIG4B,
        &[ring(2.0, Alpha)],
        sc::theory_ratio,
    )
    .decide(),
    fig4(
        "fig4b.theory_ratio4",
        FIG4B,
        &[ring(4.0, Alpha)],
        sc::theory_ratio,
    )
    .decide(),
    fig4(
        "fig4b.theory_ratio8",
        FIG4B,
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
    use crate::audit::{figures::ALL, parse_claims, CLAIMS_TOML};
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
                    At::Ring(ratio) => assert!(
                        scene
                            .ring
                            .ratio
                            .iter()
                            .any(|&x| (x - ratio).abs() <= 1e-6 * ratio),
                        "`{}` reads {} at r_out/r_in = {ratio}; the scene has {:?}",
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

    /// Every figure a record links to is drawn by the report.
    #[test]
    fn every_linked_figure_is_drawn() {
        for r in RECORDS {
            if let Some(f) = r.figure {
                assert!(
                    ALL.iter().any(|g| g.name == f.name),
                    "`{}` links to {}, which the report does not draw",
                    r.id,
                    f.name
                );
            }
        }
    }
}
