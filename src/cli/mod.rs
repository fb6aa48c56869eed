//! The command-line front end: only this layer prints, times and plots.

pub mod args;
pub mod audit;
pub mod bench;
pub mod contacts;
pub mod cost;
pub mod crosscheck;
pub mod decks;
pub mod fire_reference;
pub mod fire_step;
pub mod interchange;
pub mod moduli;
pub mod pack;
pub mod probe;
pub mod progress;
pub mod respond;
pub mod run;
pub mod speed;
pub mod theory;
