//! This engine's elastic constants: positive moduli, a fluid-like Poisson ratio near jamming
//! (κ0 ≫ μ0), stiffening under compression (κ1 < 0, Eq. 3's sign convention), and a bulk
//! modulus of the size of the pressure's own derivative `φ dP/dφ`.

use isojam::contact::{ForceField, Law};
use isojam::experiments::moduli::{measure_moduli, ModuliSpec};
use isojam::minimise::Relaxer;
use isojam::minimise::{Criteria, Fire, FireParams, NoExternal, System, Tolerance};
use isojam::observables::pressure;
use isojam::packing::{generate, packing_fraction, set_packing_fraction, PackingSpec, Target};

#[test]
fn moduli_have_the_jamming_signs_and_the_pressure_derivative_scale() {
    let mut spec = PackingSpec::new(600, Law::Hertz, Target::Dphi(0.04));
    spec.seed = 8;
    let p = generate(&spec, &mut ()).unwrap();
    let measured = measure_moduli(&p, &ModuliSpec::default()).unwrap();
    println!("{measured:?}");
    let m = measured.moduli;
    assert!(m.kappa0 > 0.0 && m.mu0 > 0.0);
    assert!(m.kappa0 > 3.0 * m.mu0, "near jamming κ0 ≫ μ0: {m:?}");
    assert!(m.kappa1 < 0.0, "packings stiffen under compression: {m:?}");
    // φ dP/dφ of the same configuration compressed freely in the arena (±1e-4)
    let sys = System::new(
        ForceField {
            law: Law::Hertz,
            arena: p.arena,
        },
        p.disks.clone(),
    );
    let fire = Fire::new(
        FireParams::default(),
        Criteria {
            tolerance: Tolerance::Relative(1e-10),
            ..Criteria::default()
        },
    )
    .unwrap();
    let phi = packing_fraction(&sys);
    let mut pressures = Vec::new();
    for d in [-1e-4, 1e-4] {
        let mut s = sys.clone();
        set_packing_fraction(&mut s, phi + d).unwrap();
        fire.relax(&mut s, &mut NoExternal, &mut ())
            .into_result()
            .unwrap();
        let c = s.contacts();
        pressures.push(pressure(&s.disks, &c, &s.field.arena));
    }
    let kappa_p = phi * (pressures[1] - pressures[0]) / 2e-4;
    // The pinned-boundary interior measurement and the free compression differ by the soft
    // boundary layer and by non-affine relaxation (one N = 600 packing: 0.055 against 0.036);
    // a factor 2 band catches errors in the strain or stress normalisation.
    let r = m.kappa0 / kappa_p;
    assert!(r > 0.5 && r < 2.0, "κ0 {} vs φ dP/dφ {kappa_p}", m.kappa0);
}
