//! FIRE 2.0 (Guénolé et al., Comput. Mater. Sci. 175, 109584 (2020)), the algorithm of LAMMPS
//! `min_style fire` (semi-implicit Euler, half step back on uphill motion, delayed time-step
//! growth, per-step displacement cap `dmax`), driven by forces only.
//!
//! Per iteration, with `P = v·F`:
//! * `P > 0`: mix `v ← (1 − α) v + α |v| F̂` after the velocity update; if more than `n_delay`
//!   steps since the last `P ≤ 0`, `dt ← min(f_inc dt, dt_max)` and `α ← f_α α`;
//! * `P ≤ 0`: `α ← α0`, `dt ← f_dec dt` (not below `dt_min`; both skipped during the first
//!   `n_delay` steps), `x ← x − dt v/2`, `v ← 0`; more than `max_uphill` such steps in a row
//!   end the relaxation as stagnated (LAMMPS `vdfmax`);
//! * `v ← v + dt F/m`, `x ← x + dt v`, with `dt` reduced so that no disk moves more than `dmax`.

use super::convergence::{Algorithm, Criteria, Monitor, Observer, Relaxation, Termination};
use super::system::{ExternalForce, System};
use super::Relaxer;
use crate::geometry::Vec2;
use crate::{IsojamError, Result};
use serde::Serialize;

/// FIRE 2.0 parameters; defaults are LAMMPS's `min_modify` defaults with `dt = 0.1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FireParams {
    /// Initial time step (units of `sqrt(m/k)`); 0.1 as in the paper-engine runs here.
    pub dt: f64,
    /// Maximum time step (LAMMPS `tmax` = 10 × dt).
    pub dt_max: f64,
    /// Minimum time step (LAMMPS `tmin` = 0.02 × dt).
    pub dt_min: f64,
    /// Steps after an uphill step before dt may grow (`delaystep` 20).
    pub n_delay: usize,
    /// Time-step growth factor (`dtgrow` 1.1).
    pub f_inc: f64,
    /// Time-step shrink factor (`dtshrink` 0.5).
    pub f_dec: f64,
    /// Initial mixing parameter (`alpha0` 0.25).
    pub alpha0: f64,
    /// Mixing decay (`alphashrink` 0.99).
    pub f_alpha: f64,
    /// Largest displacement of a disk per step (`dmax` 0.1 D).
    pub dmax: f64,
    /// Consecutive uphill steps before stopping as stagnated (`vdfmax` 2000).
    pub max_uphill: usize,
    /// Half step back on uphill motion (`halfstepback yes`).
    pub half_step_back: bool,
}

impl Default for FireParams {
    fn default() -> Self {
        FireParams::with_dt(0.1)
    }
}

/// FIRE's default cap on its step, `dt_max / dt` (LAMMPS's `min_modify tmax` default).
pub const DEFAULT_TMAX: f64 = 10.0;

impl FireParams {
    /// Default initial step of a law. Hertz: 0.1 (contact stiffness `1.5 sqrt(R δ)` ≈ 0.1–0.3
    /// keeps `dt_max = 1` inside the stability limit). Harmonic: 0.04, since `k = 1` with the
    /// small disks' mass 0.55 puts the limit `2/ω_max` near 0.5, below the Hertz `dt_max`.
    pub fn default_dt(law: crate::contact::Law) -> f64 {
        match law {
            crate::contact::Law::Hertz => 0.1,
            crate::contact::Law::Harmonic => 0.04,
        }
    }

    /// LAMMPS defaults around the law's initial step ([`FireParams::default_dt`]).
    pub fn for_law(law: crate::contact::Law) -> Self {
        FireParams::with_dt(FireParams::default_dt(law))
    }

    /// LAMMPS defaults around an initial step `dt`.
    pub fn with_dt(dt: f64) -> Self {
        FireParams {
            dt,
            dt_max: DEFAULT_TMAX * dt,
            dt_min: 0.02 * dt,
            n_delay: 20,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha0: 0.25,
            f_alpha: 0.99,
            dmax: 0.1,
            max_uphill: 2000,
            half_step_back: true,
        }
    }

    /// Checks every range.
    pub fn validate(&self) -> Result<()> {
        let pos = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(IsojamError::invalid(name, v, "finite and > 0"))
            }
        };
        pos("dt", self.dt)?;
        pos("dt_max", self.dt_max)?;
        pos("dt_min", self.dt_min)?;
        pos("dmax", self.dmax)?;
        if !(self.dt_min <= self.dt && self.dt <= self.dt_max) {
            return Err(IsojamError::invalid(
                "dt",
                self.dt,
                format!(
                    "within [dt_min, dt_max] = [{}, {}]",
                    self.dt_min, self.dt_max
                ),
            ));
        }
        if self.f_inc.is_nan() || self.f_inc <= 1.0 {
            return Err(IsojamError::invalid("f_inc", self.f_inc, "> 1"));
        }
        if !(self.f_dec > 0.0 && self.f_dec < 1.0) {
            return Err(IsojamError::invalid("f_dec", self.f_dec, "in (0, 1)"));
        }
        if !(self.alpha0 > 0.0 && self.alpha0 < 1.0) {
            return Err(IsojamError::invalid("alpha0", self.alpha0, "in (0, 1)"));
        }
        if !(self.f_alpha > 0.0 && self.f_alpha <= 1.0) {
            return Err(IsojamError::invalid("f_alpha", self.f_alpha, "in (0, 1]"));
        }
        Ok(())
    }
}

