//! Stability map (issue #6 §4): each method pushed past its measured limit reports a typed
//! failure (a `Termination`, a typed error, the elastic flag), never a silent number; and the
//! map the audit draws finds no silent failure. One N = 500 Hertz packing at Δφ = 0.03
//! (seed 1, ≈ 5 s to generate) is shared by the tests; the limits quoted are measured on it.

use isojam::contact::Law;
use isojam::experiments::response::{respond, ResponseSpec, ELASTIC_MIN_KEPT};
use isojam::experiments::stability_map::{
    harmonic_steps, stability_map_on, MapSpec, Outcome, SCANS,
};
use isojam::minimise::Relaxer;
use isojam::minimise::{
    Criteria, DampedDynamics, DampedParams, Fire, FireParams, NoExternal, Relaxation, System,
    Termination, Tolerance,
};
use isojam::packing::{generate, set_packing_fraction, Packing, PackingSpec, Target};
use isojam::theory::continuum::{
    alpha, alpha_thin_ring_slope, rho_from_ratio, PoissonMode, PowerLaw,
};
use isojam::theory::hebraud_lequeux::time_solver::{
    explicit_step_bound, solve_steady, Grid, Initial, Options, Scheme,
};
use isojam::theory::TheoryError;
use isojam::IsojamError;
use std::sync::OnceLock;

fn packing() -> &'static Packing {
    static P: OnceLock<Packing> = OnceLock::new();
    P.get_or_init(|| generate(&MapSpec::default().packing_spec(), &mut ()).unwrap())
}

/// A linear-stability probe of the relaxed packing: unreachable tolerance, 3000 iterations.
fn probe(relax: impl Fn(Criteria, &mut System) -> Relaxation) -> Relaxation {
    let p = packing();
    let mut sys = System::new(p.field(), p.disks.clone());
    let criteria = Criteria {
        tolerance: Tolerance::Absolute(f64::MIN_POSITIVE),
        max_iterations: 3000,
        ..Criteria::default()
    };
    relax(criteria, &mut sys)
}

fn fire(dt: f64) -> Relaxation {
    probe(|c, sys| {
        Fire::new(FireParams::with_dt(dt), c)
            .unwrap()
            .relax(sys, &mut NoExternal, &mut ())
    })
}

fn damped(dt: f64) -> Relaxation {
    probe(|c, sys| {
        DampedDynamics::new(DampedParams { dt, gamma: 0.2 }, c)
            .unwrap()
            .relax(sys, &mut NoExternal, &mut ())
    })
}

/// Damped (velocity Verlet, γ = 0.2, the drag in both half-kicks as LAMMPS): stable at
/// dt = 1.75, diverged at 1.8, inside the harmonic bracket [Gershgorin 1.55, stiffest pair
/// 3.12]. FIRE: stable at 2.8 (its step halving
/// rescues it), diverged at 2.9 (2.9/3.0 on the packing of the 1e-6 jamming probes; round-off passes ×1e6 within the 20 steps before it may
/// shrink dt). A diverged end is `Termination::Diverged` and `into_result` is a typed
/// `NotRelaxed` naming it.
#[test]
fn time_steps_beyond_the_limit_diverge_and_say_so() {
    let h = harmonic_steps(packing());
    assert!(h.gershgorin < 1.75 && 1.8 < h.pair, "{h:?}");
    assert_eq!(damped(1.75).termination, Termination::MaxIterations);
    let d = damped(1.8);
    assert_eq!(d.termination, Termination::Diverged, "{d:?}");
    assert_eq!(fire(2.8).termination, Termination::MaxIterations);
    let f = fire(2.9);
    assert_eq!(f.termination, Termination::Diverged, "{f:?}");
    match f.into_result() {
        Err(IsojamError::NotRelaxed { reason, .. }) => assert_eq!(reason, "diverged"),
        other => panic!("expected NotRelaxed, got {other:?}"),
    }
    // far beyond the limit as well: never a finite "converged"
    for dt in [10.0, 100.0] {
        assert_eq!(fire(dt).termination, Termination::Diverged);
        assert_eq!(damped(dt).termination, Termination::Diverged);
    }
}

fn hl(dt: f64) -> Options {
    Options {
        scheme: Scheme::Explicit,
        dt0: dt,
        grid: Grid {
            n_per_unit: 50,
            ..Grid::default()
        },
        initial: Initial::Fluidised,
        max_steps: 5000,
        ..Options::default()
    }
}

