//! The ring experiment rerun on LAMMPS: the same packing, forcing (Eq. A1), edge rule and
//! absolute force threshold as an isojam [`respond`](crate::experiments::response::respond),
//! relaxed by LAMMPS `min_style fire`, and its final state measured with the same
//! observables (Eqs. A2, A3, Eq. 1), so the two engines are compared state against state.

use super::lammps::{final_dump, fire_relax, RelaxDeck, RingDeck};
use super::parse::{lammps_version, minimize_log, read_dump};
use super::runner::run_lammps_ranks;
use crate::experiments::response::{initial_state, ResponseSpec};
use crate::forcing::RingForcing;
use crate::geometry::Vec2;
use crate::minimise::System;
use crate::observables::ring_response::{measure, StressResponse};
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
) -> super::Deck {
    let relax = RelaxDeck {
        ftol: threshold,
        max_iterations: spec.max_iterations,
        dt: spec.fire.dt,
        ring: Some(RingDeck {
            r_in: spec.r_in,
            f0: spec.f0,
            f2: spec.f2,
            edge: spec.edge,
        }),
    };
    fire_relax(packing, &relax, name, command)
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
    );
    deck.write(dir)?;
    let log = run_lammps_ranks(dir, deck.input(), ranks)?;
    let dump_path = dir.join(final_dump(name));
    let bad = |message: String| IsojamError::BadInput {
        path: dump_path.clone(),
        message,
    };
    let m = minimize_log(&log).ok_or_else(|| bad("no minimisation summary in the log".into()))?;
    let dump = read_dump(&dump_path)?;
    let (cx, cy, cm) = (
        dump.column("x")?,
        dump.column("y")?,
        dump.column("v_member")?,
    );
    if dump.rows.len() != packing.disks.len() {
        return Err(bad(format!(
            "{} atoms, the packing has {}",
            dump.rows.len(),
            packing.disks.len()
        )));
    }
    let pos: Vec<Vec2> = dump.rows.iter().map(|r| Vec2::new(r[cx], r[cy])).collect();
    let ring = RingForcing::new(spec.r_in, spec.f0, spec.f2, spec.edge, &packing.disks.pos)?;
    let applied: Vec<(usize, Vec2)> = dump
        .rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r[cm] > 0.5)
        .map(|(i, _)| (i, ring.force_at(pos[i])))
        .collect();
    let mut fin = System::new(packing.field(), packing.disks.clone());
    fin.disks.pos = pos;
    let contacts = fin.contacts();
    let r = measure(
        &initial_state(packing),
        &fin.disks,
        contacts,
        &applied,
        &spec.shells(packing.arena.r_out()),
    );
    Ok(EngineResponse {
        engine: lammps_version(&log).unwrap_or_else(|| "LAMMPS".into()),
        ranks: m.procs,
        stress: StressResponse::of(&r, applied.len(), spec.r_in),
        kept_fraction: r.kept_fraction,
        iterations: m.iterations,
        max_force: m.final_max_force,
        stopping: m.stopping,
        seconds: m.loop_seconds,
    })
}
