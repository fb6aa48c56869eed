//! Generation of a jammed packing at a requested distance above its own jamming point, or at a
//! requested pressure, by one of two protocols.

use super::anneal::{anneal, AnnealParams};
use super::initial::random_state;
use super::jamming::{
    brackets, find_jamming_point, set_packing_fraction, JammingPoint, JammingSearch,
};
use super::pressure::{PressureProtocol, PressureSearch};
pub use super::protocol::{Protocol, Target};
use super::record::{Cost, JammingReadings, Packing, PackingMeta, RecordSpec};
use crate::contact::{ForceField, Law};
use crate::geometry::WallCurvature;
use crate::minimise::Relaxer;
use crate::minimise::{
    Criteria, Fire, FireParams, NoExternal, Observer, Relaxation, System, Tolerance,
};
use crate::observables::pressure;
use crate::{IsojamError, Result};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// The largest packing one process generates: 4e6 disks is ~2 GB of neighbour lists and
/// buffers; larger systems belong on a cluster (the LAMMPS decks).
pub const MAX_DISKS: usize = 4_000_000;

/// Everything that defines a packing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PackingSpec {
    /// Number of disks, ≥ 2.
    pub n: usize,
    /// Contact law.
    pub law: Law,
    /// Wall `R_eff` convention.
    pub wall: WallCurvature,
    /// Target Δφ or pressure.
    pub target: Target,
    /// Seed of the initial state and of the annealing noise.
    pub seed: u64,
    /// Generation protocol.
    pub protocol: Protocol,
    /// Search the packing's own jamming point also for a pressure target (a
    /// [`Target::Dphi`] always does): slower, and records `φ − φ_J` beside Δφ from P and Z.
    pub own_jamming_point: bool,
    /// The secant search of a pressure target without φ_J ([`super::pressure`]).
    pub pressure_search: PressureSearch,
    /// Force tolerance of the final relaxation.
    pub ftol: Tolerance,
    /// FIRE parameters.
    pub fire: FireParams,
    /// Jamming-point search.
    pub search: JammingSearch,
    /// Annealing (used by [`Protocol::Anneal`]).
    pub anneal: AnnealParams,
}

impl PackingSpec {
    /// Defaults for `n` disks of `law` at `target`; FIRE's step is the law's default.
    pub fn new(n: usize, law: Law, target: Target) -> Self {
        PackingSpec {
            n,
            law,
            wall: WallCurvature::default(),
            target,
            seed: 1,
            protocol: Protocol::Quench,
            own_jamming_point: false,
            pressure_search: PressureSearch::default(),
            ftol: Tolerance::default(),
            fire: FireParams::for_law(law),
            search: JammingSearch {
                resolution: match target {
                    Target::Dphi(d) if d.is_finite() => (d / 60.0).clamp(1e-5, 1e-3),
                    _ => 1e-5,
                },
                ..JammingSearch::default()
            },
            anneal: AnnealParams::default(),
        }
    }

