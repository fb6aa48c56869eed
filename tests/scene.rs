//! Scenes: every embedded scene parses; bad scenes are errors naming the key; a tiny scene
//! runs end to end through the CLI and writes the contract files.

use isojam::experiments::run::{pooled_uncertainty, Estimate};
use isojam::experiments::scene::{Scene, EMBEDDED};
use isojam::minimise::Termination;
use std::process::Command;

mod common;
use common::MINI;

#[test]
fn embedded_scenes_parse_and_have_quick_variants() {
    assert!(EMBEDDED.len() >= 6);
    for (name, text) in EMBEDDED {
        let s = Scene::parse(text, name).unwrap();
        assert_eq!(&s.name, name);
        s.variant(true).validate().unwrap();
        // the paper's protocol by default: Δφ from P_init, dynamic ring membership
        assert_eq!(s.packing.dphi_convention.name(), "paper");
        assert_eq!(
            s.forcing.edge,
            isojam::forcing::EdgeRule::parse("dynamic-then-frozen").unwrap()
        );
    }
}

#[test]
fn bad_scenes_name_the_key() {
    let cases = [
        (
            MINI.replace("seeds = [1]", "seeds = [1]\ncolour = 3"),
            "colour",
        ),
        (MINI.replace("ratio = [2.0]", "ratio = [1.0]"), "ring.ratio"),
        (MINI.replace("ratio = [2.0]", "ratio = [0.5]"), "ring.ratio"),
        (MINI.replace("n = [300]", "n = [-5]"), "n"),
        (MINI.replace("n = [300]", "n = [1]"), "packing.n"),
        (
            MINI.replace(
                "dipolar = [1e-5, 2e-5]\nisotropic = [1e-5, 2e-5]",
                "dipolar = []",
            ),
            "forcing",
        ),
        (
            MINI.replace("dphi = [0.04]", "dphi = [0.7]"),
            "packing.dphi",
        ),
        (
            MINI.replace("[forcing]", "[forcing]\nedge = \"sticky\""),
            "forcing.edge",
        ),
        (
            format!("{MINI}\n[relax]\nmethod = \"verlet\"\n"),
            "relax.method",
        ),
        (format!("{MINI}\n[relax]\nmethd = \"fire\"\n"), "methd"),
        (
            MINI.replace("[packing]", "[packing]\ndphi_convention = \"contacts\""),
            "packing.dphi_convention",
        ),
        (
            MINI.replace("[packing]", "[packing]\ndphi_convention = \"from-z\""),
            "dphi_convention",
        ),
        (
            MINI.replace("[forcing]", "[forcing]\norientations = []"),
            "forcing.orientations",
        ),
        (
            MINI.replace("seeds = [1]", "seeds = [1, 1]"),
            "packing.seeds",
        ),
        (MINI.replace("version = 2", "version = 1"), "version"),
    ];
    for (text, key) in cases {
        let e = Scene::parse(&text, "case").unwrap_err().to_string();
        assert!(e.contains(key), "{e} should name {key}");
    }
}

/// `[relax] method` selects the relaxation method; absent, it is FIRE.
#[test]
fn relax_method_key_selects_the_method() {
    use isojam::experiments::response::Method;
    use isojam::minimise::DampedParams;
    let fire = Scene::parse(MINI, "mini").unwrap();
    assert_eq!(fire.relax.method, Method::Fire);
    let damped = Scene::parse(&format!("{MINI}\n[relax]\nmethod = \"damped\"\n"), "mini").unwrap();
    assert_eq!(damped.relax.method, Method::Damped(DampedParams::default()));
    assert_eq!(Method::parse("damped").unwrap().name(), "damped");
}

/// A damped-dynamics scene relaxes to the same response as FIRE (same packing, tolerance):
/// both stop at max|F| < 1e-9 × mean contact force, so the stresses agree far below the
/// forcing's own size.
#[test]
fn damped_scene_agrees_with_fire() {
    use isojam::experiments::run::run_scene;
    let dir = tempfile::tempdir().unwrap();
    let fire = Scene::parse(MINI, "mini").unwrap();
    let damped = Scene::parse(&format!("{MINI}\n[relax]\nmethod = \"damped\"\n"), "mini").unwrap();
    let a = run_scene(&fire, false, dir.path(), &|_, _| {}).unwrap();
    let b = run_scene(&damped, false, dir.path(), &|_, _| {}).unwrap();
    assert_eq!(a.rows.len(), b.rows.len());
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert_eq!(y.response.relaxation.termination, Termination::Converged);
        let scale = x.response.stress.s_l.abs().max(x.response.stress.p_l.abs());
        assert!(
            (x.response.stress.p_b - y.response.stress.p_b).abs() < 1e-3 * scale,
            "P_b fire {} damped {}",
            x.response.stress.p_b,
            y.response.stress.p_b
        );
    }
}