/// The explicit Hébraud–Lequeux scheme: stable at dt = 6e-5 (5000 steps end `NotConverged`,
/// the budget), a typed `UnstableStep` at 7e-5; the positivity bound is 6.35e-5.
#[test]
fn explicit_hebraud_lequeux_beyond_its_step_limit_is_a_typed_error() {
    let bound = explicit_step_bound(1.0, 0.0, 0.1, &hl(1e-5)).unwrap();
    assert!((6e-5..7e-5).contains(&bound), "{bound:e}");
    let stable = solve_steady(1.0, 0.0, 0.1, &hl(6e-5), false).unwrap_err();
    assert!(
        matches!(stable, TheoryError::NotConverged { .. }),
        "{stable}"
    );
    for dt in [7e-5, 1e-3, 1.0] {
        let e = solve_steady(1.0, 0.0, 0.1, &hl(dt), false).unwrap_err();
        assert!(matches!(e, TheoryError::UnstableStep { .. }), "{dt}: {e}");
    }
}

/// Decompressed below its φ_J the packing relaxes to the energy floor with every disk a
/// rattler (`Termination::EnergyFloor`); above it by 1e-3 it converges with Z_nr > 4. A target
/// Δφ below the jamming-point resolution is refused by the generator with a typed error.
#[test]
fn unjamming_is_reported_as_unjammed() {
    let p = packing();
    let relax = |dphi: f64| {
        let mut sys = System::new(p.field(), p.disks.clone());
        set_packing_fraction(&mut sys, p.meta.state.jamming.phi_j.unwrap() + dphi).unwrap();
        let criteria = Criteria {
            tolerance: Tolerance::Relative(1e-6),
            max_iterations: 40_000,
            energy_floor: Some(1e-16),
            ..Criteria::default()
        };
        let r = Fire::new(FireParams::default(), criteria).unwrap().relax(
            &mut sys,
            &mut NoExternal,
            &mut (),
        );
        let stats = isojam::observables::NetworkStats::of(sys.disks.len(), &sys.contacts());
        (r.termination, stats)
    };
    let (t, s) = relax(-1e-3);
    assert_eq!(t, Termination::EnergyFloor);
    assert_eq!(s.n_rattlers, p.meta.spec.n);
    let (t, s) = relax(1e-3);
    assert_eq!(t, Termination::Converged);
    assert!(s.z_nonrattler > 4.0, "{s:?}");
    let e = PackingSpec::new(300, Law::Hertz, Target::Dphi(1e-6))
        .validate()
        .unwrap_err();
    match e {
        IsojamError::InvalidParameter { name, .. } => assert_eq!(name, "dphi"),
        other => panic!("expected InvalidParameter, got {other}"),
    }
}

/// Ring forcing at r_out/r_in = 2: f2 = 1e-6 is elastic (99.9 % of contacts kept); f2 = 1e-3
/// is a plastic avalanche (72 % kept, Z_cons 4.54 → 3.26) and is flagged not elastic.
#[test]
fn plastic_forcing_is_flagged_and_tiny_forcing_is_not() {
    let p = packing();
    let run = |f2: f64| {
        let mut s = ResponseSpec::new(p.meta.spec.law, p.arena.r_out() / 2.0, 0.0, f2);
        s.max_iterations = 30_000;
        s.stagnation_window = 10_000;
        respond(p, &s).unwrap().0
    };
    let tiny = run(1e-6);
    assert!(tiny.is_elastic(ELASTIC_MIN_KEPT), "{tiny:?}");
    let large = run(1e-3);
    assert!(!large.is_elastic(ELASTIC_MIN_KEPT), "{large:?}");
    assert!(
        large.displacement.kept_fraction < 0.8
            && large.displacement.z_cons < tiny.displacement.z_cons - 1.0
    );
}

