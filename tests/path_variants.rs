//! Path variants (`forcing.path_freezes`): a relaxation whose ring is still dynamic at a freeze
//! count is resumed from there with the ring frozen; one that never reached the count
//! dynamically follows the same path and is not run again. The fits average each packing over
//! the paths and carry σ_path in the pooled uncertainty.

use isojam::experiments::response::{respond, respond_sampled, ResponseSpec};
use isojam::experiments::run::{run_scene_cached, DEFAULT_PATH};
use isojam::experiments::scene::Scene;
use isojam::minimise::Termination;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn packing() -> isojam::packing::Packing {
    isojam::packing::read_packing(&root().join("reference/packing_700")).unwrap()
}

/// The scene's own response is bit for bit `respond`'s (the snapshots only read positions);
/// a count reached under dynamic membership gives one resumed relaxation, which counts the
/// evaluations before its snapshot; a count past the membership's own freeze gives none.
#[test]
fn a_variant_resumes_where_the_ring_was_still_dynamic() {
    let p = packing();
    let spec = ResponseSpec::new(p.meta.spec.law, 7.0, 0.0, 3e-4);
    let (own, _) = respond(&p, &spec).unwrap();
    let (sampled, paths) = respond_sampled(&p, &spec, &[200, 1_000_000]).unwrap();
    assert_eq!(sampled, own);
    assert!(
        own.relaxation.iterations > 200,
        "{}",
        own.relaxation.iterations
    );
    assert_eq!(paths.len(), 1, "only the count reached dynamically");
    assert_eq!(paths[0].freeze, 200);
    let v = paths[0].response.as_ref().unwrap();
    assert!(v.relaxation.iterations > 200);
    assert_eq!(v.relaxation.termination, Termination::Converged);
    assert_eq!((v.f0, v.f2, v.edge), (own.f0, own.f2, own.edge));
}

/// A relaxation that converged before a count followed the same path there: not run again.
#[test]
fn a_relaxation_that_ended_before_the_count_is_not_repeated() {
    let p = packing();
    let spec = ResponseSpec::new(p.meta.spec.law, 7.0, 0.0, 1e-5);
    let (own, _) = respond(&p, &spec).unwrap();
    assert_eq!(own.relaxation.termination, Termination::Converged);
    let after = own.relaxation.iterations + 50;
    let (_, paths) = respond_sampled(&p, &spec, &[after]).unwrap();
    assert!(paths.is_empty(), "{paths:?}");
}

fn scene(freezes: &str, edge: &str) -> String {
    format!(
        "version = 2\nname = \"paths\"\npaper = \"test\"\ndescription = \"test\"\n\
         [packing]\nfolders = [\"{}\"]\ndphi = [0.03]\n[ring]\nr_in = [7.0]\n\
         [forcing]\n{edge}dipolar = [1e-5, 2e-4, 3e-4]\npath_freezes = {freezes}\n",
        root().join("reference/packing_700").display()
    )
}

/// `forcing.path_freezes` is refused, naming the key and the allowed range, under a frozen
/// edge, at or past the edge rule's own freeze, and with a count repeated or zero.
#[test]
fn bad_freeze_counts_are_refused() {
    for (freezes, edge, allowed) in [
        ("[100]", "edge = \"frozen\"\n", "empty under a frozen edge"),
        ("[500]", "edge = \"dynamic-then-frozen:500\"\n", "[1, 500)"),
        ("[100, 100]", "", "distinct"),
        ("[0]", "", "[1, 20000)"),
    ] {
        let e = Scene::parse(&scene(freezes, edge), "inline")
            .and_then(|s| s.validate())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("forcing.path_freezes") && e.contains(allowed),
            "{freezes} {edge}: {e}"
        );
    }
    Scene::parse(&scene("[200, 400]", ""), "inline")
        .unwrap()
        .validate()
        .unwrap();
}

/// A scene with path variants keeps its own rows on the default path and the variants apart;
/// its fits are the means over the paths, their σ at least σ_path, and the relaxations that
/// ran again are counted.
#[test]
fn a_scene_fits_the_mean_over_its_paths() {
    let sc = Scene::parse(&scene("[200, 400]", ""), "inline").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let r = run_scene_cached(&sc, false, cache.path(), &|_, _| {}).unwrap();
    assert_eq!(r.rows.len(), 6);
    assert!(r.rows.iter().all(|x| x.path == DEFAULT_PATH));
    assert!(!r.path_rows.is_empty());
    assert!(r
        .path_rows
        .iter()
        .all(|x| x.path == "frozen-at-200" || x.path == "frozen-at-400"));
    let f = &r.fits[0].paper;
    let noise = f.paths.as_ref().expect("paths were sampled");
    assert_eq!(
        noise.paths,
        [DEFAULT_PATH, "frozen-at-200", "frozen-at-400"].map(String::from)
    );
    let ran_again: std::collections::BTreeSet<_> =
        r.path_rows.iter().map(|x| x.f2.to_bits()).collect();
    assert_eq!(noise.repeated, ran_again.len());
    assert!(noise.changed <= noise.repeated);
    // one packing: σ is the regression's, or σ_path where that is larger
    let (alpha, path) = (f.coefficients.alpha.unwrap(), noise.sigma.alpha.unwrap());
    assert!(alpha.stderr >= path, "{alpha:?} against σ_path {path}");
    assert_eq!(alpha.stderr, f.regression.alpha.unwrap().stderr.max(path));
    let one = isojam::experiments::run::group_fits(&sc, &r.rows).unwrap();
    assert!(one[0].paper.paths.is_none());
}
