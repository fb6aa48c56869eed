//! Where a forcing ring sits: as a scene states it ([`Ring`]: by `r_out/r_in`, exact for every
//! packing, or by `r_in`), the one place that turns it into a radius ([`Ring::on`]), and the
//! one lower bound on `r_in` ([`R_IN_MIN`], [`check_r_in`]).

use crate::units::MEAN_DIAMETER;
use crate::{IsojamError, Result};

/// The smallest ring radius: `r_in > D`. The ring `[r_in − D/2, r_in + D/2]` of Eq. A1 then
/// stays clear of the centre, and so does the `ring_intact` band `|r − r_in| ≤ D` that decides
/// whether a relaxation counts.
pub const R_IN_MIN: f64 = MEAN_DIAMETER;

/// Checks `r_in` (named `name` in the error) against [`R_IN_MIN`].
pub fn check_r_in(name: &'static str, r_in: f64) -> Result<()> {
    if r_in.is_finite() && r_in > R_IN_MIN {
        Ok(())
    } else {
        Err(IsojamError::invalid(
            name,
            r_in,
            format!("finite and > D = {R_IN_MIN}"),
        ))
    }
}

/// A ring as its scene gives it. Compared by equality: a ring is the number the scene wrote,
/// never found again by a tolerance on a mean.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ring {
    /// `r_out/r_in`, the same for every packing.
    Ratio(f64),
    /// `r_in` itself.
    RIn(f64),
}

impl Ring {
    /// `(r_in, r_out/r_in)` in an arena of measurement radius `r_out`.
    pub fn on(self, r_out: f64) -> (f64, f64) {
        match self {
            Ring::Ratio(q) => (r_out / q, q),
            Ring::RIn(r) => (r, r_out / r),
        }
    }

    /// The ring radius in an arena of measurement radius `r_out`.
    pub fn r_in(self, r_out: f64) -> f64 {
        self.on(r_out).0
    }

    /// The number as the scene gives it (a ratio or an `r_in`).
    pub fn given(self) -> f64 {
        match self {
            Ring::Ratio(q) | Ring::RIn(q) => q,
        }
    }
}

impl std::fmt::Display for Ring {
    /// `r_out/r_in = 8` or `r_in = 5.5`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Ring::Ratio(q) => write!(f, "r_out/r_in = {q}"),
            Ring::RIn(r) => write!(f, "r_in = {r}"),
        }
    }
}

/// Written as the number the scene gives (`summary.json`'s `key.ring`).
impl serde::Serialize for Ring {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_f64(self.given())
    }
}
