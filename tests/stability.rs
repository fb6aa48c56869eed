//! The stability probe: a vanishing test force leaves the network intact; a rigid rotation of
//! the packing does not change what the probe measures.

use isojam::contact::Law;
use isojam::experiments::stability::stability_probe;
use isojam::observables::rotation::rotate;
use isojam::packing::{generate, PackingSpec, Target};

#[test]
fn tiny_test_force_keeps_the_network_and_rotation_is_removed() {
    let mut spec = PackingSpec::new(150, Law::Hertz, Target::Dphi(0.05));
    spec.seed = 4;
    let p = generate(&spec, &mut ()).unwrap();
    let r = stability_probe(&p, 1e-4, 1, 1e-10).unwrap();
    // a force 1e-4 of a typical contact force opens or closes no contact but those already
    // within reach of zero overlap
    assert!(r.kept_fraction > 0.99, "{r:?}");
    // and the network answers linearly: half the force, half the displacements (the
    // packing's soft modes set their size, up to ~1e-3 D for 150 disks; a rearrangement
    // would break the proportion). 5 %: the relaxation's tolerance and the contacts gained.
    let half = stability_probe(&p, 5e-5, 1, 1e-10).unwrap();
    assert!(
        (2.0 * half.rms_displacement / r.rms_displacement - 1.0).abs() < 0.05,
        "{r:?} {half:?}"
    );
    // the same packing turned by 0.5 rad answers the same way
    let mut q = p.clone();
    q.disks.pos.iter_mut().for_each(|x| *x = rotate(*x, 0.5));
    let s = stability_probe(&q, 1e-4, 1, 1e-10).unwrap();
    assert_eq!(r.contacts_before, s.contacts_before);
    assert!((r.rms_displacement - s.rms_displacement).abs() < 1e-3 * r.rms_displacement + 1e-12);
}
