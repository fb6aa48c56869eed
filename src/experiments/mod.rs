//! Experiments: sweeps over scenes and the fits that summarise them.

pub mod crosscheck;
pub mod engine;
pub mod fire_reference;
pub mod fire_step;
pub mod fit;
pub mod forcing_range;
pub mod moduli;
pub mod packing_cost;
pub mod response;
pub mod run;
pub mod scaling;
pub mod scene;
pub mod speed_accuracy;
pub mod speed_lammps;
pub mod stability;
pub mod stability_map;
