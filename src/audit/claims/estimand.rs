//! What a claim reads ([`Estimand`]: a scene, a group of it, a reading, a coefficient), the
//! report's sections, and the precision a second stage is sized to reach: the vocabulary of
//! the claim table ([`super::table`]).

use crate::audit::run::{SceneId, FIG4B_RINGS};
use crate::experiments::run::{Coefficients, Estimate, Kind, PathSigma};
use crate::forcing::Ring;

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

    /// Its σ_path in `s` (`None` for γ, which no claim reads with its path noise).
    pub fn pick_path(self, s: &PathSigma) -> Option<f64> {
        match self {
            Coefficient::Alpha => s.alpha,
            Coefficient::B => s.b,
            Coefficient::Beta => s.beta,
            Coefficient::AlphaCombined => s.alpha_combined,
            Coefficient::Gamma => None,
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
    /// The group of this ring, as the scene states it (compared by equality).
    Ring(Ring),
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
pub(super) const fn paper(scene: SceneId, ratio: f64, c: Coefficient) -> Estimand {
    fit(scene, At::Ring(Ring::Ratio(ratio)), Reading::Paper, c)
}

/// Coefficient `c` of reading `reading` of the group `at` of `scene`.
pub(super) const fn fit(scene: SceneId, at: At, reading: Reading, c: Coefficient) -> Estimand {
    Estimand {
        scene,
        at,
        reading,
        coefficient: Some(c),
    }
}

/// The converged relaxations of `kind` at ring `ratio` of `scene`.
pub(super) const fn rows(scene: SceneId, ratio: f64, kind: Kind) -> Estimand {
    Estimand {
        scene,
        at: At::Ring(Ring::Ratio(ratio)),
        reading: Reading::Relaxations(kind),
        coefficient: None,
    }
}

/// The paper's fit of `c` at the Fig. 4b ring `ratio`, read from the scene [`FIG4B_RINGS`]
/// names for it (a ratio it lacks does not compile).
pub(super) const fn ring(ratio: f64, c: Coefficient) -> Estimand {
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
pub(super) const fn rings(c: Coefficient) -> [Estimand; 3] {
    [
        ring(FIG4B_RINGS[0].0, c),
        ring(FIG4B_RINGS[1].0, c),
        ring(FIG4B_RINGS[2].0, c),
    ]
}

/// Coefficient `c` over the Fig. 4a series: every group of the Fig. 4a scene; the series'
/// records also read Fig. S4's fit, its point at Δφ ≃ 0.03 ([`crate::audit::run::FIG4A_SHARED`]).
pub(super) const fn series(c: Coefficient) -> Estimand {
    fit(SceneId::Fig4a, At::Every, Reading::Paper, c)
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
