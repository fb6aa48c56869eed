//! Packings: determinism to the bit, force balance at the tolerance, wall balance of an external
//! force, the record's consistency, and the typed errors of bad specs and files.

use isojam::contact::{ForceField, Law, WALL};
use isojam::geometry::Vec2;
use isojam::minimise::Relaxer;
use isojam::minimise::{Criteria, ExternalForce, Fire, FireParams, System, Tolerance};
use isojam::packing::{generate, PackingSpec, Protocol, Target};

fn spec(n: usize, law: Law, dphi: f64, seed: u64) -> PackingSpec {
    let mut s = PackingSpec::new(n, law, Target::Dphi(dphi));
    s.seed = seed;
    s
}

#[test]
fn same_seed_gives_bit_identical_disks_csv() {
    let a = generate(&spec(150, Law::Hertz, 0.02, 42), &mut ()).unwrap();
    let b = generate(&spec(150, Law::Hertz, 0.02, 42), &mut ()).unwrap();
    assert_eq!(
        isojam::packing::disks_csv(&a.disks),
        isojam::packing::disks_csv(&b.disks)
    );
    for (p, q) in a.disks.pos.iter().zip(&b.disks.pos) {
        assert_eq!(p.x.to_bits(), q.x.to_bits());
        assert_eq!(p.y.to_bits(), q.y.to_bits());
    }
    let c = generate(&spec(150, Law::Hertz, 0.02, 43), &mut ()).unwrap();
    assert_ne!(
        isojam::packing::disks_csv(&a.disks),
        isojam::packing::disks_csv(&c.disks)
    );
}

