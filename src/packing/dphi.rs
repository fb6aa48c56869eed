//! Δφ inferred as the paper infers it (Appendix A), from O'Hern et al. 2003's Hertzian
//! scalings `P/k ≈ 0.27 Δφ^{3/2}` and `Z − 4 ≈ 3.3 √Δφ`. These prefactors are the paper's
//! inference rule, used here only to reproduce that rule and compare it with the measured
//! `φ − φ_J`; they are not used to generate anything.

use crate::contact::Law;
use serde::{Deserialize, Serialize};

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

/// How the Δφ of a packing is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DphiConvention {
    /// The paper's definition (Appendix A): from the initial pressure, `(P_init/0.27)^{2/3}`.
    /// Scene packings are made at the pressure this gives for their Δφ.
    #[default]
    Paper,
    /// From the excess contact number, `((Z_nr − 4)/3.3)²` (the paper's second relation).
    Contacts,
    /// `φ − φ_J` above the packing's own jamming point (searched by bisection).
    OwnJammingPoint,
}

impl DphiConvention {
    /// The names accepted in scenes.
    pub const NAMES: &'static str = "paper, contacts or own-jamming-point";

    /// Parses a scene value.
    pub fn parse(s: &str) -> crate::Result<Self> {
        match s {
            "paper" => Ok(DphiConvention::Paper),
            "contacts" => Ok(DphiConvention::Contacts),
            "own-jamming-point" => Ok(DphiConvention::OwnJammingPoint),
            _ => Err(crate::IsojamError::invalid(
                "packing.dphi_convention",
                s,
                Self::NAMES,
            )),
        }
    }

    /// The name [`DphiConvention::parse`] reads back.
    pub fn name(self) -> &'static str {
        match self {
            DphiConvention::Paper => "paper",
            DphiConvention::Contacts => "contacts",
            DphiConvention::OwnJammingPoint => "own-jamming-point",
        }
    }
}

/// The initial pressure the paper's relation gives for `dphi`, `0.27 Δφ^{3/2}`: the target of a
/// packing made at the paper's Δφ. The paper states the relation for Hertz contacts only.
pub fn pressure_for(law: Law, dphi: f64) -> crate::Result<f64> {
    if law != Law::Hertz {
        return Err(crate::IsojamError::invalid(
            "dphi",
            format!("{dphi} with law {}", law.name()),
            "a Hertz packing (the paper's P_init relation is for Hertz contacts; use --pressure or --own-jamming-point)",
        ));
    }
    if !(dphi > 0.0 && dphi < 0.5) {
        return Err(crate::IsojamError::invalid("dphi", dphi, "0 < dphi < 0.5"));
    }
    Ok(PRESSURE_PREFACTOR * dphi.powf(1.5))
}
