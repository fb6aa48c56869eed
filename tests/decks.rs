//! LAMMPS parity. Offline, from `reference/` (LAMMPS 29 Sep 2021, `run 0`, see
//! reference/PROVENANCE.json): isojam's per-contact forces on the reference packing equal
//! LAMMPS's over the same contact set within 1e-10 relative (both evaluate
//! `k sqrt(R_eff) δ^{3/2}` in f64: the difference is round-off, ~1e-15), and the paper's σ^μ
//! is 2 × LAMMPS's `stress/atom NULL pair`. Live, when `lmp` is on PATH: the same on a fresh
//! packing. The generated deck is snapshotted.

use isojam::contact::WALL;
use isojam::decks::compare::{compare_contacts, EngineContact};
use isojam::decks::lammps::static_contacts;
use isojam::decks::parse::read_dump;
use isojam::decks::reference::read_reference_contacts;
use isojam::decks::runner::run_lammps;
use isojam::geometry::{Candidates, Vec2, VerletList};
use isojam::observables::{per_disk_stress, WallTerm};
use isojam::packing::Packing;
use std::path::Path;

mod common;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Tight tier: our own closed form against LAMMPS's, both in f64.
const FORCE_TOL: f64 = 1e-10;

#[test]
fn reference_contact_forces_match_lammps() {
    let p = isojam::packing::read_packing(&root().join("reference/packing_700")).unwrap();
    let lammps =
        read_reference_contacts(&root().join("reference/lammps_contacts_700.csv")).unwrap();
    let c = compare_contacts(&p, &lammps);
    println!("reference parity: {c:?}");
    assert_eq!(c.isojam, c.engine, "{c:?}");
    assert_eq!(c.common, c.engine, "same contact set: {c:?}");
    assert!(c.max_relative_error < FORCE_TOL, "{c:?}");
    assert!(c.max_distance_error < 1e-12, "{c:?}");
}

/// isojam's disk–disk forces and per-disk stresses (no wall).
fn pair_only(p: &Packing) -> (Vec<Vec2>, Vec<nalgebra::Matrix2<f64>>) {
    let field = p.field();
    let mut nl = VerletList::new(0.0);
    nl.build(&p.disks, p.arena.radius);
    let near = Candidates {
        pairs: nl.candidates().pairs.clone(),
        wall: vec![],
    };
    let mut f = vec![Vec2::zeros(); p.disks.len()];
    field.compute(&p.disks, &near, &mut f);
    let contacts: Vec<_> = field
        .contacts(&p.disks, &near)
        .into_iter()
        .filter(|c| c.j != WALL)
        .collect();
    (f, per_disk_stress(&p.disks, &contacts, WallTerm::Exclude))
}

#[test]
fn reference_per_atom_stress_is_half_the_papers() {
    let p = isojam::packing::read_packing(&root().join("reference/packing_700")).unwrap();
    let (forces, sigma) = pair_only(&p);
    let mut rdr = csv::Reader::from_path(root().join("reference/lammps_atoms_700.csv")).unwrap();
    let mut n = 0;
    for rec in rdr.records() {
        let r = rec.unwrap();
        let v: Vec<f64> = r.iter().map(|x| x.parse().unwrap()).collect();
        let i = v[0] as usize;
        let scale = sigma[i].abs().max() + 1e-300;
        assert!(
            (forces[i].x - v[1]).abs() <= 1e-10 * scale + 1e-16,
            "fx of {i}"
        );
        assert!(
            (forces[i].y - v[2]).abs() <= 1e-10 * scale + 1e-16,
            "fy of {i}"
        );
        for (a, b, k) in [(0, 0, 3), (1, 1, 4), (0, 1, 5)] {
            assert!(
                (sigma[i][(a, b)] - 2.0 * v[k]).abs() <= 1e-10 * scale,
                "σ^{i}_{a}{b}: {} vs 2 × {}",
                sigma[i][(a, b)],
                v[k]
            );
        }
        n += 1;
    }
    assert_eq!(n, p.disks.len());
}

