//! `reference/` tied to the code that made it (issue 25 item 4). Every data file has a record
//! in `reference/PROVENANCE.json` (`files`: sha256, isojam version and commit, date, protocol,
//! command, see `isojam::provenance`), and its bytes match the recorded hash. One cheap row of
//! each file (smallest N, loosest setting) is re-measured with today's code; a failure names
//! the command that regenerates the file.
//!
//! Tolerances: the generators are deterministic (same seed, same bits), so every computed
//! quantity is compared bit for bit (f64 parsed from the file against the recomputed f64; the
//! LAMMPS rows as the exact text the generator writes). Timing columns (`seconds`) cannot be
//! re-measured: they are checked for presence and positivity only, in every row. LAMMPS-made
//! rows need `lmp` (`common::live`: skipped visibly, or failed under ISOJAM_REQUIRE_LIVE=1).

use isojam::provenance::{read_records, FileRecord};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

mod common;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Hand-written files of `reference/`, not generated data (no record).
const HAND_WRITTEN: [&str; 6] = [
    "reference/README.md",
    "reference/PROVENANCE.json",
    "reference/paper_claims.toml",
    "reference/fig3b_overdamped_paper.toml",
    "reference/fig3b_lammps_paper.toml",
    "reference/fig3b_lammps_quick6.toml",
];

/// Every file under `reference/`, as a path from the repository root, sorted.
fn reference_files() -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![root().join("reference")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(root()).unwrap().to_string_lossy();
                out.push(rel.into_owned());
            }
        }
    }
    out.sort();
    out
}

fn record(file: &str) -> FileRecord {
    read_records(root())
        .unwrap()
        .into_iter()
        .find(|r| r.file == file)
        .unwrap_or_else(|| panic!("{file} has no record in reference/PROVENANCE.json"))
}

/// The message of a file that today's code no longer remakes.
fn stale(file: &str, what: &str) -> String {
    let r = record(file);
    format!(
        "{file} no longer matches today's code ({what}); it was made by isojam {} at {} \
         ({}). Regenerate it with `{}` and update its record in reference/PROVENANCE.json \
         (the test every_reference_file_matches_its_record prints the new sha256)",
        r.isojam_version, r.commit, r.date, r.command
    )
}

#[test]
fn every_reference_file_matches_its_record() {
    let records = read_records(root()).unwrap();
    let files = reference_files();
    for f in files.iter().filter(|f| !HAND_WRITTEN.contains(&f.as_str())) {
        let r = records
            .iter()
            .find(|r| &r.file == f)
            .unwrap_or_else(|| panic!("{f} has no record in reference/PROVENANCE.json (files)"));
        let sha = isojam::io::sha256_hex(&std::fs::read(root().join(f)).unwrap());
        assert_eq!(
            sha, r.sha256,
            "{f} changed since its record (made by `{}`): if it was regenerated on purpose, \
             set its record's sha256 to {sha}, with the commit, date and command that made it",
            r.command
        );
        for (key, v) in [
            ("isojam_version", &r.isojam_version),
            ("commit", &r.commit),
            ("date", &r.date),
            ("protocol", &r.protocol),
            ("command", &r.command),
        ] {
            assert!(!v.trim().is_empty(), "{f}: empty {key} in its record");
        }
        assert!(r.command.starts_with("isojam "), "{f}: {}", r.command);
    }
    for r in &records {
        assert!(
            files.contains(&r.file),
            "record of a missing file {}",
            r.file
        );
    }
}

