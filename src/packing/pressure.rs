//! Pressure-targeted generation, the paper's protocol (Appendix A): grow the packing from a
//! random state to the target initial pressure `P_init`, anneal it at that pressure, relax, and
//! read Δφ from `P_init` afterwards. No jamming-point search: the paper never needs φ_J.
//!
//! The area fraction that gives a pressure is found by a secant on `y = P^{1/a}` against φ
//! (`a` the force exponent: 3/2 Hertz, 1 harmonic). Near jamming `P ∝ (φ − φ_J)^a`, so `y` is
//! linear in φ and the secant converges in two or three steps; the model's slope `c` and
//! intercept (an estimate of φ_J, never recorded as one) come from the last two jammed
//! states. Intermediate states are relaxed to the loose probe tolerance of the jamming search
//! (1e-4 of the mean contact force: the pressure is then within ~1e-6 of its relaxed value),
//! only the last one to the packing's tolerance.
//!
//! One annealing cycle ([`AnnealParams`]): over-compress to `φ_J + overcompression · Δφ` of
//! the current model (Δφ doubled by default, so `P ≈ 2^a P_init`), relax, hold at
//! `T = temperature_fraction × (mean energy per contact)` with Langevin dynamics, cool
//! linearly to zero, relax, and come back to `P_init` by the secant.

use super::anneal::AnnealParams;
use super::jamming::{packing_fraction, set_packing_fraction};
use crate::minimise::Relaxer;
use crate::minimise::{
    Criteria, Fire, FireParams, NoExternal, Observer, Relaxation, System, Termination, Tolerance,
};
use crate::{IsojamError, Result};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// The largest area fraction the secant tries (set_packing_fraction needs φ < 1).
const MAX_PHI: f64 = 0.999;

/// Settings of the pressure search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PressureSearch {
    /// First area fraction: random disks are placed there, relaxed, and the packing grows
    /// (or shrinks) from it. 0.86 lies above φ_J ≈ 0.83–0.84 of bidisperse disks in an arena.
    pub phi_start: f64,
    /// Relative tolerance on the final pressure, `|P/P_init − 1|` (1e-3, the issue's).
    pub relative_tolerance: f64,
    /// Force tolerance of intermediate states, relative to the mean contact force.
    pub probe_tolerance: f64,
    /// Energy per disk below which a state is unjammed (O'Hern et al. use 1e-16).
    pub energy_floor: f64,
    /// Step in φ while no jammed state is known, or from the first jammed one.
    pub step: f64,
    /// Secant steps allowed per approach to the target.
    pub max_steps: usize,
    /// Iteration limit of one relaxation.
    pub max_iterations: usize,
}

impl Default for PressureSearch {
    fn default() -> Self {
        PressureSearch {
            phi_start: 0.86,
            relative_tolerance: 1e-3,
            probe_tolerance: 1e-4,
            energy_floor: 1e-16,
            step: 0.005,
            max_steps: 40,
            max_iterations: 2_000_000,
        }
    }
}

impl PressureSearch {
    /// Checks ranges (names the field).
    pub fn validate(&self) -> Result<()> {
        if !(self.phi_start > 0.0 && self.phi_start < 1.0) {
            return Err(IsojamError::invalid(
                "pressure_search.phi_start",
                self.phi_start,
                "in (0, 1)",
            ));
        }
        for (name, v) in [
            (
                "pressure_search.relative_tolerance",
                self.relative_tolerance,
            ),
            ("probe_ftol", self.probe_tolerance),
            ("pressure_search.energy_floor", self.energy_floor),
            ("pressure_search.step", self.step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(IsojamError::invalid(name, v, "finite and > 0"));
            }
        }
        if self.max_steps == 0 || self.max_iterations == 0 {
            return Err(IsojamError::invalid(
                "pressure_search.max_steps",
                self.max_steps.min(self.max_iterations),
                ">= 1",
            ));
        }
        Ok(())
    }
}

/// The linear model `y = P^{1/a} = c (φ − φ_0)` of the secant.
#[derive(Debug, Clone, Copy)]
struct Model {
    exponent: f64,
    /// The last two jammed states `(φ, y)`, newest last.
    last: [Option<(f64, f64)>; 2],
    /// The highest unjammed φ seen since the last reset.
    unjammed: Option<f64>,
    /// Slope `dy/dφ`, kept across resets (the packing changes, the stiffness hardly).
    slope: Option<f64>,
}