#[test]
fn live_lammps_agrees_on_a_fresh_packing() {
    if !common::live(&["lmp"]) {
        return;
    }
    let mut spec = isojam::packing::PackingSpec::new(
        150,
        isojam::contact::Law::Hertz,
        isojam::packing::Target::Dphi(0.05),
    );
    spec.seed = 99;
    let p = isojam::packing::generate(&spec, &mut ()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let deck = static_contacts(&p, "test");
    deck.write(dir.path()).unwrap();
    run_lammps(dir.path(), deck.input()).unwrap();
    let t = read_dump(&dir.path().join("contacts.dump")).unwrap();
    let (a, b, d, f) = (
        t.column("c_pp[1]").unwrap(),
        t.column("c_pp[2]").unwrap(),
        t.column("c_pl[1]").unwrap(),
        t.column("c_pl[2]").unwrap(),
    );
    let engine: Vec<EngineContact> = t
        .rows
        .iter()
        .map(|r| EngineContact {
            i: r[a] as usize - 1,
            j: r[b] as usize - 1,
            dist: r[d],
            force: r[f],
        })
        .collect();
    let c = compare_contacts(&p, &engine);
    assert_eq!(c.common, c.isojam);
    assert_eq!(c.common, c.engine);
    assert!(c.max_relative_error < FORCE_TOL, "{c:?}");
}

#[test]
fn generated_deck_is_reviewed() {
    let disks = isojam::geometry::Disks::new(
        vec![
            Vec2::new(-0.45, 0.0),
            Vec2::new(0.5, 0.0),
            Vec2::new(0.0, 0.9),
        ],
        vec![0.4166666666666667, 0.5833333333333334, 0.5833333333333334],
    )
    .unwrap();
    let mut spec = isojam::packing::PackingSpec::new(
        3,
        isojam::contact::Law::Hertz,
        isojam::packing::Target::Dphi(0.05),
    );
    spec.seed = 1;
    let mut p = isojam::packing::generate(&spec, &mut ()).unwrap();
    p.disks = disks;
    p.arena.radius = 2.0;
    let deck = static_contacts(&p, "isojam decks (snapshot)");
    insta::assert_snapshot!("lammps_static_input", &deck.files[0].1);
    insta::assert_snapshot!("lammps_static_data", &deck.files[1].1);
}

#[test]
fn live_liggghts_hertz_forces_match_with_the_youngs_modulus_mapping() {
    use isojam::decks::liggghts::static_forces;
    use isojam::decks::runner::run_liggghts;
    if !common::live(&["liggghts"]) {
        return;
    }
    let mut spec = isojam::packing::PackingSpec::new(
        150,
        isojam::contact::Law::Hertz,
        isojam::packing::Target::Dphi(0.05),
    );
    spec.seed = 98;
    let p = isojam::packing::generate(&spec, &mut ()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let deck = static_forces(&p, "test").unwrap();
    deck.write(dir.path()).unwrap();
    run_liggghts(dir.path(), deck.input()).unwrap();
    let t = read_dump(&dir.path().join("forces.dump")).unwrap();
    let (id, fx, fy) = (
        t.column("id").unwrap(),
        t.column("fx").unwrap(),
        t.column("fy").unwrap(),
    );
    let (ours, _) = pair_only(&p);
    let scale = ours.iter().map(|f| f.norm()).fold(0.0, f64::max);
    assert_eq!(t.rows.len(), p.disks.len());
    // Y = 1.5 (1 − ν²) k maps LIGGGHTS's Hertz force onto ours exactly: round-off only
    for r in &t.rows {
        let i = r[id] as usize - 1;
        assert!(
            (ours[i].x - r[fx]).abs() < 1e-10 * scale,
            "fx of {i}: {} vs {}",
            ours[i].x,
            r[fx]
        );
        assert!((ours[i].y - r[fy]).abs() < 1e-10 * scale, "fy of {i}");
    }
}

#[test]
fn reference_pressures_and_contact_counts_match_lammps() {
    // reference set (b): LAMMPS pressure from its per-atom stresses over the arena's area
    let mut rdr = csv::Reader::from_path(root().join("reference/lammps_scaling_700.csv")).unwrap();
    let mut k = 0;
    for rec in rdr.records() {
        let r = rec.unwrap();
        let (dphi, p_lammps, n_lammps): (f64, f64, usize) = (
            r[0].parse().unwrap(),
            r[1].parse().unwrap(),
            r[2].parse().unwrap(),
        );
        let p =
            isojam::packing::read_packing(&root().join(format!("reference/scaling_700/dphi_{k}")))
                .unwrap();
        assert_eq!(p.meta.state.jamming.dphi, Some(dphi));
        let contacts = p.contacts();
        let n_dd = contacts.iter().filter(|c| c.j != WALL).count();
        let ours = isojam::observables::pressure(&p.disks, &contacts, &p.arena);
        assert_eq!(n_dd, n_lammps, "Δφ = {dphi}");
        assert!(
            (ours / p_lammps - 1.0).abs() < FORCE_TOL,
            "Δφ = {dphi}: {ours} vs {p_lammps}"
        );
        k += 1;
    }
    assert_eq!(k, 4);
}

/// Regression (LIGGGHTS 3.8 aborted `read_data` with no message when a deck was written under
/// a long path: the data file's first line, its title, held the whole command line and passed
/// 255 characters): the title stays short whatever the command, and the command is kept on a
/// comment line.
#[test]
fn deck_title_stays_short_under_a_long_path() {
    let p = isojam::packing::read_packing(&root().join("reference/packing_700")).unwrap();
    let command = format!(
        "isojam decks --out /{}",
        "very-long-folder-name/".repeat(30)
    );
    for text in [
        isojam::decks::lammps::data_file(&p, &command),
        isojam::decks::liggghts::data_file(&p, &command),
    ] {
        assert!(
            text.lines().all(|l| l.len() < 256),
            "a line of 256 bytes or more"
        );
        let title = text.lines().next().unwrap();
        assert!(title.len() < 100, "{title}");
        // the command survives, cut over comment lines
        let kept: String = text
            .lines()
            .skip(1)
            .take_while(|l| {
                l.starts_with('#') && !l.starts_with(isojam::decks::lammps::PACKING_TAG)
            })
            .map(|l| {
                l.trim_start_matches("# command: ")
                    .trim_start_matches("#   ")
            })
            .collect();
        assert_eq!(kept, command);
    }
}
