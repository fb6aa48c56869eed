//! The cell-grid Verlet list equals the brute-force pair list, for both radii, on random
//! configurations of several sizes and after moves.

use isojam::geometry::{brute_force_pairs, Disks, Vec2, VerletList};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rstest::rstest;

fn random_disks(n: usize, box_half: f64, rng: &mut ChaCha8Rng) -> Disks {
    let pos = (0..n)
        .map(|_| {
            Vec2::new(
                rng.random_range(-box_half..box_half),
                rng.random_range(-box_half..box_half),
            )
        })
        .collect();
    let radius = (0..n)
        .map(|i| if i % 2 == 0 { 0.4167 } else { 0.5833 })
        .collect();
    Disks::new(pos, radius).unwrap()
}

/// Wall radius passed to the lists (wall candidates are tested separately).
const WALL: f64 = 1e9;

fn sorted(mut v: Vec<(u32, u32)>) -> Vec<(u32, u32)> {
    v.sort_unstable();
    v
}

#[rstest]
#[case(2, 1.0)]
#[case(10, 2.0)]
#[case(100, 5.0)]
#[case(1000, 15.0)]
#[case(3000, 30.0)]
fn cell_grid_equals_brute_force(#[case] n: usize, #[case] half: f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
    let mut d = random_disks(n, half, &mut rng);
    for skin in [0.0, 0.3] {
        let mut nl = VerletList::new(skin);
        nl.build(&d, WALL);
        assert_eq!(
            sorted(nl.candidates().pairs.clone()),
            sorted(brute_force_pairs(&d, skin))
        );
    }
    // after moves below skin/2 the list must still contain every touching pair
    let mut nl = VerletList::new(0.3);
    nl.ensure(&d, WALL);
    for p in d.pos.iter_mut() {
        *p += Vec2::new(rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1));
    }
    assert!(!nl.ensure(&d, WALL), "moves of < skin/2 must not rebuild");
    let listed: std::collections::BTreeSet<_> = nl.candidates().pairs.iter().cloned().collect();
    for pair in brute_force_pairs(&d, 0.0) {
        assert!(listed.contains(&pair), "touching pair {pair:?} missing");
    }
    // a larger move forces a rebuild
    d.pos[0] += Vec2::new(0.5, 0.0);
    assert!(nl.ensure(&d, WALL));
}

#[test]
fn wall_candidates_hold_every_wall_contact_until_a_rebuild() {
    use isojam::geometry::{Arena, WallCurvature};
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let arena = Arena::new(12.0, WallCurvature::Lammps).unwrap();
    let mut d = random_disks(400, 8.5, &mut rng);
    let mut nl = VerletList::new(0.1);
    nl.ensure(&d, arena.radius);
    // moves below skin/2 = 0.05 keep the lists; every disk touching the wall must be listed
    for p in d.pos.iter_mut() {
        *p += Vec2::new(
            rng.random_range(-0.035..0.035),
            rng.random_range(-0.035..0.035),
        );
    }
    assert!(!nl.ensure(&d, arena.radius));
    let touching: Vec<u32> = (0..d.len())
        .filter(|&i| arena.wall_overlap(d.pos[i], d.radius[i]).is_some())
        .map(|i| i as u32)
        .collect();
    assert!(!touching.is_empty(), "scene must have wall contacts");
    for i in touching {
        assert!(
            nl.candidates().wall.contains(&i),
            "disk {i} touches the wall but is not listed"
        );
    }
    // a changed arena forces a rebuild
    assert!(nl.ensure(&d, arena.radius * 0.99));
}
