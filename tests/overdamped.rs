//! The overdamped reference (`Method::Overdamped`, issue 37): it reaches FIRE's minimum where
//! the minimum is unique (a small perturbation of a jammed packing, a linear ring forcing); its
//! end state stays where it is when its tolerances are tightened (the reference's own
//! convergence, recorded on every response it relaxes); a force discontinuity ends it in a
//! typed termination; `respond --method overdamped` runs from the command line.

use isojam::contact::{ForceField, Law};
use isojam::experiments::response::{respond, Method, ResponseSpec, ToleranceCheck};
use isojam::forcing::EdgeRule;
use isojam::geometry::Vec2;
use isojam::minimise::{
    Criteria, Fire, FireParams, NoExternal, Overdamped, OverdampedParams, Relaxer, System,
    Termination, Tolerance,
};
use isojam::packing::{generate, Packing, PackingSpec, Protocol, Target};
use std::process::{Command, Output};
use std::sync::OnceLock;

mod common;
use common::{one_disk_system, SignForce};

/// One quenched 300-disk Hertz packing at Δφ = 0.03 shared by the tests.
fn packing() -> &'static Packing {
    static P: OnceLock<Packing> = OnceLock::new();
    P.get_or_init(|| {
        let mut s = PackingSpec::new(300, Law::Hertz, Target::Dphi(0.03));
        s.seed = 4;
        s.protocol = Protocol::Quench;
        generate(&s, &mut ()).unwrap()
    })
}

fn criteria() -> Criteria {
    Criteria {
        tolerance: Tolerance::Relative(1e-10),
        ..Criteria::default()
    }
}

/// From a jammed packing perturbed by 0.002 D (a tenth of a typical overlap: one basin, the
/// perturbed state's), both laws: the overdamped flow converges and ends at FIRE's energy to
/// 1e-6 relative (δE ~ F²/k_min at the force tolerance is far smaller; the rotation zero mode
/// keeps positions from being compared directly).
#[test]
fn overdamped_flow_reaches_fires_minimum_from_a_small_perturbation() {
    for law in [Law::Hertz, Law::Harmonic] {
        let mut spec = PackingSpec::new(120, law, Target::Dphi(0.05));
        spec.seed = 5;
        let p = generate(&spec, &mut ()).unwrap();
        let mut a = System::new(
            ForceField {
                law,
                arena: p.arena,
            },
            p.disks,
        );
        for (i, x) in a.disks.pos.iter_mut().enumerate() {
            let t = i as f64 * 2.399963;
            *x += Vec2::new(t.cos(), t.sin()) * 0.002;
        }
        let mut b = a.clone();
        let fire = Fire::new(FireParams::with_dt(FireParams::default_dt(law)), criteria());
        let ra = fire.unwrap().relax(&mut a, &mut NoExternal, &mut ());
        let od = Overdamped::new(OverdampedParams::default(), criteria()).unwrap();
        let (rb, stats) = od.relax_counted(&mut b, &mut NoExternal, &mut ());
        assert_eq!(ra.termination, Termination::Converged, "{law:?} {ra:?}");
        assert_eq!(rb.termination, Termination::Converged, "{law:?} {rb:?}");
        assert!(rb.max_force < rb.threshold);
        assert!(
            (ra.energy - rb.energy).abs() < 1e-6 * ra.energy,
            "{law:?}: {} vs {}",
            ra.energy,
            rb.energy
        );
        assert_eq!(stats.steps, rb.iterations);
        assert!(
            stats.factorisations >= 1 && stats.symbolic >= 1,
            "{stats:?}"
        );
    }
}

fn overdamped(spec: ResponseSpec, params: OverdampedParams) -> ResponseSpec {
    ResponseSpec {
        method: Method::Overdamped(params),
        edge: EdgeRule::Frozen,
        unload: false,
        ..spec
    }
}

