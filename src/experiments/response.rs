//! One relaxation of the ring experiment: a packing, the forcing of Eq. A1 switched on at once,
//! FIRE (or damped dynamics) on forces, and the stresses of Eqs. A2–A3 decomposed as in Eq. 1.
//!
//! Conventions of the measurement:
//! * σ^μ from disk–disk contacts only ([`WallTerm::Exclude`]), σ^{μ,init} from the packing as
//!   given.
//! * The arena's rigid-rotation zero mode is removed: the final state is turned back by the
//!   best-fit angle to the initial one (reported as `rotation`) before σ^b is measured, the
//!   applied forces and σ^l with it, so a rotated copy of a state gives the same σ^b.
//! * P and S of both tensors in the eigenbasis of σ^l ([`eigenbasis`]).
//! * If FIRE stagnates (typically a disk chattering across the ring's edge under dynamic
//!   membership), the final state is the last one reached; the response says so
//!   (`termination`, `chattering`) rather than looping to the iteration limit.
//! * Reversibility ([`ResponseSpec::unload`]): the forcing is removed and the final state
//!   relaxed again by the same method; the unloaded state's stress offsets (`residual_p_b`,
//!   `residual_s_b`) and the largest distance of an initial non-rattler from its initial
//!   position (rotation removed, `residual_displacement`) are recorded. The elastic rule of
//!   the elastic-subset reading ([`Response::is_elastic`]) uses the contacts kept and the
//!   stress offsets; the displacement is reported ([`Response::returned`]), not judged. The
//!   paper's reading fits every converged relaxation.

pub use crate::forcing::response_spec::{
    initial_state, Method, RelaxationRecord, ResponseSpec, ToleranceCheck,
};
use crate::forcing::{EdgeRule, RingForcing};
use crate::geometry::Vec2;
use crate::minimise::{
    Criteria, ExternalForce, NoExternal, Relaxation, System, Termination, Tolerance,
};
use crate::observables::load_bearing;
use crate::observables::ring_response::{
    measure, BackRotated, DisplacementStats, InitialState, StressResponse,
};
use crate::observables::ring_stress::decompose;
use crate::packing::Packing;
use crate::units::MEAN_DIAMETER;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// A disk that kept crossing the ring's edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChatteringDisk {
    pub id: usize,
    /// Times it entered or left the ring.
    pub flips: u32,
    /// `|ρ − r_in| − D/2` at the end: its distance from the ring's edge.
    pub edge_distance: f64,
    /// Its residual force.
    pub force: f64,
}

/// The measured response (CLI `respond --json` keys first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Response {
    /// Isotropic and dipolar amplitudes applied (Eq. A1).
    pub f0: f64,
    pub f2: f64,
    /// Orientation of the dipole θ0 (rad).
    pub theta0: f64,
    /// Edge rule used.
    pub edge: EdgeRule,
    /// σ^l and σ^b (Eqs. A2, A3, Eq. 1).
    #[serde(flatten)]
    pub stress: StressResponse,
    /// How the relaxation ended.
    #[serde(flatten)]
    pub relaxation: RelaxationRecord,
    /// How the disks moved and which contacts survived.
    #[serde(flatten)]
    pub displacement: DisplacementStats,
    /// The unloaded state ([`ResponseSpec::unload`]); every field `None` when not unloaded.
    #[serde(flatten)]
    pub unloading: Unloading,
    /// Disks that flipped membership at least twice, most flips first (at most 20).
    pub chattering: Vec<ChatteringDisk>,
}

impl Response {
    /// The response of a relaxation under `spec` (its amplitudes, orientation and edge rule)
    /// from what was measured at its end.
    pub fn of(
        spec: &ResponseSpec,
        stress: StressResponse,
        relaxation: RelaxationRecord,
        displacement: DisplacementStats,
        unloading: Unloading,
        chattering: Vec<ChatteringDisk>,
    ) -> Self {
        Response {
            f0: spec.f0,
            f2: spec.f2,
            theta0: spec.theta0,
            edge: spec.edge,
            stress,
            relaxation,
            displacement,
            unloading,
            chattering,
        }
    }
}

