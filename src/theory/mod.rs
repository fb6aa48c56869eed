//! Theory: the continuum prediction of α (Eq. 4, Appendix B) and the Hébraud–Lequeux model with
//! drift b (Eq. 6 and the supplement).

/// Errors of the theory module.
#[derive(Debug, thiserror::Error)]
pub enum TheoryError {
    /// A parameter outside its allowed range.
    #[error("invalid parameter `{name}` = {value}: allowed {allowed}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        allowed: String,
    },
}
