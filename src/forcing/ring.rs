//! The inner-ring forcing of Eq. A1: every disk whose centre lies in
//! `I_l = [r_in − D/2, r_in + D/2]` receives the constant radial force
//! `f^μ/k = (f0 + 2 f2 cos 2θ^μ) r̂^μ`, with `θ^μ` and `r̂^μ` evaluated at the current position.
//! `f2 = 0` is isotropic forcing, `f0 = 0` dipolar (Fig. 2b, c).
//!
//! This force has no potential and jumps where a disk crosses the ring's edge, so a disk can
//! chatter across the edge and no strict force tolerance is met. The ring-edge rule decides
//! membership ([`EdgeRule`]); directions are always radial at the current positions (frozen
//! force *vectors* would exert a torque once disks move, and a frictionless circular arena has
//! no restoring torque: the packing would turn as a whole).

use crate::geometry::Vec2;
use crate::minimise::{ExternalForce, Termination};
use crate::units::MEAN_DIAMETER;
use crate::{IsojamError, Result};
use serde::Serialize;

/// How ring membership is decided during a relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "evaluations")]
pub enum EdgeRule {
    /// Membership at the current positions at every evaluation (Fig. 2b: disks enter and leave
    /// the ring). Can chatter.
    Dynamic,
    /// Membership fixed from the initial state. Continuous, but forced disks may flow far.
    Frozen,
    /// Dynamic for the first `n` force evaluations, then frozen at the membership of that
    /// moment: disks settle into or out of the ring, then no edge is left to chatter on. The
    /// default, with `n = 20000` (dynamic membership for ~2e4 iterations followed by freezing
    /// converged where dynamic membership alone stalled, LAMMPS, 6700 disks).
    DynamicThenFrozen(usize),
}

impl Default for EdgeRule {
    fn default() -> Self {
        EdgeRule::DynamicThenFrozen(20_000)
    }
}

impl std::fmt::Display for EdgeRule {
    /// The form [`EdgeRule::parse`] reads.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EdgeRule::Dynamic => write!(f, "dynamic"),
            EdgeRule::Frozen => write!(f, "frozen"),
            EdgeRule::DynamicThenFrozen(n) => write!(f, "dynamic-then-frozen:{n}"),
        }
    }
}

impl EdgeRule {
    /// The forms accepted by [`EdgeRule::parse`].
    pub const NAMES: &'static str = "dynamic, frozen or dynamic-then-frozen[:N] with N >= 1";

    /// Parses `dynamic`, `frozen` or `dynamic-then-frozen[:N]`.
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || IsojamError::invalid("forcing", s, EdgeRule::NAMES);
        match s {
            "dynamic" => Ok(EdgeRule::Dynamic),
            "frozen" => Ok(EdgeRule::Frozen),
            "dynamic-then-frozen" => Ok(EdgeRule::default()),
            _ => {
                let n = s.strip_prefix("dynamic-then-frozen:").ok_or_else(bad)?;
                let n: usize = n.parse().map_err(|_| bad())?;
                if n == 0 {
                    return Err(bad());
                }
                Ok(EdgeRule::DynamicThenFrozen(n))
            }
        }
    }
}

/// The ring forcing of Eq. A1 as an external force.
#[derive(Debug, Clone)]
pub struct RingForcing {
    /// Ring radius `r_in`.
    pub r_in: f64,
    /// Isotropic amplitude `f0` (units of k; > 0 pushes outwards).
    pub f0: f64,
    /// Dipolar amplitude `f2`.
    pub f2: f64,
    /// Orientation θ0 of the dipole's axis (rad): the force is `f0 + 2 f2 cos 2(θ − θ0)`
    /// (Eq. A1 is θ0 = 0; θ0 and θ0 + π/2 flip the sign of S_l).
    pub theta0: f64,
    rule: EdgeRule,
    evaluations: usize,
    members: Vec<bool>,
    flips: Vec<u32>,
    early_stop: bool,
    /// The forced disks once membership is frozen (filled at the first early-stop check).
    frozen: Option<Vec<usize>>,
    /// Positions at the start (the early stop's [`RingForcing::streaming`]).
    initial: Vec<Vec2>,
}