/// `isojam run SCENE --out OUT --json`.
fn run_cli(scene: &std::path::Path, out: &std::path::Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_isojam"))
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_tiny_scene_runs_and_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mini.toml");
    std::fs::write(&path, MINI).unwrap();
    let out = dir.path().join("out");
    run_cli(&path, &out);
    let csv = std::fs::read_to_string(out.join("relaxations.csv")).unwrap();
    assert!(csv.starts_with(
        "seed,f0,f2,p_l,s_l,p_b,s_b,offdiag_ratio,n_l,z_cons,iterations,max_force,seconds"
    ));
    assert_eq!(
        csv.lines().count(),
        1 + 8,
        "2 kinds × 2 amplitudes × 2 signs"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let fit = &v["fits"][0];
    for key in ["paper", "odd_term", "elastic_subset"] {
        assert!(common::non_null(fit, key).is_object(), "{key}");
    }
    for key in ["alpha_theory", "alpha_theory_z"] {
        assert!(
            common::non_null(fit, key).as_f64().is_some_and(|a| a > 0.0),
            "{key} = {}",
            fit[key]
        );
    }
    // 2 kinds × 2 amplitudes × 2 signs, every one counted
    assert_eq!(fit["relaxations"], 8);
    // |f| ≤ 2e-5 is 1 % of this packing's P_init (2.2e-3): every relaxation converges
    assert_eq!(fit["converged"], 8);
    let elastic = common::non_null(fit, "elastic").as_u64().unwrap();
    assert!(elastic <= 8, "elastic = {elastic}");
    // the paper's reading fits α, B (dipolar) and β (isotropic); it has no odd term (γ, the
    // odd-term reading's) and this scene no combined sweep (α'), so those are null
    let paper = &fit["paper"]["coefficients"];
    for key in ["alpha", "b", "beta"] {
        let value = common::non_null(common::non_null(paper, key), "value");
        assert!(value.as_f64().is_some_and(f64::is_finite), "{key}");
    }
    for key in ["gamma", "alpha_combined"] {
        common::null(paper, key);
    }
    common::non_null(&fit["odd_term"]["coefficients"], "gamma");
    // Regression (this test said "reused on a second run" but ran once): the packing is
    // cached, and a second run reuses it instead of making it again. Every write replaces a
    // file by a new one (write_atomic renames a temporary file over it), so unchanged inodes
    // show that neither file of the cached packing was rewritten; the relaxations are the same
    // (their wall times aside).
    use std::os::unix::fs::MetadataExt;
    let cached: Vec<_> = out
        .join("packings")
        .read_dir()
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(cached.len(), 1, "{cached:?}");
    let inodes = || {
        ["disks.csv", "packing.json"].map(|f| std::fs::metadata(cached[0].join(f)).unwrap().ino())
    };
    let before = inodes();
    let rows_before = std::fs::read_to_string(out.join("relaxations.csv")).unwrap();
    let csv_inode = std::fs::metadata(out.join("relaxations.csv"))
        .unwrap()
        .ino();
    run_cli(&path, &out);
    assert_eq!(inodes(), before, "the cached packing was made again");
    assert_ne!(
        std::fs::metadata(out.join("relaxations.csv"))
            .unwrap()
            .ino(),
        csv_inode,
        "the second run did not write its relaxations"
    );
    let without_seconds = |text: &str| -> Vec<String> {
        text.lines()
            .map(|l| {
                let mut f: Vec<&str> = l.split(',').collect();
                f.remove(12); // `seconds`, the header's 13th column
                f.join(",")
            })
            .collect()
    };
    assert_eq!(
        without_seconds(&std::fs::read_to_string(out.join("relaxations.csv")).unwrap()),
        without_seconds(&rows_before)
    );
}

/// Two quenched 300-disk packings at Δφ = 0.04 with the given `[ring]` line and the text
/// after `[forcing]`.
fn two_packing_scene(ring: &str, forcing: &str) -> isojam::experiments::scene::Scene {
    let text = format!(
        "version = 2\nname = \"test\"\npaper = \"test\"\ndescription = \"two packings\"\n\
         [packing]\nn = [300]\ndphi = [0.04]\nprotocol = \"quench\"\nseeds = [1, 2]\n\
         [ring]\n{ring}\n[forcing]\n{forcing}\n"
    );
    isojam::experiments::scene::Scene::parse(&text, "test").unwrap()
}

/// Regression (the first `audit --full`: every Fig. 3b fit said "1 packings"): a scene whose
/// ring is given by r_in, as every `[full]` variant is, fits its packings together, although
/// r_out/r_in differs slightly between packings.
#[test]
fn rings_given_by_r_in_group_all_packings() {
    let scene = two_packing_scene("r_in = [3.0]", "dipolar = [1e-5, 2e-5]");
    let dir = tempfile::tempdir().unwrap();
    let r = isojam::experiments::run::run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    let ratios: Vec<f64> = r.rows.iter().map(|row| row.ratio).collect();
    assert!(ratios.iter().any(|&q| q != ratios[0]), "{ratios:?}");
    assert_eq!(r.fits.len(), 1, "{:?}", r.fits);
    assert_eq!(r.fits[0].packings, 2);
    assert_eq!(r.fits[0].relaxations, 8);
}

/// `[quick] per_pressure = true` with its own amplitudes: every applied f2 is the amplitude
/// times its packing's initial pressure, packing by packing.
#[test]
fn per_pressure_amplitudes_are_multiples_of_p_init() {
    let scene = two_packing_scene(
        "ratio = [2.0]",
        "dipolar = [1e-5]\n[quick]\ndipolar = [0.01, 0.03]\nper_pressure = true",
    );
    let dir = tempfile::tempdir().unwrap();
    assert!(!scene.forcing.per_pressure);
    let quick = scene.variant(true);
    assert!(quick.forcing.per_pressure);
    assert_eq!(quick.forcing.dipolar, vec![0.01, 0.03]);
    let r = isojam::experiments::run::run_scene(&scene, true, dir.path(), &|_, _| {}).unwrap();
    assert_eq!(r.rows.len(), 2 * 2 * 2);
    for row in &r.rows {
        let dir = std::fs::read_dir(dir.path().join("packings"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.to_string_lossy().ends_with(&format!("seed{}", row.seed)))
            .unwrap();
        let p = isojam::packing::read_packing(&dir).unwrap();
        let unit = row.f2.abs() / p.meta.state.pressure;
        assert!(
            [0.01, 0.03].iter().any(|a| (unit - a).abs() < 1e-12 * a),
            "f2 = {} is not a multiple of P_init = {}",
            row.f2,
            p.meta.state.pressure
        );
    }
}

/// Coefficients fitted packing by packing: with one packing α is the pooled fit itself; with
/// two, one entry per packing, each from that packing's own converged relaxations, and the
/// pooled α carries the larger of the regression's error and the scatter between packings.
#[test]
fn per_packing_fits_are_each_packing_fitted_alone() {
    let mut scene = two_packing_scene("ratio = [2.0]", "dipolar = [1e-5, 2e-5]");
    let dir = tempfile::tempdir().unwrap();
    let both = isojam::experiments::run::run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    let f = &both.fits[0].paper;
    assert_eq!(f.per_packing.len(), 2, "{f:?}");
    for p in &f.per_packing {
        assert!(
            [1, 2].contains(&p.seed) && p.relaxations <= 4 && p.coefficients.beta.is_none(),
            "{p:?}"
        );
    }
    let each: Vec<_> = f
        .per_packing
        .iter()
        .filter_map(|p| p.coefficients.alpha)
        .collect();
    let reg = f
        .regression
        .alpha
        .expect("α fitted on the pooled relaxations");
    match f.coefficients.alpha {
        Some(a) => {
            assert_eq!(Some(a), pooled_uncertainty(reg, &each, 2));
            assert!(a.stderr >= reg.stderr && each.len() == 2);
        }
        None => assert!(each.len() < 2, "{f:?}"),
    }
    scene.packing.seeds = vec![1];
    let one = isojam::experiments::run::run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    let f1 = &one.fits[0].paper;
    assert_eq!(
        f1.coefficients.alpha, f1.per_packing[0].coefficients.alpha,
        "{f1:?}"
    );
    assert_eq!(f1.coefficients.alpha, f1.regression.alpha);
    // the same packing's entry in the two-packing group
    let p1 = f.per_packing.iter().find(|p| p.seed == 1).unwrap();
    assert_eq!(p1.coefficients.alpha, f1.coefficients.alpha);
}

/// Dipoles along several orientations sample one packing's disorder several times for the
/// same estimand: the odd term a single packing carries along one axis (γ S_l) averages out
/// over orientations 0°, 22.5°, 45°, 67.5° (both signs each; θ0 + 90° is the sign flip), so γ
/// of P_b − P_l = γ S_l + α S_l² pooled over them is within 3 standard errors of 0 (the
/// regression's error: one packing).
#[test]
fn orientations_cancel_the_odd_term_on_one_packing() {
    let scene = Scene::parse(
        &MINI.replace(
            "dipolar = [1e-5, 2e-5]\nisotropic = [1e-5, 2e-5]",
            "dipolar = [1e-5, 2e-5, 4e-5]\norientations = [0.0, 22.5, 45.0, 67.5]",
        ),
        "mini",
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let r = isojam::experiments::run::run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    assert_eq!(r.rows.len(), 3 * 2 * 4);
    let g = r.fits[0].odd_term.coefficients.gamma.expect("γ fitted");
    println!("γ over four orientations: {} ± {}", g.value, g.stderr);
    assert!(
        g.value.abs() < 3.0 * g.stderr,
        "γ = {} ± {}",
        g.value,
        g.stderr
    );
}

/// θ0 + 90° is f2 → −f2 at θ0: the same forcing and the same P_b; S_l, measured along each
/// one's own dipole axis, flips sign.
#[test]
fn a_quarter_turn_of_the_dipole_flips_its_sign() {
    use isojam::experiments::response::{respond, ResponseSpec};
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::parse(MINI, "mini").unwrap();
    let r = isojam::experiments::run::run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    let p = isojam::packing::read_packing(
        &std::fs::read_dir(dir.path().join("packings"))
            .unwrap()
            .next()
            .unwrap()
            .unwrap()
            .path(),
    )
    .unwrap();
    let r_in = r.fits[0].r_in;
    let mut turned = ResponseSpec::new(p.meta.spec.law, r_in, 0.0, 1e-5);
    turned.theta0 = std::f64::consts::FRAC_PI_2;
    let (a, _) = respond(&p, &turned).unwrap();
    let (b, _) = respond(&p, &ResponseSpec::new(p.meta.spec.law, r_in, 0.0, -1e-5)).unwrap();
    assert!(
        (a.stress.s_l + b.stress.s_l).abs() < 1e-9 * b.stress.s_l.abs(),
        "{} {}",
        a.stress.s_l,
        b.stress.s_l
    );
    assert!(
        (a.stress.p_b - b.stress.p_b).abs() < 1e-6 * b.stress.s_l.abs(),
        "{} {}",
        a.stress.p_b,
        b.stress.p_b
    );
}

/// The pooled uncertainty is the larger of the regression's standard error and SD/√k of the
/// packings fitted alone (k ≥ 2): 5 and 15 give SD = 7.07, SD/√2 = 5. A one-packing group
/// keeps the regression's error; a group of three with one packing fitted alone has no
/// estimate of the scatter and no pooled coefficient.
#[test]
fn pooled_uncertainty_is_the_larger_of_regression_and_scatter() {
    let e = |value, stderr| Estimate { value, stderr };
    let scattered = [e(5.0, 0.1), e(15.0, 0.1)];
    let wide = pooled_uncertainty(e(10.0, 1.0), &scattered, 3).unwrap();
    assert!((wide.stderr - 5.0).abs() < 1e-12);
    let narrow = pooled_uncertainty(e(10.0, 8.0), &scattered, 3);
    assert_eq!(narrow, Some(e(10.0, 8.0)));
    let one = pooled_uncertainty(e(10.0, 1.0), &scattered[..1], 1);
    assert_eq!(one, Some(e(10.0, 1.0)));
    assert_eq!(pooled_uncertainty(e(10.0, 1.0), &scattered[..1], 3), None);
}

/// A scene run on packings 1 and 2 separately and joined (`SceneResult::joined`, how
/// `audit --decide` tops a second stage up) is the scene run once on both: the same rows in
/// the same order (all but their seconds) and the same fits bit for bit.
#[test]
fn a_scene_joined_from_two_runs_is_one_run_on_both() {
    use isojam::experiments::run::{run_scene, SceneResult};
    let dir = tempfile::tempdir().unwrap();
    let base = Scene::parse(MINI, "mini").unwrap();
    let on = |seeds: &[u64]| {
        let mut s = base.clone();
        s.packing.seeds = seeds.to_vec();
        s
    };
    let run = |seeds: &[u64]| run_scene(&on(seeds), false, dir.path(), &|_, _| {}).unwrap();
    let once = run(&[1, 2]);
    let joined = run(&[1]).joined(run(&[2]), &on(&[1, 2])).unwrap();
    let timeless = |r: &SceneResult| {
        let mut rows = r.rows.clone();
        rows.iter_mut().for_each(|row| row.seconds = 0.0);
        rows
    };
    assert_eq!(timeless(&joined), timeless(&once));
    assert_eq!(joined.fits, once.fits);
    assert_eq!(joined.fits[0].packings, 2);
}