#[test]
fn disks_csv_round_trips_exactly() {
    let p = generate(&spec(60, Law::Harmonic, 0.05, 7), &mut ()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    isojam::packing::write_packing(dir.path(), &p).unwrap();
    let q = isojam::packing::read_packing(dir.path()).unwrap();
    assert_eq!(p.disks, q.disks);
    assert_eq!(p.meta, q.meta);
}

#[test]
fn relaxed_packing_meets_its_tolerance_and_record() {
    for (law, protocol) in [
        (Law::Hertz, Protocol::Quench),
        (Law::Harmonic, Protocol::Quench),
        (Law::Hertz, Protocol::Anneal),
    ] {
        let mut s = spec(200, law, 0.03, 3);
        s.protocol = protocol;
        let p = generate(&s, &mut ()).unwrap();
        let m = &p.meta;
        assert!(
            m.state.max_force < 1e-9 * m.state.mean_contact_force,
            "{law:?}: {m:?}"
        );
        // the final φ_J re-search accepts a shift of at most 2 % of Δφ (unless it ran out of
        // checks, which the record says)
        let (phi_j, dphi) = (
            m.state.jamming.phi_j.unwrap(),
            m.state.jamming.dphi.unwrap(),
        );
        assert!((m.state.phi - phi_j - dphi).abs() < 1e-15);
        assert!(
            (dphi - 0.03).abs() <= 0.02 * 0.03
                || m.state.jamming.phi_j_checks == s.search.final_checks,
            "{m:?}"
        );
        assert!((p.disks.mean_diameter() - 1.0).abs() < 1e-14);
        assert!(
            m.state.z_nonrattler > 4.0,
            "jammed packings are hyperstatic: {m:?}"
        );
        assert!(m.state.pressure > 0.0);
        // a fresh evaluation of the written state reproduces the recorded residual
        let mut sys = System::new(
            ForceField {
                law,
                arena: p.arena,
            },
            p.disks.clone(),
        );
        let e = sys.evaluate(&mut isojam::minimise::NoExternal);
        assert!((e.max_force - m.state.max_force).abs() <= 1e-15 + 1e-9 * m.state.max_force);
        // without forcing, the wall forces balance
        let wall = net_wall_force(&mut sys);
        assert!(
            wall.norm() <= m.spec.n as f64 * m.state.max_force,
            "net wall force {wall}"
        );
    }
}

/// The paper's protocol (Appendix A): grown and annealed to a target pressure with no
/// jamming-point search; P_init within the search's 1e-3, forces balanced to the tolerance,
/// and the record carries Δφ from P and from Z but no φ_J.
#[test]
fn pressure_targeted_packings_hit_p_init_and_record_every_dphi() {
    for (protocol, p_target) in [(Protocol::Quench, 1.40e-3), (Protocol::Anneal, 1.25e-4)] {
        let mut s = PackingSpec::new(300, Law::Hertz, Target::Pressure(p_target));
        s.protocol = protocol;
        s.seed = 5;
        let p = generate(&s, &mut ()).unwrap();
        let m = &p.meta;
        assert!((m.state.pressure / p_target - 1.0).abs() < 1e-3, "{m:?}");
        assert!(
            m.state.max_force < 1e-9 * m.state.mean_contact_force,
            "{m:?}"
        );
        assert_eq!(m.state.jamming.phi_j, None);
        assert_eq!(m.state.jamming.dphi, None);
        assert_eq!(m.spec.target, Some(Target::Pressure(p_target)));
        let from_p = m.state.dphi_from_pressure.unwrap();
        assert!((0.27 * from_p.powf(1.5) / m.state.pressure - 1.0).abs() < 1e-12);
        assert!(
            m.state.dphi_from_z.is_some() && m.state.z_nonrattler > 4.0,
            "{m:?}"
        );
        assert_eq!(
            m.cost.langevin_steps,
            Some(if protocol == Protocol::Anneal {
                s.anneal.cycles * (s.anneal.hold_steps + s.anneal.cool_steps)
            } else {
                0
            })
        );
    }
}

/// `own_jamming_point` on a pressure target keeps the old path: φ_J searched and recorded.
#[test]
fn own_jamming_point_records_phi_j_for_a_pressure_target() {
    let mut s = PackingSpec::new(120, Law::Hertz, Target::Pressure(1e-3));
    s.own_jamming_point = true;
    let p = generate(&s, &mut ()).unwrap();
    let m = &p.meta;
    assert!((m.state.pressure / 1e-3 - 1.0).abs() < 1e-3);
    assert!(
        m.state.jamming.phi_j.is_some() && m.state.jamming.dphi.unwrap() > 0.0,
        "{m:?}"
    );
}

/// The total force the wall exerts on the disks.
fn net_wall_force(sys: &mut System) -> Vec2 {
    sys.contacts()
        .iter()
        .filter(|c| c.j == WALL)
        .map(|c| -c.normal * c.force)
        .sum()
}

/// A uniform force on every disk.
struct Uniform(Vec2);

impl ExternalForce for Uniform {
    fn add_forces(&mut self, _pos: &[Vec2], forces: &mut [Vec2]) {
        forces.iter_mut().for_each(|f| *f += self.0);
    }
}

#[test]
fn wall_balances_the_external_force() {
    let p = generate(&spec(200, Law::Hertz, 0.03, 11), &mut ()).unwrap();
    let mut sys = System::new(
        ForceField {
            law: Law::Hertz,
            arena: p.arena,
        },
        p.disks,
    );
    let g = Vec2::new(2e-5, -1e-5);
    let tol = 1e-12;
    let fire = Fire::new(
        FireParams::default(),
        Criteria {
            tolerance: Tolerance::Absolute(tol),
            ..Criteria::default()
        },
    )
    .unwrap();
    fire.relax(&mut sys, &mut Uniform(g), &mut ())
        .into_result()
        .unwrap();
    let wall = net_wall_force(&mut sys);
    let n = sys.disks.len() as f64;
    // Σ_i F_i = Σ wall + N g, and each |F_i| < tol
    assert!(
        (wall + g * n).norm() <= n * tol,
        "wall {wall} vs external {}",
        g * n
    );
}

#[test]
fn bad_specs_are_errors_naming_the_parameter() {
    let cases: Vec<(PackingSpec, &str)> = vec![
        (spec(1, Law::Hertz, 0.01, 1), "`n`"),
        (spec(10, Law::Hertz, 0.0, 1), "`dphi`"),
        (spec(10, Law::Hertz, -0.1, 1), "`dphi`"),
        (spec(10, Law::Hertz, 0.5, 1), "`dphi`"),
        (
            PackingSpec::new(10, Law::Hertz, Target::Pressure(-1e-3)),
            "`pressure`",
        ),
        (
            PackingSpec::new(10, Law::Hertz, Target::Pressure(f64::NAN)),
            "`pressure`",
        ),
    ];
    for (s, name) in cases {
        let e = generate(&s, &mut ()).unwrap_err().to_string();
        assert!(e.contains(name), "{e} should name {name}");
    }
}

#[test]
fn pressure_target_is_met() {
    let mut s = PackingSpec::new(200, Law::Hertz, Target::Pressure(1e-4));
    s.seed = 2;
    let p = generate(&s, &mut ()).unwrap();
    assert!(
        (p.meta.state.pressure / 1e-4 - 1.0).abs() < 1e-3,
        "{:?}",
        p.meta
    );
}

/// The two-probe check of a compressed packing's jamming point (`brackets`) agrees with the
/// bisection: it holds for a bracket around the bisected φ_J, fails for brackets wholly above
/// or below it, and rejects an empty bracket by name.
#[test]
fn bracket_test_agrees_with_bisection() {
    use isojam::packing::{brackets, jammed_state};
    let s = spec(120, Law::Hertz, 0.03, 5);
    let state = jammed_state(&s, &mut ()).unwrap();
    let jp = state.jamming;
    let sys = state.system;
    // bracket width of the bisection; a margin of 10 widths keeps both probes clear of φ_J
    let w = (jp.phi_jammed - jp.phi_unjammed).max(s.search.resolution);
    let check = |lo: f64, hi: f64| {
        brackets(&sys, lo, hi, s.fire, &s.search, &mut ())
            .unwrap()
            .holds
    };
    assert!(check(jp.phi_unjammed - 10.0 * w, jp.phi_jammed + 10.0 * w));
    assert!(!check(jp.phi_jammed + 10.0 * w, jp.phi_jammed + 20.0 * w));
    assert!(!check(
        jp.phi_unjammed - 20.0 * w,
        jp.phi_unjammed - 10.0 * w
    ));
    let err = brackets(&sys, 0.84, 0.83, s.fire, &s.search, &mut ()).unwrap_err();
    assert!(err.to_string().contains("lo"), "{err}");
}

/// Jamming probes relaxed to 1e-4 of the mean contact force (the default) classify like
/// probes relaxed to 1e-6: the final bracket of a search with loose probes — unjammed at
/// `phi_unjammed`, jammed at `phi_jammed` — is confirmed by strict probes from the same
/// configuration, for three seeds (quenched and annealed).
#[test]
fn loose_probes_bracket_like_strict_probes() {
    use isojam::packing::{brackets, jammed_state};
    for (seed, protocol) in [
        (1, Protocol::Quench),
        (2, Protocol::Quench),
        (3, Protocol::Anneal),
    ] {
        let mut s = spec(300, Law::Hertz, 0.01, seed);
        s.protocol = protocol;
        assert_eq!(s.search.probe_tolerance, 1e-4);
        let state = jammed_state(&s, &mut ()).unwrap();
        let jp = state.jamming;
        let strict = isojam::packing::JammingSearch {
            probe_tolerance: 1e-6,
            ..s.search
        };
        let test = brackets(
            &state.system,
            jp.phi_unjammed,
            jp.phi_jammed,
            s.fire,
            &strict,
            &mut (),
        )
        .unwrap();
        assert!(
            test.holds,
            "seed {seed} {protocol:?}: strict probes disagree with the bracket [{}, {}]",
            jp.phi_unjammed, jp.phi_jammed
        );
    }
}