/// α of Eq. 4 as r_out/r_in → 1: finite and linear in ρ − 1, with the slope of
/// `alpha_thin_ring_slope` (relative deviation ≈ 0.6 (ρ − 1)); ρ = 1 and r_out/r_in = 1 are
/// typed errors naming `rho` and `ratio`.
#[test]
fn alpha_has_a_finite_thin_ring_limit_and_refuses_rho_one() {
    let law = PowerLaw::HERTZ;
    for dphi in [1e-3, 0.01, 0.1] {
        let slope = alpha_thin_ring_slope(&law, dphi, PoissonMode::Exact).unwrap();
        assert!(slope.is_finite() && slope > 0.0);
        for x in [1e-2, 1e-4, 1e-8, 1e-12] {
            let rho = rho_from_ratio(1.0 + x).unwrap();
            let a = alpha(&law, dphi, rho, PoissonMode::Exact).unwrap().alpha;
            let rel = a / ((rho - 1.0) * slope) - 1.0;
            assert!(rel.abs() <= rho - 1.0 + 1e-9, "Δφ {dphi}, x {x}: {rel:e}");
        }
    }
    let e = alpha(&law, 0.01, 1.0, PoissonMode::Exact).unwrap_err();
    assert!(
        matches!(&e, TheoryError::InvalidParameter { name: "rho", .. }),
        "{e}"
    );
    let e = rho_from_ratio(1.0).unwrap_err();
    assert!(
        matches!(&e, TheoryError::InvalidParameter { name: "ratio", .. }),
        "{e}"
    );
}

/// The map the audit draws, on the shared packing with a reduced scan: every scan has a
/// healthy and a failing row, no row is a silent failure, and the figure is titled.
#[test]
fn the_map_sees_every_failure() {
    let spec = MapSpec {
        fire_dt: vec![1.0, 3.0],
        damped_dt: vec![1.0, 2.0],
        hl_dt: vec![3e-5, 1e-3],
        unjam_dphi: vec![0.01, -1e-3],
        generator_dphi: vec![1e-3, 1e-6],
        f2: vec![1e-6, 1e-3],
        alpha_ratio_excess: vec![0.1, 0.0],
        ..MapSpec::default()
    };
    let t0 = std::time::Instant::now();
    let map = stability_map_on(packing(), &spec).unwrap();
    assert!(t0.elapsed().as_secs_f64() < 10.0);
    assert!(map.rows.iter().all(|r| r.detected), "{:#?}", map.rows);
    for l in map.limits() {
        let s = l.scan;
        assert!(l.last_ok.is_some(), "{} has no healthy row", s.method);
        let fail = l.first_failure.expect("a failing row");
        assert!(fail.outcome.is_failure());
        if s.method == "hebraud_lequeux" || s.method == "alpha" || s.method == "generate" {
            assert!(matches!(fail.outcome, Outcome::Error(_)), "{fail:?}");
        }
    }
    assert_eq!(map.limits().len(), SCANS.len());
    let svg = isojam::audit::report::stability::plot(&map).unwrap();
    assert!(svg.contains("Stability map"));
    let md =
        isojam::audit::report::document::markdown(&isojam::audit::report::stability::section(&map));
    assert!(md.contains("## Stability map") && !md.contains("NaN"));
}

/// Regression (the ring scan built its spec with `ResponseSpec::new`, so it relaxed every
/// packing at the Hertz FIRE step, a harmonic one too): on a harmonic packing the scan's ring
/// relaxation is the one a spec built for the harmonic law gives (the same iterations).
#[test]
fn the_ring_scan_relaxes_a_harmonic_packing_at_its_own_step() {
    let mut ps = PackingSpec::new(200, Law::Harmonic, Target::Dphi(0.03));
    ps.seed = 2;
    let p = generate(&ps, &mut ()).unwrap();
    let spec = MapSpec {
        fire_dt: vec![],
        damped_dt: vec![],
        hl_dt: vec![],
        unjam_dphi: vec![],
        generator_dphi: vec![],
        alpha_ratio_excess: vec![],
        f2: vec![1e-5],
        ..MapSpec::default()
    };
    let map = stability_map_on(&p, &spec).unwrap();
    let ring = map
        .rows
        .iter()
        .find(|r| r.parameter == "f2")
        .expect("the ring scan's row");
    let mut s = ResponseSpec::new(Law::Harmonic, p.arena.r_out() / spec.ring_ratio, 0.0, 1e-5);
    s.max_iterations = spec.response_budget;
    s.stagnation_window = spec.response_budget / 3;
    let want = respond(&p, &s).unwrap().0;
    let expected = format!(
        "{} after {} iterations,",
        want.relaxation.termination, want.relaxation.iterations
    );
    assert!(
        ring.detail.starts_with(&expected),
        "{} / {expected}",
        ring.detail
    );
}