/// The reference's own convergence (issue 37, item 2) on the small packing under a ring of
/// ratio 2 at f2 = 1e-5 (1 % of P_init): relaxed again with rtol, atol ÷ 10, the end state
/// keeps its load-bearing contacts and P_b, S_b to 1e-6 relative, and the response records
/// that the check was made; with the check off it records that none was made, and a FIRE
/// response has no such record. Then FIRE's end state there is the inherent state: P_b and
/// S_b of the two methods agree to 1e-5 relative (both converged to 1e-9 of the mean contact
/// force in a basin whose minimum is unique at this amplitude).
#[test]
fn the_end_state_stays_when_the_tolerances_are_tightened() {
    let p = packing();
    let base = ResponseSpec {
        edge: EdgeRule::Frozen,
        unload: false,
        ..ResponseSpec::new(p.meta.spec.law, p.arena.r_out() / 2.0, 0.0, 1e-5)
    };
    let (r, _) = respond(p, &overdamped(base, OverdampedParams::default())).unwrap();
    assert!(r.converged(), "{:?}", r.relaxation);
    match r.relaxation.tolerance_check {
        Some(ToleranceCheck::Made {
            same,
            termination,
            contacts_changed,
            p_b_change,
            s_b_change,
            largest_gap,
        }) => {
            assert_eq!(termination, Termination::Converged);
            assert!(same, "{:?}", r.relaxation.tolerance_check);
            assert_eq!(contacts_changed, 0);
            assert!(p_b_change <= 1e-6 && s_b_change <= 1e-6);
            assert!(largest_gap.is_finite());
        }
        other => panic!("the check must be made: {other:?}"),
    }
    let unchecked = OverdampedParams {
        check_tightened: false,
        ..OverdampedParams::default()
    };
    let (off, _) = respond(p, &overdamped(base, unchecked)).unwrap();
    assert_eq!(off.relaxation.tolerance_check, Some(ToleranceCheck::Off));
    assert_eq!(
        off.stress, r.stress,
        "the check does not change the response"
    );
    let (fire, _) = respond(p, &base).unwrap();
    assert_eq!(fire.relaxation.tolerance_check, None);
    let rel = |a: f64, b: f64| (a - b).abs() / r.stress.s_b.abs().max(r.stress.p_b.abs());
    assert!(
        rel(fire.stress.p_b, r.stress.p_b) < 1e-5,
        "{:?}",
        (fire.stress, r.stress)
    );
    assert!(rel(fire.stress.s_b, r.stress.s_b) < 1e-5);
}

/// The overdamped method integrates a smooth flow: a ring whose membership switches is refused
/// with an error naming `forcing`.
#[test]
fn overdamped_responses_need_a_frozen_ring() {
    let p = packing();
    let spec = ResponseSpec {
        method: Method::Overdamped(OverdampedParams::default()),
        ..ResponseSpec::new(p.meta.spec.law, p.arena.r_out() / 2.0, 0.0, 1e-5)
    };
    let e = respond(p, &spec).err().expect("must fail").to_string();
    assert!(e.contains("`forcing`") && e.contains("frozen"), "{e}");
    let bad = OverdampedParams {
        rtol: 0.0,
        ..OverdampedParams::default()
    };
    let e = Overdamped::new(bad, criteria()).err().unwrap().to_string();
    assert!(e.contains("`rtol`"), "{e}");
}

/// The flow reaches the discontinuity at t = 300 and cannot pass it: a typed end (the step
/// collapsing, or no progress), not a loop, with the state at the discontinuity.
#[test]
fn a_force_discontinuity_ends_in_a_typed_termination() {
    let mut sys = one_disk_system();
    let c = Criteria {
        tolerance: Tolerance::Absolute(1e-6),
        max_iterations: 100_000,
        stagnation_window: 2_000,
        ..Criteria::default()
    };
    let r = Overdamped::new(OverdampedParams::default(), c)
        .unwrap()
        .relax(&mut sys, &mut SignForce, &mut ());
    assert!(
        matches!(
            r.termination,
            Termination::StepTooSmall | Termination::Stagnated
        ),
        "{r:?}"
    );
    assert!(sys.disks.pos[0].x.abs() < 1e-3, "{:?}", sys.disks.pos[0]);
    assert!(r.into_result().is_err());
}

fn isojam(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_isojam"))
        .args(args)
        .output()
        .expect("run isojam")
}