/// A validated FIRE 2.0 minimiser.
#[derive(Debug, Clone, Copy)]
pub struct Fire {
    params: FireParams,
    criteria: Criteria,
}

impl Fire {
    /// Builds the minimiser, validating parameters and criteria.
    pub fn new(params: FireParams, criteria: Criteria) -> Result<Self> {
        params.validate()?;
        criteria.validate()?;
        Ok(Fire { params, criteria })
    }
}

/// The semi-implicit Euler step of every disk, `v ← v + dt F/m`, then the FIRE mixing
/// `v ← s1 v + s2 F` when `mix = Some((s1, s2))`, then `x ← x + dt v` (one loop per case, so
/// that neither tests `mix` per disk).
fn euler_step(
    pos: &mut [Vec2],
    v: &mut [Vec2],
    forces: &[Vec2],
    inv_mass: &[f64],
    dt: f64,
    mix: Option<(f64, f64)>,
) {
    let disks = pos
        .iter_mut()
        .zip(v.iter_mut())
        .zip(forces.iter().zip(inv_mass));
    match mix {
        Some((s1, s2)) => {
            for ((x, v), (f, im)) in disks {
                *v += f * (dt * im);
                *v = *v * s1 + f * s2;
                *x += *v * dt;
            }
        }
        None => {
            for ((x, v), (f, im)) in disks {
                *v += f * (dt * im);
                *x += *v * dt;
            }
        }
    }
}

impl Relaxer for Fire {
    /// Relaxes `sys` under `external` forces from rest. Always returns the state reached; see
    /// [`Relaxation::termination`] (and [`Relaxation::into_result`]) for how it ended.
    fn relax(
        &self,
        sys: &mut System,
        external: &mut dyn ExternalForce,
        observer: &mut dyn Observer,
    ) -> Relaxation {
        let p = &self.params;
        let n = sys.disks.len();
        let mut v = vec![Vec2::zeros(); n];
        let inv_mass: Vec<f64> = sys.disks.mass.iter().map(|m| 1.0 / m).collect();
        let (mut monitor, mut e) =
            match Monitor::start(Algorithm::Fire, self.criteria, sys, external) {
                Ok(started) => started,
                Err(done) => return done,
            };
        let (mut dt, mut alpha) = (p.dt, p.alpha0);
        let (mut last_uphill, mut uphill_run) = (0usize, 0usize);
        for iter in 1.. {
            // one pass for the power, |v|² and the largest velocity component (the
            // displacement cap of a step that does not start from rest); |F|² is the
            // evaluation's
            let (mut power, mut vv, mut vmax) = (0.0, 0.0, 0.0f64);
            for (v, f) in v.iter().zip(&sys.forces) {
                power += v.dot(f);
                vv += v.norm_squared();
                vmax = vmax.max(v.x.abs().max(v.y.abs()));
            }
            let ff = e.sum_squares;
            let mut mix = None;
            if power > 0.0 {
                uphill_run = 0;
                let s2 = if ff <= 1e-40 {
                    0.0
                } else {
                    alpha * (vv / ff).sqrt()
                };
                mix = Some((1.0 - alpha, s2));
                if iter - last_uphill > p.n_delay {
                    dt = (dt * p.f_inc).min(p.dt_max);
                    alpha *= p.f_alpha;
                }
            } else {
                last_uphill = iter;
                if iter >= p.n_delay {
                    alpha = p.alpha0;
                    if dt * p.f_dec >= p.dt_min {
                        dt *= p.f_dec;
                    }
                }
                uphill_run += 1;
                if uphill_run > p.max_uphill {
                    return monitor.finish(Algorithm::Fire, Termination::Stagnated, iter, &e);
                }
                if p.half_step_back {
                    for (x, v) in sys.disks.pos.iter_mut().zip(&v) {
                        *x -= 0.5 * dt * v;
                    }
                    sys.evaluate(external);
                }
                v.iter_mut().for_each(|v| *v = Vec2::zeros());
                // from rest the step's velocities are dt F/m
                vmax = 0.0;
                for (f, im) in sys.forces.iter().zip(&inv_mass) {
                    let probe = f * (dt * im);
                    vmax = vmax.max(probe.x.abs().max(probe.y.abs()));
                }
            }
            // cap the displacement per step at dmax
            let dtv = if dt * vmax > p.dmax {
                p.dmax / vmax
            } else {
                dt
            };
            euler_step(&mut sys.disks.pos, &mut v, &sys.forces, &inv_mass, dtv, mix);
            e = sys.evaluate(external);
            observer.observe(iter, &e, dtv);
            if let Some(t) = monitor.check_step(iter, &e, external, &sys.disks.pos) {
                return monitor.finish(Algorithm::Fire, t, iter, &e);
            }
        }
        unreachable!("the iteration limit ends the loop")
    }
}
