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
    /// A scene of an audit that could not be measured, and why (shared: the audit files it
    /// beside the scene's result and among the run's failures).
    #[error("scene {scene} failed: {source}")]
    SceneFailed {
        scene: String,
        #[source]
        source: std::sync::Arc<IsojamError>,
    },
    #[error("scene {scene}: {missing} of its relaxations have no outcome (a shard of the batch is missing)")]
    MissingOutcomes { scene: String, missing: usize },
    #[error("I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A scene that does not load, named by its embedded name or path: not a scene's TOML
    /// (syntax, an unknown key, a value of the wrong type or not among the allowed names) or a
    /// key outside its range (`key` names it then).
    #[error("scene {scene}: {message}")]
    Scene {
        scene: String,
        key: Option<&'static str>,
        message: String,
    },
    /// Errors of the theory module.
    #[error(transparent)]
    Theory(#[from] TheoryError),
}

/// An [`IsojamError`] as a batch keeps and writes it (shard records, a scene's failed
/// relaxations): which failure it was and what it said.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, thiserror::Error)]
#[error("{message}")]
pub struct RecordedError {
    pub kind: ErrorKind,
    pub message: String,
}

/// The variant of an [`IsojamError`], without its data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorKind {
    InvalidParameter,
    BadInput,
    NonFinite,
    NotConverged,
    NotRelaxed,
    PackingUnavailable,
    SceneFailed,
    MissingOutcomes,
    Io,
    Scene,
    Theory,
}

impl From<&IsojamError> for RecordedError {
    fn from(e: &IsojamError) -> Self {
        let kind = match e {
            IsojamError::InvalidParameter { .. } => ErrorKind::InvalidParameter,
            IsojamError::BadInput { .. } => ErrorKind::BadInput,
            IsojamError::NonFinite { .. } => ErrorKind::NonFinite,
            IsojamError::NotConverged { .. } => ErrorKind::NotConverged,
            IsojamError::NotRelaxed { .. } => ErrorKind::NotRelaxed,
            IsojamError::PackingUnavailable { .. } => ErrorKind::PackingUnavailable,
            IsojamError::SceneFailed { .. } => ErrorKind::SceneFailed,
            IsojamError::MissingOutcomes { .. } => ErrorKind::MissingOutcomes,
            IsojamError::Io { .. } => ErrorKind::Io,
            IsojamError::Scene { .. } => ErrorKind::Scene,
            IsojamError::Theory(_) => ErrorKind::Theory,
        };
        RecordedError {
            kind,
            message: e.to_string(),
        }
    }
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

/// Errors of the theory module ([`crate::theory`], which re-exports it). Every variant names what went wrong and, for parameters, the
/// allowed range, so that the CLI can print it unchanged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TheoryError {
    /// A parameter outside its allowed range.
    #[error("invalid parameter `{name}` = {value}: allowed {allowed}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        allowed: String,
    },
    /// An iterative method (root finder, time integration to steady state) stopped before
    /// reaching its criterion.
    #[error("{what} did not converge after {iterations} iterations: {detail}")]
    NotConverged {
        what: &'static str,
        iterations: usize,
        detail: String,
    },
    /// A time step of the time-dependent solver was rejected (negative or non-finite density,
    /// runaway Γ) and could not be rescued by reducing the step.
    #[error("unstable time step at t = {t:e} (dt = {dt:e}): {detail}")]
    UnstableStep { t: f64, dt: f64, detail: String },
    /// No solution exists on the requested branch for these parameters.
    #[error("no solution: {detail}")]
    NoSolution { detail: String },
    /// A non-finite value appeared where a finite one is required.
    #[error("non-finite value in {what}")]
    NonFinite { what: String },
}

impl TheoryError {
    /// Shorthand for [`TheoryError::InvalidParameter`].
    pub fn invalid(name: &'static str, value: f64, allowed: impl ToString) -> Self {
        TheoryError::InvalidParameter {
            name,
            // 1e-300 as 1e-300, not as 300 digits
            value: if value != 0.0 && !(1e-4..1e6).contains(&value.abs()) {
                format!("{value:e}")
            } else {
                format!("{value}")
            },
            allowed: allowed.to_string(),
        }
    }
}
