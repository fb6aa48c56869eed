//! Relaxation methods: both reach force balance on the same start state and agree; every
//! failure mode ends in its typed termination (divergence above the stability limit,
//! chattering across a force discontinuity, the iteration limit), and bad parameters are errors.

use isojam::contact::{ForceField, Law};
use isojam::geometry::Vec2;
use isojam::minimise::Relaxer;
use isojam::minimise::{
    Criteria, DampedDynamics, DampedParams, Fire, FireParams, NoExternal, System, Termination,
    Tolerance,
};
use isojam::packing::{generate, PackingSpec, Target};

mod common;
use common::{one_disk_system, SignForce};

/// A small jammed packing, perturbed by a deterministic displacement of 0.002 D (a tenth of a typical overlap, so both methods stay in the basin; at 0.02 D they were seen to settle 2 % apart in energy).
fn perturbed(law: Law) -> System {
    let mut spec = PackingSpec::new(120, law, Target::Dphi(0.05));
    spec.seed = 5;
    let p = generate(&spec, &mut ()).unwrap();
    let mut sys = System::new(
        ForceField {
            law,
            arena: p.arena,
        },
        p.disks,
    );
    for (i, x) in sys.disks.pos.iter_mut().enumerate() {
        let a = i as f64 * 2.399963;
        *x += Vec2::new(a.cos(), a.sin()) * 0.002;
    }
    sys
}

fn criteria(tol: f64) -> Criteria {
    Criteria {
        tolerance: Tolerance::Relative(tol),
        ..Criteria::default()
    }
}

#[test]
fn fire_and_damped_dynamics_reach_the_same_minimum() {
    let mut a = perturbed(Law::Hertz);
    let mut b = a.clone();
    let fire = Fire::new(FireParams::default(), criteria(1e-10)).unwrap();
    let ra = fire.relax(&mut a, &mut NoExternal, &mut ());
    let damped = DampedDynamics::new(DampedParams::default(), criteria(1e-10)).unwrap();
    let rb = damped.relax(&mut b, &mut NoExternal, &mut ());
    assert_eq!(ra.termination, Termination::Converged, "{ra:?}");
    assert_eq!(rb.termination, Termination::Converged, "{rb:?}");
    assert!(ra.max_force < ra.threshold && rb.max_force < rb.threshold);
    // Same basin from a small perturbation: energies agree to the accuracy the force
    // tolerance allows (δE ~ F²/k_min; 1e-6 relative is generous), positions modulo the
    // arena's rotation zero mode are compared through the energy only.
    assert!(
        (ra.energy - rb.energy).abs() < 1e-6 * ra.energy,
        "{} vs {}",
        ra.energy,
        rb.energy
    );
}

#[test]
fn time_step_above_stability_limit_is_detected_as_divergence() {
    for law in [Law::Harmonic, Law::Hertz] {
        let mut sys = perturbed(law);
        // dt_min = dt = dt_max pins FIRE's step far above 2/ω_max; dmax is lifted so the
        // displacement cap cannot hide the instability.
        let p = FireParams {
            dt: 20.0,
            dt_min: 20.0,
            dt_max: 20.0,
            dmax: 1e9,
            ..FireParams::default()
        };
        let r = Fire::new(p, criteria(1e-10)).unwrap().relax(
            &mut sys.clone(),
            &mut NoExternal,
            &mut (),
        );
        assert!(
            matches!(
                r.termination,
                Termination::Diverged | Termination::NonFinite | Termination::Stagnated
            ),
            "{law:?} FIRE: {r:?}"
        );
        let r = DampedDynamics::new(
            DampedParams {
                dt: 20.0,
                gamma: 0.0,
            },
            criteria(1e-10),
        )
        .unwrap()
        .relax(&mut sys, &mut NoExternal, &mut ());
        assert!(
            matches!(
                r.termination,
                Termination::Diverged | Termination::NonFinite
            ),
            "{law:?} damped: {r:?}"
        );
        assert!(r.into_result().is_err());
    }
}

#[test]
fn chattering_across_a_discontinuity_is_reported_not_looped() {
    let mut sys = one_disk_system();
    let c = Criteria {
        tolerance: Tolerance::Absolute(1e-9),
        max_iterations: 10_000_000,
        stagnation_window: 5_000,
        ..Criteria::default()
    };
    let r = Fire::new(FireParams::default(), c)
        .unwrap()
        .relax(&mut sys, &mut SignForce, &mut ());
    assert_eq!(r.termination, Termination::Stagnated, "{r:?}");
    assert!(r.iterations < 100_000);
    assert!((r.max_force - 1e-3).abs() < 1e-12);
    assert!(sys.disks.pos[0].x.abs() < 0.1);
}

#[test]
fn iteration_limit_is_a_typed_end() {
    let mut sys = perturbed(Law::Hertz);
    let c = Criteria {
        max_iterations: 10,
        ..criteria(1e-12)
    };
    let r = Fire::new(FireParams::default(), c)
        .unwrap()
        .relax(&mut sys, &mut NoExternal, &mut ());
    assert_eq!(r.termination, Termination::MaxIterations);
    assert_eq!(r.iterations, 10);
    let e = r.into_result().unwrap_err().to_string();
    assert!(e.contains("max_iterations"), "{e}");
}

#[test]
fn bad_parameters_are_errors_naming_them() {
    let e = Fire::new(FireParams::with_dt(-1.0), Criteria::default()).unwrap_err();
    assert!(e.to_string().contains("`dt`"), "{e}");
    let e = Fire::new(FireParams::default(), criteria(f64::NAN)).unwrap_err();
    assert!(e.to_string().contains("`ftol`"), "{e}");
    let e = DampedDynamics::new(
        DampedParams {
            dt: 0.1,
            gamma: -1.0,
        },
        Criteria::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("`gamma`"), "{e}");
}
