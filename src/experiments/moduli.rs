//! This engine's own elastic constants (issue: "beyond the paper"): the differential bulk and
//! shear moduli κ0, μ0 of a packing and their first-order changes κ1, μ1 under an extra
//! compression δφ (Eq. 3: `κ = κ0 (1 − κ1 δφ/φ_c)`, `μ = μ0 (1 − μ1 δφ/φ_c)`), so that Eq. 4
//! can be evaluated with measured rather than O'Hern's constants.
//!
//! Method: an affine strain of all positions — isotropic compression `x → (1 − ε) x` or pure
//! shear `(x, y) → ((1 + ε) x, (1 − ε) y)` — with the disks within `pin_width` of the wall held
//! at their strained positions (the circular wall cannot impose a shear), FIRE relaxation of
//! the interior, and the stress change of the interior region (disks with `ρ < r_a − 2·pin`),
//! `σ̄ = Σ σ^μ/(2 A)`. Then `κ = ΔP/(2ε)` (area strain `−η_ii = 2ε`, Eq. B1's
//! `κ = ∂σ_xx/∂η_ii`) and `μ = Δ(σ̄_xx − σ̄_yy)/(4ε)`. Strains of both signs are averaged
//! (central difference). The stress is tension-positive (σ^μ of Appendix A).
//!
//! κ1 and μ1 come from a least-squares line through κ and μ measured on copies compressed or
//! decompressed by `δφ_k = k·dphi_step`, `k = −2…2` (Eq. 3: `κ1 = −(φ_c/κ0) dκ/dφ`): single
//! finite differences were dominated by rearrangements (one N = 1000 packing gave μ1 from +88
//! to −29 as δφ went from 0.002 to 0.01).

use super::fit::least_squares;
use crate::geometry::Vec2;
use crate::minimise::Relaxer;
use crate::minimise::{Criteria, Fire, FireParams, NoExternal, System, Tolerance};
use crate::observables::{per_disk_stress, WallTerm};
use crate::packing::{packing_fraction, set_packing_fraction, Packing};
use crate::theory::continuum::Moduli;
use crate::{IsojamError, Result};
use nalgebra::Matrix2;
use serde::Serialize;

/// Settings of the modulus measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModuliSpec {
    /// Strain amplitude ε (1e-5: far below Δφ, large against the force tolerance).
    pub strain: f64,
    /// Width of the pinned boundary layer (units of D).
    pub pin_width: f64,
    /// Step δφ between the compressions of the κ1, μ1 fit.
    pub dphi_step: f64,
    /// Relative force tolerance.
    pub ftol: f64,
}

impl Default for ModuliSpec {
    fn default() -> Self {
        ModuliSpec {
            strain: 1e-5,
            pin_width: 1.5,
            dphi_step: 0.003,
            ftol: 1e-10,
        }
    }
}

/// Measured constants: the theory's parameters of Eq. B4 with their standard errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeasuredModuli {
    /// κ0, μ0, κ1, μ1 as the theory module takes them.
    #[serde(flatten)]
    pub moduli: Moduli,
    /// Standard errors of κ1 and μ1 from the line fits.
    pub kappa1_stderr: f64,
    pub mu1_stderr: f64,
    /// Poisson's ratio `(κ0 − μ0)/(κ0 + μ0)`.
    pub nu: f64,
    /// φ_c used in Eq. 3 (the packing's own φ_J).
    pub phi_c: f64,
}

/// Mean stress of the interior disks (`ρ < r_cut`) over their region's area `π r_cut²`.
fn interior_stress(sys: &mut System, r_cut: f64) -> Matrix2<f64> {
    let c = sys.contacts();
    let s = per_disk_stress(&sys.disks, &c, WallTerm::Exclude);
    let mut sum = Matrix2::zeros();
    for (i, x) in sys.disks.pos.iter().enumerate() {
        if x.norm() < r_cut {
            sum += s[i];
        }
    }
    sum / (2.0 * std::f64::consts::PI * r_cut * r_cut)
}

