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

use crate::contact::Mat2;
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
    /// Dynamic until the packing stands still while the membership still flips, at most for
    /// the first `n` force evaluations, then frozen at the membership of that moment. Still:
    /// over the last [`STILL_WINDOW`] evaluations no disk moved more than
    /// [`STILL_DISPLACEMENT`] and some disk entered or left the ring. From then on only the
    /// phase of the flip changes (docs/verdicts.md, "Path noise"), so the membership frozen
    /// there is the one a later freeze would snapshot, up to that phase.
    DynamicUntilStill(usize),
}

/// The window, in force evaluations, over which [`EdgeRule::DynamicUntilStill`] asks whether
/// the packing stands still.
pub const STILL_WINDOW: usize = 1000;

/// The largest displacement over [`STILL_WINDOW`] evaluations (units of D) of a packing that
/// stands still. Measured on the Fig. 3b relaxations of the default audit's first packing
/// (2026-12-22): with a disk chattering on the edge the largest displacement from the start
/// changed by less than 1e-3 D from 500 to 20000 evaluations at f0 = 1e-4; while the packing
/// still rearranged at f2 = 7e-4 its disks moved 0.48 D over 7000 evaluations, about 0.07 D
/// per window.
pub const STILL_DISPLACEMENT: f64 = 1e-3 * MEAN_DIAMETER;

/// The evaluation count of the freezing rules when none is given.
pub const DEFAULT_FREEZE: usize = 20_000;

impl Default for EdgeRule {
    fn default() -> Self {
        EdgeRule::DynamicThenFrozen(DEFAULT_FREEZE)
    }
}

impl std::fmt::Display for EdgeRule {
    /// The form [`EdgeRule::parse`] reads.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EdgeRule::Dynamic => write!(f, "dynamic"),
            EdgeRule::Frozen => write!(f, "frozen"),
            EdgeRule::DynamicThenFrozen(n) => write!(f, "dynamic-then-frozen:{n}"),
            EdgeRule::DynamicUntilStill(n) => write!(f, "dynamic-until-still:{n}"),
        }
    }
}

impl EdgeRule {
    /// The most force evaluations it keeps the membership dynamic for: 0 frozen, unbounded
    /// dynamic, else its count (a freeze at or after it is the same path).
    pub fn dynamic_limit(self) -> usize {
        match self {
            EdgeRule::Frozen => 0,
            EdgeRule::Dynamic => usize::MAX,
            EdgeRule::DynamicThenFrozen(n) | EdgeRule::DynamicUntilStill(n) => n,
        }
    }

    /// The forms accepted by [`EdgeRule::parse`].
    pub const NAMES: &'static str =
        "dynamic, frozen, dynamic-then-frozen[:N] or dynamic-until-still[:N] with N >= 1";

    /// Parses `dynamic`, `frozen`, `dynamic-then-frozen[:N]` or `dynamic-until-still[:N]`
    /// (N = 20000 when not given).
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || IsojamError::invalid("forcing", s, EdgeRule::NAMES);
        let count = |n: Option<&str>| -> Result<usize> {
            match n {
                None => Ok(DEFAULT_FREEZE),
                Some(n) => n.parse().ok().filter(|&n| n >= 1).ok_or_else(bad),
            }
        };
        let (name, n) = match s.split_once(':') {
            Some((name, n)) => (name, Some(n)),
            None => (s, None),
        };
        match (name, n) {
            ("dynamic", None) => Ok(EdgeRule::Dynamic),
            ("frozen", None) => Ok(EdgeRule::Frozen),
            ("dynamic-then-frozen", n) => Ok(EdgeRule::DynamicThenFrozen(count(n)?)),
            ("dynamic-until-still", n) => Ok(EdgeRule::DynamicUntilStill(count(n)?)),
            _ => Err(bad()),
        }
    }
}