/// Displacement from its start (units of D) beyond which a forced disk shows the packing
/// streaming through the ring ([`RingForcing::streaming`]). Measured: relaxations that count
/// (converged, ring intact) moved a disk by at most 1.04 D over the whole relaxation
/// (two of them on the first 6700-disk annealed Fig. 3b packing at Δφ = 0.03: ratio 2 with
/// f2 = 3e-4 and with f0 = 1e-3, 0.94 D and 0.72 D; 1.04 D on the 700-disk reference packing
/// at ratio 2 with f2 = 3e-4; irreversible rearrangements at paper sizes
/// leave 0.015–0.71 D, see [`crate::experiments::response::ELASTIC_MAX_RESIDUAL`]); of three
/// relaxations there whose ring flowed (ratio 8 with f2 = 1e-3 and 7e-4, ratio 4 with
/// f2 = −1e-3), two moved one by 3.6–3.9 D within 2000 iterations and 4.4–5.7 D within 3000,
/// under dynamic membership, long before it freezes (2e4 evaluations); the third moved 1.3 D
/// and was caught by [`RingForcing::flowed`] once frozen. 5 D lies nearly five times above the
/// largest displacement of a relaxation that counts; the default audit's row-by-row
/// comparison with `--no-early-stop` checks that no relaxation that counts is stopped.
pub const STREAM_DISPLACEMENT: f64 = 5.0 * MEAN_DIAMETER;

/// `r ∈ [r_in − D/2, r_in + D/2]`.
#[inline]
pub fn in_ring(rho: f64, r_in: f64) -> bool {
    (rho - r_in).abs() <= 0.5 * MEAN_DIAMETER
}

impl RingForcing {
    /// A ring forcing on a packing whose initial positions are `initial`.
    pub fn new(r_in: f64, f0: f64, f2: f64, rule: EdgeRule, initial: &[Vec2]) -> Result<Self> {
        if !(r_in.is_finite() && r_in > 0.5 * MEAN_DIAMETER) {
            return Err(IsojamError::invalid("r_in", r_in, "finite and > D/2 = 0.5"));
        }
        for (name, v) in [("f0", f0), ("f2", f2)] {
            if !v.is_finite() {
                return Err(IsojamError::invalid(name, v, "finite"));
            }
        }
        Ok(RingForcing {
            r_in,
            f0,
            f2,
            theta0: 0.0,
            rule,
            evaluations: 0,
            members: initial.iter().map(|x| in_ring(x.norm(), r_in)).collect(),
            flips: vec![0; initial.len()],
            early_stop: false,
            frozen: None,
            initial: initial.to_vec(),
        })
    }

    /// The same forcing with the early stop on or off (off by default): a relaxer asking
    /// [`ExternalForce::abandon`] is told [`Termination::RingFlowed`] as soon as a forced disk
    /// lies more than `D` from `r_in` ([`RingForcing::flowed`]), or
    /// [`Termination::RingStreaming`] as soon as one lies more than [`STREAM_DISPLACEMENT`]
    /// from where it started ([`RingForcing::streaming`]).
    pub fn with_early_stop(self, on: bool) -> Self {
        RingForcing {
            early_stop: on,
            ..self
        }
    }

    /// Whether a forced disk lies more than `D` from `r_in` at positions `pos`: the ring of
    /// Eq. A1 has flowed, and the relaxation can no longer count (it fails the `ring_intact`
    /// rule of the ring experiment, `spread(pos) <= D`, at these positions). Only frozen
    /// memberships are read: a membership still re-evaluated has every forced disk within
    /// `D/2` of `r_in` at the last evaluation, and no step moves a disk by `D/2` (FIRE's
    /// `dmax` is 0.1 D). Reads only the forced disks.
    pub fn flowed(&mut self, pos: &[Vec2]) -> bool {
        if self.is_dynamic() {
            return false;
        }
        let members = &self.members;
        let forced = self
            .frozen
            .get_or_insert_with(|| (0..members.len()).filter(|&i| members[i]).collect());
        let r_in = self.r_in;
        forced
            .iter()
            .any(|&i| (pos[i].norm() - r_in).abs() > MEAN_DIAMETER)
    }