    /// Checks every user-facing range.
    pub fn validate(&self) -> Result<()> {
        if !(2..=MAX_DISKS).contains(&self.n) {
            return Err(IsojamError::invalid(
                "n",
                self.n,
                format!("an integer in [2, {MAX_DISKS}] (one process holds every disk, its contacts and neighbour list in memory)"),
            ));
        }
        let ftol = match self.ftol {
            Tolerance::Relative(v) | Tolerance::Absolute(v) => v,
        };
        if let Tolerance::Relative(v) = self.ftol {
            if !(v > 0.0 && v < 1.0) {
                return Err(IsojamError::invalid(
                    "ftol",
                    v,
                    "in (0, 1): max|F| below a fraction of the mean contact force (>= 1 is not a balanced packing)",
                ));
            }
        } else if !(ftol > 0.0 && ftol.is_finite()) {
            return Err(IsojamError::invalid("ftol-abs", ftol, "finite and > 0"));
        } else if let Target::Pressure(p) = self.target {
            // the mean contact force of a disk packing at pressure P is ≈ 0.8 P D
            if ftol >= p {
                return Err(IsojamError::invalid(
                    "ftol-abs",
                    ftol,
                    format!("below the target pressure {p:.3e} (the mean contact force is ≈ 0.8 P D: a larger max|F| is not a balanced packing)"),
                ));
            }
        }
        match self.target {
            Target::Dphi(d) if !(d > 0.0 && d < 0.5) => {
                return Err(IsojamError::invalid("dphi", d, "0 < dphi < 0.5"))
            }
            // φ_J is only known to within the final bracket width: a smaller Δφ cannot be told
            // from an unjammed state (relaxations within one bracket width of φ_J end neither
            // converged nor unjammed, see `experiments::stability_map`)
            Target::Dphi(d) if d < self.search.resolution => {
                return Err(IsojamError::invalid(
                    "dphi",
                    d,
                    format!(
                        ">= the jamming-point resolution {:e} (φ_J is known only to within it)",
                        self.search.resolution
                    ),
                ))
            }
            Target::Pressure(p) if !(p > 0.0 && p.is_finite()) => {
                return Err(IsojamError::invalid("pressure", p, "finite and > 0"))
            }
            _ => {}
        }
        self.fire.validate()?;
        self.pressure_search.validate()?;
        if self.protocol == Protocol::Anneal {
            self.anneal.validate()?;
        }
        Ok(())
    }
}

/// A jammed state at its own jamming point, produced by the spec's protocol.
pub struct JammedState {
    /// The system at φ_J (last probe of the search).
    pub system: System,
    /// The jamming point.
    pub jamming: JammingPoint,
}

/// Runs the spec's protocol up to the jamming point (random start, search, annealing).
pub fn jammed_state(spec: &PackingSpec, observer: &mut dyn Observer) -> Result<JammedState> {
    spec.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let (disks, arena) = random_state(spec.n, spec.search.phi_start, spec.wall, &mut rng)?;
    let mut system = System::new(
        ForceField {
            law: spec.law,
            arena,
        },
        disks,
    );
    let first_search = match spec.protocol {
        Protocol::Quench => spec.search,
        Protocol::Anneal => spec.anneal.coarse(&spec.search, anneal_dphi(spec.target)),
    };
    let mut jamming = find_jamming_point(&mut system, spec.fire, &first_search, observer)?;
    if spec.protocol == Protocol::Anneal {
        jamming = anneal(
            &mut system,
            jamming,
            anneal_dphi(spec.target),
            &spec.anneal,
            spec.fire,
            &spec.search,
            &mut rng,
            observer,
        )?;
    }
    Ok(JammedState { system, jamming })
}

/// Δφ scale of the annealing cycles: the target Δφ, or 0.01 for a pressure target.
fn anneal_dphi(target: Target) -> f64 {
    match target {
        Target::Dphi(d) => d,
        Target::Pressure(_) => 0.01,
    }
}

/// Generates a packing from `spec`: a pressure target without `own_jamming_point` by the
/// paper's protocol ([`super::pressure`]), anything else through the jamming-point search.
pub fn generate(spec: &PackingSpec, observer: &mut dyn Observer) -> Result<Packing> {
    match spec.target {
        Target::Pressure(p) if !spec.own_jamming_point => at_pressure(spec, p, observer),
        target => {
            let state = jammed_state(spec, observer)?;
            compress(state, spec, target, observer)
        }
    }
}

/// The random state the paper's protocol starts from ([`generate`] with a pressure target draws
/// the same disks from the same seed): what a generation deck for another engine starts from.
pub fn pressure_start(spec: &PackingSpec) -> Result<Packing> {
    spec.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let (disks, arena) = random_state(spec.n, spec.pressure_search.phi_start, spec.wall, &mut rng)?;
    Ok(Packing::from_disks(
        disks,
        arena,
        spec.law,
        spec.protocol,
        spec.seed,
        format!("isojam random start (seed {})", spec.seed),
    ))
}

