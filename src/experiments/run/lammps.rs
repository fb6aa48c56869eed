//! One relaxation of a scene by LAMMPS ([`crate::experiments::engine::Engine::Lammps`]): the
//! same start state, ring, amplitudes, edge rule and absolute force threshold as isojam's
//! [`respond_from`](super::super::response::respond_from), relaxed by the generated ring deck
//! (`min_style fire`, [`ring_deck`]) and its end state measured with isojam's observables
//! (Eqs. A1–A3, Eq. 1) into the same [`Response`].
//!
//! How LAMMPS's run is read:
//! * *converged*: the last `minimize` stopped on `force tolerance` (max force component below
//!   the threshold, `min_modify norm max`); `max iterations` and `max force evaluations` are
//!   the iteration limit; any other stop (`max iterations with v.f negative`, a line search
//!   that cannot go on, …) is [`Termination::Stagnated`]. A LAMMPS error (`Lost atoms` when a
//!   ring flows to the wall) is a relaxation that could not be measured.
//! * *ring intact*: measured by isojam on the end state, the disks the deck forced at the end
//!   (`v_member`) all within D of r_in ([`ring_intact`]), as for isojam's own relaxations.
//! * The dipole's axis: the deck forces along x, so a relaxation at θ0 ≠ 0 runs on the packing
//!   turned by −θ0 about the arena's centre (the circular wall and the contact law do not see
//!   the turn) and its end state is turned back by θ0 before it is measured.
//! * Unloading ([`ResponseSpec::unload`]): a converged response with its ring intact is relaxed
//!   again by LAMMPS without the ring, to [`UNLOAD_THRESHOLD`] × the threshold, and its offsets
//!   measured as isojam's ([`Unloading::of`]).
//! * LAMMPS has no early stop and no freeze on stagnation: a relaxation runs its stages
//!   (dynamic-then-frozen:N is two `minimize` of N and `max_iterations − N` iterations) to
//!   their end. `chattering` stays empty (the deck does not count membership flips).

use super::super::engine::Engine;
use super::super::response::{
    RelaxationRecord, Response, ResponseSpec, Unloading, UNLOAD_THRESHOLD,
};
use crate::decks::lammps::{final_dump, fire_relax, RelaxDeck};
use crate::decks::response::{
    measure_state, read_final_positions, read_final_state, ring_deck, run_relax_deck,
};
use crate::forcing::initial_state;
use crate::forcing::ring::ring_intact;
use crate::geometry::Vec2;
use crate::minimise::{NoExternal, System, Termination};
use crate::observables::rotation::rotate;
use crate::packing::Packing;
use crate::{IsojamError, Result};
use std::path::{Path, PathBuf};

/// The command line a scene's decks record in their header.
const COMMAND: &str = "isojam run (--engine lammps)";

/// How a LAMMPS `Stopping criterion = …` reads as the end of a relaxation.
pub fn termination_of(stopping: &str) -> Termination {
    match stopping.trim() {
        "force tolerance" | "forces are zero" => Termination::Converged,
        "max iterations" | "max force evaluations" => Termination::MaxIterations,
        _ => Termination::Stagnated,
    }
}

/// The absolute force threshold `spec.ftol` resolves to at positions `start` of `packing`
/// (a relative tolerance times the state's mean contact force: what isojam's criterion is at
/// the first iteration).
pub fn start_threshold(packing: &Packing, start: &[Vec2], spec: &ResponseSpec) -> f64 {
    let mut sys = System::new(packing.field(), packing.disks.clone());
    sys.disks.pos = start.to_vec();
    let e = sys.evaluate(&mut NoExternal);
    spec.ftol.threshold(e.summary.mean_contact_force())
}

/// A scratch folder for one LAMMPS run, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> Result<Scratch> {
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("isojam-lammps-{}-{k}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|source| IsojamError::Io {
            path: dir.clone(),
            source,
        })?;
        Ok(Scratch(dir))
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `packing` with its disks at `pos` turned by `angle` about the arena's centre.
fn turned(packing: &Packing, pos: &[Vec2], angle: f64) -> Packing {
    let mut p = packing.clone();
    p.disks.pos = pos.iter().map(|&x| rotate(x, angle)).collect();
    p
}

