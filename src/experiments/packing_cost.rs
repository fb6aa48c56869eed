//! What a packing costs: the paper's protocol (pressure-targeted, annealed, [`crate::packing`])
//! timed over N and Δφ, one seed each, on one core; and how the annealing schedule changes what
//! matters downstream (energy per disk, the share of ring relaxations that pass the elastic
//! rule, the scatter of α between packings).

use super::run::{run_scene, SceneResult};
use super::scene::{AnnealTable, Scene};
use crate::contact::Law;
use crate::packing::anneal::AnnealParams;
use crate::packing::dphi::pressure_for;
use crate::packing::{generate, PackingSpec, Protocol, Target};
use crate::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One timed generation (a row of `packing_cost.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CostRow {
    pub n: usize,
    /// The paper's Δφ the target pressure comes from.
    pub dphi: f64,
    pub pressure: f64,
    pub seconds: f64,
    /// FIRE iterations (Langevin steps apart).
    pub iterations: usize,
    pub langevin_steps: usize,
    pub energy_per_disk: f64,
}

/// `(N, Δφ)` of the cost scan: N from 700 to 13000 at the paper's Δφ = 0.03, and Δφ from 0.006
/// to 0.1 at N = 6700.
pub const COST_POINTS: [(usize, f64); 8] = [
    (700, 0.03),
    (1700, 0.03),
    (3400, 0.03),
    (6700, 0.03),
    (13000, 0.03),
    (6700, 0.006),
    (6700, 0.01),
    (6700, 0.1),
];

/// Times one annealed packing at each point of `points` (seed 1, sequentially: one core).
pub fn cost_scan(points: &[(usize, f64)]) -> Result<Vec<CostRow>> {
    points
        .iter()
        .map(|&(n, dphi)| {
            let p = pressure_for(Law::Hertz, dphi)?;
            let mut spec = PackingSpec::new(n, Law::Hertz, Target::Pressure(p));
            spec.protocol = Protocol::Anneal;
            let t0 = std::time::Instant::now();
            let packing = generate(&spec, &mut ())?;
            Ok(CostRow {
                n,
                dphi,
                pressure: packing.meta.state.pressure,
                seconds: t0.elapsed().as_secs_f64(),
                iterations: packing.meta.cost.iterations,
                langevin_steps: packing.meta.cost.langevin_steps.unwrap_or(0),
                energy_per_disk: packing.meta.state.energy / n as f64,
            })
        })
        .collect()
}

/// The least-squares slope of ln(seconds) against ln N at Δφ = 0.03.
pub fn n_slope(rows: &[CostRow]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.dphi == 0.03)
        .map(|r| ((r.n as f64).ln(), r.seconds.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    Some(sxy / sxx)
}

/// One annealing schedule measured downstream (a row of `anneal_schedule.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScheduleRow {
    pub cycles: usize,
    pub hold_steps: usize,
    pub cool_steps: usize,
    /// Mean generation seconds per packing.
    pub seconds: f64,
    pub energy_per_disk: f64,
    /// Share of the converged relaxations that pass the elastic rule.
    pub elastic_fraction: f64,
    /// α of the paper's reading and its uncertainty (packing scatter included).
    pub alpha: Option<f64>,
    pub alpha_stderr: Option<f64>,
}

/// The schedules compared: none (a quench), 1, 3 (the default) and 5 cycles, and the default
/// number of cycles with holds and coolings half and twice as long.
pub fn schedules() -> Vec<(usize, usize, usize)> {
    let d = AnnealParams::default();
    vec![
        (0, 0, 0),
        (1, d.hold_steps, d.cool_steps),
        (d.cycles, d.hold_steps / 2, d.cool_steps / 2),
        (d.cycles, d.hold_steps, d.cool_steps),
        (d.cycles, 2 * d.hold_steps, 2 * d.cool_steps),
        (5, d.hold_steps, d.cool_steps),
    ]
}

/// Runs the quick Fig. 3b scene (N = 1700, three packings) on packings made by each schedule.
pub fn schedule_scan(out: &Path) -> Result<Vec<ScheduleRow>> {
    schedules()
        .into_iter()
        .map(|schedule| schedule_row(schedule, out))
        .collect()
}

/// One row of [`schedule_scan`]: the quick Fig. 3b scene (isotropic sweep and second shell
/// off) on packings annealed by `(cycles, hold_steps, cool_steps)` (0 cycles: quenched),
/// cached under `out/cycles<c>_hold<h>_cool<k>/`.
pub fn schedule_row(
    (cycles, hold, cool): (usize, usize, usize),
    out: &Path,
) -> Result<ScheduleRow> {
    let mut sc = Scene::load("fig3b")?.variant(true);
    // the schedules are compared on one relaxation path each, as reference/ records them
    sc.forcing.path_freezes.clear();
    sc.forcing.isotropic.clear();
    sc.ring.r_res_over_r_in = None;
    if cycles == 0 {
        sc.packing.protocol = Protocol::Quench;
    } else {
        sc.packing.anneal = Some(AnnealTable {
            cycles,
            hold_steps: hold,
            cool_steps: cool,
        });
    }
    let dir = out.join(format!("cycles{cycles}_hold{hold}_cool{cool}"));
    let r: SceneResult = run_scene(&sc, false, &dir, &|_, _| {})?;
    let converged = r.rows.iter().filter(|r| r.converged).count();
    let elastic = r.rows.iter().filter(|r| r.elastic).count();
    let metas: Vec<_> = std::fs::read_dir(dir.join("packings"))
        .map_err(|source| crate::IsojamError::Io {
            path: dir.clone(),
            source,
        })?
        .filter_map(|e| crate::packing::read_packing(&e.ok()?.path()).ok())
        .map(|p| p.meta)
        .collect();
    let k = metas.len().max(1) as f64;
    let alpha = r.fits.first().and_then(|f| f.paper.coefficients.alpha);
    Ok(ScheduleRow {
        cycles,
        hold_steps: hold,
        cool_steps: cool,
        seconds: metas.iter().map(|m| m.cost.seconds).sum::<f64>() / k,
        energy_per_disk: metas
            .iter()
            .map(|m| m.state.energy / m.spec.n as f64)
            .sum::<f64>()
            / k,
        elastic_fraction: elastic as f64 / converged.max(1) as f64,
        alpha: alpha.map(|a| a.value),
        alpha_stderr: alpha.map(|a| a.stderr),
    })
}

/// The committed cost scan (`reference/packing_cost.csv`, `isojam pack-cost`).
pub const COST_CSV: &str = include_str!("../../reference/packing_cost.csv");

/// The committed schedule comparison (`reference/anneal_schedule.csv`,
/// `isojam anneal-schedule`).
pub const SCHEDULE_CSV: &str = include_str!("../../reference/anneal_schedule.csv");
