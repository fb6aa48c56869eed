//! isojam against LAMMPS on the same start state, same tolerance, in the same run.

use super::lammps::{fire_relax, RelaxDeck};
use super::parse::{minimize_log, MinimizeLog};
use super::runner::{on_path, run_lammps_ranks};
use crate::geometry::Vec2;
use crate::minimise::{Criteria, Fire, FireParams, NoExternal, System, Tolerance};
use crate::packing::Packing;
use crate::{IsojamError, Result};
use serde::Serialize;
use std::path::Path;

/// One side of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EngineRun {
    pub engine: String,
    pub ranks: usize,
    pub iterations: usize,
    pub seconds: f64,
    pub final_max_force: f64,
    pub stopping: String,
    /// LAMMPS only: seconds spent in fixes (the variable-based wall).
    pub modify_seconds: Option<f64>,
}

/// The comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VersusLammps {
    pub n: usize,
    pub ftol: f64,
    pub perturbation: f64,
    pub runs: Vec<EngineRun>,
    /// LAMMPS serial wall time over isojam's.
    pub speedup_vs_serial: Option<f64>,
    /// The same without LAMMPS's time in fixes (a lower bound on the speed-up: the wall costs
    /// LAMMPS most of its time through atom-style variables).
    pub speedup_vs_serial_without_fixes: Option<f64>,
}

/// Displaces every disk by `amplitude` in a deterministic direction (golden-angle sequence).
pub fn perturbed(p: &Packing, amplitude: f64) -> Packing {
    let mut q = p.clone();
    for (i, x) in q.disks.pos.iter_mut().enumerate() {
        let a = i as f64 * 2.399963229728653;
        *x += Vec2::new(a.cos(), a.sin()) * amplitude;
    }
    q
}

/// Relaxes the perturbed packing with isojam's FIRE and with LAMMPS `min_style fire` on each
/// rank count (ranks > 1 need `mpirun`), to `max|F| < ftol`, writing LAMMPS decks under `dir`.
pub fn versus_lammps(
    p: &Packing,
    amplitude: f64,
    ftol: f64,
    ranks: &[usize],
    dir: &Path,
) -> Result<VersusLammps> {
    let start = perturbed(p, amplitude);
    let fire = Fire::new(
        FireParams::with_dt(FireParams::default_dt(p.meta.law)),
        Criteria {
            tolerance: Tolerance::Absolute(ftol),
            ..Criteria::default()
        },
    )?;
    let mut sys = System::new(p.field(), start.disks.clone());
    let t0 = std::time::Instant::now();
    let r = fire.relax(&mut sys, &mut NoExternal, &mut ());
    let seconds = t0.elapsed().as_secs_f64();
    let mut runs = vec![EngineRun {
        engine: format!("isojam {}", crate::VERSION),
        ranks: 1,
        iterations: r.iterations,
        seconds,
        final_max_force: r.max_force,
        stopping: r.termination.name().into(),
        modify_seconds: None,
    }];
    let relax = RelaxDeck {
        ftol,
        max_iterations: 1_000_000,
        dt: FireParams::default_dt(p.meta.law),
        ring: None,
    };
    let deck = fire_relax(&start, &relax, "relax", "isojam bench --vs lammps");
    deck.write(dir)?;
    for &k in ranks {
        if k > 1 && !on_path("mpirun") {
            continue;
        }
        let log = run_lammps_ranks(dir, deck.input(), k)?;
        let m: MinimizeLog = minimize_log(&log).ok_or_else(|| IsojamError::BadInput {
            path: dir.join("log.lammps"),
            message: "no minimisation summary in the LAMMPS log".into(),
        })?;
        runs.push(EngineRun {
            engine: super::parse::lammps_version(&log).unwrap_or_else(|| "LAMMPS".into()),
            ranks: m.procs,
            iterations: m.iterations,
            seconds: m.loop_seconds,
            final_max_force: m.final_max_force,
            stopping: m.stopping,
            modify_seconds: m.modify_seconds,
        });
    }
    let speedup_vs_serial = runs
        .iter()
        .skip(1)
        .find(|r| r.ranks == 1)
        .map(|l| l.seconds / runs[0].seconds);
    let speedup_vs_serial_without_fixes = runs
        .iter()
        .skip(1)
        .find(|r| r.ranks == 1)
        .and_then(|l| l.modify_seconds.map(|m| (l.seconds - m) / runs[0].seconds));
    Ok(VersusLammps {
        speedup_vs_serial_without_fixes,
        n: p.disks.len(),
        ftol,
        perturbation: amplitude,
        runs,
        speedup_vs_serial,
    })
}
