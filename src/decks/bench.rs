//! isojam against LAMMPS (FIRE) and LIGGGHTS (damped dynamics) on the same start state, same
//! tolerance, in the same run.

use super::lammps::{final_dump, fire_relax, RelaxDeck};
use super::liggghts::{damped_relax, DampedDeck};
use super::parse::{loop_time, minimize_log, read_dump, MinimizeLog};
use super::runner::{mpirun_available, run_lammps_ranks, run_liggghts};
use crate::forcing::Ring;
use crate::forcing::{RelaxationRecord, ResponseSpec};
use crate::geometry::Vec2;
use crate::minimise::Relaxer;
use crate::minimise::{
    Criteria, DampedDynamics, DampedParams, Fire, FireParams, NoExternal, Relaxation, System,
    Tolerance,
};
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
    /// `seconds / (iterations × N)` in nanoseconds.
    pub ns_per_disk_step: f64,
}

impl EngineRun {
    fn per_disk_step(mut self, n: usize) -> Self {
        self.ns_per_disk_step = 1e9 * self.seconds / (self.iterations.max(1) * n) as f64;
        self
    }
}

/// The comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VersusLammps {
    pub n: usize,
    pub ftol: f64,
    pub perturbation: f64,
    pub runs: Vec<EngineRun>,
    /// The ring-forced relaxation of the README's table (r_out/r_in = 2, f2 = 1e-5, max|F| <
    /// 1e-9 × the mean contact force, dynamic-then-frozen edge, no unloading), isojam first.
    pub ring: Vec<EngineRun>,
    /// LAMMPS serial wall time over isojam's.
    pub speedup_vs_serial: Option<f64>,
    /// The same without LAMMPS's time in fixes (a lower bound on the speed-up: the wall costs
    /// LAMMPS most of its time through atom-style variables).
    pub speedup_vs_serial_without_fixes: Option<f64>,
}

/// Criteria stopping at `max|F| < ftol`.
fn absolute(ftol: f64) -> Criteria {
    Criteria {
        tolerance: Tolerance::Absolute(ftol),
        ..Criteria::default()
    }
}

/// Runs isojam's `relax` on the start state, timed; returns the run and the final positions.
fn timed(start: &Packing, relax: impl FnOnce(&mut System) -> Relaxation) -> (EngineRun, Vec<Vec2>) {
    let mut sys = System::new(start.field(), start.disks.clone());
    let t0 = std::time::Instant::now();
    let r = relax(&mut sys);
    let seconds = t0.elapsed().as_secs_f64();
    let run = EngineRun {
        engine: format!("isojam {} ({})", crate::VERSION, r.method),
        ranks: 1,
        iterations: r.iterations,
        seconds,
        final_max_force: r.max_force,
        stopping: r.termination.name().into(),
        modify_seconds: None,
        ns_per_disk_step: 0.0,
    }
    .per_disk_step(start.disks.len());
    (run, sys.disks.pos)
}

/// isojam's damped dynamics against LIGGGHTS's on the same start state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VersusLiggghts {
    pub n: usize,
    pub ftol: f64,
    pub perturbation: f64,
    pub params: DampedParams,
    /// isojam first, then LIGGGHTS (its final max|F| evaluated by isojam at its positions).
    pub runs: Vec<EngineRun>,
    /// Largest distance between the two engines' final positions of a disk.
    pub max_position_difference: f64,
    /// LIGGGHTS wall time over isojam's.
    pub speedup: f64,
}

