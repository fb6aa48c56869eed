//! Experiments: sweeps over scenes and the fits that summarise them.

pub mod response;
pub mod scaling;
pub mod stability;
