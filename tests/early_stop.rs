//! The early stop of the ring experiment (`ResponseSpec::early_stop`, a scene's
//! `relax.early_stop`): a relaxation whose forced disks leave `[r_in − D, r_in + D]` can no
//! longer count (the `ring_intact` rule, Eq. A1), so it ends there as `RingFlowed`, well
//! before the iteration limit; with the switch off it runs on as before; a relaxation the
//! stop does not end is bit for bit the same either way.

use isojam::contact::Law;
use isojam::experiments::response::{respond, Response, ResponseSpec};
use isojam::experiments::run::response_spec;
use isojam::experiments::scene::Scene;
use isojam::minimise::Termination;
use isojam::packing::Packing;
use std::path::PathBuf;
use std::sync::OnceLock;

/// The 700-disk reference packing (Δφ ≈ 0.03, P ≈ 9e-4).
fn packing() -> &'static Packing {
    static P: OnceLock<Packing> = OnceLock::new();
    P.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        isojam::packing::read_packing(&root.join("reference/packing_700")).unwrap()
    })
}

/// A minimal scene, relaxation settings at their defaults.
const SCENE: &str = "version = 2\nname = \"x\"\npaper = \"x\"\ndescription = \"x\"\n\
    [packing]\nn = [700]\ndphi = [0.03]\nseeds = [1]\n[ring]\nratio = [2.0]\n\
    [forcing]\ndipolar = [1e-5]\n";

/// Ratio 2 under the scenes' FIRE iteration limit (4e4), dipolar `f2`.
fn run(f2: f64, early_stop: bool) -> Response {
    let p = packing();
    let mut s = ResponseSpec::new(p.meta.spec.law, p.arena.r_out() / 2.0, 0.0, f2);
    s.max_iterations = Scene::parse(SCENE, "inline")
        .unwrap()
        .relax
        .iteration_limit(s.method);
    s.early_stop = early_stop;
    respond(p, &s).unwrap().0
}

/// f2 = 1e-2 (11 P_init) makes the ring flow: a disk chatters on the ring's edge, FIRE
/// stagnates, the membership is frozen and the frozen ring flows (19.7 D by the end with the
/// switch off). With the early stop, the relaxation ends as `RingFlowed` within a few thousand
/// iterations of the 4e4 limit, not counting (`converged()` false) as before.
#[test]
fn a_flowing_ring_ends_early_as_ring_flowed() {
    let early = run(1e-2, true);
    let paper = run(1e-2, false);
    assert_eq!(early.relaxation.termination, Termination::RingFlowed);
    assert!(!early.relaxation.ring_intact, "{:?}", early.relaxation);
    assert!(!early.converged());
    assert!(
        early.relaxation.iterations <= 5_000,
        "stopped at {} iterations",
        early.relaxation.iterations
    );
    // the same relaxation without the stop does not count either
    assert!(!paper.converged(), "{:?}", paper.relaxation);
    assert!(!paper.relaxation.ring_intact);
    assert!(paper.relaxation.iterations > early.relaxation.iterations);
    // nothing was tested for reversibility: only relaxations that count are unloaded
    assert_eq!(early.unloading.residual_displacement, None);
}

/// f2 = 1e-3 (1.1 P_init) makes the packing stream through the ring under dynamic
/// membership: with the switch off the relaxation runs on for ten times as long and ends with
/// its forced disks far off the ring (on the reference packing regenerated 2026-12-23: 31 128
/// iterations, converged with a disk 22.7 D from its start, the ring not intact; the packing
/// of 2026-12-14 ran to the 4e4 limit); with it on, it ends as `RingStreaming` once a forced
/// disk is 5 D from its start, about 3000 iterations in.
#[test]
fn a_streaming_ring_ends_early_and_the_switch_off_runs_to_the_old_end() {
    let paper = run(1e-3, false);
    assert!(!paper.converged(), "{:?}", paper.relaxation);
    assert!(!paper.relaxation.ring_intact);
    let early = run(1e-3, true);
    assert_eq!(early.relaxation.termination, Termination::RingStreaming);
    assert!(
        early.relaxation.iterations <= 3_000,
        "{:?}",
        early.relaxation
    );
    assert!(paper.relaxation.iterations > 10 * early.relaxation.iterations);
    assert!(!early.converged());
    assert!(early.displacement.max_displacement > 5.0);
}

/// A relaxation the stop does not end is the same to the last bit with the switch on and off:
/// f2 = 2e-4 converges with its ring intact after about 4800 iterations, although it moves a
/// disk by 0.71 D (on the reference packing regenerated 2026-12-23; f2 = 3e-4, the case
/// before, now ends with its ring flowed).
#[test]
fn a_relaxation_that_counts_is_bit_identical() {
    let on = run(2e-4, true);
    let off = run(2e-4, false);
    assert!(on.converged(), "{:?}", on.relaxation);
    assert!(on.displacement.max_displacement > 0.5);
    assert_eq!(on, off);
}

/// Scenes stop early by default and `[relax] early_stop = false` turns it off (what
/// `--no-early-stop` sets); a bare `ResponseSpec` runs as the paper writes it; both CLI
/// commands take the switch.
#[test]
fn scenes_stop_early_unless_told_not_to() {
    let on = Scene::parse(SCENE, "inline").unwrap();
    assert!(on.relax.early_stop);
    assert!(response_spec(&on, Law::Hertz, 5.0, 0.0, 1e-5).early_stop);
    let off = Scene::parse(&format!("{SCENE}[relax]\nearly_stop = false\n"), "inline").unwrap();
    assert!(!response_spec(&off, Law::Hertz, 5.0, 0.0, 1e-5).early_stop);
    assert!(!ResponseSpec::new(Law::Hertz, 5.0, 0.0, 1e-5).early_stop);
    for cmd in ["audit", "run"] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_isojam"))
            .args([cmd, "--help"])
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(help.contains("--no-early-stop"), "{cmd}: {help}");
    }
}
