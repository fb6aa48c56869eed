//! The jamming point of one packing, by compression/decompression bisection
//! (O'Hern et al., PRE 68, 011306 (2003); Gao, Blawzdziewicz & O'Hern, PRE 74, 061304 (2006)).
//!
//! The area fraction is changed by an affine rescaling of positions and arena about the
//! centre, radii fixed (so the mean diameter stays exactly 1). At each probe φ the state is
//! relaxed by FIRE; it is *jammed* if it converges with an energy per disk above the floor,
//! *unjammed* if the energy per disk falls below it. Starting from `phi_start`, φ moves by
//! `step` until the two kinds bracket φ_J, then the bracket is halved until it is narrower
//! than `resolution`. Once a jammed state exists, every probe starts from the lowest jammed
//! state found so far (an unjammed probe's state is discarded): the bracket then belongs to one
//! configuration — jammed at `phi_jammed`, unjammed once decompressed to `phi_unjammed` — and
//! that configuration is returned. (Continuing from unjammed probes instead let long unjamming
//! relaxations move the packing to another jamming point: at N = 700, Δφ = 0.003, pressures
//! then scattered by a factor 3 between seeds.)

use crate::minimise::Relaxer;
use crate::minimise::{
    Criteria, Fire, FireParams, NoExternal, Observer, System, Termination, Tolerance,
};
use crate::{IsojamError, Result};
use serde::Serialize;

/// Settings of the jamming-point search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JammingSearch {
    /// First probe; 0.80 lies below φ_J ≈ 0.82–0.84 of bidisperse disks in an arena.
    pub phi_start: f64,
    /// Initial step in φ.
    pub step: f64,
    /// Width of the final bracket. [`PackingSpec::new`](crate::packing::PackingSpec::new)
    /// sets `Δφ/60` within [1e-5, 1e-3]: φ_J to ±Δφ/120, so Δφ to ±0.8 %, α ∝ Δφ⁻² to ±1.7 %
    /// and P ∝ Δφ^{3/2} to ±1.3 %, below the standard error of every fit made from the
    /// packings (α: ≥ 7 % over three packings). A finer bracket only adds the slowest probes,
    /// those next to φ_J: at N = 6700, Δφ = 0.006, the three probes within 3e-5 of φ_J took
    /// 118 of the generation's 305 s with the earlier `Δφ/300`.
    pub resolution: f64,
    /// Energy per disk below which a state is unjammed (O'Hern et al. use 1e-16).
    pub energy_floor: f64,
    /// Force tolerance of a probe, relative to the mean contact force. 1e-4: a probe only has
    /// to tell jammed from unjammed, and the slowest probes are jammed ones next to φ_J, whose
    /// last decades of force cost the most. Checked against 1e-6 on an annealed 6700-disk
    /// packing at Δφ = 0.006 (searched with 1e-4 in 127 s, against 305 s with 1e-6): probes
    /// at 1e-6 found it unjammed at φ_J − 5e-5 and jammed at φ_J + 1e-4, the bracket of the
    /// 1e-4 search (test `loose_probes_bracket_like_strict_probes`).
    pub probe_tolerance: f64,
    /// Iteration limit of a probe.
    pub max_iterations: usize,
    /// Stagnation window of a probe (see [`Criteria::stagnation_window`]).
    pub stagnation_window: usize,
    /// Times the jamming point is searched again on the compressed packing (0: never); see
    /// [`crate::packing::compress`].
    pub final_checks: usize,
}

impl Default for JammingSearch {
    fn default() -> Self {
        JammingSearch {
            phi_start: 0.80,
            step: 0.01,
            resolution: 1e-5,
            energy_floor: 1e-16,
            probe_tolerance: 1e-4,
            max_iterations: 2_000_000,
            stagnation_window: 50_000,
            final_checks: 3,
        }
    }
}

impl JammingSearch {
    /// Checks ranges.
    pub fn validate(&self) -> Result<()> {
        if !(self.phi_start > 0.0 && self.phi_start < 1.0) {
            return Err(IsojamError::invalid(
                "phi_start",
                self.phi_start,
                "in (0, 1)",
            ));
        }
        for (name, v) in [
            ("step", self.step),
            ("resolution", self.resolution),
            ("energy_floor", self.energy_floor),
            ("probe_ftol", self.probe_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(IsojamError::invalid(name, v, "finite and > 0"));
            }
        }
        Ok(())
    }
}

/// The result of a jamming-point search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JammingPoint {
    /// Midpoint of the final bracket.
    pub phi_j: f64,
    /// Lowest jammed probe.
    pub phi_jammed: f64,
    /// Highest unjammed probe.
    pub phi_unjammed: f64,
    /// Number of probes.
    pub probes: usize,
    /// FIRE iterations over all probes.
    pub iterations: usize,
    /// Probes that stagnated or ran out of iterations (counted as unjammed).
    pub marginal_probes: usize,
}

/// `φ = Σ π r²/(π r_a²)`.
pub fn packing_fraction(sys: &System) -> f64 {
    sys.disks.total_area() / sys.field.arena.area()
}

/// Rescales positions and arena about the centre so that the area fraction is `phi`.
pub fn set_packing_fraction(sys: &mut System, phi: f64) -> Result<()> {
    if !(phi > 0.0 && phi < 1.0) {
        return Err(IsojamError::invalid("phi", phi, "in (0, 1)"));
    }
    let r_new = (sys.disks.total_area() / (std::f64::consts::PI * phi)).sqrt();
    let scale = r_new / sys.field.arena.radius;
    sys.disks.pos.iter_mut().for_each(|p| *p *= scale);
    sys.field.arena.radius = r_new;
    Ok(())
}

