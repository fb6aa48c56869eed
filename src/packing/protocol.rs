//! What a packing is made to ([`Target`]) and how ([`Protocol`]): the two choices a packing's
//! spec and its record share.

use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// What the packing is compressed to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Target {
    /// `φ = φ_J + Δφ` above the packing's own jamming point, `0 < Δφ < 0.5` (needs the φ_J
    /// search).
    Dphi(f64),
    /// Pressure `P > 0` (units of k), reached within relative 1e-3: the paper's protocol,
    /// whose Δφ is read from `P_init` afterwards (Appendix A).
    Pressure(f64),
}

/// Generation protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Protocol {
    /// Random start, FIRE, bisection to φ_J, affine compression to the target, FIRE.
    #[default]
    Quench,
    /// The quench followed by thermal-annealing cycles (Appendix A), see [`super::anneal`].
    Anneal,
}

impl Protocol {
    /// Name in outputs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Protocol::Quench => "quench",
            Protocol::Anneal => "anneal",
        }
    }

    /// Parses `quench` or `anneal`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "quench" => Ok(Protocol::Quench),
            "anneal" => Ok(Protocol::Anneal),
            _ => Err(IsojamError::invalid("protocol", s, "quench or anneal")),
        }
    }
}