    /// The same forcing with its dipole turned to `theta0` (rad, finite).
    pub fn oriented(self, theta0: f64) -> Result<Self> {
        if !theta0.is_finite() {
            return Err(IsojamError::invalid("theta0", theta0, "finite (radians)"));
        }
        Ok(RingForcing { theta0, ..self })
    }

    /// The force of Eq. A1 on a disk at `x` (whatever its membership), with the dipole along
    /// `theta0`.
    #[inline]
    pub fn force_at(&self, x: Vec2) -> Vec2 {
        let rho = x.norm();
        if rho == 0.0 {
            return Vec2::zeros();
        }
        // cos 2θ = (x² − y²)/ρ², sin 2θ = 2xy/ρ²; cos 2(θ − θ0) by the addition formula
        let rho2 = rho * rho;
        let cos2 = (x.x * x.x - x.y * x.y) / rho2;
        let shape = if self.theta0 == 0.0 {
            cos2
        } else {
            let sin2 = 2.0 * x.x * x.y / rho2;
            let (s0, c0) = (2.0 * self.theta0).sin_cos();
            cos2 * c0 + sin2 * s0
        };
        x * ((self.f0 + 2.0 * self.f2 * shape) / rho)
    }

    /// Current membership of every disk.
    pub fn members(&self) -> &[bool] {
        &self.members
    }

    /// How often each disk entered or left the ring.
    pub fn flips(&self) -> &[u32] {
        &self.flips
    }

    /// Freezes a [`EdgeRule::DynamicThenFrozen`] membership now, before its evaluation count
    /// (a relaxation that stagnated on a chattering edge goes on frozen); true when it did.
    pub fn freeze(&mut self) -> bool {
        match self.rule {
            EdgeRule::DynamicThenFrozen(_) if self.is_dynamic() => {
                self.rule = EdgeRule::Frozen;
                true
            }
            _ => false,
        }
    }

    /// The largest distance `|ρ − r_in|` of a forced disk from the ring's centre line at
    /// positions `pos` (0 when none is forced): beyond `D`, the forced disks no longer form the
    /// ring of Eq. A1 (a frozen membership can let them flow away).
    pub fn spread(&self, pos: &[Vec2]) -> f64 {
        pos.iter()
            .zip(&self.members)
            .filter(|(_, &m)| m)
            .map(|(x, _)| (x.norm() - self.r_in).abs())
            .fold(0.0, f64::max)
    }

    /// Whether a disk forced now lies more than [`STREAM_DISPLACEMENT`] from its position at
    /// the start: the packing streams through the ring, and (measured, see the constant) such
    /// a relaxation does not end with the ring intact. Under dynamic membership this is seen
    /// thousands of iterations before [`RingForcing::flowed`] can be (only once frozen). Reads
    /// only the forced disks' positions.
    pub fn streaming(&self, pos: &[Vec2]) -> bool {
        let far = |i: usize| (pos[i] - self.initial[i]).norm() > STREAM_DISPLACEMENT;
        match &self.frozen {
            Some(forced) => forced.iter().any(|&i| far(i)),
            None => (0..pos.len()).any(|i| self.members[i] && far(i)),
        }
    }

    /// Whether membership is still re-evaluated.
    fn is_dynamic(&self) -> bool {
        match self.rule {
            EdgeRule::Dynamic => true,
            EdgeRule::Frozen => false,
            EdgeRule::DynamicThenFrozen(n) => self.evaluations < n,
        }
    }

    /// The forces applied at positions `pos` under the current membership, by disk.
    pub fn applied(&self, pos: &[Vec2]) -> Vec<(usize, Vec2)> {
        (0..pos.len())
            .filter(|&i| self.members[i])
            .map(|i| (i, self.force_at(pos[i])))
            .collect()
    }
}

impl ExternalForce for RingForcing {
    /// With the early stop on ([`RingForcing::with_early_stop`]): [`Termination::RingFlowed`]
    /// once [`RingForcing::flowed`], else [`Termination::RingStreaming`] once
    /// [`RingForcing::streaming`]. Reads positions only, so a relaxation it does not stop
    /// is bit for bit the same with it off.
    fn abandon(&mut self, pos: &[Vec2]) -> Option<Termination> {
        if !self.early_stop {
            None
        } else if self.flowed(pos) {
            Some(Termination::RingFlowed)
        } else if self.streaming(pos) {
            Some(Termination::RingStreaming)
        } else {
            None
        }
    }