/// The ring forcing of Eq. A1 as an external force.
#[derive(Debug, Clone)]
pub struct RingForcing {
    /// Ring radius `r_in` (its [`RingBand`] is derived from it, so it is set once, in
    /// [`RingForcing::new`]).
    r_in: f64,
    /// Isotropic amplitude `f0` (units of k; > 0 pushes outwards).
    f0: f64,
    /// Dipolar amplitude `f2`.
    f2: f64,
    /// Orientation θ0 of the dipole's axis (rad): the force is `f0 + 2 f2 cos 2(θ − θ0)`
    /// (Eq. A1 is θ0 = 0; θ0 and θ0 + π/2 flip the sign of S_l).
    theta0: f64,
    rule: EdgeRule,
    evaluations: usize,
    members: Vec<bool>,
    /// The indices of the disks forced now (`members[i]`), in no particular order: the force
    /// pass and the early stop's checks visit only these.
    forced: Vec<usize>,
    /// [`RingBand`] of `r_in`: which disks the membership test needs to look at.
    band: RingBand,
    flips: Vec<u32>,
    early_stop: bool,
    /// Positions at the start (the early stop's [`RingForcing::streaming`]).
    initial: Vec<Vec2>,
    /// [`EdgeRule::DynamicUntilStill`]: the positions and the total flip count at the start
    /// of the current window.
    window: Option<(Vec<Vec2>, u32)>,
    /// Evaluation counts at which to take a [`Snapshot`] while the membership is dynamic
    /// ([`RingForcing::with_snapshots`]).
    snapshot_at: Vec<usize>,
    snapshots: Vec<Snapshot>,
}

/// The state of a relaxation under dynamic membership at one force evaluation: what a freeze
/// at that moment would freeze ([`RingForcing::resumed`]). Taken before that evaluation's
/// membership update, so that its membership is the one a [`EdgeRule::DynamicThenFrozen`]
/// rule with this count freezes.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Force evaluations made before it.
    pub evaluations: usize,
    /// Positions of every disk.
    pub pos: Vec<Vec2>,
    members: Vec<bool>,
    flips: Vec<u32>,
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

/// The largest distance `|ρ − r_in|` of a disk marked in `forced` from the ring's centre line
/// at positions `pos` (0 when none is marked): beyond `D`, the forced disks no longer form the
/// ring of Eq. A1 (a frozen membership can let them flow away).
pub fn spread_of(pos: &[Vec2], forced: &[bool], r_in: f64) -> f64 {
    pos.iter()
        .zip(forced)
        .filter(|(_, &m)| m)
        .map(|(x, _)| (x.norm() - r_in).abs())
        .fold(0.0, f64::max)
}

/// Whether the disks marked in `forced` still form the ring of Eq. A1 at `pos`: every one within
/// `D` of `r_in` (the `ring_intact` rule of a response, whichever engine relaxed it).
pub fn ring_intact(pos: &[Vec2], forced: &[bool], r_in: f64) -> bool {
    spread_of(pos, forced, r_in) <= MEAN_DIAMETER
}

/// `r ∈ [r_in − D/2, r_in + D/2]`.
#[inline]
pub fn in_ring(rho: f64, r_in: f64) -> bool {
    (rho - r_in).abs() <= 0.5 * MEAN_DIAMETER
}

/// Bounds on `|x|²` outside which [`in_ring`]`(|x|, r_in)` is false for certain, so that the
/// membership test takes the square root of only the disks near the ring's edges (the same
/// answer, bit for bit: `|x|` is `sqrt(|x|²)` correctly rounded, and the bounds keep a
/// relative margin of 1e-9 that no rounding crosses).
#[derive(Debug, Clone, Copy)]
struct RingBand {
    below: f64,
    above: f64,
}

impl RingBand {
    const MARGIN: f64 = 1e-9;

    fn new(r_in: f64) -> Self {
        let (lo, hi) = (r_in - 0.5 * MEAN_DIAMETER, r_in + 0.5 * MEAN_DIAMETER);
        RingBand {
            below: lo * lo * (1.0 - Self::MARGIN),
            above: hi * hi * (1.0 + Self::MARGIN),
        }
    }

