//! The system the integrators move: disks in a force field, their neighbour list, the force
//! buffer, and a hook for external per-disk forces.

use super::termination::Termination;
use crate::contact::{ForceField, ForceSummary, Mat2};
use crate::geometry::{Disks, Vec2, VerletList};

/// External per-disk forces evaluated from the current positions at every step (the ring
/// forcing of Eq. A1 is one). May keep state (e.g. frozen membership).
pub trait ExternalForce {
    /// Adds the external forces at positions `pos` to `forces`.
    fn add_forces(&mut self, pos: &[Vec2], forces: &mut [Vec2]);

    /// Why a relaxation under this force can no longer count at positions `pos`, if it cannot
    /// (the relaxers then stop it with that [`Termination`]); asked every
    /// [`super::Criteria::check_every`] iterations, after the convergence test. `None` (the
    /// default): never. It must not change the force, so a relaxation it does not stop is
    /// bit for bit the one without it.
    fn abandon(&mut self, _pos: &[Vec2]) -> Option<Termination> {
        None
    }

    /// Adds `∂f_i/∂x_i` of the external force at positions `pos` to `diag[i]` (implicit
    /// integrators, [`super::Overdamped`]): external forces act on each disk from its own
    /// position only, so their Jacobian is block-diagonal. Must not change the force's state.
    /// The default adds nothing, which is exact for forces that do not depend on the positions;
    /// a force that does must add its own (a missing term leaves the end state the same but
    /// slows Newton's iteration down, or makes it fail and the step shrink).
    fn add_jacobian(&self, _pos: &[Vec2], _diag: &mut [Mat2]) {}
}

/// No external force.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoExternal;

impl ExternalForce for NoExternal {
    fn add_forces(&mut self, _pos: &[Vec2], _forces: &mut [Vec2]) {}
}

/// The result of one force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Evaluation {
    /// Contact totals (energy, contact counts, virial).
    pub summary: ForceSummary,
    /// `max_i |F_i|` of the total force (contacts, wall, external).
    pub max_force: f64,
    /// `sqrt(Σ|F_i|²/N)`.
    pub rms_force: f64,
    /// `Σ|F_i|²`, summed in disk order (FIRE's `F·F`).
    pub sum_squares: f64,
}

/// Disks in a force field with their neighbour list and force buffer.
#[derive(Debug, Clone)]
pub struct System {
    /// Contact law and arena.
    pub field: ForceField,
    /// The disks (moved in place by the integrators).
    pub disks: Disks,
    /// Verlet list, rebuilt on demand.
    pub neighbours: VerletList,
    /// Total forces of the last evaluation.
    pub forces: Vec<Vec2>,
    /// Disks held in place (their force is zeroed, so no integrator moves them from rest);
    /// `None` when every disk is free.
    pub pinned: Option<Vec<bool>>,
}

impl System {
    /// A system with the default neighbour skin.
    pub fn new(field: ForceField, disks: Disks) -> Self {
        let n = disks.len();
        System {
            field,
            disks,
            neighbours: VerletList::with_default_skin(),
            forces: vec![Vec2::zeros(); n],
            pinned: None,
        }
    }

    /// Evaluates contact, wall and external forces at the current positions.
    pub fn evaluate(&mut self, external: &mut dyn ExternalForce) -> Evaluation {
        self.neighbours.ensure(&self.disks, self.field.arena.radius);
        let summary = self
            .field
            .compute_listed(&self.disks, &self.neighbours, &mut self.forces);
        external.add_forces(&self.disks.pos, &mut self.forces);
        if let Some(pinned) = &self.pinned {
            for (f, &p) in self.forces.iter_mut().zip(pinned) {
                if p {
                    *f = Vec2::zeros();
                }
            }
        }
        let (mut max2, mut sum2) = (0.0f64, 0.0);
        for f in &self.forces {
            let f2 = f.norm_squared();
            max2 = max2.max(f2);
            sum2 += f2;
        }
        Evaluation {
            summary,
            max_force: max2.sqrt(),
            rms_force: (sum2 / self.forces.len().max(1) as f64).sqrt(),
            sum_squares: sum2,
        }
    }

    /// Contacts of the current state (rebuilding the neighbour list if needed).
    pub fn contacts(&mut self) -> Vec<crate::contact::Contact> {
        self.neighbours.ensure(&self.disks, self.field.arena.radius);
        self.field
            .contacts(&self.disks, self.neighbours.candidates())
    }
}