/// The rows of a CSV as header → field maps.
fn rows(file: &str) -> Vec<HashMap<String, String>> {
    let mut rdr = csv::Reader::from_path(root().join(file)).unwrap();
    let h = rdr.headers().unwrap().clone();
    rdr.records()
        .map(|r| {
            let r = r.unwrap();
            h.iter()
                .zip(r.iter())
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

/// Every row's timing column present, finite and positive (a wall time cannot be remade).
fn timings_positive(file: &str, key: &str) {
    for (k, r) in rows(file).iter().enumerate() {
        let t = num(r, key);
        assert!(t.is_finite() && t > 0.0, "{file} row {k}: {key} = {t}");
    }
}

/// `fields` of `got` equal (f64 bits) those of the committed row `want`.
fn same_bits(file: &str, want: &HashMap<String, String>, got: &[(&str, f64)]) {
    for &(key, v) in got {
        let w = num(want, key);
        assert!(
            w.to_bits() == v.to_bits(),
            "{}",
            stale(file, &format!("{key}: committed {w:?}, today {v:?}"))
        );
    }
}

#[test]
fn packing_cost_smallest_row_is_remade() {
    use isojam::experiments::packing_cost::cost_scan;
    let file = "reference/packing_cost.csv";
    timings_positive(file, "seconds");
    let want = &rows(file)[0];
    let (n, dphi) = (num(want, "n") as usize, num(want, "dphi"));
    assert_eq!((n, dphi), (700, 0.03), "the smallest N comes first");
    let got = &cost_scan(&[(n, dphi)]).unwrap()[0];
    same_bits(
        file,
        want,
        &[
            ("pressure", got.pressure),
            ("iterations", got.iterations as f64),
            ("langevin_steps", got.langevin_steps as f64),
            ("energy_per_disk", got.energy_per_disk),
        ],
    );
}

#[test]
fn anneal_schedule_quench_row_is_remade() {
    use isojam::experiments::packing_cost::schedule_row;
    let file = "reference/anneal_schedule.csv";
    timings_positive(file, "seconds");
    let want = &rows(file)[0];
    assert_eq!(
        num(want, "cycles"),
        0.0,
        "the quench (cheapest) row comes first"
    );
    let dir = tempfile::tempdir().unwrap();
    let got = schedule_row((0, 0, 0), dir.path()).unwrap();
    same_bits(
        file,
        want,
        &[
            ("energy_per_disk", got.energy_per_disk),
            ("elastic_fraction", got.elastic_fraction),
            ("alpha", got.alpha.unwrap_or(f64::NAN)),
            ("alpha_stderr", got.alpha_stderr.unwrap_or(f64::NAN)),
        ],
    );
}

#[test]
fn fire_step_default_rows_are_remade() {
    use isojam::experiments::fire_step::{scan_settings, SETTINGS};
    use isojam::packing::{dphi::pressure_for, generate, PackingSpec, Protocol, Target};
    let file = "reference/fire_step.csv";
    timings_positive(file, "seconds");
    // the packing of the committed run: the first annealed 6700-disk packing at the paper's
    // P_init for Δφ = 0.03, seed 1 (its protocol in the record)
    let law = isojam::contact::Law::Hertz;
    let mut spec = PackingSpec::new(
        6700,
        law,
        Target::Pressure(pressure_for(law, 0.03).unwrap()),
    );
    spec.protocol = Protocol::Anneal;
    let packing = generate(&spec, &mut ()).unwrap();
    let got = scan_settings(&packing, &SETTINGS[..1]).unwrap();
    for (want, got) in rows(file).iter().zip(&got) {
        assert_eq!(want["case"], got.case);
        assert_eq!(
            want["termination"],
            serde_json::to_value(got.termination)
                .unwrap()
                .as_str()
                .unwrap()
        );
        same_bits(
            file,
            want,
            &[
                ("dt", got.dt),
                ("dt_max", got.dt_max),
                ("iterations", got.iterations as f64),
                ("p", got.p),
                ("s", got.s),
                ("max_position_change", got.max_position_change),
            ],
        );
    }
}

/// The cheapest isojam row (N = 700, FIRE 1e-9, one packing, dipolar design) re-measured:
/// its packing generated and its sweep relaxed alone give the committed α, B and their
/// stderrs bit for bit (the committed point is the first seed of a ten-packing run, so this
/// also checks that a run's k-packing point is what the k-packing setting alone measures).
#[test]
fn speed_accuracy_cheapest_row_is_remade() {
    use isojam::experiments::response::Method;
    use isojam::experiments::scene::Scene;
    use isojam::experiments::speed_accuracy::{measure_run, Setting};
    let file = "reference/speed_accuracy.csv";
    timings_positive(file, "seconds");
    let all = rows(file);
    let want = all
        .iter()
        .find(|r| {
            r["n"] == "700"
                && num(r, "ftol") == 1e-9
                && r["packings"] == "1"
                && r["method"] == "fire"
                && r["design"] == "dipolar"
        })
        .expect("an N = 700, ftol 1e-9, one-packing FIRE dipolar row");
    let setting = Setting::isojam(700, 1e-9, 1, Method::Fire);
    let (_dir, out) = scratch();
    let got = measure_run(&Scene::load("fig3b").unwrap(), &setting, &[1], &out).unwrap()[0];
    same_bits(
        file,
        want,
        &[
            ("alpha", got.alpha),
            ("alpha_stderr", got.alpha_stderr),
            ("b", got.b),
            ("b_stderr", got.b_stderr),
        ],
    );
}

/// Bytes of `disks.csv` and `packing.json` of `p` as `write_packing` writes them.
fn packing_files(p: &isojam::packing::Packing) -> [(String, Vec<u8>); 2] {
    let dir = tempfile::tempdir().unwrap();
    isojam::packing::write_packing(dir.path(), p).unwrap();
    ["disks.csv", "packing.json"]
        .map(|f| (f.to_string(), std::fs::read(dir.path().join(f)).unwrap()))
}

fn same_packing(folder: &str, p: &isojam::packing::Packing) {
    for (f, bytes) in packing_files(p) {
        let file = format!("{folder}/{f}");
        let committed = std::fs::read(root().join(&file)).unwrap();
        assert!(
            committed == bytes,
            "{}",
            stale(&file, "a different packing")
        );
    }
}

#[test]
fn reference_packing_700_is_remade() {
    let p = isojam::decks::reference::reference_packing().unwrap();
    same_packing("reference/packing_700", &p);
}

#[test]
fn scaling_700_smallest_dphi_packing_is_remade() {
    use isojam::decks::reference::{scaling_packings, SCALING_DPHI};
    let p = scaling_packings(&SCALING_DPHI[..1]).unwrap();
    same_packing("reference/scaling_700/dphi_0", &p[0]);
}

/// A scratch folder for one LAMMPS run.
fn scratch() -> (tempfile::TempDir, PathBuf) {
    let t = tempfile::tempdir().unwrap();
    let d = t.path().join("run");
    std::fs::create_dir_all(&d).unwrap();
    (t, d)
}

fn committed_packing(folder: &str) -> isojam::packing::Packing {
    isojam::packing::read_packing(&root().join(folder)).unwrap()
}

/// The committed text of `file` equals `got` (whole files or their first data row).
fn same_text(file: &str, got: &str, rows: Option<usize>) {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    let cut = |t: &str| match rows {
        Some(k) => t.lines().take(1 + k).collect::<Vec<_>>().join("\n"),
        None => t.to_string(),
    };
    let (want, got) = (cut(&text), cut(got));
    if want != got {
        let line = want
            .lines()
            .zip(got.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(want.lines().count().min(got.lines().count()));
        panic!(
            "{}",
            stale(
                file,
                &format!(
                    "first difference at line {}: committed {:?}, today {:?}",
                    line + 1,
                    want.lines().nth(line),
                    got.lines().nth(line)
                )
            )
        );
    }
}

#[test]
fn lammps_static_700_tables_are_remade() {
    if !common::live(&["lmp"]) {
        return;
    }
    let (_t, dir) = scratch();
    let p = committed_packing("reference/packing_700");
    let tables = isojam::decks::reference::static_tables(&p, &dir, "test").unwrap();
    same_text(
        "reference/lammps_contacts_700.csv",
        &tables.contacts_csv,
        None,
    );
    same_text("reference/lammps_atoms_700.csv", &tables.atoms_csv, None);
}

#[test]
fn lammps_scaling_700_smallest_dphi_row_is_remade() {
    if !common::live(&["lmp"]) {
        return;
    }
    let (_t, dir) = scratch();
    let p = committed_packing("reference/scaling_700/dphi_0");
    let row = isojam::decks::reference::scaling_row(&p, &dir, "test").unwrap();
    same_text(
        "reference/lammps_scaling_700.csv",
        &format!("dphi,pressure,n_contacts\n{row}"),
        Some(1),
    );
}

#[test]
fn lammps_response_700_first_row_is_remade() {
    use isojam::decks::reference::{response_row, response_sweep, RESPONSE_FTOL};
    if !common::live(&["lmp"]) {
        return;
    }
    let (_t, dir) = scratch();
    let p = committed_packing("reference/packing_700");
    let file = "reference/lammps_response_700.csv";
    let header = std::fs::read_to_string(root().join(file)).unwrap();
    let header = header.lines().next().unwrap();
    // the first relaxation of the sweep (smallest amplitude), as the file holds it first
    let first = response_sweep()[0];
    let threshold = RESPONSE_FTOL * p.mean_contact_force();
    let row = response_row(&p, first, threshold, &dir).unwrap();
    same_text(file, &format!("{header}\n{row}"), Some(1));
}

/// The last decided verdict (`isojam audit --decide --record .`) belongs to today's claims:
/// it judged exactly today's decide claims, at today's paper values and tolerances, and its
/// record names the packings it rests on; the report's headline can show it.
#[test]
fn decided_claims_are_todays_decide_claims() {
    use isojam::audit::claims::parse_claims;
    use isojam::audit::decide::decide_claims;
    use isojam::audit::report::decided::{Decided, DECIDED_FILE};
    let decided = Decided::committed().unwrap_or_else(|why| panic!("{why}"));
    let want: Vec<&str> = decide_claims().map(|r| r.id).collect();
    let got: Vec<&str> = decided.claims.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(
        got, want,
        "{DECIDED_FILE} judged other claims than today's decide claims: decide again with `isojam audit --decide --record .`"
    );
    let claims =
        parse_claims(&std::fs::read_to_string(root().join("reference/paper_claims.toml")).unwrap())
            .unwrap();
    for row in rows(DECIDED_FILE) {
        let c = claims.iter().find(|c| c.id == row["id"]).unwrap();
        for (key, today) in [("paper_value", c.paper_value), ("tolerance", c.tolerance)] {
            assert_eq!(
                num(&row, key),
                today,
                "{}: {key} in {DECIDED_FILE} is not today's; decide again",
                c.id
            );
        }
    }
    let k = decided
        .record
        .packings
        .expect("the record names its packings");
    assert!(k >= 3, "decided on {k} packings");
}

/// Every committed crosscheck reads back (its classes are crosscheck's own), and each one run
/// from a scene file of `reference/` holds exactly the relaxations of the scene file its
/// record's command names (each amplitude, both signs, on each listed packing), so the file and
/// the scene cannot drift apart.
#[test]
fn committed_crosschecks_read_back_and_match_their_scene() {
    use isojam::experiments::crosscheck::COMMITTED;
    use isojam::experiments::run::Kind;
    for c in &COMMITTED {
        let pairs = c.read().unwrap_or_else(|e| panic!("{}: {e}", c.file));
        assert!(!pairs.is_empty(), "{}", c.file);
        // the command the report prints is the one that made the file
        assert!(
            record(c.file).command.contains(c.command),
            "{}: {}",
            c.file,
            c.command
        );
        for p in &pairs {
            assert!(p.amplitude > 0.0, "{}: {p:?}", c.file);
        }
    }
    for (file, scene_file) in [
        (
            "reference/crosscheck_overdamped_fig3b_paper.csv",
            "reference/fig3b_overdamped_paper.toml",
        ),
        (
            "reference/crosscheck_lammps_fig3b.csv",
            "reference/fig3b_lammps_paper.toml",
        ),
        (
            "reference/crosscheck_lammps_fig3b_quick6.csv",
            "reference/fig3b_lammps_quick6.toml",
        ),
    ] {
        assert!(record(file).command.contains(scene_file), "{file}");
        let path = root().join(scene_file);
        let scene = isojam::experiments::scene::Scene::load(path.to_str().unwrap()).unwrap();
        let mut want: Vec<(u64, Kind, i64)> = Vec::new();
        for &seed in &scene.packing.seeds {
            for (kind, amps) in [
                (Kind::Dipolar, &scene.forcing.dipolar),
                (Kind::Isotropic, &scene.forcing.isotropic),
            ] {
                for a in amps.iter() {
                    for sign in [1.0, -1.0] {
                        want.push((seed, kind, (sign * a * 1e9).round() as i64));
                    }
                }
            }
        }
        let mut got: Vec<(u64, Kind, i64)> = rows(file)
            .iter()
            .map(|r| {
                let (f0, f2) = (num(r, "f0"), num(r, "f2"));
                let seed = num(r, "seed") as u64;
                if f2 == 0.0 {
                    (seed, Kind::Isotropic, (f0 * 1e9).round() as i64)
                } else {
                    (seed, Kind::Dipolar, (f2 * 1e9).round() as i64)
                }
            })
            .collect();
        want.sort();
        got.sort();
        assert_eq!(got, want, "{file} against {scene_file}");
    }
}

/// The committed default audit under `--count converged` (the headline's other counting rule)
/// is what its record says, and judged today's decide claims (the headline among them) at
/// today's paper values and tolerances, on the packings its record names.
#[test]
fn converged_claims_are_the_default_audit_under_the_other_rule() {
    use isojam::audit::claims::parse_claims;
    use isojam::audit::decide::decide_claims;
    use isojam::audit::report::decided::{Decided, CONVERGED_FILE};
    let converged = Decided::converged().unwrap_or_else(|why| panic!("{why}"));
    assert!(
        converged
            .record
            .command
            .contains("isojam audit --count converged"),
        "{}",
        converged.record.command
    );
    let claims =
        parse_claims(&std::fs::read_to_string(root().join("reference/paper_claims.toml")).unwrap())
            .unwrap();
    let rows = rows(CONVERGED_FILE);
    for id in decide_claims().map(|r| r.id) {
        let row = rows.iter().find(|r| r["id"] == id).unwrap_or_else(|| {
            panic!("{CONVERGED_FILE} has no {id}: rerun `isojam audit --count converged`")
        });
        let c = claims.iter().find(|c| c.id == id).unwrap();
        for (key, today) in [("paper_value", c.paper_value), ("tolerance", c.tolerance)] {
            assert_eq!(
                num(row, key),
                today,
                "{id}: {key} in {CONVERGED_FILE} is not today's"
            );
        }
        assert!(
            converged.claim(id).is_some_and(|c| c.measured.is_some()),
            "{id} not measured"
        );
    }
    assert_eq!(
        converged.record.packings,
        Some(3),
        "the default audit's packings"
    );
}
