//! Packings in and out: export → import gives the same disks bit for bit (LAMMPS dump and the
//! LAMMPS data file of a deck), the isojam tag of a data file carries the arena, law, wall,
//! protocol and seed, and LAMMPS itself reads the exported dump (`read_dump`, live).

use isojam::decks::lammps::static_contacts;
use isojam::decks::runner::run_lammps;
use isojam::interchange::{export, import, ExportFormat, ImportSource, ImportSpec, PerDisk};
use isojam::packing::{generate, PackingSpec, Protocol, Target};
use std::path::PathBuf;

mod common;

fn packing() -> isojam::packing::Packing {
    let mut spec = PackingSpec::new(150, isojam::contact::Law::Hertz, Target::Pressure(1.4e-3));
    spec.seed = 7;
    spec.protocol = Protocol::Anneal;
    generate(&spec, &mut ()).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("isojam-interchange-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn same_bits(a: &isojam::packing::Packing, b: &isojam::packing::Packing) {
    assert_eq!(a.disks.len(), b.disks.len());
    for i in 0..a.disks.len() {
        assert_eq!(
            a.disks.pos[i].x.to_bits(),
            b.disks.pos[i].x.to_bits(),
            "x of {i}"
        );
        assert_eq!(
            a.disks.pos[i].y.to_bits(),
            b.disks.pos[i].y.to_bits(),
            "y of {i}"
        );
        assert_eq!(
            a.disks.radius[i].to_bits(),
            b.disks.radius[i].to_bits(),
            "r of {i}"
        );
    }
    assert_eq!(a.arena.radius.to_bits(), b.arena.radius.to_bits());
    assert_eq!(
        isojam::packing::disks_csv(&a.disks),
        isojam::packing::disks_csv(&b.disks)
    );
    // the record is recomputed from the same disks: the same pressure and contacts
    assert_eq!(
        a.meta.state.pressure.to_bits(),
        b.meta.state.pressure.to_bits()
    );
    assert_eq!(a.meta.state.n_contacts, b.meta.state.n_contacts);
    assert_eq!(a.meta.state.z_nonrattler, b.meta.state.z_nonrattler);
}

#[test]
fn dump_export_then_import_gives_the_same_disks_bit_for_bit() {
    let p = packing();
    let dir = scratch("dump");
    let per = PerDisk::of(&p, Some(3.0)).unwrap();
    let file = dir.join("packing.dump");
    std::fs::write(&file, export(&p, &per, ExportFormat::LammpsDump)).unwrap();
    let spec = ImportSpec {
        arena_radius: Some(p.arena.radius),
        ..ImportSpec::default()
    };
    let back = import(&ImportSource::LammpsDump(file.clone()), &spec).unwrap();
    same_bits(&p, &back);
    assert!(back
        .meta
        .provenance
        .origin
        .as_deref()
        .unwrap()
        .contains("lammps-dump"));
    // written and read back as a packing folder, it passes every check of read_packing
    isojam::packing::write_packing(&dir.join("imported"), &back).unwrap();
    let read = isojam::packing::read_packing(&dir.join("imported")).unwrap();
    same_bits(&p, &read);
    // the ring column flags exactly the disks within D/2 of r_in
    let ring = per.ring.as_ref().unwrap();
    let expected = p
        .disks
        .pos
        .iter()
        .filter(|x| (x.norm() - 3.0).abs() <= 0.5)
        .count();
    assert_eq!(ring.iter().filter(|&&b| b).count(), expected);
    assert!(expected > 0);
}

#[test]
fn dump_without_arena_radius_is_refused_naming_the_flag() {
    let p = packing();
    let dir = scratch("noradius");
    let file = dir.join("packing.dump");
    let per = PerDisk::of(&p, None).unwrap();
    std::fs::write(&file, export(&p, &per, ExportFormat::LammpsDump)).unwrap();
    let e = import(&ImportSource::LammpsDump(file), &ImportSpec::default()).unwrap_err();
    assert!(e.to_string().contains("arena-radius"), "{e}");
}

#[test]
fn deck_data_file_imports_with_its_tag() {
    let p = packing();
    let dir = scratch("data");
    let deck = static_contacts(&p, "isojam decks (interchange test)");
    deck.write(&dir).unwrap();
    let back = import(
        &ImportSource::LammpsData(dir.join("data.packing")),
        &ImportSpec::default(),
    )
    .unwrap();
    same_bits(&p, &back);
    assert_eq!(back.meta.spec.protocol, Protocol::Anneal);
    assert_eq!(back.meta.spec.seed, 7);
    assert_eq!(back.meta.spec.wall, p.meta.spec.wall);
}

#[test]
fn extxyz_has_one_line_per_disk_and_the_properties_header() {
    let p = packing();
    let per = PerDisk::of(&p, None).unwrap();
    let text = export(&p, &per, ExportFormat::Extxyz);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], p.disks.len().to_string());
    assert!(lines[1].contains("Properties=species:S:1:pos:R:3:radius:R:1"));
    assert!(lines[1].contains("arena_radius="));
    assert_eq!(lines.len(), p.disks.len() + 2);
    // σ^μ summed over disks is twice the pair virial: −tr/2 of Σσ^μ/(2A) is P
    let tr: f64 = per.stress.iter().map(|s| s.trace()).sum();
    let p_from_export = -tr / 2.0 / (2.0 * p.arena.area());
    assert!((p_from_export / p.meta.state.pressure - 1.0).abs() < 1e-12);
}

