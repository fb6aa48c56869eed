//! The ring experiment: σ^l from the applied forces equals the analytic sum of Eq. A1,
//! P_l ∝ f0 and S_l ∝ f2, the linear regime propagates stress unchanged (Eq. A3's
//! normalisation), the measurement is blind to the arena's rotation mode, and bad specs are
//! errors naming the key.

use isojam::contact::Law;
use isojam::experiments::response::{initial_state, respond, ResponseSpec, ELASTIC_MIN_KEPT};
use isojam::minimise::Termination;
use isojam::observables::ring_response::measure;
use isojam::observables::rotation::rotate;
use isojam::packing::{generate, Packing, PackingSpec, Target};
use std::sync::OnceLock;

/// One 1000-disk Hertz packing at Δφ = 0.03 shared by the tests.
fn packing() -> &'static Packing {
    static P: OnceLock<Packing> = OnceLock::new();
    P.get_or_init(|| {
        let mut s = PackingSpec::new(1000, Law::Hertz, Target::Dphi(0.03));
        s.seed = 21;
        generate(&s, &mut ()).unwrap()
    })
}

fn ratio2(f0: f64, f2: f64) -> ResponseSpec {
    ResponseSpec::new(Law::Hertz, packing().arena.r_out() / 2.0, f0, f2)
}

#[test]
fn local_stress_is_the_analytic_sum_and_linear_in_the_amplitudes() {
    let p = packing();
    let (a, sa) = respond(p, &ratio2(2e-6, 1e-6)).unwrap();
    // recompute Eq. A2 directly from Eq. A1 at the final positions (lab frame)
    let pos = &sa.system.disks.pos;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for &(i, f) in &sa.applied {
        let x = pos[i];
        let rho = x.norm();
        let c2 = (x.x * x.x - x.y * x.y) / (rho * rho);
        let mag = 2e-6 + 2.0 * 1e-6 * c2;
        assert!((f.norm() - mag.abs()).abs() < 1e-18);
        sxx -= mag * (x.x / rho) * (x.x / rho);
        syy -= mag * (x.y / rho) * (x.y / rho);
        sxy -= mag * (x.x / rho) * (x.y / rho);
    }
    let k = 2.0 / (std::f64::consts::TAU * ratio2(0.0, 0.0).r_in);
    // in the eigenbasis of σ^l, S is half the eigenvalue difference
    let p_direct = -(sxx + syy) * k / 2.0;
    let s_direct = k * (((sxx - syy) / 2.0).powi(2) + sxy * sxy).sqrt();
    // the response rotates the frame by ~1e-7 rad at most: agreement to 1e-6 relative
    assert!(
        (a.stress.p_l - p_direct).abs() < 1e-6 * p_direct.abs(),
        "{} {}",
        a.stress.p_l,
        p_direct
    );
    assert!(
        (a.stress.s_l - s_direct).abs() < 1e-6 * s_direct.abs(),
        "{} {}",
        a.stress.s_l,
        s_direct
    );
    // doubling both amplitudes at this tiny forcing keeps the ring's membership: exact doubling
    let (b, _) = respond(p, &ratio2(4e-6, 2e-6)).unwrap();
    assert_eq!(a.stress.n_l, b.stress.n_l);
    assert!(
        (b.stress.p_l / a.stress.p_l - 2.0).abs() < 1e-3,
        "{} {}",
        b.stress.p_l,
        a.stress.p_l
    );
    assert!(
        (b.stress.s_l / a.stress.s_l - 2.0).abs() < 1e-3,
        "{} {}",
        b.stress.s_l,
        a.stress.s_l
    );
    // the supplement's S_l ≈ (D N_l/A_l) f2 up to the angular discreteness of the ring
    let (c, _) = respond(p, &ratio2(0.0, 1e-6)).unwrap();
    assert!(
        (c.stress.s_l / (c.stress.dn_over_a * 1e-6) - 1.0).abs() < 0.2,
        "{c:?}"
    );
}