/// The paper's protocol: random disks grown to pressure `p`, annealed there (with
/// [`Protocol::Anneal`]), relaxed; no jamming point.
fn at_pressure(spec: &PackingSpec, p: f64, observer: &mut dyn Observer) -> Result<Packing> {
    spec.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let (disks, arena) = random_state(spec.n, spec.pressure_search.phi_start, spec.wall, &mut rng)?;
    let mut sys = System::new(
        ForceField {
            law: spec.law,
            arena,
        },
        disks,
    );
    let protocol = PressureProtocol {
        exponent: spec.law.force_exponent(),
        fire: spec.fire,
        tolerance: spec.ftol,
        search: spec.pressure_search,
        anneal: (spec.protocol == Protocol::Anneal).then_some(spec.anneal),
    };
    let run = protocol.run(&mut sys, p, &mut rng, observer)?;
    record(
        spec,
        sys,
        &run.relaxation,
        None,
        Generation {
            iterations: run.iterations,
            langevin_steps: run.langevin_steps,
            probes: 0,
            checks: 0,
            shift: 0.0,
        },
    )
}

/// Packings of one jammed state at several Δφ: the protocol runs once, then each Δφ is reached
/// from the state at φ_J (so the series differs only in compression).
pub fn generate_series(
    spec: &PackingSpec,
    dphis: &[f64],
    observer: &mut dyn Observer,
) -> Result<Vec<Packing>> {
    for &d in dphis {
        PackingSpec {
            target: Target::Dphi(d),
            ..*spec
        }
        .validate()?;
    }
    let state = jammed_state(spec, observer)?;
    dphis
        .iter()
        .map(|&d| {
            let copy = JammedState {
                system: state.system.clone(),
                jamming: state.jamming,
            };
            compress(copy, spec, Target::Dphi(d), observer)
        })
        .collect()
}

/// Sets φ and relaxes with `fire`, adding its iterations to `iterations`.
fn relax_at(
    fire: &Fire,
    sys: &mut System,
    phi: f64,
    observer: &mut dyn Observer,
    iterations: &mut usize,
) -> Result<Relaxation> {
    set_packing_fraction(sys, phi)?;
    let r = fire.relax(sys, &mut NoExternal, observer).into_result()?;
    *iterations += r.iterations;
    Ok(r)
}

/// How far the re-searched φ_J may move and still count as unchanged: 2 % of Δφ or two
/// bracket widths.
fn check_band(spec: &PackingSpec, dphi: f64) -> f64 {
    (0.02 * dphi).max(2.0 * spec.search.resolution)
}

/// The jamming point of a copy of `sys` (compressed to `φ_J + Δφ`), searched from
/// `previous + band` in steps of the band, so that an unchanged φ_J costs a few probes.
fn own_jamming_point(
    sys: &System,
    spec: &PackingSpec,
    previous: f64,
    dphi: f64,
    observer: &mut dyn Observer,
) -> Result<JammingPoint> {
    let mut copy = sys.clone();
    let band = check_band(spec, dphi);
    let search = JammingSearch {
        phi_start: previous + band,
        step: band,
        ..spec.search
    };
    find_jamming_point(&mut copy, spec.fire, &search, observer)
}

