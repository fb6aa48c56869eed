//! The crosschecks committed in `reference/` ([`COMMITTED`]): each one's file, text, second
//! engine and what it was run as, read back by the audit's report without remaking them.

use super::{read_crosscheck_csv, Against, PairRecord};
use crate::Result;

/// A committed `crosscheck.csv` and what it was run as (its record in
/// `reference/PROVENANCE.json` holds the commit, date and command).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Committed {
    /// Its path from the repository's root.
    pub file: &'static str,
    /// Its text.
    pub text: &'static str,
    pub against: Against,
    /// The scene and size, as its figure names them.
    pub scene: &'static str,
    /// Its report section's title.
    pub title: &'static str,
    /// The command that remakes it.
    pub command: &'static str,
    /// What the two engines did, after "every relaxation by isojam's FIRE and by ".
    pub engines: &'static str,
}

impl Committed {
    /// Its pairs.
    pub fn read(&self) -> Result<Vec<PairRecord>> {
        read_crosscheck_csv(self.text, self.file, self.against)
    }
}

/// The committed crosschecks, in report order: Fig. 3b's quick scene against the overdamped
/// flow; Fig. 3b at paper size against LAMMPS (issue 34: the default audit's 6700-disk packings
/// that `reference/fig3b_lammps_paper.toml` lists, every relaxation on its own path, one rank
/// each); Fig. 3b's quick scene on six 1700-disk packings against LAMMPS (issue 34's figure
/// over ≥ 6 packings per engine, `reference/fig3b_lammps_quick6.toml`); one Fig. 3b packing at
/// paper size against the overdamped flow at every |f| ≥ 1e-4 (issue 37).
pub const COMMITTED: [Committed; 4] = [
    Committed {
        file: "reference/crosscheck_overdamped_fig3b_quick.csv",
        text: include_str!("../../../reference/crosscheck_overdamped_fig3b_quick.csv"),
        against: Against::Overdamped,
        scene: "fig3b (quick)",
        title: "Where FIRE leaves the inherent state: Fig. 3b's quick scene against the overdamped flow",
        command: "isojam crosscheck fig3b --quick --engines isojam,overdamped",
        engines: "the overdamped flow dx/dt = F(x) from the same start state, both with the ring frozen at the start state, so both minimise the same energy; the flow's end state is the inherent state of the start state",
    },
    Committed {
        file: "reference/crosscheck_lammps_fig3b.csv",
        text: include_str!("../../../reference/crosscheck_lammps_fig3b.csv"),
        against: Against::Lammps { ranks: 1 },
        scene: "fig3b",
        title: "Where the minimisers part at paper size: Fig. 3b with isojam and LAMMPS",
        command: "isojam crosscheck reference/fig3b_lammps_paper.toml",
        engines: "LAMMPS (min_style fire, one rank) from the same start state, ring, amplitudes, edge rule and absolute force threshold, each end state measured with isojam's observables; each engine on its own path (no path variants)",
    },
    Committed {
        file: "reference/crosscheck_lammps_fig3b_quick6.csv",
        text: include_str!("../../../reference/crosscheck_lammps_fig3b_quick6.csv"),
        against: Against::Lammps { ranks: 1 },
        scene: "fig3b (N = 1700, 6 packings)",
        title: "Where the minimisers part over six packings: Fig. 3b's quick scene with isojam and LAMMPS",
        command: "isojam crosscheck reference/fig3b_lammps_quick6.toml",
        engines: "LAMMPS (min_style fire, one rank) from the same start state (six 1700-disk packings of Fig. 3b's quick scene), ring, amplitudes, edge rule and absolute force threshold, each end state measured with isojam's observables; each engine on its own path (no path variants)",
    },
    Committed {
        file: "reference/crosscheck_overdamped_fig3b_paper.csv",
        text: include_str!("../../../reference/crosscheck_overdamped_fig3b_paper.csv"),
        against: Against::Overdamped,
        scene: "fig3b (N = 6700, |f| ≥ 1e-4)",
        title: "Where FIRE leaves the inherent state at paper size: one Fig. 3b packing against the overdamped flow",
        command: "isojam crosscheck reference/fig3b_overdamped_paper.toml --engines isojam,overdamped",
        engines: "the overdamped flow dx/dt = F(x) from the same start state (the first 6700-disk Fig. 3b packing, every amplitude |f| ≥ 1e-4), both with the ring frozen at the start state; the flow's end state is the inherent state of the start state",
    },
];