/// Which relaxations count toward the fits of Eq. 2 (`relax.count`, CLI `--count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CountRule {
    /// Converged with the forced disks still the ring of Eq. A1 ([`Response::converged`]):
    /// isojam's rule, the default.
    #[default]
    RingIntact,
    /// Every converged relaxation, wherever its forced disks went: what LAMMPS's runs count
    /// and, as far as the text says, what the paper counted ("Eq. 2 on every converged
    /// relaxation"). The ring's early stop would end relaxations this rule counts, so a scene
    /// under it runs without ([`CountRule::allows_early_stop`]).
    Converged,
}

impl CountRule {
    /// Whether `r` counts under this rule.
    pub fn counts(self, r: &Response) -> bool {
        match self {
            CountRule::RingIntact => r.converged(),
            CountRule::Converged => r.relaxation.termination == Termination::Converged,
        }
    }

    /// Whether the ring's early stop (which ends a relaxation once its ring is no longer
    /// intact) leaves every relaxation this rule counts as it would have ended.
    pub fn allows_early_stop(self) -> bool {
        self == CountRule::RingIntact
    }

    /// The rule's name as `--count` and `relax.count` spell it.
    pub fn name(self) -> &'static str {
        match self {
            CountRule::RingIntact => "ring-intact",
            CountRule::Converged => "converged",
        }
    }

    /// The rule named `name` (`ring-intact` or `converged`).
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "ring-intact" => Ok(CountRule::RingIntact),
            "converged" => Ok(CountRule::Converged),
            _ => Err(IsojamError::invalid(
                "count",
                name,
                "ring-intact or converged",
            )),
        }
    }
}

/// After unloading ([`ResponseSpec::unload`]), `None` each when not unloaded.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Unloading {
    /// The largest distance of an initial non-rattler from its initial position, rotation
    /// removed.
    pub residual_displacement: Option<f64>,
    /// `P_b` of the unloaded state (σ^b of Eq. A3 against the initial state, in the loaded
    /// eigenbasis of σ^l): the offset an irreversible change leaves in the measured `P_b`.
    pub residual_p_b: Option<f64>,
    /// `S_b` of the unloaded state, in the same basis.
    pub residual_s_b: Option<f64>,
}

/// The unloaded state is relaxed to this multiple of the loaded relaxation's force threshold:
/// forces balanced to 1e-8 of a contact force fix the offset to 1e-4 of the smallest signals
/// the scenes fit (f2 = 1e-6 in the tests), and the threshold stays meaningful when the
/// unloaded state unjams (one relative to its own vanishing mean contact force never is met).
pub const UNLOAD_THRESHOLD: f64 = 10.0;

impl Unloading {
    /// The offsets `unloaded` (the relaxed state with the forcing removed) keeps against
    /// `init`: σ^b at `r_shell` in the loaded response's `basis` (the eigenbasis of its σ^l),
    /// and the farthest initial non-rattler from home, rotation removed. Only σ^b and the
    /// positions are needed, not a full measurement.
    pub fn of(
        init: &crate::observables::ring_response::InitialState,
        unloaded: &mut System,
        basis: &nalgebra::Matrix2<f64>,
        r_in: f64,
        r_shell: f64,
    ) -> Unloading {
        let contacts = unloaded.contacts();
        let u = BackRotated::of(init, &unloaded.disks, contacts, r_in, r_shell);
        let stress = decompose(&u.sigma_b, basis);
        Unloading {
            residual_displacement: Some(u.farthest_from_home(init)),
            residual_p_b: Some(stress.p),
            residual_s_b: Some(stress.s),
        }
    }
}

/// Default of the elastic rule: at least 95 % of the initial contacts kept. A weakly jammed
/// packing loses a few contacts smoothly under small forcing (0.1–2 % at f2 ≤ 1e-4 on the
/// N = 500, Δφ = 0.03 packing of the stability map); a plastic avalanche loses 20 % or more at
/// once (24 % at f2 = 3e-4 there), so 5 % separates the two.
pub const ELASTIC_MIN_KEPT: f64 = 0.95;

