//! Experiments: sweeps over scenes and the fits that summarise them.

pub mod fit;
pub mod scaling;