#[test]
fn linear_regime_propagates_stress_unchanged() {
    // Linear elasticity predicts σ^b = σ^l (Eq. A3's (r_out/r_in)² factor). A single disordered
    // packing deviates: at N = 1000, ratio 2, f = 1e-5, three quenched packings gave
    // P_b/P_l = 0.76–0.89 and S_b/S_l = 1.0–1.85 (LAMMPS runs of this project: B = 0.42 ± 0.04
    // at N = 6700). The bands below catch wrong normalisations (a missing (r_out/r_in)² is a
    // factor 4, a missing 2 a factor 2, a sign flip), not disorder; the values are the audit's.
    let p = packing();
    let (iso, _) = respond(p, &ratio2(1e-5, 0.0)).unwrap();
    assert_eq!(iso.relaxation.termination, Termination::Converged);
    assert!(
        (iso.stress.p_b / iso.stress.p_l - 1.0).abs() < 0.5,
        "{iso:?}"
    );
    let (dip, _) = respond(p, &ratio2(0.0, 1e-5)).unwrap();
    let ratio = dip.stress.s_b / dip.stress.s_l;
    assert!(ratio > 0.5 && ratio < 2.2, "{dip:?}");
    // P_b stays below S_l under small dipolar forcing (the single-packing term γ S_l was at
    // most 0.47 S_l in the runs above)
    assert!(dip.stress.p_b.abs() < dip.stress.s_l.abs(), "{dip:?}");
    println!(
        "ratio 2: P_b/P_l = {:.3}, S_b/S_l = {:.3}, offdiag {:.3}",
        iso.stress.p_b / iso.stress.p_l,
        dip.stress.s_b / dip.stress.s_l,
        dip.stress.offdiag_ratio
    );
}

#[test]
fn rotated_final_state_gives_the_same_boundary_stress() {
    let p = packing();
    let spec = ratio2(0.0, 2e-5);
    let (r, state) = respond(p, &spec).unwrap();
    // turn the relaxed state and its applied forces by 0.035 rad (the example)
    let mut turned = state.system.clone();
    turned
        .disks
        .pos
        .iter_mut()
        .for_each(|x| *x = rotate(*x, 0.035));
    let applied: Vec<_> = state
        .applied
        .iter()
        .map(|&(i, f)| (i, rotate(f, 0.035)))
        .collect();
    let contacts = turned.contacts();
    let m = measure(
        &initial_state(p),
        &turned.disks,
        contacts,
        &applied,
        &spec.shells(p.arena.r_out()),
    );
    assert!((m.rotation - r.displacement.rotation - 0.035).abs() < 1e-9);
    for (a, b) in [
        (m.boundary.p, r.stress.p_b),
        (m.boundary.s, r.stress.s_b),
        (m.local.s, r.stress.s_l),
    ] {
        assert!((a - b).abs() < 1e-9 * b.abs().max(1e-12), "{a} vs {b}");
    }
}

#[test]
fn bad_specs_name_the_key() {
    let p = packing();
    let r_out = p.arena.r_out();
    for (spec, key) in [
        (ResponseSpec::new(Law::Hertz, r_out, 0.0, 1e-5), "`r_in`"),
        (ResponseSpec::new(Law::Hertz, 0.3, 0.0, 1e-5), "`r_in`"),
        (
            ResponseSpec::new(Law::Hertz, r_out / 2.0, f64::NAN, 1e-5),
            "`f0`",
        ),
        (
            ResponseSpec {
                r_res: Some(r_out + 3.0),
                ..ResponseSpec::new(Law::Hertz, r_out / 2.0, 0.0, 1e-5)
            },
            "`r_res`",
        ),
    ] {
        let e = respond(p, &spec).err().expect("must fail").to_string();
        assert!(e.contains(key), "{e}");
    }
}

