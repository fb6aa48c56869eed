//! The ring experiment rerun on LAMMPS: the same packing, forcing (Eq. A1), edge rule and
//! absolute force threshold as an isojam [`respond`](crate::experiments::response::respond),
//! relaxed by LAMMPS `min_style fire`, and its final state measured with the same
//! observables (Eqs. A2, A3, Eq. 1), so the two engines are compared state against state.

use super::lammps::{final_dump, fire_relax, RelaxDeck, RingDeck};
use super::parse::{lammps_version, minimize_log, read_dump};
use super::runner::run_lammps_ranks;
use crate::forcing::RingForcing;
use crate::forcing::{initial_state, ResponseSpec};
use crate::geometry::Vec2;
use crate::minimise::{ExternalForce, System};
use crate::observables::ring_response::{measure, DisplacementStats, StressResponse};
use crate::packing::Packing;
use crate::{IsojamError, Result};
use serde::Serialize;
use std::path::Path;

/// A relaxed ring response as another engine found it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineResponse {
    /// Engine and version.
    pub engine: String,
    pub ranks: usize,
    /// σ^l and σ^b of the engine's final state, measured by isojam as for its own responses.
    #[serde(flatten)]
    pub stress: StressResponse,
    /// Fraction of the initial contacts still closed in the final state.
    pub kept_fraction: f64,
    pub iterations: usize,
    /// The engine's final max force component.
    pub max_force: f64,
    /// The engine's stopping criterion.
    pub stopping: String,
    /// Wall seconds of the engine's minimisation loops.
    pub seconds: f64,
}

/// The deck of `spec` on `packing` relaxed to `max|F| < threshold` (absolute: pass the
/// threshold isojam's relative tolerance resolved to, [`Response::threshold`]).
///
/// [`Response::threshold`]: crate::experiments::response::Response::threshold
pub fn ring_deck(
    packing: &Packing,
    spec: &ResponseSpec,
    threshold: f64,
    name: &str,
    command: &str,
) -> Result<super::Deck> {
    let relax = RelaxDeck {
        ftol: threshold,
        max_iterations: spec.max_iterations,
        dt: spec.fire.dt,
        ring: Some(RingDeck::new(spec.r_in, spec.f0, spec.f2, spec.edge)?),
    };
    Ok(fire_relax(packing, &relax, name, command))
}

/// Writes the deck `name` into `dir`, runs LAMMPS on `ranks`, reads its final dump and
/// measures the final state against `packing`.
pub fn lammps_response(
    packing: &Packing,
    spec: &ResponseSpec,
    threshold: f64,
    ranks: usize,
    dir: &Path,
    name: &str,
) -> Result<EngineResponse> {
    spec.validate(packing.arena.r_out())?;
    let deck = ring_deck(
        packing,
        spec,
        threshold,
        name,
        "isojam (LAMMPS ring response)",
    )?;
    let (log, m) = run_relax_deck(&deck, dir, ranks)?;
    let state = read_final_state(packing, &dir.join(final_dump(name)))?;
    let r = measure_final_state(packing, spec, &state)?;
    Ok(EngineResponse {
        engine: lammps_version(&log).unwrap_or_else(|| "LAMMPS".into()),
        ranks: m.procs,
        stress: r.stress,
        kept_fraction: r.displacement.kept_fraction,
        iterations: m.iterations,
        max_force: m.final_max_force,
        stopping: m.stopping,
        seconds: m.loop_seconds,
    })
}

/// Writes relaxation deck `deck` (of [`fire_relax`] or [`ring_deck`]) into `dir` and runs
/// LAMMPS there on `ranks`: its log and its minimisation summary (the stages of a freezing
/// ring combined, [`minimize_log`]). The final dump is left in `dir`.
pub fn run_relax_deck(
    deck: &super::Deck,
    dir: &Path,
    ranks: usize,
) -> Result<(String, super::parse::MinimizeLog)> {
    deck.write(dir)?;
    let log = run_lammps_ranks(dir, deck.input(), ranks)?;
    let m = minimize_log(&log).ok_or_else(|| IsojamError::BadInput {
        path: dir.join("log.lammps"),
        message: "no minimisation summary in the log".into(),
    })?;
    Ok((log, m))
}

/// The final state of another engine's ring relaxation of a packing, read from its final dump
/// ([`super::lammps::final_columns`]): positions by isojam id, and ring membership.
#[derive(Debug, Clone, PartialEq)]
pub struct FinalState {
    pub pos: Vec<Vec2>,
    /// `v_member > 0.5`: the disks the ring forced at the end.
    pub member: Vec<bool>,
}

/// Reads the final dump at `path` of a ring relaxation of `packing` (a deck of
/// [`ring_deck`]): one row per disk, ids 1..=N in order (isojam ids + 1, `sort id`), columns
/// `x`, `y`, `v_member`; a `radius` (or else `type`) column, when present, must give each
/// disk the packing's radius — a dump of another packing is refused.
pub fn read_final_state(packing: &Packing, path: &Path) -> Result<FinalState> {
    read_final(packing, path, true)
}

/// The final positions by isojam id of a relaxation deck of `packing` with or without a ring,
/// read from its final dump at `path` as [`read_final_state`] reads it (no `v_member` needed).
pub fn read_final_positions(packing: &Packing, path: &Path) -> Result<Vec<Vec2>> {
    read_final(packing, path, false).map(|s| s.pos)
}

