//! What a ring response applies and how it relaxes ([`ResponseSpec`]), the unforced state it
//! is measured against ([`initial_state`]) and how its relaxation ended ([`RelaxationRecord`]): plain data shared by isojam's relaxation
//! ([`crate::experiments::response`]) and the decks that run the same response in other
//! engines ([`crate::decks`]).

use super::EdgeRule;
use crate::contact::Law;
use crate::minimise::{
    Criteria, DampedDynamics, DampedParams, Fire, FireParams, Overdamped, OverdampedParams,
    Relaxer, System, Termination, Tolerance,
};
use crate::observables::ring_response::{InitialState, Shells};
use crate::packing::Packing;
use crate::units::MEAN_DIAMETER;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// The relaxation method of a response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "name", rename_all = "lowercase")]
pub enum Method {
    /// FIRE 2.0 with the spec's [`FireParams`].
    Fire,
    /// Damped molecular dynamics (velocity Verlet with viscous drag).
    Damped(DampedParams),
    /// The overdamped flow `dx/dt = F(x)` integrated with error control
    /// ([`crate::minimise::Overdamped`]): the inherent state of the start state, the reference
    /// the other methods are judged against. Its ring membership must be frozen
    /// ([`EdgeRule::Frozen`], [`ResponseSpec::validate`]).
    Overdamped(OverdampedParams),
}

impl Method {
    /// The names accepted by [`Method::parse`].
    pub const NAMES: &'static str = "fire, damped or overdamped";

    /// `fire`, `damped` with the default [`DampedParams`], or `overdamped` with the default
    /// [`OverdampedParams`] (the tightened-tolerance check on).
    pub fn parse(s: &str) -> Result<Method> {
        match s {
            "fire" => Ok(Method::Fire),
            "damped" => Ok(Method::Damped(DampedParams::default())),
            "overdamped" => Ok(Method::Overdamped(OverdampedParams::default())),
            _ => Err(IsojamError::invalid("method", s, Method::NAMES)),
        }
    }

    /// The relaxer of this method with `criteria` (FIRE with `fire`).
    pub fn relaxer(self, fire: FireParams, criteria: Criteria) -> Result<Box<dyn Relaxer>> {
        Ok(match self {
            Method::Fire => Box::new(Fire::new(fire, criteria)?),
            Method::Damped(p) => Box::new(DampedDynamics::new(p, criteria)?),
            Method::Overdamped(p) => Box::new(Overdamped::new(p, criteria)?),
        })
    }

    /// The name [`Method::parse`] reads back.
    pub fn name(self) -> &'static str {
        match self {
            Method::Fire => "fire",
            Method::Damped(_) => "damped",
            Method::Overdamped(_) => "overdamped",
        }
    }
}

impl std::fmt::Display for Method {
    /// The name [`Method::parse`] reads back.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What to apply and how to relax.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResponseSpec {
    /// Ring radius `r_in`.
    pub r_in: f64,
    /// A second measurement shell inside the arena (Fig. S8's `r_res`), measured beside the
    /// one at `r_out`.
    pub r_res: Option<f64>,
    /// Orientation of the dipole's axis θ0 (rad, [`super::RingForcing::oriented`]).
    pub theta0: f64,
    /// Isotropic amplitude.
    pub f0: f64,
    /// Dipolar amplitude.
    pub f2: f64,
    /// Ring-edge rule.
    pub edge: EdgeRule,
    /// Force tolerance (relative to the mean contact force by default).
    pub ftol: Tolerance,
    /// Relaxation method.
    pub method: Method,
    /// FIRE parameters (used when `method` is [`Method::Fire`]).
    pub fire: FireParams,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Stagnation window (chattering detection).
    pub stagnation_window: usize,
    /// Relax once more without the forcing and measure how far the packing stays from its
    /// initial state (the reversibility test of the elastic rule).
    pub unload: bool,
    /// Stop the relaxation as soon as it can no longer count ([`crate::experiments::response::Response::converged`]): a
    /// forced disk more than `D` from `r_in` fails the `ring_intact` rule, so it ends as
    /// [`crate::minimise::Termination::RingFlowed`] (checked every 100 iterations, [`super::RingForcing::flowed`]); a
    /// forced disk more than 5 D from its start ends it as [`crate::minimise::Termination::RingStreaming`]
    /// (measured not to count, [`super::RingForcing::streaming`]).
    /// Off here (the relaxation as the paper writes it); scenes turn it on by default
    /// ([`crate::experiments::scene::RelaxTable::early_stop`]). A relaxation it does not stop is bit for
    /// bit the same either way.
    pub early_stop: bool,
}

impl ResponseSpec {
    /// Where this response is measured, σ^b over the shell at `r_shell`.
    pub fn shells(&self, r_shell: f64) -> Shells {
        Shells {
            r_in: self.r_in,
            r_shell,
            r_res: self.r_res,
            axis: self.theta0,
        }
    }

    /// A response of a packing of contact law `law`, built whole: dynamic-then-frozen
    /// membership, relative tolerance 1e-9, FIRE at the law's step ([`FireParams::for_law`]:
    /// the time step follows from the law, so no caller sets it after).
    pub fn new(law: Law, r_in: f64, f0: f64, f2: f64) -> Self {
        ResponseSpec {
            r_in,
            r_res: None,
            theta0: 0.0,
            f0,
            f2,
            edge: EdgeRule::default(),
            ftol: Tolerance::default(),
            method: Method::Fire,
            fire: FireParams::for_law(law),
            max_iterations: 1_000_000,
            stagnation_window: 50_000,
            unload: true,
            early_stop: false,
        }
    }

