//! LAMMPS points of the speed-against-accuracy chart: the Fig. 3b dipolar sweep of a setting
//! relaxed by LAMMPS `min_style fire` on the same packings, with the same forcing, edge rule and
//! force threshold (the setting's relative tolerance resolved against each packing's mean
//! contact force, as isojam resolves it at the start of a relaxation), fitted by the paper's
//! reading as isojam's points are: every relaxation LAMMPS ended on its force tolerance,
//! `P_b − P_l = α S_l²`.
//!
//! Cost: the LAMMPS minimisation-loop seconds (its own `Loop time`, no start-up or file
//! writing) plus the packings' generation seconds, as for isojam's points.

use super::run::{
    packing_dirs, paper_alpha, paper_b, pooled_uncertainty, prepare_packings, response_spec, rings,
    Estimate,
};
use super::scene::Scene;
use super::speed_accuracy::{scene_for, Engine, ExternalEngine, Point, Setting};
use crate::decks::response::lammps_response;
use crate::{IsojamError, Result};
use std::path::Path;

/// LAMMPS on one MPI rank.
#[derive(Debug, Clone, Copy, Default)]
pub struct LammpsEngine;

/// The other engines installed here (LAMMPS when `lmp` is on the path), for
/// [`super::speed_accuracy::run_grid`].
pub fn installed_engines() -> Vec<&'static dyn ExternalEngine> {
    static LAMMPS: LammpsEngine = LammpsEngine;
    if crate::decks::runner::lammps_available() {
        vec![&LAMMPS]
    } else {
        Vec::new()
    }
}

/// The stopping criterion LAMMPS reports when `max|F|` fell below the threshold.
const CONVERGED: &str = "force tolerance";

impl ExternalEngine for LammpsEngine {
    fn engine(&self) -> Engine {
        Engine::Lammps
    }

    fn measure(&self, base: &Scene, setting: &Setting, out: &Path) -> Result<Point> {
        let sc = scene_for(base, setting)?;
        let cache = out.join("packings");
        if let Some((dir, e)) = prepare_packings(std::slice::from_ref(&sc), &cache)?
            .into_iter()
            .next()
        {
            return Err(IsojamError::NotConverged {
                what: format!("packing {}", dir.display()),
                detail: e,
            });
        }
        // (S_l, P_b − P_l, S_b) of the kept relaxations, pooled and packing by packing
        let (mut s_l, mut dp, mut s_b) = (Vec::new(), Vec::new(), Vec::new());
        let (mut alphas, mut bs) = (Vec::new(), Vec::new());
        let mut seconds = 0.0;
        let dirs = packing_dirs(&sc, &cache);
        for dir in &dirs {
            let first = s_l.len();
            let p = crate::packing::read_packing(dir)?;
            seconds += p.meta.cost.seconds;
            let threshold = setting.ftol * p.mean_contact_force();
            let work = out.join("lammps").join(
                dir.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            );
            for (r_in, _) in rings(&sc).into_iter().map(|r| r.on(p.arena.r_out())) {
                for sign in [1.0, -1.0] {
                    for &a in &sc.forcing.dipolar {
                        let spec = response_spec(&sc, p.meta.spec.law, r_in, 0.0, sign * a);
                        let name = format!("ftol{:e}_f2_{:e}", setting.ftol, sign * a);
                        let r = lammps_response(&p, &spec, threshold, 1, &work, &name)?;
                        seconds += r.seconds;
                        let _ = std::fs::remove_file(
                            work.join(crate::decks::lammps::final_dump(&name)),
                        );
                        if r.stopping == CONVERGED {
                            s_l.push(r.stress.s_l);
                            dp.push(r.stress.p_b - r.stress.p_l);
                            s_b.push(r.stress.s_b);
                        }
                    }
                }
            }
            alphas.extend(paper_alpha(&s_l[first..], &dp[first..]));
            bs.extend(paper_b(&s_l[first..], &s_b[first..]));
        }
        // the same uncertainty as isojam's points (the packing scatter included)
        let k = dirs.len();
        let pooled = |fit: Option<Estimate>, each: &[Estimate]| {
            fit.and_then(|a| pooled_uncertainty(a, each, k))
        };
        Ok(Point::fitted(
            *setting,
            pooled(paper_alpha(&s_l, &dp), &alphas),
            pooled(paper_b(&s_l, &s_b), &bs),
            seconds,
        ))
    }
}