/// κ and μ of the relaxed state in `sys`.
fn moduli_at(sys: &System, spec: &ModuliSpec) -> Result<(f64, f64)> {
    let r_a = sys.field.arena.radius;
    let r_cut = r_a - 2.0 * spec.pin_width;
    if r_cut < 2.0 {
        return Err(IsojamError::invalid(
            "pin_width",
            spec.pin_width,
            "small enough to leave an interior of radius >= 2",
        ));
    }
    let fire = Fire::new(
        FireParams::for_law(sys.field.law),
        Criteria {
            tolerance: Tolerance::Relative(spec.ftol),
            ..Criteria::default()
        },
    )?;
    let strained = |map: &dyn Fn(Vec2) -> Vec2| -> Result<Matrix2<f64>> {
        let mut s = sys.clone();
        s.disks.pos.iter_mut().for_each(|x| *x = map(*x));
        s.pinned = Some(
            s.disks
                .pos
                .iter()
                .map(|x| x.norm() > r_a - spec.pin_width)
                .collect(),
        );
        fire.relax(&mut s, &mut NoExternal, &mut ()).into_result()?;
        Ok(interior_stress(&mut s, r_cut))
    };
    let e = spec.strain;
    let comp_p = strained(&|x| x * (1.0 - e))?;
    let comp_m = strained(&|x| x * (1.0 + e))?;
    let shear_p = strained(&|x| Vec2::new(x.x * (1.0 + e), x.y * (1.0 - e)))?;
    let shear_m = strained(&|x| Vec2::new(x.x * (1.0 - e), x.y * (1.0 + e)))?;
    let p = |s: &Matrix2<f64>| -(s[(0, 0)] + s[(1, 1)]) / 2.0;
    let kappa = (p(&comp_p) - p(&comp_m)) / (2.0 * 2.0 * e);
    let dev = |s: &Matrix2<f64>| s[(0, 0)] - s[(1, 1)];
    let mu = (dev(&shear_p) - dev(&shear_m)) / (2.0 * 4.0 * e);
    if !(kappa.is_finite() && mu.is_finite()) {
        return Err(IsojamError::NonFinite {
            what: "moduli".into(),
        });
    }
    Ok((kappa, mu))
}

/// κ0, μ0 of `packing`, and κ1, μ1 from compressed and decompressed copies.
pub fn measure_moduli(packing: &Packing, spec: &ModuliSpec) -> Result<MeasuredModuli> {
    if !(spec.strain > 0.0 && spec.strain < 1e-2) {
        return Err(IsojamError::invalid("strain", spec.strain, "in (0, 0.01)"));
    }
    let (phi_c, dphi) = packing.meta.jamming_reference()?;
    if !(spec.dphi_step > 0.0 && 2.0 * spec.dphi_step < dphi) {
        return Err(IsojamError::invalid(
            "dphi_step",
            spec.dphi_step,
            format!("in (0, Δφ/2 = {})", dphi / 2.0),
        ));
    }
    let field = packing.field();
    let sys = System::new(field, packing.disks.clone());
    let (kappa0, mu0) = moduli_at(&sys, spec)?;
    let fire = Fire::new(
        FireParams::for_law(packing.meta.spec.law),
        Criteria {
            tolerance: Tolerance::Relative(spec.ftol),
            ..Criteria::default()
        },
    )?;
    let phi0 = packing_fraction(&sys);
    let (mut x, mut k, mut m) = (vec![0.0], vec![kappa0], vec![mu0]);
    for step in [-2.0, -1.0, 1.0, 2.0] {
        let mut copy = sys.clone();
        let d = step * spec.dphi_step;
        set_packing_fraction(&mut copy, phi0 + d)?;
        fire.relax(&mut copy, &mut NoExternal, &mut ())
            .into_result()?;
        let (kd, md) = moduli_at(&copy, spec)?;
        x.push(d);
        k.push(kd);
        m.push(md);
    }
    let ones = vec![1.0; x.len()];
    let fk = least_squares(&[ones.clone(), x.clone()], &k)?;
    let fm = least_squares(&[ones, x], &m)?;
    Ok(MeasuredModuli {
        moduli: Moduli {
            kappa0,
            mu0,
            kappa1: -phi_c * fk.coef[1] / kappa0,
            mu1: -phi_c * fm.coef[1] / mu0,
        },
        kappa1_stderr: phi_c * fk.stderr[1] / kappa0,
        mu1_stderr: phi_c * fm.stderr[1] / mu0,
        nu: (kappa0 - mu0) / (kappa0 + mu0),
        phi_c,
    })
}