    /// Checks the spec against a packing's geometry.
    pub fn validate(&self, r_out: f64) -> Result<()> {
        super::placement::check_r_in("r_in", self.r_in)?;
        if self.r_in >= r_out - MEAN_DIAMETER {
            return Err(IsojamError::invalid(
                "r_in",
                self.r_in,
                format!(
                    "< r_out − D = {:.4} (the ring must lie inside the packing)",
                    r_out - 1.0
                ),
            ));
        }
        if let Some(r) = self.r_res {
            if !(r > self.r_in + MEAN_DIAMETER && r <= r_out) {
                return Err(IsojamError::invalid(
                    "r_res",
                    r,
                    format!("in (r_in + D, r_out] = ({}, {r_out:.4}]", self.r_in + 1.0),
                ));
            }
        }
        for (name, v) in [("f0", self.f0), ("f2", self.f2), ("theta0", self.theta0)] {
            if !v.is_finite() {
                return Err(IsojamError::invalid(name, v, "finite"));
            }
        }
        if matches!(self.method, Method::Overdamped(_)) && self.edge != EdgeRule::Frozen {
            return Err(IsojamError::invalid(
                "forcing",
                self.edge,
                "frozen under the overdamped method (it integrates a smooth flow: the ring's membership is frozen at the start state)",
            ));
        }
        Ok(())
    }
}

/// How a response's relaxation ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RelaxationRecord {
    pub iterations: usize,
    pub max_force: f64,
    /// Force threshold of the relaxation.
    pub threshold: f64,
    /// How the relaxation ended.
    pub termination: Termination,
    /// Whether every forced disk ended within `D` of `r_in`: the forcing is still the ring of
    /// Eq. A1 (false when a frozen membership let the ring flow).
    pub ring_intact: bool,
    /// The overdamped reference's own convergence ([`ToleranceCheck`]); absent (and not
    /// written) for the other methods, which have no such check.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance_check: Option<ToleranceCheck>,
}

/// Largest change of `P_b` and of `S_b`, relative to the larger of `|P_b|` and `|S_b|` (`P_b`
/// of dipolar forcing can pass through zero), between the end states of an overdamped
/// relaxation at its tolerances and at `rtol`, `atol` ÷ 10 for the end state to count as
/// converged in its tolerances (issue 37).
pub const TIGHTENED_STRESS_CHANGE: f64 = 1e-6;

/// Whether the end state of an overdamped relaxation ([`Method::Overdamped`]) stays where it
/// is when its integration tolerances are tightened: the same start relaxed again with `rtol`
/// and `atol` divided by 10.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "check", rename_all = "snake_case")]
pub enum ToleranceCheck {
    /// Not made: [`OverdampedParams::check_tightened`] is off.
    Off,
    /// Not made: the relaxation did not converge, so there is no end state to check.
    Unconverged,
    /// Made.
    Made {
        /// The same contacts, and `P_b`, `S_b` within [`TIGHTENED_STRESS_CHANGE`]: the end
        /// state is converged in the integration tolerances.
        same: bool,
        /// How the tightened relaxation ended.
        termination: Termination,
        /// Contacts (disk–disk and wall) of the load-bearing network (force above the
        /// relaxation's threshold, rattlers removed:
        /// [`crate::observables::load_bearing`]) in one end state and not in the other.
        contacts_changed: usize,
        /// `|ΔP_b|` and `|ΔS_b|` relative to `max(|P_b|, |S_b|)`.
        p_b_change: f64,
        s_b_change: f64,
        /// The largest distance between a disk's two end positions (units of D).
        largest_gap: f64,
    },
}

impl ToleranceCheck {
    /// The verdict on two end states: `contacts_changed` contacts differ, stresses
    /// `(P_b, S_b)` at the spec's and at the tightened tolerances.
    pub fn made(
        termination: Termination,
        contacts_changed: usize,
        stress: (f64, f64),
        tightened: (f64, f64),
        largest_gap: f64,
    ) -> Self {
        let scale = stress.0.abs().max(stress.1.abs());
        let change = |a: f64, b: f64| (a - b).abs() / scale;
        let (p_b_change, s_b_change) =
            (change(stress.0, tightened.0), change(stress.1, tightened.1));
        ToleranceCheck::Made {
            same: termination == Termination::Converged
                && contacts_changed == 0
                && p_b_change <= TIGHTENED_STRESS_CHANGE
                && s_b_change <= TIGHTENED_STRESS_CHANGE,
            termination,
            contacts_changed,
            p_b_change,
            s_b_change,
            largest_gap,
        }
    }
}

/// The unforced state of `packing` a response is measured against (contacts from the
/// relaxer's own neighbour list, as the relaxation sees them).
pub fn initial_state(packing: &Packing) -> InitialState {
    let mut sys = System::new(packing.field(), packing.disks.clone());
    let contacts = sys.contacts();
    InitialState::of(&packing.disks, contacts)
}