    /// Whether a disk at `x` lies in the ring ([`in_ring`]).
    #[inline]
    fn contains(self, x: Vec2, r_in: f64) -> bool {
        let s = x.norm_squared();
        s >= self.below && s <= self.above && in_ring(x.norm(), r_in)
    }
}

impl RingForcing {
    /// A ring forcing on a packing whose initial positions are `initial`.
    pub fn new(r_in: f64, f0: f64, f2: f64, rule: EdgeRule, initial: &[Vec2]) -> Result<Self> {
        super::placement::check_r_in("r_in", r_in)?;
        for (name, v) in [("f0", f0), ("f2", f2)] {
            if !v.is_finite() {
                return Err(IsojamError::invalid(name, v, "finite"));
            }
        }
        let members: Vec<bool> = initial.iter().map(|x| in_ring(x.norm(), r_in)).collect();
        Ok(RingForcing {
            r_in,
            f0,
            f2,
            theta0: 0.0,
            rule,
            evaluations: 0,
            forced: (0..members.len()).filter(|&i| members[i]).collect(),
            members,
            band: RingBand::new(r_in),
            flips: vec![0; initial.len()],
            early_stop: false,
            initial: initial.to_vec(),
            window: None,
            snapshot_at: Vec::new(),
            snapshots: Vec::new(),
        })
    }

    /// The same forcing taking a [`Snapshot`] at each evaluation count of `at` reached while
    /// its membership is still dynamic (none at a count reached frozen: a freeze at that count
    /// would follow the same path).
    pub fn with_snapshots(self, at: &[usize]) -> Self {
        RingForcing {
            snapshot_at: at.to_vec(),
            ..self
        }
    }

    /// The snapshots taken so far, in the order taken.
    pub fn take_snapshots(&mut self) -> Vec<Snapshot> {
        std::mem::take(&mut self.snapshots)
    }

    /// This forcing frozen at the membership of `snap` (one of its own snapshots), counting on
    /// from its evaluations: the forcing of a relaxation resumed from that moment with the ring
    /// frozen.
    pub fn resumed(&self, snap: &Snapshot) -> RingForcing {
        RingForcing {
            rule: EdgeRule::Frozen,
            evaluations: snap.evaluations,
            forced: (0..snap.members.len())
                .filter(|&i| snap.members[i])
                .collect(),
            members: snap.members.clone(),
            flips: snap.flips.clone(),
            window: None,
            snapshot_at: Vec::new(),
            snapshots: Vec::new(),
            ..self.clone()
        }
    }

    /// Ring radius `r_in`.
    pub fn r_in(&self) -> f64 {
        self.r_in
    }

    /// Isotropic amplitude `f0`.
    pub fn f0(&self) -> f64 {
        self.f0
    }

    /// Dipolar amplitude `f2`.
    pub fn f2(&self) -> f64 {
        self.f2
    }