/// Relaxes `spec` on `packing` from positions `start` with LAMMPS on `ranks` ranks, stopping at
/// `max|F| < threshold` (absolute: [`start_threshold`], or the threshold isojam's own
/// relaxation of the same spec resolved to, [`RelaxationRecord::threshold`]), and measures it
/// against `packing` (the unforced initial state) as isojam measures its own: the response and
/// the end positions. `spec.method` must be FIRE and `spec.edge` a rule a deck can carry
/// (typed errors otherwise).
pub fn lammps_respond(
    packing: &Packing,
    start: &[Vec2],
    spec: &ResponseSpec,
    threshold: f64,
    ranks: usize,
) -> Result<(Response, Vec<Vec2>)> {
    spec.validate(packing.arena.r_out())?;
    Engine::Lammps { ranks }.accepts(spec.edge, spec.method)?;
    let scratch = Scratch::new()?;
    let dir = scratch.path();
    let along_x = ResponseSpec {
        theta0: 0.0,
        ..*spec
    };
    let deck_packing = turned(packing, start, -spec.theta0);
    let deck = ring_deck(&deck_packing, &along_x, threshold, "ring", COMMAND)?;
    let (_, log) = run_relax_deck(&deck, dir, ranks)?;
    let mut state = read_final_state(&deck_packing, &dir.join(final_dump("ring")))?;
    let deck_end = state.pos.clone();
    state.pos = state.pos.iter().map(|&x| rotate(x, spec.theta0)).collect();
    let (m, basis) = measure_state(packing, spec, &state)?;
    let termination = termination_of(&log.stopping);
    let intact = ring_intact(&state.pos, &state.member, spec.r_in);
    let unloading = if spec.unload && termination == Termination::Converged && intact {
        let pos = unload(&deck_packing, &deck_end, spec, threshold, ranks, dir)?;
        let mut sys = System::new(packing.field(), packing.disks.clone());
        sys.disks.pos = pos.iter().map(|&x| rotate(x, spec.theta0)).collect();
        let init = initial_state(packing);
        Unloading::of(&init, &mut sys, &basis, spec.r_in, packing.arena.r_out())
    } else {
        Unloading::default()
    };
    let record = RelaxationRecord {
        iterations: log.iterations,
        max_force: m.max_force,
        threshold,
        termination,
        ring_intact: intact,
        tolerance_check: None,
    };
    let response = Response::of(
        spec,
        m.stress,
        record,
        m.displacement,
        unloading,
        Vec::new(),
    );
    Ok((response, state.pos))
}

/// The unloaded state of a LAMMPS response: `deck_packing`'s disks from `end` (the loaded end
/// state in the deck's frame) relaxed by LAMMPS without the ring to [`UNLOAD_THRESHOLD`] ×
/// `threshold`, in the deck's frame. A relaxation that does not stop on the force tolerance is
/// an error (as isojam's unloading: the response cannot be judged elastic or not).
fn unload(
    deck_packing: &Packing,
    end: &[Vec2],
    spec: &ResponseSpec,
    threshold: f64,
    ranks: usize,
    dir: &Path,
) -> Result<Vec<Vec2>> {
    let mut loaded = deck_packing.clone();
    loaded.disks.pos = end.to_vec();
    let relax = RelaxDeck {
        ftol: UNLOAD_THRESHOLD * threshold,
        max_iterations: spec.max_iterations,
        dt: spec.fire.dt,
        ring: None,
    };
    let deck = fire_relax(&loaded, &relax, "unload", COMMAND);
    let (_, log) = run_relax_deck(&deck, dir, ranks)?;
    if termination_of(&log.stopping) != Termination::Converged {
        return Err(IsojamError::NotConverged {
            what: "LAMMPS unloading".into(),
            detail: format!(
                "stopped on `{}` after {} iterations (max force component {:e}, threshold {:e})",
                log.stopping, log.iterations, log.final_max_force, relax.ftol
            ),
        });
    }
    read_final_positions(&loaded, &dir.join(final_dump("unload")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stopping_criteria_read_as_terminations() {
        assert_eq!(termination_of("force tolerance"), Termination::Converged);
        assert_eq!(termination_of("max iterations"), Termination::MaxIterations);
        assert_eq!(
            termination_of("max iterations with v.f negative"),
            Termination::Stagnated
        );
        assert_eq!(
            termination_of("linesearch alpha is zero"),
            Termination::Stagnated
        );
    }
}