    fn add_forces(&mut self, pos: &[Vec2], forces: &mut [Vec2]) {
        if self.is_dynamic() {
            for (i, x) in pos.iter().enumerate() {
                let now = in_ring(x.norm(), self.r_in);
                if now != self.members[i] {
                    self.members[i] = now;
                    self.flips[i] += 1;
                }
            }
        }
        self.evaluations += 1;
        for (i, x) in pos.iter().enumerate() {
            if self.members[i] {
                forces[i] += self.force_at(*x);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_is_eq_a1() {
        let r = RingForcing::new(5.0, 1e-4, 2e-4, EdgeRule::Dynamic, &[]).unwrap();
        let th: f64 = 0.7;
        let x = Vec2::new(5.0 * th.cos(), 5.0 * th.sin());
        let f = r.force_at(x);
        let expect = (1e-4 + 2.0 * 2e-4 * (2.0 * th).cos()) * x / 5.0;
        assert!((f - expect).norm() < 1e-18);
    }

    /// The early stop's two checks on one frozen forced disk: none while it is within D of
    /// r_in and within 5 D of its start; `RingFlowed` once it is 1.2 D out (the `ring_intact`
    /// rule); `RingStreaming` for a disk 6 D along the ring from its start but still on it;
    /// nothing with the switch off, and never under a membership still re-evaluated.
    #[test]
    fn early_stop_checks() {
        let start = [Vec2::new(5.0, 0.0), Vec2::new(0.0, 9.0)];
        let frozen = || {
            RingForcing::new(5.0, 1e-3, 0.0, EdgeRule::Frozen, &start)
                .unwrap()
                .with_early_stop(true)
        };
        let mut r = frozen();
        assert_eq!(r.abandon(&start), None);
        assert_eq!(
            r.abandon(&[Vec2::new(5.9, 0.0), start[1]]),
            None,
            "within D of r_in"
        );
        let out = [Vec2::new(6.2, 0.0), start[1]];
        assert_eq!(r.abandon(&out), Some(Termination::RingFlowed));
        // the far unforced disk does not count: only the forced ones are read
        let mut r = frozen();
        assert_eq!(r.abandon(&[start[0], Vec2::new(0.0, -9.0)]), None);
        let along = 6.0f64 / 5.0; // an arc of 6 D on the ring
        let moved = [Vec2::new(5.0 * along.cos(), 5.0 * along.sin()), start[1]];
        assert_eq!(r.abandon(&moved), Some(Termination::RingStreaming));
        let mut off = RingForcing::new(5.0, 1e-3, 0.0, EdgeRule::Frozen, &start).unwrap();
        assert_eq!(off.abandon(&out), None);
        assert_eq!(off.abandon(&moved), None);
        // a dynamic membership never flows (it follows the disks), but can stream
        let mut dynamic = RingForcing::new(5.0, 1e-3, 0.0, EdgeRule::Dynamic, &start)
            .unwrap()
            .with_early_stop(true);
        assert!(!dynamic.flowed(&out));
        assert_eq!(dynamic.abandon(&moved), Some(Termination::RingStreaming));
    }

    #[test]
    fn membership_rules() {
        let inside = Vec2::new(5.2, 0.0);
        let outside = Vec2::new(5.7, 0.0);
        let mut f = vec![Vec2::zeros(); 1];
        for (rule, moved_in) in [
            (EdgeRule::Dynamic, true),
            (EdgeRule::Frozen, false),
            (EdgeRule::DynamicThenFrozen(1), false),
        ] {
            let mut r = RingForcing::new(5.0, 1e-3, 0.0, rule, &[outside]).unwrap();
            r.add_forces(&[outside], &mut f);
            r.add_forces(&[inside], &mut f);
            assert_eq!(r.members()[0], moved_in, "{rule:?}");
        }
        assert!(EdgeRule::parse("dynamic-then-frozen:0").is_err());
        assert_eq!(
            EdgeRule::parse("dynamic-then-frozen:7").unwrap(),
            EdgeRule::DynamicThenFrozen(7)
        );
        let e = EdgeRule::parse("sticky").unwrap_err().to_string();
        assert!(e.contains("`forcing`"), "{e}");
    }
}
