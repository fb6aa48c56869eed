//! Δφ inferred as the paper infers it (Appendix A), from O'Hern et al. 2003's Hertzian
//! scalings `P/k ≈ 0.27 Δφ^{3/2}` and `Z − 4 ≈ 3.3 √Δφ`. These prefactors are the paper's
//! inference rule, used here only to reproduce that rule and compare it with the measured
//! `φ − φ_J`; they are not used to generate anything.

use crate::contact::Law;

/// O'Hern's Hertz pressure prefactor as quoted in Appendix A.
pub const PRESSURE_PREFACTOR: f64 = 0.27;
/// O'Hern's excess-contact prefactor as quoted in Appendix A.
pub const CONTACT_PREFACTOR: f64 = 3.3;
/// Isostatic contact number of frictionless disks.
pub const Z_ISOSTATIC: f64 = 4.0;

/// `(P/0.27)^{2/3}`; the paper gives the prefactor for Hertz only, so `None` otherwise or for
/// `P ≤ 0`.
pub fn from_pressure(law: Law, pressure: f64) -> Option<f64> {
    (law == Law::Hertz && pressure > 0.0).then(|| (pressure / PRESSURE_PREFACTOR).powf(2.0 / 3.0))
}

/// `((Z − 4)/3.3)²` for `Z > 4`, else `None`.
pub fn from_contacts(z: f64) -> Option<f64> {
    (z > Z_ISOSTATIC).then(|| ((z - Z_ISOSTATIC) / CONTACT_PREFACTOR).powi(2))
}
