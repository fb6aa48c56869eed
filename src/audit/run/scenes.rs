//! Which scenes an audit runs ([`SceneId`]) at which sizes ([`Variant`]).

/// Which sizes an audit runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// The paper's sizes for Figs. 3, S4–S6, S8, S9 and 4b (the default).
    Paper,
    /// The paper's sizes plus Fig. 4a's Δφ series and Fig. S7's N series.
    Full,
    /// Every scene small (`[quick]` overrides): a one-minute look, claims that need the
    /// paper's sizes are inconclusive.
    Quick,
}

/// The embedded scenes an audit runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SceneId {
    /// Figs. 3b, 3c, S5 (ratio 8) and S8.
    Fig3b,
    /// Figs. S4–S6 (ratio 2).
    S4S6,
    /// Fig. 4b (ratios 2, 4, 8).
    Fig4b,
    /// Fig. S9, the quasistatic ramp.
    S9,
    /// Fig. 4a, the Δφ series (`--full`).
    Fig4a,
    /// Fig. S7, the N series (`--full`).
    S7,
}

impl SceneId {
    /// The embedded scene's name.
    pub fn name(self) -> &'static str {
        match self {
            SceneId::Fig3b => "fig3b",
            SceneId::S4S6 => "s4-s6",
            SceneId::Fig4b => "fig4b",
            SceneId::S9 => "s9",
            SceneId::Fig4a => "fig4a",
            SceneId::S7 => "s7",
        }
    }
}

impl std::fmt::Display for SceneId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Variant {
    /// Every variant.
    pub const ALL: [Variant; 3] = [Variant::Paper, Variant::Full, Variant::Quick];

    /// The scenes this variant runs, in report order.
    pub fn scenes(self) -> &'static [SceneId] {
        use SceneId::*;
        match self {
            Variant::Paper => &[Fig3b, S4S6, Fig4b, S9],
            Variant::Full | Variant::Quick => &[Fig3b, S4S6, Fig4b, S9, Fig4a, S7],
        }
    }

    /// The variant whose [`Variant::label`] is `label` (a `run.json`'s), if any.
    pub fn of_label(label: &str) -> Option<Variant> {
        Variant::ALL.into_iter().find(|v| v.label() == label)
    }

    /// The variant as a run records it (`run.json`).
    pub fn label(self) -> &'static str {
        match self {
            Variant::Paper => "paper-size (default)",
            Variant::Full => "paper-size with Fig. 4a and S7 (--full)",
            Variant::Quick => "quick (small scenes)",
        }
    }

    /// Whether scenes run their `[quick]` variant.
    pub fn quick(self) -> bool {
        self == Variant::Quick
    }
}
