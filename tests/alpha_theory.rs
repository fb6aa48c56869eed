//! Fitted α against the theory curve (Eq. 4) on a small scene: the table (scene, Δφ,
//! r_out/r_in, α_fit ± error, α_theory with O'Hern's prefactors, α_theory with this engine's
//! measured constants) is snapshotted at two significant digits so every change is reviewed,
//! and one assertion catches gross errors. Tolerance: the theory is a continuum, weakly
//! nonlinear prediction, and a 700-disk packing at ratio 2 has a ring of ~40 disks, so α_fit
//! is only expected within an order of magnitude; a sign error or a missing (r_out/r_in)²
//! (a factor 16 in α at ratio 2) fails it. A disagreement is a finding for the audit.

use isojam::experiments::moduli::{measure_moduli, ModuliSpec};
use isojam::experiments::run::run_scene;
use isojam::experiments::scene::Scene;
use isojam::theory::continuum::alpha_from_moduli;

const SCENE: &str = r#"
version = 1
name = "alpha-small"
paper = "Fig. 4 (small)"
description = "ratio 2, Δφ = 0.03, two annealed 700-disk packings"
[packing]
n = [700]
dphi = [0.03]
protocol = "anneal"
seeds = [1, 2]
[ring]
ratio = [2.0]
[forcing]
dipolar = [1e-5, 2e-5, 4e-5]
"#;

fn sig2(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    let scale = 10f64.powi(e - 1);
    format!("{}", (x / scale).round() * scale)
}

#[test]
fn fitted_alpha_against_theory() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::parse(SCENE, "alpha-small").unwrap();
    let r = run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    let f = &r.fits[0];
    let fit = f.alpha.expect("α fitted");
    let theory = f.alpha_theory.expect("α theory");
    // this engine's constants, averaged over the scene's packings
    let mut own = Vec::new();
    for entry in std::fs::read_dir(dir.path().join("packings")).unwrap() {
        let p = isojam::io::read_packing(&entry.unwrap().path()).unwrap();
        let m = measure_moduli(&p, &ModuliSpec::default()).unwrap().moduli;
        own.push(
            alpha_from_moduli(m.kappa0, m.mu0, m.kappa1, m.mu1, 4.0)
                .unwrap()
                .alpha,
        );
    }
    let own_mean = own.iter().sum::<f64>() / own.len() as f64;
    let table = format!(
        "scene | dphi | ratio | alpha_fit | stderr | alpha_theory_ohern | alpha_theory_own\n\
         {} | {} | {} | {} | {} | {} | {}\n",
        r.scene,
        sig2(f.dphi),
        sig2(f.ratio),
        sig2(fit.value),
        sig2(fit.stderr),
        sig2(theory),
        sig2(own_mean)
    );
    println!("{table}");
    insta::assert_snapshot!("alpha_vs_theory", table);
    assert!(theory > 0.0);
    assert!(
        fit.value.abs() < 10.0 * theory,
        "α_fit = {} ± {} against α_theory = {theory}",
        fit.value,
        fit.stderr
    );
}