/// P_b is even in f2 once disorder is averaged out. f2 → −f2 is the forcing turned by 90°, so
/// over independent packings P_b(+f2) and P_b(−f2) share one distribution; a single packing
/// carries an odd term γ S_l (the γ ≈ 0.2) that flips sign with f2. Test: over 8
/// quenched 300-disk packings at r_out/r_in = 2, f2 = ±1e-5, the mean of the odd part
/// γ_k = [P_b(+f2) − P_b(−f2)]/(2 S_l) is within 3 standard errors of zero (a wrong sign in the
/// eigenbasis or an anisotropic arena would make it systematic), while its spread is not zero.
/// Pairs enter by the elastic rule fixed before fitting. Seen (stress rule of the unloaded
/// state, 2026-12-15): all 8 pairs, γ_k from −0.43 to 0.67, mean 0.04 ± 0.13.
#[test]
fn p_b_is_even_in_f2_on_average_over_packings() {
    use rayon::prelude::*;
    let gammas: Vec<f64> = (1..=8u64)
        .into_par_iter()
        .map(|seed| {
            let mut s = PackingSpec::new(300, Law::Hertz, Target::Dphi(0.03));
            s.seed = seed;
            let p = generate(&s, &mut ()).unwrap();
            let spec = |f2: f64| ResponseSpec::new(p.meta.spec.law, p.arena.r_out() / 2.0, 0.0, f2);
            let (plus, _) = respond(&p, &spec(1e-5)).unwrap();
            let (minus, _) = respond(&p, &spec(-1e-5)).unwrap();
            println!(
                "seed {seed}: kept {:.3}/{:.3}, max displacement {:.2e}/{:.2e}",
                plus.displacement.kept_fraction,
                minus.displacement.kept_fraction,
                plus.displacement.max_displacement,
                minus.displacement.max_displacement
            );
            let elastic = plus.is_elastic(ELASTIC_MIN_KEPT) && minus.is_elastic(ELASTIC_MIN_KEPT);
            elastic.then(|| {
                (plus.stress.p_b - minus.stress.p_b) / (plus.stress.s_l - minus.stress.s_l)
            })
        })
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect();
    assert!(gammas.len() >= 6, "{} elastic pairs of 8", gammas.len());
    let n = gammas.len() as f64;
    let mean = gammas.iter().sum::<f64>() / n;
    let sd = (gammas.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let se = sd / n.sqrt();
    println!("odd part γ per packing: {gammas:.3?}; mean {mean:.3} ± {se:.3}");
    assert!(mean.abs() < 3.0 * se, "mean odd part {mean} ± {se}");
    assert!(sd > 0.0);
}

/// Regression (seed 3 of the Fig. 3b scene, f2 = −5e-5: 97.8 % of contacts kept, a disk moved
/// 0.24 D and P_b jumped 40-fold): a rearrangement that keeps more than `ELASTIC_MIN_KEPT` of
/// the contacts is seen once the forcing is removed. Tiny forcing returns, geometrically and in
/// its stresses, to within the relaxation's tolerance; the first amplitude that does not
/// return geometrically leaves a stress offset after unloading that is measured (above the
/// tolerance's 1e-4 of the signal), and the elastic rule decides on that offset, not on the
/// contacts alone.
#[test]
fn rearrangement_keeping_most_contacts_is_seen_on_unloading() {
    use isojam::experiments::response::ELASTIC_MAX_STRESS_OFFSET;
    let p = packing();
    let (tiny, _) = respond(p, &ratio2(0.0, 1e-6)).unwrap();
    let back = tiny
        .unloading
        .residual_displacement
        .expect("unloaded by default");
    assert!(back < 1e-5, "f2 = 1e-6 left a residual of {back} D");
    assert_eq!(tiny.returned(), Some(true));
    let tiny_offset =
        tiny.unloading.residual_p_b.unwrap().abs() / (tiny.stress.p_b - tiny.stress.p_l).abs();
    assert!(
        tiny_offset < 1e-4,
        "f2 = 1e-6 left {tiny_offset} of its P_b signal"
    );
    assert!(tiny.is_elastic(ELASTIC_MIN_KEPT));
    // the smallest amplitude (either sign) whose rearrangement keeps most contacts: the case
    // the contact rule alone let through
    let first_irreversible = [1e-5, 2e-5, 3e-5, 4e-5, 5e-5, 1e-4, 2e-4]
        .into_iter()
        .flat_map(|a| [a, -a])
        .map(|f2| (f2, respond(p, &ratio2(0.0, f2)).unwrap().0))
        .find(|(_, r)| {
            r.returned() == Some(false) && r.displacement.kept_fraction >= ELASTIC_MIN_KEPT
        });
    let (f2, r) = first_irreversible
        .expect("some amplitude up to 2e-4 rearranges the packing and keeps 95 % of its contacts");
    let offset_p = r.unloading.residual_p_b.unwrap().abs() / (r.stress.p_b - r.stress.p_l).abs();
    let offset_s = r.unloading.residual_s_b.unwrap().abs() / r.stress.s_b.abs();
    println!(
        "first irreversible f2 = {f2:e}: kept {:.4}, residual {:.3e} D, stress offsets {offset_p:.3e} (P) {offset_s:.3e} (S), termination {}",
        r.displacement.kept_fraction,
        r.unloading.residual_displacement.unwrap(),
        r.relaxation.termination
    );
    assert!(offset_p.max(offset_s) > 1e-4, "{r:?}");
    let within = offset_p <= ELASTIC_MAX_STRESS_OFFSET && offset_s <= ELASTIC_MAX_STRESS_OFFSET;
    assert_eq!(r.is_elastic(ELASTIC_MIN_KEPT), within);
}