/// [`read_final_state`]; without `ring`, no `v_member` column is read (every `member` false).
fn read_final(packing: &Packing, path: &Path, ring: bool) -> Result<FinalState> {
    let bad = |message: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message,
    };
    let dump = read_dump(path)?;
    let n = packing.disks.len();
    if dump.rows.len() != n {
        return Err(bad(format!(
            "{} atoms, the packing has {n}",
            dump.rows.len()
        )));
    }
    let named = |c: &str| dump.columns.iter().position(|x| x == c);
    let need = |c: &str| {
        named(c).ok_or_else(|| {
            bad(format!(
                "no `{c}` column (has {:?}; a relaxation deck of `isojam decks` dumps {})",
                dump.columns,
                super::lammps::final_columns(ring)
            ))
        })
    };
    let (cid, cx, cy) = (need("id")?, need("x")?, need("y")?);
    let cm = if ring { Some(need("v_member")?) } else { None };
    let radii = super::lammps::radius_types(packing);
    for (i, row) in dump.rows.iter().enumerate() {
        if row[cid] != (i + 1) as f64 {
            return Err(bad(format!(
                "row {} has id {}: expected ids 1..={n} in order (`sort id`, isojam id + 1)",
                i + 1,
                row[cid]
            )));
        }
        let r = packing.disks.radius[i];
        // the deck writes diameters at full precision and LAMMPS halves them: the same
        // radius to round-off (1e-12 relative leaves room for a %.17g round trip)
        let dumped = match (named("radius"), named("type")) {
            (Some(c), _) => Some(row[c]),
            (None, Some(c)) => radii.get(row[c] as usize - 1).copied(),
            (None, None) => None,
        };
        if let Some(d) = dumped {
            let same = (d - r).abs() <= 1e-12 * r;
            if !same {
                return Err(bad(format!(
                    "atom {} has radius {d}, disk {i} of the packing {r}: the dump is not of this packing",
                    i + 1
                )));
            }
        }
    }
    Ok(FinalState {
        pos: dump.rows.iter().map(|r| Vec2::new(r[cx], r[cy])).collect(),
        member: dump
            .rows
            .iter()
            .map(|r| cm.is_some_and(|c| r[c] > 0.5))
            .collect(),
    })
}

/// A final state measured as isojam measures its own responses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredState {
    /// σ^l and σ^b (Eqs. A2, A3, Eq. 1): the keys of `isojam respond --json`.
    #[serde(flatten)]
    pub stress: StressResponse,
    /// How the disks moved and which contacts survived (as `respond --json`).
    #[serde(flatten)]
    pub displacement: DisplacementStats,
    /// `max_i |F_i|` of the state as isojam evaluates it (contacts, wall, the ring's forces
    /// on its members): how close to force balance the other engine stopped.
    pub max_force: f64,
}

/// The ring forces on the members of `state` (Eq. A1 at their final positions, the dipole
/// along `spec.theta0`).
fn applied_forces(
    spec: &ResponseSpec,
    packing: &Packing,
    state: &FinalState,
) -> Result<Vec<(usize, Vec2)>> {
    let ring = RingForcing::new(spec.r_in, spec.f0, spec.f2, spec.edge, &packing.disks.pos)?
        .oriented(spec.theta0)?;
    Ok(state
        .member
        .iter()
        .enumerate()
        .filter(|(_, &m)| m)
        .map(|(i, _)| (i, ring.force_at(state.pos[i])))
        .collect())
}

/// Fixed forces on given disks.
struct Applied<'a>(&'a [(usize, Vec2)]);

impl ExternalForce for Applied<'_> {
    fn add_forces(&mut self, _pos: &[Vec2], forces: &mut [Vec2]) {
        for &(i, f) in self.0 {
            forces[i] += f;
        }
    }
}

/// Measures `state`, a final state of `spec` on `packing`, with the observables of isojam's
/// own responses (the same initial state, shells and eigenbasis): what `isojam respond
/// --from-lammps-dump` reports. The dipole's axis must be θ0 = 0 (the decks force along x).
pub fn measure_final_state(
    packing: &Packing,
    spec: &ResponseSpec,
    state: &FinalState,
) -> Result<MeasuredState> {
    spec.validate(packing.arena.r_out())?;
    if spec.theta0 != 0.0 {
        return Err(IsojamError::invalid(
            "theta0",
            spec.theta0,
            "0 (the decks' forcing is f0 + 2 f2 cos 2θ, its dipole along x)",
        ));
    }
    measure_state(packing, spec, state).map(|(m, _)| m)
}

/// [`measure_final_state`] of a final state in the packing's own frame with the dipole along
/// `spec.theta0` (a deck's final state turned back by the caller when the deck's packing was
/// turned to put the dipole along x), and the eigenbasis of its σ^l (the basis an unloaded
/// state's offsets are read in, [`crate::experiments::response::Unloading::of`]).
pub fn measure_state(
    packing: &Packing,
    spec: &ResponseSpec,
    state: &FinalState,
) -> Result<(MeasuredState, nalgebra::Matrix2<f64>)> {
    let applied = applied_forces(spec, packing, state)?;
    let mut fin = System::new(packing.field(), packing.disks.clone());
    fin.disks.pos = state.pos.clone();
    let max_force = fin.evaluate(&mut Applied(&applied)).max_force;
    let contacts = fin.contacts();
    let m = measure(
        &initial_state(packing),
        &fin.disks,
        contacts,
        &applied,
        &spec.shells(packing.arena.r_out()),
    );
    let measured = MeasuredState {
        stress: StressResponse::of(&m, applied.len(), spec.r_in),
        displacement: DisplacementStats::of(&m),
        max_force,
    };
    Ok((measured, m.basis))
}