/// Residual displacement (units of D) beyond which a response did not return geometrically
/// after unloading (relative tolerance 1e-9): an irreversible rearrangement. Measured gaps
/// between returning and non-returning responses:
/// * the three annealed 1700-disk Fig. 3b packings (ratio 8, f2 = ±1e-5…±1e-4): returned to
///   within 5e-8–4e-6 D; the two rearrangements stayed 0.235 D away although they kept
///   97.8 % of their contacts (the contact rule alone let them through);
/// * the three 1000-disk S4–S6 packings (ratio 2, 54 relaxations): 31 returned to within
///   8e-9–2.2e-5 D, 20 stayed 0.015–0.30 D away.
///
/// 1e-3 D lies well over an order of magnitude from both sides. The elastic rule judges such
/// a rearrangement by what it leaves in the stresses ([`ELASTIC_MAX_STRESS_OFFSET`]).
pub const ELASTIC_MAX_RESIDUAL: f64 = 1e-3;

/// Largest stress offset an unloaded response may keep, relative to its signal: `|P_b|` of
/// the unloaded state at most this fraction of the loaded `|P_b − P_l|` (the left side of the
/// fits of Eq. 2) and, under dipolar forcing, `|S_b|` of the unloaded state at most this
/// fraction of the loaded `|S_b|`.
///
/// Why a stress criterion: at paper sizes ([`ELASTIC_MAX_RESIDUAL`] alone) one soft spot per
/// packing flips under any forcing — the same 0.0402 D and 0.7145 D residual in five
/// relaxations of two 6700-disk packings at Δφ = 0.006, at amplitudes from 0.01 P_init — and
/// the displacement rule discarded 90–100 % of those relaxations while they kept 95–99.9 %
/// of their contacts. An irreversible change biases a point of a fit by about the offset it
/// leaves once unloaded; bounding that offset by 10 % of the point's own signal keeps the
/// bias below the fits' uncertainty (10–50 % from the packing scatter on the default scenes).
/// The 10 % is a choice, fixed before any fit under it was seen: on the default S4–S6 and
/// Fig. 3b scenes the offsets of the non-returning responses spread continuously from 1 % to
/// 10 times their signal (returning ones ≤ 0.8 %), so there is no gap to place it in.
///
/// Measured after the choice, on six 6700-disk Fig. 4a packings (r_in = 22, 0.01–0.1 P_init):
/// it admits 8 of 36 relaxations at Δφ = 0.006 (the same 8 as the displacement rule) and 16
/// of 36 at Δφ = 0.03 (13 before). At paper sizes most rearrangements leave offsets of 15 % to
/// 150 times the dipolar signal, so they do bias P_b; the fits without the unloading test are
/// reported beside the elastic ones ([`crate::experiments::run::ContactRuleFit`]).
pub const ELASTIC_MAX_STRESS_OFFSET: f64 = 0.1;

impl Response {
    /// The elastic rule fixed before any fit: the relaxation converged, kept at least
    /// `min_kept` of the initial contacts, and (when unloaded) left no stress offset above
    /// [`ELASTIC_MAX_STRESS_OFFSET`] of its signal. A lower kept fraction or a larger offset is
    /// a plastic rearrangement; a response may be elastic by this rule and still not return
    /// geometrically ([`Response::returned`]).
    pub fn is_elastic(&self, min_kept: f64) -> bool {
        let within = |offset: Option<f64>, signal: f64| {
            offset.is_none_or(|o| o.abs() <= ELASTIC_MAX_STRESS_OFFSET * signal.abs())
        };
        self.holds_contacts(min_kept)
            && within(
                self.unloading.residual_p_b,
                self.stress.p_b - self.stress.p_l,
            )
            && (self.f2 == 0.0 || within(self.unloading.residual_s_b, self.stress.s_b))
    }

    /// The contact part of the elastic rule alone: converged and kept at least `min_kept` of
    /// the initial contacts.
    pub fn holds_contacts(&self, min_kept: f64) -> bool {
        self.converged() && self.displacement.kept_fraction >= min_kept
    }

    /// A converged state of the ring experiment: forces balanced, and the forced disks still
    /// the ring of Eq. A1 ([`Response::ring_intact`]). The paper's reading fits every one.
    pub fn converged(&self) -> bool {
        self.relaxation.termination == Termination::Converged && self.relaxation.ring_intact
    }

