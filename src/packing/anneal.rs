//! The paper's protocol (Appendix A, after Schreck et al., PRE 2011): grow the disks beyond
//! the target and let the packing relax by thermal annealing, then find the annealed
//! packing's own jamming point again.
//!
//! One cycle: compress to `φ_J + overcompression·Δφ`, relax; hold at temperature
//! `T = temperature_fraction × (mean energy per contact)` with Langevin dynamics, cool linearly
//! to zero, relax with FIRE; search φ_J of the annealed state by decompression bisection.
//! φ_J before a cycle only sets how far that cycle over-compresses, so every search but the
//! last is coarse ([`AnnealParams::coarse`]): the bisection's slowest probes are those next
//! to φ_J (at N = 1700 a probe within 1e-4 of φ_J took up to 2.7e5 FIRE iterations, against
//! ~1e4 for one 1e-3 away).

use super::jamming::{
    find_jamming_point, packing_fraction, set_packing_fraction, JammingPoint, JammingSearch,
};
use crate::minimise::Relaxer;
use crate::minimise::{
    Criteria, DampedParams, Fire, FireParams, Langevin, LangevinParams, NoExternal, Observer,
    System, Tolerance,
};
use crate::{IsojamError, Result};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Parameters of the annealing protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AnnealParams {
    /// Number of compress–heat–cool–relax cycles (3–5 made packings more stable here).
    pub cycles: usize,
    /// Over-compression above φ_J in units of the target Δφ (2: "twice the target").
    pub overcompression: f64,
    /// Temperature in units of the mean elastic energy per contact (0.2–0.5 tried here).
    pub temperature_fraction: f64,
    /// Langevin steps at constant temperature.
    pub hold_steps: usize,
    /// Langevin steps of linear cooling.
    pub cool_steps: usize,
    /// Largest area fraction a cycle compresses to: at Δφ = 0.1 twice the target would ask
    /// for φ ≈ 1.04, so the over-compression is capped here (the cap only binds for
    /// Δφ ≳ 0.05).
    pub max_phi: f64,
    /// Langevin time step and drag.
    pub dynamics: DampedParams,
}

impl Default for AnnealParams {
    fn default() -> Self {
        AnnealParams {
            cycles: 3,
            overcompression: 2.0,
            temperature_fraction: 0.3,
            hold_steps: 2000,
            cool_steps: 4000,
            max_phi: 0.95,
            dynamics: DampedParams {
                dt: 0.1,
                gamma: 0.05,
            },
        }
    }
}

impl AnnealParams {
    /// The search used before the last cycle: bracket width `overcompression·Δφ/20`, which
    /// sets the over-compression to within 5 % (never finer than `search`).
    pub fn coarse(&self, search: &JammingSearch, dphi: f64) -> JammingSearch {
        JammingSearch {
            resolution: (self.overcompression * dphi / 20.0).max(search.resolution),
            ..*search
        }
    }

    /// Holds `sys` at `temperature_fraction` × its mean elastic energy per contact with
    /// Langevin dynamics for `hold_steps`, then cools it linearly to zero over `cool_steps`:
    /// the heating of one cycle, shared by both protocols.
    pub fn heat_and_cool(&self, sys: &mut System, rng: &mut ChaCha8Rng) -> Result<()> {
        let langevin = Langevin::new(LangevinParams {
            dynamics: self.dynamics,
            hold_steps: self.hold_steps,
            cool_steps: self.cool_steps,
        })?;
        let e = sys.evaluate(&mut NoExternal);
        let per_contact =
            e.summary.energy / (e.summary.n_contacts + e.summary.n_wall).max(1) as f64;
        langevin.anneal(
            sys,
            &mut NoExternal,
            self.temperature_fraction * per_contact,
            rng,
        );
        Ok(())
    }

    /// Checks ranges.
    pub fn validate(&self) -> Result<()> {
        if self.cycles == 0 {
            return Err(IsojamError::invalid("anneal.cycles", 0, ">= 1"));
        }
        if !(self.overcompression >= 1.0 && self.overcompression.is_finite()) {
            return Err(IsojamError::invalid(
                "anneal.overcompression",
                self.overcompression,
                ">= 1",
            ));
        }
        if !(self.temperature_fraction > 0.0 && self.temperature_fraction.is_finite()) {
            return Err(IsojamError::invalid(
                "anneal.temperature_fraction",
                self.temperature_fraction,
                "> 0",
            ));
        }
        if !(self.max_phi > 0.0 && self.max_phi < 1.0) {
            return Err(IsojamError::invalid(
                "anneal.max_phi",
                self.max_phi,
                "in (0, 1)",
            ));
        }
        if self.cool_steps == 0 {
            return Err(IsojamError::invalid("anneal.cool_steps", 0, ">= 1"));
        }
        self.dynamics.validate()
    }
}

/// Runs the annealing cycles from a state at its jamming point `jp`; returns the jamming point
/// of the annealed packing (the state is left there).
#[allow(clippy::too_many_arguments)]
pub fn anneal(
    sys: &mut System,
    mut jp: JammingPoint,
    dphi: f64,
    params: &AnnealParams,
    fire: FireParams,
    search: &JammingSearch,
    rng: &mut ChaCha8Rng,
    observer: &mut dyn Observer,
) -> Result<JammingPoint> {
    params.validate()?;
    let relax = Fire::new(
        fire,
        Criteria {
            tolerance: Tolerance::Relative(search.probe_tolerance),
            max_iterations: search.max_iterations,
            ..Criteria::default()
        },
    )?;
    for cycle in 0..params.cycles {
        set_packing_fraction(
            sys,
            (jp.phi_j + params.overcompression * dphi).min(params.max_phi),
        )?;
        relax.relax(sys, &mut NoExternal, observer).into_result()?;
        params.heat_and_cool(sys, rng)?;
        relax.relax(sys, &mut NoExternal, observer).into_result()?;
        let last = cycle + 1 == params.cycles;
        let restart = JammingSearch {
            phi_start: packing_fraction(sys),
            step: params.overcompression * dphi / 2.0,
            ..if last {
                *search
            } else {
                params.coarse(search, dphi)
            }
        };
        let found = find_jamming_point(sys, fire, &restart, observer)?;
        jp = JammingPoint {
            probes: jp.probes + found.probes,
            iterations: jp.iterations + found.iterations,
            ..found
        };
    }
    Ok(jp)
}
