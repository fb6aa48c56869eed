//! How a relaxation ended ([`Termination`]): the typed ends every relaxer and the external
//! forces' early stop ([`super::ExternalForce::abandon`]) share.

use serde::{Deserialize, Serialize};

/// Why a relaxation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// `max|F|` below the threshold.
    Converged,
    /// Energy per disk below the floor: unjammed.
    EnergyFloor,
    /// Iteration limit reached.
    MaxIterations,
    /// `max|F|` grew beyond the divergence factor (unstable step).
    Diverged,
    /// A position or force became non-finite.
    NonFinite,
    /// No progress over the stagnation window (e.g. chattering across a force discontinuity).
    Stagnated,
    /// Stopped early because it can no longer count: a disk forced by the ring of Eq. A1 left
    /// `[r_in − D, r_in + D]` (the `ring_intact` rule of the ring experiment, Appendix A), so
    /// the forcing is no longer the paper's ring and the relaxation enters no fit whatever it
    /// does next ([`super::ExternalForce::abandon`]).
    RingFlowed,
    /// Stopped early because it will not count: a disk forced by the ring of Eq. A1 lies
    /// several diameters from where it started, the packing streaming through the ring
    /// (measured: such relaxations end with the ring flowed;
    /// [`crate::forcing::ring::STREAM_DISPLACEMENT`]).
    RingStreaming,
    /// The adaptive step of the overdamped flow ([`super::Overdamped`]) fell below 10 ulps of
    /// its time: the error control could not pass a discontinuity of the force.
    StepTooSmall,
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Termination {
    /// Name used in reports (and in CSVs, through serde).
    pub fn name(self) -> &'static str {
        match self {
            Termination::Converged => "converged",
            Termination::EnergyFloor => "energy_floor",
            Termination::MaxIterations => "max_iterations",
            Termination::Diverged => "diverged",
            Termination::NonFinite => "non_finite",
            Termination::Stagnated => "stagnated",
            Termination::RingFlowed => "ring_flowed",
            Termination::RingStreaming => "ring_streaming",
            Termination::StepTooSmall => "step_too_small",
        }
    }

    /// Converged or reached the energy floor: the state is meaningful.
    pub fn is_success(self) -> bool {
        matches!(self, Termination::Converged | Termination::EnergyFloor)
    }
}