impl Model {
    fn new(exponent: f64) -> Self {
        Model {
            exponent,
            last: [None, None],
            unjammed: None,
            slope: None,
        }
    }

    fn y(&self, p: f64) -> f64 {
        p.max(0.0).powf(1.0 / self.exponent)
    }

    /// Forgets the states (the packing changed), keeps the slope.
    fn reset(&mut self) {
        self.last = [None, None];
        self.unjammed = None;
    }

    fn add(&mut self, phi: f64, p: Option<f64>) {
        match p {
            Some(p) if p > 0.0 => {
                let y = self.y(p);
                self.last = [self.last[1], Some((phi, y))];
                if let [Some((p1, y1)), Some((p2, y2))] = self.last {
                    if (p2 - p1).abs() > 1e-12 && (y2 - y1) / (p2 - p1) > 0.0 {
                        self.slope = Some((y2 - y1) / (p2 - p1));
                    }
                }
            }
            _ => self.unjammed = Some(self.unjammed.map_or(phi, |u: f64| u.max(phi))),
        }
    }

    /// The next area fraction to try for pressure `p`, never at or below an unjammed φ.
    fn next(&self, p: f64, step: f64, max_phi: f64) -> f64 {
        let target = self.y(p);
        let phi = match (self.last[1], self.slope) {
            (Some((phi, y)), Some(c)) => phi + (target - y) / c,
            (Some((phi, y)), None) => phi + if y < target { step } else { -step },
            (None, _) => self.unjammed.map_or(0.0, |u| u) + step,
        };
        let floor = self
            .unjammed
            .map_or(0.0, |u| u + 0.25 * step.min(phi - u).max(0.0));
        let upper = self.last[1].map_or(max_phi, |(f, _)| (f + 4.0 * step).min(max_phi));
        phi.max(floor).min(upper)
    }

    /// The area fraction at which `y` would be `factor` times its value at pressure `p`
    /// (the model's Δφ scaled by `factor`), capped at `max_phi`.
    fn scaled(&self, p: f64, factor: f64, max_phi: f64) -> Option<f64> {
        let ((phi, y), c) = (self.last[1]?, self.slope?);
        let phi0 = phi - y / c;
        Some((phi0 + factor * self.y(p) / c).min(max_phi))
    }
}

/// The disk–disk virial pressure of the state of `sys` (Eq. in [`crate::observables`]).
fn pressure_of(sys: &mut System) -> f64 {
    let e = sys.evaluate(&mut NoExternal);
    e.summary.pair_virial / (2.0 * sys.field.arena.area())
}

/// FIRE relaxations of the protocol, with their iteration count.
struct Relaxers {
    probe: Fire,
    tight: Fire,
    iterations: usize,
}

impl Relaxers {
    fn new(fire: FireParams, tight: Tolerance, search: &PressureSearch) -> Result<Self> {
        let criteria = |tolerance| Criteria {
            tolerance,
            max_iterations: search.max_iterations,
            energy_floor: Some(search.energy_floor),
            ..Criteria::default()
        };
        Ok(Relaxers {
            probe: Fire::new(fire, criteria(Tolerance::Relative(search.probe_tolerance)))?,
            tight: Fire::new(fire, criteria(tight))?,
            iterations: 0,
        })
    }

    /// Relaxes `sys` (tightly or to the probe tolerance); the pressure, `None` when it unjammed.
    fn relax(
        &mut self,
        sys: &mut System,
        tight: bool,
        observer: &mut dyn Observer,
    ) -> Result<(Relaxation, Option<f64>)> {
        let fire = if tight { &self.tight } else { &self.probe };
        let r = fire.relax(sys, &mut NoExternal, observer);
        self.iterations += r.iterations;
        match r.termination {
            Termination::Converged => {
                let p = pressure_of(sys);
                Ok((r, Some(p)))
            }
            Termination::EnergyFloor => Ok((r, None)),
            _ => r.into_result().map(|r| (r, None)),
        }
    }
}

/// The secant search towards one target pressure.
struct Seeker {
    p_target: f64,
    model: Model,
    relaxers: Relaxers,
    search: PressureSearch,
    max_phi: f64,
}

