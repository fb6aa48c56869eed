//! Forcing protocols: the paper's inner-ring forcing (Eq. A1) and its ring-edge rules.

pub mod ring;

pub use ring::{EdgeRule, RingForcing};