/// The verdict of one probe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Probe {
    /// Converged with an energy per disk at or above the floor.
    Jammed,
    /// Fell below the energy floor.
    Unjammed,
    /// Neither balanced its forces nor unjammed within its budget.
    Marginal,
}

/// FIRE with the probe criteria of `search`.
fn probe_fire(fire: FireParams, search: &JammingSearch) -> Result<Fire> {
    search.validate()?;
    Fire::new(
        fire,
        Criteria {
            tolerance: Tolerance::Relative(search.probe_tolerance),
            max_iterations: search.max_iterations,
            energy_floor: Some(search.energy_floor),
            stagnation_window: search.stagnation_window,
            ..Criteria::default()
        },
    )
}

/// Sets φ, relaxes and classifies the state; returns the verdict and the iterations.
fn probe(
    sys: &mut System,
    phi: f64,
    fire: &Fire,
    search: &JammingSearch,
    observer: &mut dyn Observer,
) -> Result<(Probe, usize)> {
    set_packing_fraction(sys, phi)?;
    let r = fire.relax(sys, &mut NoExternal, observer);
    let verdict = match r.termination {
        Termination::Converged if r.energy / sys.disks.len() as f64 >= search.energy_floor => {
            Probe::Jammed
        }
        Termination::Converged | Termination::EnergyFloor => Probe::Unjammed,
        // A probe that neither balances its forces nor unjams within its budget is marginal:
        // not a mechanically stable jammed state, so it counts as unjammed (seen at
        // N = 6700 a few 1e-6 above φ_J: max|F| stuck at 2.6e-11 for 4e5 iterations).
        Termination::Stagnated | Termination::MaxIterations => Probe::Marginal,
        other => {
            return r.into_result().and_then(|_| {
                Err(IsojamError::NotConverged {
                    what: "jamming-point probe".into(),
                    detail: format!("ended with {other:?}"),
                })
            })
        }
    };
    Ok((verdict, r.iterations))
}

/// Finds φ_J of the state in `sys`, which is left in the lowest jammed configuration, at
/// `phi_jammed`.
pub fn find_jamming_point(
    sys: &mut System,
    fire: FireParams,
    search: &JammingSearch,
    observer: &mut dyn Observer,
) -> Result<JammingPoint> {
    let fire = probe_fire(fire, search)?;
    let (mut lo, mut hi): (Option<f64>, Option<f64>) = (None, None);
    let mut phi = search.phi_start;
    let (mut probes, mut iterations, mut marginal) = (0, 0, 0);
    // lowest jammed configuration so far, with its arena radius
    let mut jammed: Option<(Vec<crate::geometry::Vec2>, f64)> = None;
    loop {
        let (verdict, its) = probe(sys, phi, &fire, search, observer)?;
        probes += 1;
        iterations += its;
        if verdict == Probe::Jammed {
            hi = Some(phi);
            jammed = Some((sys.disks.pos.clone(), sys.field.arena.radius));
        } else {
            marginal += usize::from(verdict == Probe::Marginal);
            lo = Some(phi);
            if let Some((pos, radius)) = &jammed {
                sys.disks.pos.clone_from(pos);
                sys.field.arena.radius = *radius;
            }
        }
        phi = match (lo, hi) {
            (Some(l), Some(h)) if h - l < search.resolution => {
                if let Some((pos, radius)) = jammed {
                    sys.disks.pos = pos;
                    sys.field.arena.radius = radius;
                }
                return Ok(JammingPoint {
                    marginal_probes: marginal,
                    phi_j: 0.5 * (l + h),
                    phi_jammed: h,
                    phi_unjammed: l,
                    probes,
                    iterations,
                });
            }
            (Some(l), Some(h)) => 0.5 * (l + h),
            (None, Some(h)) => h - search.step,
            (Some(l), None) => l + search.step,
            (None, None) => unreachable!("every probe sets a bound"),
        };
        if !(phi > 0.0 && phi < 1.0) {
            return Err(IsojamError::NotConverged {
                what: "jamming-point search".into(),
                detail: format!("probe φ = {phi} left (0, 1)"),
            });
        }
    }
}

/// The outcome of [`brackets`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BracketTest {
    /// Whether φ_J of the configuration lies in `(lo, hi]`.
    pub holds: bool,
    /// Probes run (1 or 2).
    pub probes: usize,
    /// FIRE iterations over them.
    pub iterations: usize,
}

/// Whether the jamming point of the configuration in `sys` (left unchanged) lies in
/// `(lo, hi]`: jammed once rescaled to `hi` and unjammed once rescaled to `lo`, each probe
/// starting from `sys`. Two probes at a distance from φ_J instead of a bisection down to the
/// slowest probes next to it.
pub fn brackets(
    sys: &System,
    lo: f64,
    hi: f64,
    fire: FireParams,
    search: &JammingSearch,
    observer: &mut dyn Observer,
) -> Result<BracketTest> {
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        return Err(IsojamError::invalid("lo", lo, format!("< hi = {hi}")));
    }
    let fire = probe_fire(fire, search)?;
    let mut test = BracketTest {
        holds: false,
        probes: 0,
        iterations: 0,
    };
    for (phi, wanted) in [(lo, false), (hi, true)] {
        let (verdict, its) = probe(&mut sys.clone(), phi, &fire, search, observer)?;
        test.probes += 1;
        test.iterations += its;
        if (verdict == Probe::Jammed) != wanted {
            return Ok(test);
        }
    }
    test.holds = true;
    Ok(test)
}