    /// Whether every initial non-rattler came back to within [`ELASTIC_MAX_RESIDUAL`] once
    /// the forcing was removed (`None` when not unloaded).
    pub fn returned(&self) -> Option<bool> {
        self.unloading
            .residual_displacement
            .map(|d| d <= ELASTIC_MAX_RESIDUAL)
    }
}

/// The relaxed state of a response, for output.
pub struct ResponseState {
    /// Relaxed system (lab frame).
    pub system: System,
    /// Applied forces at the end, by disk (lab frame).
    pub applied: Vec<(usize, Vec2)>,
    /// Per-disk displacement (rotation removed).
    pub displacement: Vec<Vec2>,
    /// The relaxation record.
    pub relaxation: Relaxation,
}

/// Applies `spec` to `packing`, relaxes and measures.
pub fn respond(packing: &Packing, spec: &ResponseSpec) -> Result<(Response, ResponseState)> {
    respond_from(packing, &packing.disks.pos, spec)
}

/// Applies `spec` starting from positions `start` (a quasistatic ramp's previous state) and
/// measures against `packing`, the unforced initial state.
pub fn respond_from(
    packing: &Packing,
    start: &[Vec2],
    spec: &ResponseSpec,
) -> Result<(Response, ResponseState)> {
    spec.validate(packing.arena.r_out())?;
    let init = initial_state(packing);
    let loaded = relax_loaded(packing, start, spec, &[])?;
    measured(packing, start, spec, &init, loaded)
}

/// A relaxation on another path from the same start: the membership frozen after `freeze`
/// force evaluations of the relaxation's own path and FIRE restarted from rest there (as a
/// relaxation that stagnates on a chattering edge goes on), and what it measured.
#[derive(Debug)]
pub struct PathResponse {
    pub freeze: usize,
    pub response: Result<Response>,
    /// Wall-clock seconds of the resumed relaxation and its measurement.
    pub seconds: f64,
}

/// [`respond`] with path variants: the relaxation of `spec`, and for each count of `freezes`
/// at which its membership was still dynamic, the relaxation resumed from its state at that
/// count with the membership frozen there ([`PathResponse`]). A count the relaxation never
/// reached dynamically (it ended, or froze on a stall, before) would follow the same path: it
/// is not run, so path-agreeing relaxations (most small forcings, which converge within 2000
/// evaluations) cost nothing.
pub fn respond_sampled(
    packing: &Packing,
    spec: &ResponseSpec,
    freezes: &[usize],
) -> Result<(Response, Vec<PathResponse>)> {
    let start = &packing.disks.pos;
    spec.validate(packing.arena.r_out())?;
    let init = initial_state(packing);
    let mut loaded = relax_loaded(packing, start, spec, freezes)?;
    let snapshots = loaded.ring.take_snapshots();
    let ring = loaded.ring.clone();
    let (own, _) = measured(packing, start, spec, &init, loaded)?;
    let paths = snapshots
        .iter()
        .map(|snap| {
            let t0 = std::time::Instant::now();
            let response = relax_resumed(packing, spec, &ring, snap)
                .and_then(|l| measured(packing, start, spec, &init, l))
                .map(|(r, _)| r);
            PathResponse {
                freeze: snap.evaluations,
                response,
                seconds: t0.elapsed().as_secs_f64(),
            }
        })
        .collect();
    Ok((own, paths))
}

