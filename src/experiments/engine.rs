//! Which engine relaxes a scene's relaxations: isojam's own minimiser, or LAMMPS through the
//! generated ring deck ([`crate::decks::response::ring_deck`]), its end state measured back
//! with isojam's observables ([`super::run::lammps_respond`]).

use crate::forcing::{EdgeRule, Method};
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// The engine of a scene's relaxations (`relaxations.csv`'s `engine` column is its
/// [`Engine::name`]).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// isojam's own relaxation ([`super::response::respond`]).
    #[default]
    Isojam,
    /// LAMMPS `min_style fire` on `ranks` MPI ranks (`ISOJAM_LMP`, `ISOJAM_MPIRUN`).
    Lammps { ranks: usize },
}

impl Engine {
    /// The names [`Engine::parse`] takes.
    pub const NAMES: &'static str = "isojam or lammps";

    /// The engine called `name` ([`Engine::NAMES`]); LAMMPS on `ranks` ≥ 1 ranks.
    pub fn parse(name: &str, ranks: usize) -> Result<Engine> {
        if ranks == 0 {
            return Err(IsojamError::invalid("ranks", ranks, ">= 1"));
        }
        match name {
            "isojam" => Ok(Engine::Isojam),
            "lammps" => Ok(Engine::Lammps { ranks }),
            other => Err(IsojamError::invalid("engine", other, Engine::NAMES)),
        }
    }

    /// `isojam` or `lammps`.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Isojam => "isojam",
            Engine::Lammps { .. } => "lammps",
        }
    }

    /// Checks, before any packing is made, that the engine can run here: for LAMMPS, that
    /// its executable (`ISOJAM_LMP`) and, on several ranks, its MPI launcher (`ISOJAM_MPIRUN`)
    /// exist ([`crate::decks::runner::check_lammps`]).
    pub fn check(self) -> Result<()> {
        match self {
            Engine::Isojam => Ok(()),
            Engine::Lammps { ranks } => crate::decks::runner::check_lammps(ranks),
        }
    }
}

impl Engine {
    /// Refuses relaxation settings the engine cannot carry: LAMMPS relaxes by FIRE (its
    /// `min_style fire`) under every edge rule a deck can carry
    /// ([`crate::decks::lammps::RingDeck::new`]: not `dynamic-until-still`).
    pub fn accepts(self, edge: EdgeRule, method: Method) -> Result<()> {
        match self {
            Engine::Isojam => Ok(()),
            Engine::Lammps { .. } => {
                if method != Method::Fire {
                    return Err(IsojamError::invalid(
                        "relax.method",
                        method,
                        "fire with the LAMMPS engine (its min_style fire)",
                    ));
                }
                crate::decks::lammps::RingDeck::new(1.0, 0.0, 0.0, edge).map(|_| ())
            }
        }
    }
}

impl std::fmt::Display for Engine {
    /// `isojam`, `lammps` (one rank) or `lammps on R ranks`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Engine::Lammps { ranks } if *ranks > 1 => write!(f, "lammps on {ranks} ranks"),
            e => f.write_str(e.name()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_bad_ones_name_the_parameter() {
        assert_eq!(Engine::parse("isojam", 1).unwrap(), Engine::Isojam);
        assert_eq!(
            Engine::parse("lammps", 2).unwrap(),
            Engine::Lammps { ranks: 2 }
        );
        assert_eq!(Engine::Lammps { ranks: 2 }.to_string(), "lammps on 2 ranks");
        assert_eq!(Engine::Lammps { ranks: 1 }.to_string(), "lammps");
        let e = Engine::parse("gromacs", 1).unwrap_err().to_string();
        assert!(
            e.contains("`engine` = gromacs") && e.contains(Engine::NAMES),
            "{e}"
        );
        let e = Engine::parse("lammps", 0).unwrap_err().to_string();
        assert!(e.contains("`ranks` = 0"), "{e}");
    }

    #[test]
    fn lammps_refuses_what_a_deck_cannot_carry() {
        let lmp = Engine::Lammps { ranks: 1 };
        assert!(lmp.accepts(EdgeRule::default(), Method::Fire).is_ok());
        let still = EdgeRule::DynamicUntilStill(20_000);
        let e = lmp.accepts(still, Method::Fire).unwrap_err().to_string();
        assert!(e.contains("dynamic-until-still"), "{e}");
        let damped = Method::parse("damped").unwrap();
        let e = lmp
            .accepts(EdgeRule::default(), damped)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`relax.method`"), "{e}");
        assert!(Engine::Isojam.accepts(still, damped).is_ok());
    }
}
