//! The counting rule (`relax.count`, `--count`): `ring-intact` counts a converged relaxation
//! only while its forced disks are still the ring of Eq. A1; `converged` counts every converged
//! relaxation (LAMMPS's rule, the paper's text) and so runs without the ring's early stop,
//! which would end relaxations it counts.

use isojam::contact::Law;
use isojam::experiments::response::{respond, CountRule, ResponseSpec};
use isojam::experiments::run::response_spec;
use isojam::experiments::scene::Scene;
use isojam::minimise::Termination;
use std::path::PathBuf;

const SCENE: &str = "version = 2\nname = \"x\"\npaper = \"x\"\ndescription = \"x\"\n\
    [packing]\nn = [700]\ndphi = [0.03]\nseeds = [1]\n[ring]\nratio = [2.0]\n\
    [forcing]\ndipolar = [1e-5]\n";

/// The scene's rule is read from its TOML (default ring-intact); under `converged` its
/// relaxations run without the early stop, under `ring-intact` with the scene's own.
#[test]
fn the_converged_rule_turns_the_early_stop_off() {
    let own = Scene::parse(SCENE, "inline").unwrap();
    assert_eq!(own.relax.count, CountRule::RingIntact);
    assert!(response_spec(&own, Law::Hertz, 7.0, 0.0, 1e-4).early_stop);
    let text = SCENE.replace("[forcing]", "[relax]\ncount = \"converged\"\n[forcing]");
    let converged = Scene::parse(&text, "inline").unwrap();
    assert_eq!(converged.relax.count, CountRule::Converged);
    assert!(!response_spec(&converged, Law::Hertz, 7.0, 0.0, 1e-4).early_stop);
    let bad = SCENE.replace("[forcing]", "[relax]\ncount = \"all\"\n[forcing]");
    assert!(Scene::parse(&bad, "inline").is_err());
    assert!(CountRule::parse("all")
        .unwrap_err()
        .to_string()
        .contains("ring-intact or converged"));
}

/// A converged relaxation counts under both rules; once its ring is no longer intact, only
/// under `converged`; one that did not converge under neither.
#[test]
fn each_rule_counts_what_it_says() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let p = isojam::packing::read_packing(&root.join("reference/packing_700")).unwrap();
    let spec = ResponseSpec::new(p.meta.spec.law, p.arena.r_out() / 2.0, 0.0, 1e-5);
    let mut r = respond(&p, &spec).unwrap().0;
    assert_eq!(r.relaxation.termination, Termination::Converged);
    assert!(CountRule::RingIntact.counts(&r) && CountRule::Converged.counts(&r));
    r.relaxation.ring_intact = false;
    assert!(!CountRule::RingIntact.counts(&r));
    assert!(CountRule::Converged.counts(&r));
    r.relaxation.termination = Termination::MaxIterations;
    assert!(!CountRule::RingIntact.counts(&r) && !CountRule::Converged.counts(&r));
}
