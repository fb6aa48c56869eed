//! Fitted α against the theory curve (Eq. 4) on the quick S4–S6 scene with twelve annealed
//! 1000-disk packings (r_out/r_in = 2, the paper's Δφ = 0.03, dipolar, isotropic and combined
//! sweeps of both signs, the paper's reading of the fits): the table (scene, Δφ, r_out/r_in, α_fit ± error, α_theory with
//! O'Hern's prefactors, α_theory with this engine's measured constants) is snapshotted at two
//! significant digits so every change is reviewed, and the assertions catch gross errors.
//!
//! Tolerances:
//! * α > 0 and β > 0 (the paper's dilatancy, Figs. S4–S5) each by at least two standard errors
//!   of its fit over the elastic relaxations (the standard error comes from the scatter
//!   between packings and amplitudes; two of them is a 2.3 % one-sided chance of a false
//!   failure for a Gaussian estimate, and the seeds are fixed, so the verdict is reproducible).
//! * |α_fit| < 10 α_theory: the theory is a continuum, weakly nonlinear prediction and the
//!   ring holds ~50 disks, so agreement is only expected within an order of magnitude; a sign
//!   error or a missing (r_out/r_in)² (a factor 16 in α at ratio 2) fails it. A disagreement
//!   is a finding for the audit, not a reason to widen the band.
//!
//! Why twelve packings: α of one 1000-disk packing at this ring (~50 disks in it) scatters over
//! an order of magnitude, and the uncertainty includes that scatter (the larger of the
//! regression's error and SD/√k of the packings fitted alone), so three or six packings could
//! not resolve the signs of α and β at two standard errors; the audit's S4–S6 claims use the
//! scene as it is. The packings are made at the paper's P_init for Δφ = 0.03 (Appendix A).

use isojam::experiments::moduli::{measure_moduli, ModuliSpec};
use isojam::experiments::run::run_scene;
use isojam::experiments::scene::Scene;
use isojam::theory::continuum::alpha_from_moduli;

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
    let mut scene = Scene::load("s4-s6").unwrap().variant(true);
    scene.packing.n = vec![1000];
    scene.packing.seeds = (1..=12).collect();
    let r = run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    let f = &r.fits[0];
    let fit = f.paper.coefficients.alpha.expect("α fitted");
    let beta = f.paper.coefficients.beta.expect("β fitted");
    let theory = f.alpha_theory.expect("α theory");
    // this engine's constants, averaged over the scene's packings
    let mut own = Vec::new();
    for entry in std::fs::read_dir(dir.path().join("packings")).unwrap() {
        let p = isojam::packing::read_packing(&entry.unwrap().path()).unwrap();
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
        fit.value > 2.0 * fit.stderr,
        "α = {} ± {} is not positive by two standard errors",
        fit.value,
        fit.stderr
    );
    assert!(
        beta.value > 2.0 * beta.stderr,
        "β = {} ± {} is not positive by two standard errors",
        beta.value,
        beta.stderr
    );
    assert!(
        fit.value.abs() < 10.0 * theory,
        "α_fit = {} ± {} against α_theory = {theory}",
        fit.value,
        fit.stderr
    );
}