/// `respond --method overdamped --forcing frozen --json` on a 150-disk packing: converged, the
/// tightened check made and passed; without `--forcing frozen` it fails naming `forcing`, and
/// an unknown method names `method` and the choices.
#[test]
fn respond_method_overdamped_runs() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p");
    let p = p.to_str().unwrap();
    let o = isojam(&[
        "pack",
        "--n",
        "150",
        "--dphi",
        "0.03",
        "--protocol",
        "quench",
        "--seed",
        "2",
        "--out",
        p,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let respond = |extra: &[&str]| {
        let mut args = vec!["respond", "--packing", p, "--r-in", "3", "--f2", "1e-5"];
        args.extend_from_slice(extra);
        isojam(&args)
    };
    let o = respond(&["--method", "overdamped", "--forcing", "frozen", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["termination"], "converged", "{v}");
    assert_eq!(v["tolerance_check"]["check"], "made", "{v}");
    assert_eq!(v["tolerance_check"]["same"], true, "{v}");
    let o = respond(&["--method", "overdamped"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("`forcing`"), "{err}");
    let o = respond(&["--method", "steepest"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("`method`") && err.contains("overdamped"),
        "{err}"
    );
    let o = respond(&["--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v.get("tolerance_check").is_none(),
        "FIRE writes no check: {v}"
    );
}

/// `crosscheck --engines isojam,overdamped` through the library on `reference/packing_700`
/// (r_in = 7, r_out/r_in ≈ 2; dipolar and isotropic ±1e-5: four pairs). The scene asks for the
/// dynamic edge rule: the crosscheck must freeze the ring for both engines (the overdamped flow
/// refuses any other rule, so a side left dynamic would fail and the pair not be
/// `same_minimum`). At |f| = 1e-5 the response is elastic and the minimum unique where tested
/// (issue 37's probe on this packing: FIRE's and the flow's P_b equal to 5 digits, end states
/// 4e-9 D apart at f2 = 1e-5; docs/performance.md: the same end state under tightened
/// tolerances), so every pair must be `same_minimum` (P_b and S_b within 1e-3 relative) and
/// every flow's end state converged in its tolerances (`tolerance_check_overdamped` = `same`).
#[test]
fn crosscheck_against_the_overdamped_flow_finds_fires_minimum_where_elastic() {
    use isojam::audit::report::crosscheck::section;
    use isojam::audit::report::document::markdown;
    use isojam::experiments::crosscheck::{crosscheck, crosscheck_csv, Against, Class};
    let scene = ref700_scene();
    let cache = tempfile::tempdir().unwrap();
    let c = crosscheck(&scene, false, cache.path(), Against::Overdamped, &|_, _| {}).unwrap();
    assert_eq!(c.pairs.len(), 4);
    for p in &c.pairs {
        assert_eq!(p.class, Class::SameMinimum, "{p:?}");
    }
    assert_eq!(c.isojam.rows.len(), 4);
    assert_eq!(c.other.rows.len(), 4);
    // α and B per engine on the same relaxations (both counted every one)
    assert_eq!(c.both_isojam.len(), 1);
    assert_eq!(c.both_other[0].converged, 4);
    let csv = crosscheck_csv(&c).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "seed,f0,f2,theta0,p_l_isojam,s_l_isojam,p_b_isojam,s_b_isojam,termination_isojam,\
         ring_intact_isojam,p_l_overdamped,s_l_overdamped,p_b_overdamped,s_b_overdamped,\
         termination_overdamped,ring_intact_overdamped,class,tolerance_check_overdamped"
    );
    for l in lines {
        assert!(l.ends_with(",same_minimum,same"), "{l}");
    }
    let md = markdown(&section(&c));
    assert!(
        md.contains("with isojam and overdamped") && md.contains("counted by overdamped only"),
        "{md}"
    );
}

/// `reference/packing_700` at r_in = 7, dipolar and isotropic ±1e-5 (four relaxations), under
/// the dynamic edge rule (the overdamped engine must freeze it).
fn ref700_scene() -> isojam::experiments::scene::Scene {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = format!(
        "version = 2\nname = \"ref700\"\npaper = \"test\"\ndescription = \"the reference packing, ratio 2\"\n\
         [packing]\nfolders = [\"{}\"]\ndphi = [0.03]\n[ring]\nr_in = [7.0]\n\
         [forcing]\nedge = \"dynamic\"\ndipolar = [1e-5]\nisotropic = [1e-5]\norientations = [0.0]\n",
        root.join("reference/packing_700").display()
    );
    isojam::experiments::scene::Scene::parse(&text, "ref700").unwrap()
}

/// `fire-reference` on the four elastic relaxations of [`ref700_scene`] with caps 1 (no step
/// growth) and 10 (the default) on the frozen ring, and the default cap with the ring dynamic for
/// 2000 evaluations: on the frozen ring the minimum is unique there (see the crosscheck test
/// above), so both caps must end every relaxation in the inherent state, with B within the same-minimum
/// tolerance of the flow's; FIRE without step growth must take more iterations
/// than with it (its step never grows past the initial one); each row names its dt_max (the
/// cap times Hertz's initial step 0.1).
#[test]
fn fire_reference_tables_each_cap_against_the_flow() {
    use isojam::experiments::fire_reference::{fire_reference, settings};
    use isojam::forcing::EdgeRule;
    let cache = tempfile::tempdir().unwrap();
    let grid = settings(&[1.0, 10.0], &[EdgeRule::DynamicThenFrozen(2000)]);
    let r = fire_reference(&ref700_scene(), false, cache.path(), &grid, &|_, _| {}).unwrap();
    assert_eq!(r.rows.len(), 3);
    assert!(r.flow_cpu_seconds > 0.0);
    let edges: Vec<&str> = r.rows.iter().map(|r| r.edge.as_str()).collect();
    assert_eq!(edges, ["frozen", "frozen", "dynamic-then-frozen:2000"]);
    // under the later freeze FIRE minimises another energy (the membership of its own moment
    // 2000: at this soft packing a disk can cross the edge even at 1e-5), so only its shape is
    // asserted: every relaxation converged with its ring intact
    let later = &r.rows[2];
    assert!((later.dt_max - 1.0).abs() < 1e-12);
    assert_eq!((later.relaxations, later.fire_counts), (4, 4), "{later:?}");
    for (row, dt_max) in r.rows[..2].iter().zip([0.1, 1.0]) {
        assert!((row.dt_max - dt_max).abs() < 1e-12, "{row:?}");
        assert_eq!((row.relaxations, row.inherent), (4, 4), "{row:?}");
        assert_eq!(row.share_inherent, 1.0);
        assert_eq!(row.dipolar_fitted, 2);
        // S_b within 1e-3 relative (the same minimum) puts 1 + B there; at |f| = 1e-5 the
        // difference P_b − P_l is resolved only to about the force tolerance, so α (≈ 0 at
        // this ring) is compared within its own regression error
        let (b_fire, b_flow) = (row.b_fire.unwrap(), row.b_flow.unwrap());
        assert!(
            (b_fire - b_flow).abs() <= 1e-3 * (1.0 + b_flow).abs(),
            "{row:?}"
        );
        let (a, b) = (row.alpha_fire.unwrap(), row.alpha_flow.unwrap());
        assert!((a - b).abs() <= row.alpha_fire_stderr.unwrap(), "{row:?}");
        assert!(row.cpu_seconds > 0.0);
    }
    assert!(
        r.rows[0].iterations_mean > r.rows[1].iterations_mean,
        "{:?}",
        r.rows
    );
    let csv = isojam::io::csv_string(&r.rows).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "fire_tmax,dt_max,edge,relaxations,fire_counts,flow_counts,inherent,share_inherent,\
         alpha_fire,alpha_fire_stderr,alpha_flow,b_fire,b_flow,dipolar_fitted,iterations_mean,\
         iterations_max,cpu_seconds"
    );
}

/// A cap below 1 is refused before anything is relaxed, naming the key and its range.
#[test]
fn fire_reference_refuses_a_cap_below_one() {
    let out = tempfile::tempdir().unwrap();
    let o = isojam(&[
        "fire-reference",
        "--tmax",
        "0.5",
        "--out",
        out.path().to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("relax.fire_tmax") && err.contains(">= 1"),
        "{err}"
    );
}