impl Seeker {
    /// Moves `sys` to the target pressure within the search's tolerance; returns the last
    /// relaxation and its pressure.
    fn seek(
        &mut self,
        sys: &mut System,
        tight: bool,
        observer: &mut dyn Observer,
    ) -> Result<(Relaxation, f64)> {
        let mut last = None;
        for _ in 0..self.search.max_steps {
            let phi = packing_fraction(sys);
            let (r, p) = self.relaxers.relax(sys, tight, observer)?;
            self.model.add(phi, p);
            if let Some(p) = p {
                last = Some(p);
                if (p / self.p_target - 1.0).abs() < self.search.relative_tolerance {
                    return Ok((r, p));
                }
            }
            let next = self
                .model
                .next(self.p_target, self.search.step, self.max_phi);
            // the disks already cover the arena and the pressure is still short of the target
            let at_cap = phi >= self.max_phi - 1e-9 && next >= self.max_phi - 1e-9;
            if let Some(p) = last.filter(|&p| p < self.p_target && at_cap) {
                return Err(IsojamError::invalid(
                    "pressure",
                    self.p_target,
                    format!(
                        "at most the pressure {p:.3e} reached at packing fraction {} (disk area / arena area; a higher pressure needs more disk area than the arena holds)",
                        self.max_phi
                    ),
                ));
            }
            if !(next > 0.0 && next < 1.0) || (next - phi).abs() < 1e-15 {
                break;
            }
            set_packing_fraction(sys, next)?;
        }
        Err(IsojamError::NotConverged {
            what: "pressure target".into(),
            detail: format!(
                "reached P = {} for target {:e} after {} steps",
                last.map_or("0 (unjammed)".into(), |p| format!("{p:e}")),
                self.p_target,
                self.search.max_steps
            ),
        })
    }
}

/// What the pressure protocol did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureRun {
    /// The final (tight) relaxation.
    pub relaxation: Relaxation,
    /// Its pressure.
    pub pressure: f64,
    /// FIRE iterations over the whole protocol (Langevin steps not included).
    pub iterations: usize,
    /// Langevin steps.
    pub langevin_steps: usize,
}

/// The whole protocol: force law exponent, relaxation settings, and the annealing cycles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureProtocol {
    /// Exponent `a` of `P ∝ (φ − φ_J)^a` (the force law's: 3/2 Hertz, 1 harmonic).
    pub exponent: f64,
    /// FIRE parameters of every relaxation.
    pub fire: FireParams,
    /// Force tolerance of the final relaxation.
    pub tolerance: Tolerance,
    /// The secant search.
    pub search: PressureSearch,
    /// Annealing cycles at the target pressure (`None`: a quench).
    pub anneal: Option<AnnealParams>,
}

impl PressureProtocol {
    /// Brings `sys` (any state, e.g. random disks) to pressure `p_target`, annealing it at that
    /// pressure when the protocol anneals.
    pub fn run(
        &self,
        sys: &mut System,
        p_target: f64,
        rng: &mut ChaCha8Rng,
        observer: &mut dyn Observer,
    ) -> Result<PressureRun> {
        let (search, anneal, exponent) = (&self.search, self.anneal.as_ref(), self.exponent);
        search.validate()?;
        if !(p_target > 0.0 && p_target.is_finite()) {
            return Err(IsojamError::invalid("pressure", p_target, "finite and > 0"));
        }
        let mut seeker = Seeker {
            p_target,
            model: Model::new(exponent),
            relaxers: Relaxers::new(self.fire, self.tolerance, search)?,
            search: *search,
            // the secant may go beyond the annealing cap: at the paper's Δφ = 0.1 the target
            // pressure lies near φ = 0.97 on this engine (its prefactor is 0.17, not 0.27)
            max_phi: MAX_PHI,
        };
        let mut langevin_steps = 0;
        set_packing_fraction(sys, search.phi_start)?;
        seeker.seek(sys, false, observer)?;
        if let Some(a) = anneal {
            a.validate()?;
            for _ in 0..a.cycles {
                if let Some(phi) = seeker.model.scaled(p_target, a.overcompression, a.max_phi) {
                    set_packing_fraction(sys, phi)?;
                }
                seeker.relaxers.relax(sys, false, observer)?;
                a.heat_and_cool(sys, rng)?;
                langevin_steps += a.hold_steps + a.cool_steps;
                seeker.model.reset();
                seeker.seek(sys, false, observer)?;
            }
        }
        let (relaxation, pressure) = seeker.seek(sys, true, observer)?;
        Ok(PressureRun {
            relaxation,
            pressure,
            iterations: seeker.relaxers.iterations,
            langevin_steps,
        })
    }
}