    /// Orientation θ0 of the dipole's axis (rad, [`RingForcing::oriented`]).
    pub fn theta0(&self) -> f64 {
        self.theta0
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
    /// rule of the ring experiment, [`ring_intact`], at these positions). Only frozen
    /// memberships are read: a membership still re-evaluated has every forced disk within
    /// `D/2` of `r_in` at the last evaluation, and no step moves a disk by `D/2` (FIRE's
    /// `dmax` is 0.1 D). Reads only the forced disks.
    pub fn flowed(&self, pos: &[Vec2]) -> bool {
        !self.is_dynamic()
            && self
                .forced
                .iter()
                .any(|&i| (pos[i].norm() - self.r_in).abs() > MEAN_DIAMETER)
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

    /// `∂f/∂x` of [`RingForcing::force_at`] at `x` ([`ExternalForce::add_jacobian`]; zero at
    /// the origin, where the force is set to zero).
    pub fn jacobian_at(&self, x: Vec2) -> Mat2 {
        let rho = x.norm();
        if rho == 0.0 {
            return Mat2::zeros();
        }
        let theta = x.y.atan2(x.x) - self.theta0;
        let (s2, c2) = (2.0 * theta).sin_cos();
        let g = self.f0 + 2.0 * self.f2 * c2;
        let dg = -4.0 * self.f2 * s2;
        let r_hat = x / rho;
        let t_hat = Vec2::new(-r_hat.y, r_hat.x);
        (t_hat * t_hat.transpose()) * (g / rho) + (r_hat * t_hat.transpose()) * (dg / rho)
    }

    /// Current membership of every disk.
    pub fn members(&self) -> &[bool] {
        &self.members
    }

    /// How often each disk entered or left the ring.
    pub fn flips(&self) -> &[u32] {
        &self.flips
    }

    /// Freezes a [`EdgeRule::DynamicThenFrozen`] or [`EdgeRule::DynamicUntilStill`]
    /// membership now, before its evaluation count (a relaxation that stagnated on a chattering
    /// edge goes on frozen); true when it did.
    pub fn freeze(&mut self) -> bool {
        match self.rule {
            EdgeRule::DynamicThenFrozen(_) | EdgeRule::DynamicUntilStill(_)
                if self.is_dynamic() =>
            {
                self.rule = EdgeRule::Frozen;
                true
            }
            _ => false,
        }
    }

    /// Whether a disk forced now lies more than [`STREAM_DISPLACEMENT`] from its position at
    /// the start: the packing streams through the ring, and (measured, see the constant) such
    /// a relaxation does not end with the ring intact. Under dynamic membership this is seen
    /// thousands of iterations before [`RingForcing::flowed`] can be (only once frozen). Reads
    /// only the forced disks' positions.
    pub fn streaming(&self, pos: &[Vec2]) -> bool {
        self.forced
            .iter()
            .any(|&i| (pos[i] - self.initial[i]).norm() > STREAM_DISPLACEMENT)
    }

    /// Whether membership is still re-evaluated.
    fn is_dynamic(&self) -> bool {
        match self.rule {
            EdgeRule::Dynamic => true,
            EdgeRule::Frozen => false,
            EdgeRule::DynamicThenFrozen(n) | EdgeRule::DynamicUntilStill(n) => self.evaluations < n,
        }
    }

    /// Under [`EdgeRule::DynamicUntilStill`], at the end of each window of [`STILL_WINDOW`]
    /// evaluations: freezes the membership when no disk moved more than
    /// [`STILL_DISPLACEMENT`] over the window and some disk flipped in it.
    fn freeze_when_still(&mut self, pos: &[Vec2]) {
        if !matches!(self.rule, EdgeRule::DynamicUntilStill(_))
            || !self.evaluations.is_multiple_of(STILL_WINDOW)
        {
            return;
        }
        let flips: u32 = self.flips.iter().sum();
        if let Some((start, flips_then)) = &self.window {
            let still = pos
                .iter()
                .zip(start)
                .all(|(x, x0)| (x - x0).norm() <= STILL_DISPLACEMENT);
            if still && flips > *flips_then {
                self.freeze();
                self.window = None;
                return;
            }
        }
        self.window = Some((pos.to_vec(), flips));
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

    /// `∂f/∂x` of Eq. A1 on every disk forced now, with `g(θ) = f0 + 2 f2 cos 2(θ − θ0)`,
    /// `f = g ρ̂`: `∂f/∂x = (g/ρ) θ̂ θ̂ᵀ + (g'(θ)/ρ) ρ̂ θ̂ᵀ`, `g' = −4 f2 sin 2(θ − θ0)` (the
    /// second term makes it non-symmetric: the force has no potential). Membership is held
    /// as it is (its switches are no part of the derivative).
    fn add_jacobian(&self, pos: &[Vec2], diag: &mut [Mat2]) {
        for &i in &self.forced {
            diag[i] += self.jacobian_at(pos[i]);
        }
    }

    fn add_forces(&mut self, pos: &[Vec2], forces: &mut [Vec2]) {
        if self.is_dynamic() {
            if self.snapshot_at.contains(&self.evaluations) {
                self.snapshots.push(Snapshot {
                    evaluations: self.evaluations,
                    pos: pos.to_vec(),
                    members: self.members.clone(),
                    flips: self.flips.clone(),
                });
            }
            let (band, r_in) = (self.band, self.r_in);
            for (i, x) in pos.iter().enumerate() {
                let now = band.contains(*x, r_in);
                if now != self.members[i] {
                    self.members[i] = now;
                    self.flips[i] += 1;
                    if now {
                        self.forced.push(i);
                    } else {
                        self.forced.retain(|&j| j != i);
                    }
                }
            }
        }
        self.evaluations += 1;
        if self.is_dynamic() {
            self.freeze_when_still(pos);
        }
        for &i in &self.forced {
            forces[i] += self.force_at(pos[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The squared-radius prefilter gives `in_ring`'s answer bit for bit, also for disks a few
    /// ulps from either edge (where the chattering disks of Eq. A1's dynamic membership sit).
    #[test]
    fn ring_band_is_in_ring() {
        for r_in in [0.500001, 0.6, 5.466329896559702, 21.868141508755667, 43.7] {
            let band = RingBand::new(r_in);
            for edge in [r_in - 0.5, r_in + 0.5] {
                for k in -40i64..=40 {
                    // edge ± k ulps, and ± k × 1e-10 relative
                    let near = [
                        f64::from_bits((edge.to_bits() as i64 + k) as u64),
                        edge * (1.0 + k as f64 * 1e-10),
                    ];
                    for rho in near {
                        for th in [0.0f64, 0.3, 1.1, 2.9, 4.4] {
                            let x = Vec2::new(rho * th.cos(), rho * th.sin());
                            assert_eq!(
                                band.contains(x, r_in),
                                in_ring(x.norm(), r_in),
                                "r_in {r_in}, ρ {rho:e}, θ {th}"
                            );
                        }
                    }
                }
            }
        }
    }

    /// The Jacobian of Eq. A1 against central differences of `force_at` (h = 1e-6: the
    /// truncation error O(h² f/ρ³) ≈ 1e-17 and the rounding error O(ε f/h) ≈ 2e-13 at
    /// f ≈ 1.7e-3, ρ ≈ 5, against entries of order f/ρ ≈ 3e-4; 1e-8 f/ρ leaves room for
    /// rounding and none for a missing term of size f/ρ).
    #[test]
    fn ring_jacobian_is_the_derivative_of_eq_a1() {
        for theta0 in [0.0, 0.4] {
            let r = RingForcing::new(5.0, 3e-4, -7e-4, EdgeRule::Frozen, &[])
                .unwrap()
                .oriented(theta0)
                .unwrap();
            for th in [0.1f64, 0.9, 2.0, 3.7, 5.5] {
                let x = Vec2::new(5.2 * th.cos(), 5.2 * th.sin());
                let j = r.jacobian_at(x);
                let h = 1e-6;
                for c in 0..2 {
                    let mut e = Vec2::zeros();
                    e[c] = h;
                    let fd = (r.force_at(x + e) - r.force_at(x - e)) / (2.0 * h);
                    for a in 0..2 {
                        let err = (fd[a] - j[(a, c)]).abs();
                        assert!(err < 1e-8 * 1.7e-3 / 5.2, "θ {th}, ({a}, {c}): {err:e}");
                    }
                }
                assert!((j - j.transpose()).norm() > 1e-6 * 1e-3, "not symmetric");
            }
        }
    }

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
        for (form, rule) in [
            ("dynamic-until-still", EdgeRule::DynamicUntilStill(20_000)),
            ("dynamic-until-still:300", EdgeRule::DynamicUntilStill(300)),
            ("dynamic-then-frozen", EdgeRule::default()),
        ] {
            assert_eq!(EdgeRule::parse(form).unwrap(), rule, "{form}");
            assert_eq!(EdgeRule::parse(&rule.to_string()).unwrap(), rule);
        }
        for bad in [
            "dynamic-until-still:0",
            "dynamic-until-still:x",
            "dynamic:5",
        ] {
            assert!(EdgeRule::parse(bad).is_err(), "{bad}");
        }
    }

    /// One disk chattering across the outer edge (`ρ − r_in = D/2 ± 1e-6`) with the rest at
    /// rest: `dynamic-until-still` freezes at the end of the second window (the first one
    /// that has a start to compare with), at the membership of that moment; a packing that
    /// moves by more than `STILL_DISPLACEMENT` per window, or stands still without a flip,
    /// stays dynamic up to its count.
    #[test]
    fn dynamic_until_still_freezes_once_only_the_edge_flips() {
        let r_in = 5.0;
        let edge = r_in + 0.5 * MEAN_DIAMETER;
        let at = |rho: f64| [Vec2::new(rho, 0.0), Vec2::new(0.0, 2.0)];
        let mut f = vec![Vec2::zeros(); 2];
        let mut run = |path: &dyn Fn(usize) -> [Vec2; 2]| {
            let start = path(0);
            let mut r = RingForcing::new(
                r_in,
                1e-3,
                0.0,
                EdgeRule::DynamicUntilStill(10 * STILL_WINDOW),
                &start,
            )
            .unwrap();
            let mut frozen_at = None;
            for k in 0..5 * STILL_WINDOW {
                r.add_forces(&path(k), &mut f);
                if frozen_at.is_none() && !r.is_dynamic() {
                    frozen_at = Some((r.evaluations, r.members()[0]));
                }
            }
            frozen_at
        };
        let chatter = |k: usize| at(edge + if k.is_multiple_of(2) { -1e-6 } else { 1e-6 });
        // evaluation 2000 is the 2000th call, k = 1999: outside, so frozen out of the ring
        assert_eq!(run(&chatter), Some((2 * STILL_WINDOW, false)));
        let creeping = |k: usize| {
            let mut p = chatter(k);
            p[1].x += 2.0 * STILL_DISPLACEMENT * k as f64 / STILL_WINDOW as f64;
            p
        };
        assert_eq!(run(&creeping), None);
        let resting = |_: usize| at(edge - 0.1);
        assert_eq!(run(&resting), None);
    }

    /// A snapshot at count N freezes the membership a `dynamic-then-frozen:N` rule freezes:
    /// on a disk that crosses the edge at every evaluation, the two agree for odd and even N,
    /// the resumed forcing is frozen and counts on from N, and no snapshot is taken at a count
    /// reached once the membership is frozen.
    #[test]
    fn a_snapshot_freezes_what_a_freeze_at_its_count_freezes() {
        let r_in = 5.0;
        let edge = r_in + 0.5 * MEAN_DIAMETER;
        let at = |k: usize| {
            let d = if k.is_multiple_of(2) { -1e-6 } else { 1e-6 };
            [Vec2::new(edge + d, 0.0), Vec2::new(0.0, r_in)]
        };
        let mut f = vec![Vec2::zeros(); 2];
        for n in [7usize, 8] {
            let mut frozen =
                RingForcing::new(r_in, 1e-3, 0.0, EdgeRule::DynamicThenFrozen(n), &at(0)).unwrap();
            let mut sampled =
                RingForcing::new(r_in, 1e-3, 0.0, EdgeRule::DynamicThenFrozen(100), &at(0))
                    .unwrap()
                    .with_snapshots(&[n, 200]);
            for k in 0..150 {
                frozen.add_forces(&at(k), &mut f);
                sampled.add_forces(&at(k), &mut f);
            }
            let snaps = sampled.take_snapshots();
            assert_eq!(snaps.len(), 1, "none at 200: frozen since 100");
            assert_eq!(snaps[0].evaluations, n);
            assert_eq!(snaps[0].pos, at(n).to_vec());
            let resumed = sampled.resumed(&snaps[0]);
            assert_eq!(resumed.members(), frozen.members(), "N = {n}");
            assert!(!resumed.is_dynamic());
            assert_eq!(resumed.evaluations, n);
        }
    }
}
