//! Contact assembly: F = −∇U by central differences (both laws, disk–disk and disk–wall),
//! Newton's third law, and the summed pair force equal to the law evaluated directly.

use isojam::contact::{ForceField, Law, WALL};
use isojam::geometry::{brute_force_candidates, Arena, Disks, Vec2, WallCurvature};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rstest::rstest;

/// A random overlapping configuration touching the wall.
fn scene(n: usize, seed: u64) -> (Disks, Arena) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let arena = Arena::new(2.5, WallCurvature::Lammps).unwrap();
    let radius: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 0.4167 } else { 0.5833 })
        .collect();
    let pos = radius
        .iter()
        .enumerate()
        .map(|(i, r)| {
            // the first three disks overlap the wall by 0.03; the rest anywhere inside
            let rho = if i < 3 {
                arena.radius - r + 0.03
            } else {
                (arena.radius - r) * rng.random::<f64>().sqrt()
            };
            let t = std::f64::consts::TAU * rng.random::<f64>();
            Vec2::new(rho * t.cos(), rho * t.sin())
        })
        .collect();
    (Disks::new(pos, radius).unwrap(), arena)
}

fn energy(field: &ForceField, d: &Disks) -> f64 {
    field.energy(d, &brute_force_candidates(d, 0.5))
}

#[rstest]
#[case(Law::Hertz, WallCurvature::Lammps)]
#[case(Law::Hertz, WallCurvature::Concave)]
#[case(Law::Hertz, WallCurvature::Flat)]
#[case(Law::Harmonic, WallCurvature::Lammps)]
fn force_is_minus_energy_gradient(#[case] law: Law, #[case] wall: WallCurvature) {
    let (disks, mut arena) = scene(12, 3);
    arena.wall = wall;
    let field = ForceField { law, arena };
    let mut forces = vec![Vec2::zeros(); disks.len()];
    let s = field.compute(&disks, &brute_force_candidates(&disks, 0.5), &mut forces);
    assert!(
        s.n_wall > 0 && s.n_contacts > 0,
        "scene must test both kinds: {s:?}"
    );
    let h = 1e-6;
    for (i, force) in forces.iter().enumerate() {
        for axis in 0..2 {
            let mut plus = disks.clone();
            plus.pos[i][axis] += h;
            let mut minus = disks.clone();
            minus.pos[i][axis] -= h;
            let fd = -(energy(&field, &plus) - energy(&field, &minus)) / (2.0 * h);
            // central differences err by O(h² U''') ≈ 1e-12 here; 1e-7 absolute leaves room
            // for the round-off of energies of order 1e-3 divided by 2h.
            assert!(
                (fd - force[axis]).abs() < 1e-7,
                "disk {i} axis {axis}: fd {fd} vs {}",
                force[axis]
            );
        }
    }
}

#[rstest]
#[case(Law::Hertz)]
#[case(Law::Harmonic)]
fn newton_third_law_and_wall_balance(#[case] law: Law) {
    let (disks, arena) = scene(20, 9);
    let field = ForceField { law, arena };
    let pairs = brute_force_candidates(&disks, 0.5);
    let mut forces = vec![Vec2::zeros(); disks.len()];
    field.compute(&disks, &pairs, &mut forces);
    // internal forces cancel: the net force equals the sum of the wall forces alone
    let wall_total: Vec2 = field
        .contacts(&disks, &pairs)
        .iter()
        .filter(|c| c.j == WALL)
        .map(|c| -c.normal * c.force)
        .sum();
    let net: Vec2 = forces.iter().sum();
    assert!((net - wall_total).norm() < 1e-12, "{net} vs {wall_total}");
}

#[test]
fn summed_pair_force_equals_the_law() {
    let d = Disks::new(
        vec![Vec2::new(0.0, 0.0), Vec2::new(0.95, 0.0)],
        vec![0.4, 0.6],
    )
    .unwrap();
    let arena = Arena::new(10.0, WallCurvature::Lammps).unwrap();
    for law in [Law::Hertz, Law::Harmonic] {
        let field = ForceField { law, arena };
        let mut f = vec![Vec2::zeros(); 2];
        field.compute(
            &d,
            &isojam::geometry::Candidates {
                pairs: vec![(0, 1)],
                wall: vec![],
            },
            &mut f,
        );
        let expect = law.force(0.05, 0.24);
        assert!((f[1].x - expect).abs() < 1e-16 && f[1].y == 0.0);
        assert_eq!(f[0], -f[1]);
    }
}