#[test]
fn lammps_reads_the_exported_dump() {
    if !common::live(&["lmp"]) {
        return;
    }
    let p = packing();
    let dir = scratch("live");
    let deck = static_contacts(&p, "isojam decks (interchange test)");
    deck.write(&dir).unwrap();
    // move every disk, export, and let LAMMPS read the moved positions back in
    let mut moved = p.clone();
    for x in moved.disks.pos.iter_mut() {
        *x *= 0.999;
    }
    moved.refresh_record();
    let per = PerDisk::of(&moved, None).unwrap();
    std::fs::write(
        dir.join("moved.dump"),
        export(&moved, &per, ExportFormat::LammpsDump),
    )
    .unwrap();
    let input = "units lj\ndimension 2\natom_style sphere\nboundary f f p\natom_modify map array\nread_data data.packing\n\
                 read_dump moved.dump 0 x y box no\n\
                 write_dump all custom back.dump id x y modify format float %.17g sort id\n";
    std::fs::write(dir.join("in.read"), input).unwrap();
    run_lammps(&dir, "in.read").unwrap();
    let spec = ImportSpec {
        arena_radius: Some(p.arena.radius),
        ..ImportSpec::default()
    };
    let t = isojam::decks::parse::read_dump(&dir.join("back.dump")).unwrap();
    assert!(t.column("radius").is_err());
    // radii by type from the data file
    let radii = isojam::decks::lammps::radius_types(&p);
    let mut typed = String::new();
    for (k, row) in t.rows.iter().enumerate() {
        let ty = per.kind[k];
        typed.push_str(&format!("{:?} {ty} {:?} {:?}\n", row[0], row[1], row[2]));
    }
    let file = dir.join("typed.dump");
    std::fs::write(
        &file,
        format!(
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: ATOMS id type x y\n{typed}",
            t.rows.len()
        ),
    )
    .unwrap();
    let back = import(
        &ImportSource::LammpsDump(file),
        &ImportSpec {
            type_radii: Some(radii),
            ..spec
        },
    )
    .unwrap();
    same_bits(&moved, &back);
}

