//! Packing stability as a measured property: the response of the contact network to a small
//! seeded random test force (the "contact network's response to a small test forcing",
//! used to compare the quench and annealing protocols).
//!
//! Every disk receives a radial force `a_i x̂_i` along its current direction from the centre,
//! with `a_i` uniform in `[−1, 1] × amplitude × mean contact force`. Radial forces exert no
//! torque in any configuration: a frictionless circular arena has no restoring torque, and
//! fixed force vectors would turn the whole packing (seen here: displacements of 20 D).
//! The packing is relaxed with FIRE and compared with its initial state in the best-matching
//! rotated frame.

use crate::geometry::Vec2;
use crate::minimise::Relaxer;
use crate::minimise::{Criteria, ExternalForce, Fire, FireParams, NoExternal, System, Tolerance};
use crate::observables::conserved_contacts;
use crate::observables::rotation::{best_fit_angle, rotate};
use crate::packing::{rattlers, Packing};
use crate::{IsojamError, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Radial per-disk forces `a_i x̂_i` at the current positions.
struct RadialForces(Vec<f64>);

impl ExternalForce for RadialForces {
    fn add_forces(&mut self, pos: &[Vec2], forces: &mut [Vec2]) {
        for ((f, x), a) in forces.iter_mut().zip(pos).zip(&self.0) {
            let rho = x.norm();
            if rho > 0.0 {
                *f += x * (a / rho);
            }
        }
    }
}

/// How a packing answered a test force.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StabilityReport {
    /// Elastic energy per disk before forcing.
    pub energy_per_disk: f64,
    /// Largest force magnitude applied per disk (absolute).
    pub force: f64,
    /// Rigid rotation of the packing removed before measuring displacements (rad).
    pub rotation: f64,
    /// Contacts (disk–disk and wall) before forcing.
    pub contacts_before: usize,
    /// Of those, still present after relaxation.
    pub contacts_kept: usize,
    /// Contacts present after but not before.
    pub contacts_gained: usize,
    /// Fraction of initial contacts kept.
    pub kept_fraction: f64,
    /// Largest displacement of a non-rattler (units of D).
    pub max_displacement: f64,
    /// RMS displacement of the non-rattlers (units of D).
    pub rms_displacement: f64,
    /// FIRE iterations of the forced relaxation.
    pub iterations: usize,
}

/// Applies the test force of relative `amplitude` with `seed` and relaxes to `ftol` (relative).
/// Displacements are those of the initial non-rattlers, modulo the best-fit rigid rotation.
pub fn stability_probe(
    packing: &Packing,
    amplitude: f64,
    seed: u64,
    ftol: f64,
) -> Result<StabilityReport> {
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(IsojamError::invalid(
            "amplitude",
            amplitude,
            "finite and > 0",
        ));
    }
    let field = packing.field();
    let mut sys = System::new(field, packing.disks.clone());
    let fire = Fire::new(
        FireParams::for_law(packing.meta.spec.law),
        Criteria {
            tolerance: Tolerance::Relative(ftol),
            ..Criteria::default()
        },
    )?;
    let before = sys.contacts();
    let e0 = sys.evaluate(&mut NoExternal);
    let force = amplitude * e0.summary.mean_contact_force();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let amplitudes: Vec<f64> = (0..sys.disks.len())
        .map(|_| force * (2.0 * rng.random::<f64>() - 1.0))
        .collect();
    let start = sys.disks.pos.clone();
    let r = fire
        .relax(&mut sys, &mut RadialForces(amplitudes), &mut ())
        .into_result()?;
    let after = sys.contacts();
    let (dd, w) = conserved_contacts(&before, &after);
    let kept = dd + w;
    // rattlers carry no load and drift freely under any force: the network's rotation and
    // displacements are measured without them (a rotation fitted with them was off by
    // 1e-4 rad on 150 disks, 8.5e-4 D of false displacement at any amplitude)
    let is_rattler = rattlers(sys.disks.len(), &before);
    let network: Vec<usize> = (0..sys.disks.len()).filter(|&i| !is_rattler[i]).collect();
    let pick = |p: &[Vec2]| network.iter().map(|&i| p[i]).collect::<Vec<_>>();
    let theta = best_fit_angle(&pick(&start), &pick(&sys.disks.pos));
    let d2: Vec<f64> = network
        .iter()
        .map(|&i| (sys.disks.pos[i] - rotate(start[i], theta)).norm_squared())
        .collect();
    Ok(StabilityReport {
        energy_per_disk: e0.summary.energy / sys.disks.len() as f64,
        force,
        rotation: theta,
        contacts_before: before.len(),
        contacts_kept: kept,
        contacts_gained: after.len() - kept,
        kept_fraction: kept as f64 / before.len().max(1) as f64,
        max_displacement: d2.iter().cloned().fold(0.0, f64::max).sqrt(),
        rms_displacement: (d2.iter().sum::<f64>() / d2.len().max(1) as f64).sqrt(),
        iterations: r.iterations,
    })
}
