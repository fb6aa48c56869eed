//! The library's one error type. Inner loops cannot fail; errors appear where things are built,
//! read or checked (conventions 3–4).

use std::path::PathBuf;

/// Every failure the library reports.
#[derive(Debug, thiserror::Error)]
pub enum IsojamError {
    /// A parameter outside its allowed range (names the parameter and the range).
    #[error("invalid parameter `{name}` = {value}: allowed {allowed}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        allowed: String,
    },
    /// A file that could not be read or parsed.
    #[error("{path}: {message}")]
    BadInput { path: PathBuf, message: String },
    /// A non-finite value appeared in a computation.
    #[error("non-finite value in {what}")]
    NonFinite { what: String },
    /// A relaxation or solver that did not reach its criterion.
    #[error("{what} did not converge: {detail}")]
    NotConverged { what: String, detail: String },
    /// A relaxation that ended without meeting its criterion.
    #[error("{method} relaxation failed ({reason}) after {iterations} iterations: max|F| = {max_force:e}, threshold {threshold:e}")]
    NotRelaxed {
        method: &'static str,
        reason: &'static str,
        iterations: usize,
        max_force: f64,
        threshold: f64,
    },
    /// I/O failure.
    #[error("packing {dir} could not be had: {why}")]
    PackingUnavailable { dir: PathBuf, why: String },
    #[error("scene {scene}: {missing} of its relaxations have no outcome (a shard of the batch is missing)")]
    MissingOutcomes { scene: String, missing: usize },
    #[error("I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Errors of the theory module.
    #[error(transparent)]
    Theory(#[from] crate::theory::TheoryError),
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, IsojamError>;

impl IsojamError {
    /// Shorthand for [`IsojamError::InvalidParameter`].
    pub fn invalid(name: &'static str, value: impl ToString, allowed: impl ToString) -> Self {
        IsojamError::InvalidParameter {
            name,
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}