/// The LAMMPS generation deck reaches the target pressure from isojam's random start, and its
/// end state imports as a packing whose P and Z are those of isojam's generator on the same
/// start: P within the search's 1e-3 (2e-3: the deck's P is LAMMPS's, re-measured here), Z_nr
/// within 0.1 = 3 √2 × 0.024, the SD of Z_nr between annealed 200-disk packings (8 seeds,
/// measured 2026-12-16) — the two engines' annealing noise differs, so the packings do.
#[test]
fn lammps_generation_deck_reaches_the_target_and_imports() {
    if !common::live(&["lmp"]) {
        return;
    }
    for protocol in [Protocol::Quench, Protocol::Anneal] {
        let p_target = 1.4e-3;
        let mut spec =
            PackingSpec::new(200, isojam::contact::Law::Hertz, Target::Pressure(p_target));
        spec.seed = 3;
        spec.protocol = protocol;
        let dir = scratch(&format!("generate-{}", protocol.name()));
        let start = isojam::packing::pressure_start(&spec).unwrap();
        let deck =
            isojam::decks::generate::generation_deck(&start, &spec, p_target, "test").unwrap();
        deck.write(&dir).unwrap();
        run_lammps(&dir, "in.generate").unwrap();
        let spec_in = ImportSpec::default()
            .with_tag_file(&dir.join("final.tag"))
            .unwrap();
        let p = import(&ImportSource::LammpsDump(dir.join("final.dump")), &spec_in).unwrap();
        assert_eq!(p.meta.spec.protocol, protocol);
        // the tag carries the target, so a scene's packing cache takes the packing
        assert_eq!(p.meta.spec.target, Some(Target::Pressure(p_target)));
        assert!(
            (p.meta.state.pressure / p_target - 1.0).abs() < 2e-3,
            "{protocol:?}: P = {:e}",
            p.meta.state.pressure
        );
        assert!(
            p.meta.state.max_force < 1e-6 * p.meta.state.mean_contact_force,
            "{protocol:?}: max|F| = {:e}",
            p.meta.state.max_force
        );
        let native = generate(&spec, &mut ()).unwrap();
        assert!(
            (p.meta.state.z_nonrattler - native.meta.state.z_nonrattler).abs() < 0.1,
            "{protocol:?}: Z_nr {} against isojam's {}",
            p.meta.state.z_nonrattler,
            native.meta.state.z_nonrattler
        );
    }
}

/// Regression: `fix wall/gran/region` does not act during `minimize` (a relaxation with it alone
/// lost a disk through the wall), so the generation deck may use it only in its Langevin runs.
/// Walks the anneal deck: every `minimize` runs with the atom-style wall fixes, every `run` of
/// steps with the granular wall (Hertz, `lammps` wall) or the atom-style one (other walls).
#[test]
fn generation_deck_minimizes_with_the_atom_style_wall_only() {
    use isojam::geometry::WallCurvature;
    for wall in [WallCurvature::Lammps, WallCurvature::Concave] {
        let mut spec = PackingSpec::new(60, isojam::contact::Law::Hertz, Target::Pressure(1.4e-3));
        spec.protocol = Protocol::Anneal;
        spec.wall = wall;
        let start = isojam::packing::pressure_start(&spec).unwrap();
        let deck = isojam::decks::generate::generation_deck(&start, &spec, 1.4e-3, "test").unwrap();
        let text: String = deck.files.iter().map(|(_, t)| t.as_str()).collect();
        let (mut atom_style, mut granular) = (false, false);
        let (mut minimizes, mut runs) = (0, 0);
        for line in text.lines() {
            match line.split_whitespace().collect::<Vec<_>>().as_slice() {
                ["fix", "wall1", ..] => atom_style = true,
                ["unfix", "wall1"] => atom_style = false,
                ["fix", "gwall", ..] => granular = true,
                ["unfix", "gwall"] => granular = false,
                ["minimize", ..] => {
                    minimizes += 1;
                    assert!(
                        atom_style && !granular,
                        "{wall:?}: minimize without the wall fixes"
                    );
                }
                ["run", steps, ..] if *steps != "0" => {
                    runs += 1;
                    assert!(
                        atom_style != granular,
                        "{wall:?}: run with two walls or none"
                    );
                    assert_eq!(
                        granular,
                        wall == WallCurvature::Lammps,
                        "{wall:?}: run's wall"
                    );
                }
                _ => {}
            }
        }
        assert!(
            minimizes >= 3 && runs == 2 * spec.anneal.cycles,
            "{wall:?}: {minimizes} minimize, {runs} runs"
        );
    }
}