/// The response of `spec` on `packing` measured from the loaded state of a relaxation from
/// `start` (`init` the unforced initial state).
fn measured(
    packing: &Packing,
    start: &[Vec2],
    spec: &ResponseSpec,
    init: &InitialState,
    loaded: Loaded,
) -> Result<(Response, ResponseState)> {
    let criteria = spec.criteria();
    let Loaded {
        mut sys,
        ring,
        relaxation,
    } = loaded;
    // a diverged or non-finite state has no meaningful stress; a stagnated or unfinished one is
    // reported as such with the last state reached
    if matches!(
        relaxation.termination,
        Termination::NonFinite | Termination::Diverged
    ) {
        relaxation.into_result()?;
    }
    let applied = ring.applied(&sys.disks.pos);
    let r_shell = packing.arena.r_out();
    let contacts = sys.contacts();
    let m = measure(init, &sys.disks, contacts, &applied, &spec.shells(r_shell));
    let mut chattering: Vec<ChatteringDisk> = ring
        .flips()
        .iter()
        .enumerate()
        .filter(|(_, &f)| f >= 2)
        .map(|(id, &flips)| ChatteringDisk {
            id,
            flips,
            edge_distance: (sys.disks.pos[id].norm() - spec.r_in).abs() - 0.5 * MEAN_DIAMETER,
            force: sys.forces[id].norm(),
        })
        .collect();
    chattering.sort_by(|a, b| b.flips.cmp(&a.flips).then(a.id.cmp(&b.id)));
    chattering.truncate(20);
    // only a converged response is tested for reversibility (the others enter no fit); the
    // unloaded state is relaxed to [`UNLOAD_THRESHOLD`] × the loaded one's force threshold
    let ring_intact = crate::forcing::ring::ring_intact(&sys.disks.pos, ring.members(), spec.r_in);
    let tolerance_check = tolerance_check(
        packing,
        start,
        spec,
        (&mut sys, &relaxation),
        (m.boundary.p, m.boundary.s),
        init,
    )?;
    let unloading =
        if spec.unload && relaxation.termination == Termination::Converged && ring_intact {
            let mut unloaded = sys.clone();
            let anchored = Criteria {
                tolerance: Tolerance::Absolute(UNLOAD_THRESHOLD * relaxation.threshold),
                ..criteria
            };
            spec.relax(&mut unloaded, &mut NoExternal, anchored)?
                .into_result()?;
            Unloading::of(init, &mut unloaded, &m.basis, spec.r_in, r_shell)
        } else {
            Unloading::default()
        };
    let record = RelaxationRecord {
        iterations: relaxation.iterations,
        max_force: relaxation.max_force,
        threshold: relaxation.threshold,
        termination: relaxation.termination,
        ring_intact,
        tolerance_check,
    };
    let stress = StressResponse::of(&m, applied.len(), spec.r_in);
    let displacement = DisplacementStats::of(&m);
    let response = Response::of(spec, stress, record, displacement, unloading, chattering);
    Ok((
        response,
        ResponseState {
            system: sys,
            applied,
            displacement: m.displacement,
            relaxation,
        },
    ))
}

impl ResponseSpec {
    /// The stopping criteria of this spec's relaxations.
    fn criteria(&self) -> Criteria {
        Criteria {
            tolerance: self.ftol,
            max_iterations: self.max_iterations,
            stagnation_window: self.stagnation_window,
            ..Criteria::default()
        }
    }

    /// Relaxes `sys` under `external` by this spec's method.
    fn relax(
        &self,
        sys: &mut System,
        external: &mut dyn ExternalForce,
        criteria: Criteria,
    ) -> Result<Relaxation> {
        Ok(self
            .method
            .relaxer(self.fire, criteria)?
            .relax(sys, external, &mut ()))
    }
}

/// The loaded state of a response: the relaxed system, the forcing and how it ended.
struct Loaded {
    sys: System,
    ring: RingForcing,
    relaxation: Relaxation,
}

/// The forcing of `spec` switched on at positions `start` of `packing`, relaxed, with a
/// [`crate::forcing::ring::Snapshot`] at each evaluation count of `snapshots` reached under
/// dynamic membership.
fn relax_loaded(
    packing: &Packing,
    start: &[Vec2],
    spec: &ResponseSpec,
    snapshots: &[usize],
) -> Result<Loaded> {
    let mut sys = System::new(packing.field(), packing.disks.clone());
    sys.disks.pos = start.to_vec();
    let mut ring = RingForcing::new(spec.r_in, spec.f0, spec.f2, spec.edge, start)?
        .oriented(spec.theta0)?
        .with_early_stop(spec.early_stop)
        .with_snapshots(snapshots);
    let criteria = spec.criteria();
    // A disk chattering on the ring's edge stalls FIRE (2000 uphill steps in a row) before the
    // edge rule's count freezes the membership (seen from |f2| = 1e-4 at ratio 2, 6700 disks):
    // the membership is frozen there and the relaxation goes on. A frozen ring can flow under
    // strong forcing (47 D, to the wall, at |f2| = 1e-3): `ring_intact` records whether the
    // forced disks still form the ring of Eq. A1 at the end; with `early_stop` the relaxation
    // ends as soon as they do not (`RingFlowed`), since it can no longer count, or as soon as a
    // forced disk is 5 D from its start (`RingStreaming`, measured not to count).
    let mut relaxation = spec.relax(&mut sys, &mut ring, criteria)?;
    if relaxation.termination == Termination::Stagnated && ring.freeze() {
        // the iteration limit holds for the whole relaxation, both stages
        let first = relaxation.iterations;
        let rest = Criteria {
            max_iterations: criteria.max_iterations.saturating_sub(first).max(1),
            ..criteria
        };
        relaxation = spec.relax(&mut sys, &mut ring, rest)?;
        relaxation.iterations += first;
    }
    Ok(Loaded {
        sys,
        ring,
        relaxation,
    })
}