/// Compresses a jammed state to `target`, relaxes it and records it.
pub fn compress(
    state: JammedState,
    spec: &PackingSpec,
    target: Target,
    observer: &mut dyn Observer,
) -> Result<Packing> {
    let JammedState {
        system: mut sys,
        jamming: mut jp,
    } = state;
    let dphi_scale = anneal_dphi(target);
    let fire = Fire::new(
        spec.fire,
        Criteria {
            tolerance: spec.ftol,
            max_iterations: spec.search.max_iterations,
            ..Criteria::default()
        },
    )?;
    let mut iterations = jp.iterations;
    let mut checks = 0;
    let first_phi_j = jp.phi_j;
    let relaxation = match target {
        Target::Dphi(d) => {
            let mut r = relax_at(&fire, &mut sys, jp.phi_j + d, observer, &mut iterations)?;
            // Compression can rearrange a marginal packing and move its jamming point. Check
            // that the compressed configuration still jams within ±band of φ_J (two probes
            // away from φ_J, see `brackets`); when it does not, search its own jamming point
            // again and recompress, at most `final_checks` times.
            while checks < spec.search.final_checks {
                checks += 1;
                let band = check_band(spec, d);
                let test = brackets(
                    &sys,
                    jp.phi_j - band,
                    jp.phi_j + band,
                    spec.fire,
                    &spec.search,
                    observer,
                )?;
                iterations += test.iterations;
                jp.probes += test.probes;
                if test.holds {
                    break;
                }
                let own = own_jamming_point(&sys, spec, jp.phi_j, d, observer)?;
                iterations += own.iterations;
                jp = JammingPoint {
                    probes: jp.probes + own.probes,
                    iterations: jp.iterations,
                    ..own
                };
                if checks == spec.search.final_checks {
                    break;
                }
                r = relax_at(&fire, &mut sys, jp.phi_j + d, observer, &mut iterations)?;
            }
            r
        }
        Target::Pressure(p_target) => {
            let measure = |sys: &mut System| {
                let c = sys.contacts();
                pressure(&sys.disks, &c, &sys.field.arena)
            };
            let (mut d0, mut r) = (
                dphi_scale,
                relax_at(
                    &fire,
                    &mut sys,
                    jp.phi_j + dphi_scale,
                    observer,
                    &mut iterations,
                )?,
            );
            let mut p0 = measure(&mut sys);
            // secant iteration on ln P(ln Δφ); the law's exponent only seeds the first step
            let mut slope = spec.law.force_exponent();
            let mut done = false;
            for _ in 0..30 {
                if (p0 / p_target - 1.0).abs() < 1e-3 {
                    done = true;
                    break;
                }
                let d1 = (d0 * (p_target / p0).powf(1.0 / slope)).clamp(1e-7, 0.45);
                r = relax_at(&fire, &mut sys, jp.phi_j + d1, observer, &mut iterations)?;
                let p1 = measure(&mut sys);
                if p1 > 0.0 && p0 > 0.0 && (d1 / d0).ln().abs() > 1e-12 {
                    slope = ((p1 / p0).ln() / (d1 / d0).ln()).clamp(0.3, 5.0);
                }
                d0 = d1;
                p0 = p1;
            }
            if !done {
                return Err(IsojamError::NotConverged {
                    what: "pressure target".into(),
                    detail: format!("reached P = {p0:e} for target {p_target:e}"),
                });
            }
            r
        }
    };
    record(
        spec,
        sys,
        &relaxation,
        Some(jp),
        Generation {
            iterations,
            langevin_steps: if spec.protocol == Protocol::Anneal {
                spec.anneal.cycles * (spec.anneal.hold_steps + spec.anneal.cool_steps)
            } else {
                0
            },
            probes: jp.probes,
            checks,
            shift: jp.phi_j - first_phi_j,
        },
    )
}

/// Counts of a generation, for its record.
struct Generation {
    iterations: usize,
    langevin_steps: usize,
    probes: usize,
    checks: usize,
    shift: f64,
}

/// The packing of the relaxed state of `sys` with its record ([`PackingMeta::measure`]), at
/// its own jamming point `jp` when searched; an unjammed final state is refused.
fn record(
    spec: &PackingSpec,
    mut sys: System,
    relaxation: &Relaxation,
    jp: Option<JammingPoint>,
    counts: Generation,
) -> Result<Packing> {
    if relaxation.energy / (sys.disks.len() as f64) < spec.search.energy_floor {
        return Err(IsojamError::NotConverged {
            what: "packing".into(),
            detail: "the final state is unjammed (energy per disk below the floor)".into(),
        });
    }
    let meta = PackingMeta::measure(
        &mut sys,
        RecordSpec {
            target: Some(spec.target),
            ..RecordSpec::of(spec.n, spec.law, spec.wall, spec.protocol, spec.seed)
        },
        JammingReadings {
            phi_j: jp.map(|j| j.phi_j),
            phi_j_checks: counts.checks,
            phi_j_shift: counts.shift,
            dphi: None,
        },
        Some(relaxation.threshold),
        Cost {
            iterations: counts.iterations,
            langevin_steps: Some(counts.langevin_steps),
            jamming_probes: counts.probes,
            seconds: 0.0,
        },
        None,
    );
    Ok(Packing {
        arena: sys.field.arena,
        disks: sys.disks,
        meta,
    })
}
