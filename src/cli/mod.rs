//! The command-line front end: only this layer prints, times and plots.

pub mod theory;