/// Relaxes the perturbed packing by damped dynamics with isojam to `max|F| < ftol`, then runs
/// LIGGGHTS for the same number of steps (it has no force-based stop) from the same start
/// state, and compares times, final forces and final positions.
pub fn versus_liggghts(
    p: &Packing,
    amplitude: f64,
    ftol: f64,
    params: DampedParams,
    dir: &Path,
) -> Result<VersusLiggghts> {
    let start = perturbed(p, amplitude);
    let damped = DampedDynamics::new(params, absolute(ftol))?;
    let (isojam, ours) = timed(&start, |sys| damped.relax(sys, &mut NoExternal, &mut ()));
    let relax = DampedDeck {
        params,
        steps: isojam.iterations,
        ring: None,
    };
    let deck = damped_relax(&start, &relax, "damped", "isojam bench --vs liggghts")?;
    deck.write(dir)?;
    let log = run_liggghts(dir, deck.input())?;
    let bad = |message: String| IsojamError::BadInput {
        path: dir.join("log.liggghts"),
        message,
    };
    let (seconds, steps) = loop_time(&log).ok_or_else(|| bad("no `Loop time` line".into()))?;
    let dump = read_dump(&dir.join(final_dump("damped")))?;
    let (cx, cy) = (dump.column("x")?, dump.column("y")?);
    if dump.rows.len() != ours.len() {
        return Err(bad(format!("{} atoms in the final dump", dump.rows.len())));
    }
    let theirs: Vec<Vec2> = dump.rows.iter().map(|r| Vec2::new(r[cx], r[cy])).collect();
    let max_position_difference = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    let mut sys = System::new(start.field(), start.disks.clone());
    sys.disks.pos = theirs;
    let e = sys.evaluate(&mut NoExternal);
    let speedup = seconds / isojam.seconds;
    let liggghts = EngineRun {
        engine: log
            .lines()
            .find(|l| l.starts_with("LIGGGHTS"))
            .unwrap_or("LIGGGHTS")
            .trim()
            .to_string(),
        ranks: 1,
        iterations: steps,
        seconds,
        final_max_force: e.max_force,
        stopping: "step count".into(),
        modify_seconds: None,
        ns_per_disk_step: 0.0,
    }
    .per_disk_step(p.disks.len());
    Ok(VersusLiggghts {
        n: p.disks.len(),
        ftol,
        perturbation: amplitude,
        params,
        runs: vec![isojam, liggghts],
        max_position_difference,
        speedup,
    })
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

/// isojam's relaxation of a ring response (`isojam::experiments::response::respond`), which
/// the ring comparison times; the caller passes it in, as decks sit below experiments.
pub type RingRelaxation<'a> = &'a dyn Fn(&Packing, &ResponseSpec) -> Result<RelaxationRecord>;

/// Relaxes the perturbed packing with isojam's FIRE and with LAMMPS `min_style fire` on each
/// rank count (ranks > 1 need `mpirun`), to `max|F| < ftol`, writing LAMMPS decks under `dir`;
/// then the ring response of [`VersusLammps::ring`], by `isojam_ring` and by LAMMPS.
pub fn versus_lammps(
    p: &Packing,
    amplitude: f64,
    ftol: f64,
    ranks: &[usize],
    dir: &Path,
    isojam_ring: RingRelaxation,
) -> Result<VersusLammps> {
    let start = perturbed(p, amplitude);
    let fire = Fire::new(FireParams::for_law(p.meta.spec.law), absolute(ftol))?;
    let (isojam, _) = timed(&start, |sys| fire.relax(sys, &mut NoExternal, &mut ()));
    let mut runs = vec![isojam];
    let relax = RelaxDeck {
        ftol,
        max_iterations: 1_000_000,
        dt: FireParams::default_dt(p.meta.spec.law),
        ring: None,
    };
    let deck = fire_relax(&start, &relax, "relax", "isojam bench --vs lammps");
    deck.write(dir)?;
    for &k in ranks {
        if k > 1 && !mpirun_available() {
            continue;
        }
        let log = run_lammps_ranks(dir, deck.input(), k)?;
        let m: MinimizeLog = minimize_log(&log).ok_or_else(|| IsojamError::BadInput {
            path: dir.join("log.lammps"),
            message: "no minimisation summary in the LAMMPS log".into(),
        })?;
        runs.push(
            EngineRun {
                engine: super::parse::lammps_version(&log).unwrap_or_else(|| "LAMMPS".into()),
                ranks: m.procs,
                iterations: m.iterations,
                seconds: m.loop_seconds,
                final_max_force: m.final_max_force,
                stopping: m.stopping,
                modify_seconds: m.modify_seconds,
                ns_per_disk_step: 0.0,
            }
            .per_disk_step(p.disks.len()),
        );
    }
    let ring = ring_runs(p, ranks, &dir.join("ring"), isojam_ring)?;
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
        ring,
        speedup_vs_serial,
    })
}

/// The ring relaxation of [`VersusLammps::ring`] by isojam (`isojam_ring`) and LAMMPS on each
/// rank count, from the packing as given.
fn ring_runs(
    p: &Packing,
    ranks: &[usize],
    dir: &Path,
    isojam_ring: RingRelaxation,
) -> Result<Vec<EngineRun>> {
    let mut spec = ResponseSpec::new(
        p.meta.spec.law,
        Ring::Ratio(2.0).r_in(p.arena.r_out()),
        0.0,
        1e-5,
    );
    spec.unload = false;
    let threshold = 1e-9 * p.mean_contact_force();
    let t0 = std::time::Instant::now();
    let r = isojam_ring(p, &spec)?;
    let mut out = vec![EngineRun {
        engine: format!("isojam {} (fire, ring)", crate::VERSION),
        ranks: 1,
        iterations: r.iterations,
        seconds: t0.elapsed().as_secs_f64(),
        final_max_force: r.max_force,
        stopping: r.termination.name().into(),
        modify_seconds: None,
        ns_per_disk_step: 0.0,
    }
    .per_disk_step(p.disks.len())];
    for &k in ranks {
        if k > 1 && !mpirun_available() {
            continue;
        }
        let l = super::response::lammps_response(p, &spec, threshold, k, dir, "ring")?;
        out.push(
            EngineRun {
                engine: format!("{} (ring)", l.engine),
                ranks: l.ranks,
                iterations: l.iterations,
                seconds: l.seconds,
                final_max_force: l.max_force,
                stopping: l.stopping,
                modify_seconds: None,
                ns_per_disk_step: 0.0,
            }
            .per_disk_step(p.disks.len()),
        );
    }
    Ok(out)
}
