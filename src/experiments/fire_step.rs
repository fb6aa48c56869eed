//! FIRE's time step against cost and outcome: the same two relaxations of one packing — the
//! packing perturbed by 0.002 D, and the Fig. 3b ring forcing (`r_out/r_in = 8`, `f2 = 1e-4`,
//! unloading off) — relaxed with several initial steps `dt` and caps `dt_max`, each compared
//! with the default `dt = 0.1`, `dt_max = 1` (LAMMPS's `tmax = 10 dt`): iterations, seconds,
//! and whether it ended in the same minimum (P_b and S_b, or the pressure, within 1e-5
//! relative; the largest displacement of a disk from the reference state is reported beside).

use super::response::{respond, ResponseSpec};
use crate::forcing::Ring;
use crate::geometry::Vec2;
use crate::minimise::Relaxer;
use crate::minimise::{Criteria, Fire, FireParams, NoExternal, System, Termination, Tolerance};
use crate::packing::Packing;
use crate::Result;
use serde::{Deserialize, Serialize};

/// The `(dt, dt_max)` settings scanned; the first is the reference (the default).
pub const SETTINGS: [(f64, f64); 9] = [
    (0.1, 1.0),
    (0.2, 1.0),
    (0.5, 1.0),
    (1.0, 1.0),
    (0.1, 0.5),
    (0.1, 1.3),
    (0.2, 2.0),
    (0.5, 5.0),
    (1.0, 10.0),
];

/// Relative agreement of the stresses that counts as the same minimum.
pub const SAME_MINIMUM: f64 = 1e-5;

/// One relaxation of the scan (a row of `fire_step.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FireStepRow {
    /// `perturbed` or `ring`.
    pub case: String,
    pub n: usize,
    pub dt: f64,
    pub dt_max: f64,
    pub termination: Termination,
    pub iterations: usize,
    pub seconds: f64,
    /// `P_b` (ring) or the pressure (perturbed) of the final state.
    pub p: f64,
    /// `S_b` (ring; 0 for the perturbed case).
    pub s: f64,
    /// Largest displacement of a disk from the reference setting's final state (units of D).
    pub max_position_change: f64,
    /// Whether `p` and `s` agree with the reference's within [`SAME_MINIMUM`].
    pub same_minimum: bool,
}

/// The FIRE parameters of `(dt, dt_max)`: LAMMPS's defaults with the cap set apart, and
/// `dt_min` kept at the default's 0.002.
pub fn params(dt: f64, dt_max: f64) -> FireParams {
    FireParams {
        dt_max,
        dt_min: 0.002_f64.min(dt),
        ..FireParams::with_dt(dt)
    }
}

/// Displaces every disk by 0.002 D in a deterministic direction (the benchmarks' start).
pub fn perturbed(packing: &Packing) -> System {
    let mut sys = System::new(packing.field(), packing.disks.clone());
    for (i, x) in sys.disks.pos.iter_mut().enumerate() {
        let a = i as f64 * 2.399963;
        *x += Vec2::new(a.cos(), a.sin()) * 0.002;
    }
    sys
}

fn max_change(a: &[Vec2], b: &[Vec2]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max)
}

/// Runs the scan on `packing` (relative tolerance 1e-9, as the scenes).
pub fn scan(packing: &Packing) -> Result<Vec<FireStepRow>> {
    scan_settings(packing, &SETTINGS)
}

/// The scan over `settings` only, the first the reference of "same minimum" (`&SETTINGS[..1]`:
/// the default's two rows, as `fire_step.csv` holds them first).
pub fn scan_settings(packing: &Packing, settings: &[(f64, f64)]) -> Result<Vec<FireStepRow>> {
    let mut rows = Vec::new();
    let mut reference: [Option<(Vec<Vec2>, f64, f64)>; 2] = [None, None];
    for &(dt, dt_max) in settings {
        let fire = params(dt, dt_max);
        fire.validate()?;
        // the perturbed packing
        let mut sys = perturbed(packing);
        let t0 = std::time::Instant::now();
        let r = Fire::new(
            fire,
            Criteria {
                tolerance: Tolerance::Relative(1e-9),
                ..Criteria::default()
            },
        )?
        .relax(&mut sys, &mut NoExternal, &mut ());
        let seconds = t0.elapsed().as_secs_f64();
        let p = sys.evaluate(&mut NoExternal).summary.pair_virial / (2.0 * sys.field.arena.area());
        rows.push(row(
            "perturbed",
            packing,
            (dt, dt_max),
            r.termination,
            r.iterations,
            seconds,
            (p, 0.0),
            &sys.disks.pos,
            &mut reference[0],
        ));
        // the ring forcing of Fig. 3b
        let mut spec = ResponseSpec::new(
            packing.meta.spec.law,
            Ring::Ratio(8.0).r_in(packing.arena.r_out()),
            0.0,
            1e-4,
        );
        spec.fire = fire;
        spec.unload = false;
        let t0 = std::time::Instant::now();
        let (resp, state) = respond(packing, &spec)?;
        let seconds = t0.elapsed().as_secs_f64();
        rows.push(row(
            "ring",
            packing,
            (dt, dt_max),
            state.relaxation.termination,
            resp.relaxation.iterations,
            seconds,
            (resp.stress.p_b, resp.stress.s_b),
            &state.system.disks.pos,
            &mut reference[1],
        ));
    }
    Ok(rows)
}

#[allow(clippy::too_many_arguments)]
fn row(
    case: &str,
    packing: &Packing,
    (dt, dt_max): (f64, f64),
    termination: Termination,
    iterations: usize,
    seconds: f64,
    (p, s): (f64, f64),
    pos: &[Vec2],
    reference: &mut Option<(Vec<Vec2>, f64, f64)>,
) -> FireStepRow {
    let reference = reference.get_or_insert_with(|| (pos.to_vec(), p, s));
    let close = |a: f64, b: f64| (a - b).abs() <= SAME_MINIMUM * b.abs().max(f64::MIN_POSITIVE);
    FireStepRow {
        case: case.into(),
        n: packing.meta.spec.n,
        dt,
        dt_max,
        termination,
        iterations,
        seconds,
        p,
        s,
        max_position_change: max_change(pos, &reference.0),
        same_minimum: close(p, reference.1) && (s == 0.0 || close(s, reference.2)),
    }
}

/// `fire_step.csv`.
pub fn to_csv(rows: &[FireStepRow]) -> Result<String> {
    crate::io::csv_string(rows)
}

/// Reads `fire_step.csv`.
pub fn from_csv(text: &str, origin: &str) -> Result<Vec<FireStepRow>> {
    crate::io::csv_rows(text, origin)
}

/// The committed scan (`reference/fire_step.csv`).
pub const REFERENCE_CSV: &str = include_str!("../../reference/fire_step.csv");