/// The relaxation of `spec` on `packing` resumed from `snap` (a snapshot of `ring`, the
/// relaxation's forcing) with the membership frozen there and FIRE from rest; its iterations
/// count the evaluations before the snapshot, and the iteration limit holds for both parts.
fn relax_resumed(
    packing: &Packing,
    spec: &ResponseSpec,
    ring: &RingForcing,
    snap: &crate::forcing::ring::Snapshot,
) -> Result<Loaded> {
    let mut sys = System::new(packing.field(), packing.disks.clone());
    sys.disks.pos.clone_from(&snap.pos);
    let mut ring = ring.resumed(snap);
    let criteria = spec.criteria();
    let rest = Criteria {
        max_iterations: criteria
            .max_iterations
            .saturating_sub(snap.evaluations)
            .max(1),
        ..criteria
    };
    let mut relaxation = spec.relax(&mut sys, &mut ring, rest)?;
    relaxation.iterations += snap.evaluations;
    Ok(Loaded {
        sys,
        ring,
        relaxation,
    })
}

/// The overdamped method's check of its own convergence ([`ToleranceCheck`]) on a response
/// whose loaded end state is `sys` with boundary stress `(P_b, S_b)`; `None` for the other
/// methods. The same start is relaxed again with `rtol`, `atol` ÷ 10 and measured the same way;
/// contacts are compared over the load-bearing networks ([`load_bearing`] above the first
/// relaxation's force threshold: measured on `reference/packing_700` at f2 = 1e-5, the two end
/// states differed only by a contact of overlap 4e-10 D, force 4e-15, and by a rattler that
/// touched two neighbours in one of them, while no other disk moved by more than 9e-10 D).
fn tolerance_check(
    packing: &Packing,
    start: &[Vec2],
    spec: &ResponseSpec,
    loaded: (&mut System, &Relaxation),
    stress: (f64, f64),
    init: &InitialState,
) -> Result<Option<ToleranceCheck>> {
    let Method::Overdamped(p) = spec.method else {
        return Ok(None);
    };
    let (
        sys,
        &Relaxation {
            termination,
            threshold,
            ..
        },
    ) = loaded;
    if !p.check_tightened {
        return Ok(Some(ToleranceCheck::Off));
    }
    if termination != Termination::Converged {
        return Ok(Some(ToleranceCheck::Unconverged));
    }
    let tight = ResponseSpec {
        method: Method::Overdamped(p.tightened()),
        ..*spec
    };
    let mut t = relax_loaded(packing, start, &tight, &[])?;
    let n = sys.disks.len();
    let a = load_bearing(n, &sys.contacts(), threshold);
    let contacts = t.sys.contacts();
    let b = load_bearing(n, &contacts, threshold);
    let applied = t.ring.applied(&t.sys.disks.pos);
    let shells = spec.shells(packing.arena.r_out());
    let m = measure(init, &t.sys.disks, contacts, &applied, &shells);
    let gap = sys
        .disks
        .pos
        .iter()
        .zip(&t.sys.disks.pos)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    Ok(Some(ToleranceCheck::made(
        t.relaxation.termination,
        a.symmetric_difference(&b).count(),
        stress,
        (m.boundary.p, m.boundary.s),
        gap,
    )))
}
