//! Regenerating `reference/` with LAMMPS, and reading it back.
//!
//! Set (a): a fixed 700-disk Hertz packing (quench, Δφ = 0.03, seed 7), its LAMMPS `run 0`
//! per-contact forces and per-atom stresses. Written: `reference/packing_700/` (disks.csv,
//! packing.json), `reference/lammps_contacts_700.csv` (`i,j,dist,force`, 0-based ids),
//! `reference/lammps_atoms_700.csv` (`id,fx,fy,sxx,syy,sxy`, LAMMPS stress/atom pair part),
//! `reference/PROVENANCE.json`; the deck in `lammps_inputs/static_700/`.
//! Set (b): pressures and contact counts across Δφ ([`SCALING_DPHI`]). Set (c): relaxed ring
//! responses of the reference packing (`reference/lammps_response_700.csv`).

use super::compare::EngineContact;
use super::lammps::static_contacts;
use super::parse::{lammps_version, read_dump};
use super::response::lammps_response;
use super::runner::run_lammps;
use crate::contact::Law;
use crate::forcing::ResponseSpec;
use crate::io::write_atomic;
use crate::packing::{generate, Packing, PackingSpec, Target};
use crate::{IsojamError, Result};
use std::path::Path;

/// Seed of the reference packing.
pub const REFERENCE_SEED: u64 = 7;
/// Size of the reference packing.
pub const REFERENCE_N: usize = 700;

fn sha256(text: &str) -> String {
    crate::io::sha256_hex(text.as_bytes())
}

/// The set-(a) reference packing as today's code makes it: [`REFERENCE_N`] Hertz disks,
/// quenched to Δφ = 0.03 above its own φ_J, seed [`REFERENCE_SEED`].
pub fn reference_packing() -> Result<Packing> {
    let mut spec = PackingSpec::new(REFERENCE_N, Law::Hertz, Target::Dphi(0.03));
    spec.seed = REFERENCE_SEED;
    generate(&spec, &mut ())
}

/// The LAMMPS `run 0` tables of set (a) for one packing: `lammps_contacts_700.csv` and
/// `lammps_atoms_700.csv` as written, and the LAMMPS log.
pub struct StaticTables {
    pub contacts_csv: String,
    pub atoms_csv: String,
    pub log: String,
}

/// Writes the `run 0` deck of `packing` into `dir`, runs LAMMPS there and reads its dumps
/// into [`StaticTables`] (0-based ids; the dumps and log removed after).
pub fn static_tables(packing: &Packing, dir: &Path, command: &str) -> Result<StaticTables> {
    let deck = static_contacts(packing, command);
    deck.write(dir)?;
    let log = run_lammps(dir, deck.input())?;
    let contacts = read_dump(&dir.join("contacts.dump"))?;
    let atoms = read_dump(&dir.join("atoms.dump"))?;
    let (ci, cj, cd, cf) = (
        contacts.column("c_pp[1]")?,
        contacts.column("c_pp[2]")?,
        contacts.column("c_pl[1]")?,
        contacts.column("c_pl[2]")?,
    );
    let mut csv = String::from("i,j,dist,force\n");
    for r in &contacts.rows {
        csv.push_str(&format!(
            "{},{},{:?},{:?}\n",
            r[ci] as usize - 1,
            r[cj] as usize - 1,
            r[cd],
            r[cf]
        ));
    }
    let cols: Vec<usize> = ["id", "fx", "fy", "c_st[1]", "c_st[2]", "c_st[4]"]
        .iter()
        .map(|c| atoms.column(c))
        .collect::<Result<_>>()?;
    let mut acsv = String::from("id,fx,fy,sxx,syy,sxy\n");
    for r in &atoms.rows {
        acsv.push_str(&format!(
            "{},{:?},{:?},{:?},{:?},{:?}\n",
            r[cols[0]] as usize - 1,
            r[cols[1]],
            r[cols[2]],
            r[cols[3]],
            r[cols[4]],
            r[cols[5]]
        ));
    }
    // the dumps are outputs, not deck files: keep a committed deck folder to the inputs
    for f in ["contacts.dump", "atoms.dump", "log.lammps"] {
        let _ = std::fs::remove_file(dir.join(f));
    }
    Ok(StaticTables {
        contacts_csv: csv,
        atoms_csv: acsv,
        log,
    })
}

/// Regenerates sets (a), (b), (c) under `root` (the repository: `reference/`,
/// `lammps_inputs/`) and their records in `reference/PROVENANCE.json`.
pub fn regenerate(root: &Path, command: &str) -> Result<serde_json::Value> {
    let packing = reference_packing()?;
    crate::packing::write_packing(&root.join("reference/packing_700"), &packing)?;
    let tables = static_tables(&packing, &root.join("lammps_inputs/static_700"), command)?;
    write_atomic(
        &root.join("reference/lammps_contacts_700.csv"),
        tables.contacts_csv.as_bytes(),
    )?;
    write_atomic(
        &root.join("reference/lammps_atoms_700.csv"),
        tables.atoms_csv.as_bytes(),
    )?;
    let log = tables.log;
    let deck = static_contacts(&packing, command);
    let set_b = regenerate_scaling(root, command)?;
    let set_c = regenerate_response(root, &packing)?;
    // the response runs wrote their decks with a run-internal command line: write the
    // committed decks once more, as `isojam reference decks` does (header aside, the same bytes)
    for (folder, deck) in committed_decks(&packing, command)? {
        deck.write(&root.join(folder))?;
    }
    let provenance = serde_json::json!({
        "sets": {
            "b": set_b,
            "c": set_c,
            "a": {
                "what": "per-contact forces and per-atom stresses of a fixed 700-disk Hertz packing, LAMMPS run 0",
                "files": ["reference/lammps_contacts_700.csv", "reference/lammps_atoms_700.csv", "reference/packing_700/"],
                "deck": "lammps_inputs/static_700/",
                "tolerance": "forces within 1e-10 relative of isojam's (same contact set): both evaluate the same closed form in f64",
            }
        },
        "engine": lammps_version(&log).unwrap_or_else(|| "unknown".into()),
        "isojam_version": crate::VERSION,
        "command": command,
        "date": chrono::Utc::now().format("%Y-%m-%dT%H:%M:%SZ").to_string(),
        "seed": REFERENCE_SEED,
        "packing_sha256": packing.meta.provenance.disks_sha256,
        "deck_sha256": sha256(&deck.files[0].1),
        "data_sha256": sha256(&deck.files[1].1),
    });
    crate::provenance::record_files(root, Some(provenance.clone()), file_records(root, command)?)?;
    Ok(provenance)
}

/// The protocol of each file `regenerate` writes, by set: `(files, protocol)`.
fn set_protocols() -> Vec<(Vec<String>, String)> {
    let packing = format!(
        "isojam packing: N = {REFERENCE_N}, Hertz, quench, target Δφ = 0.03 from its own searched φ_J, seed {REFERENCE_SEED}"
    );
    let scaling: Vec<String> = (0..SCALING_DPHI.len())
        .flat_map(|k| {
            ["disks.csv", "packing.json"].map(|f| format!("reference/scaling_700/dphi_{k}/{f}"))
        })
        .collect();
    vec![
        (
            vec![
                "reference/packing_700/disks.csv".into(),
                "reference/packing_700/packing.json".into(),
            ],
            format!("set (a) packing: {packing}"),
        ),
        (
            vec![
                "reference/lammps_contacts_700.csv".into(),
                "reference/lammps_atoms_700.csv".into(),
            ],
            format!("set (a): LAMMPS run 0 (lammps_inputs/static_700/) on reference/packing_700 ({packing}): per-contact forces, per-atom stress/atom pair part"),
        ),
        (
            scaling,
            format!("set (b) packings: one {REFERENCE_N}-disk Hertz jammed state (seed {REFERENCE_SEED}) compressed to Δφ = {SCALING_DPHI:?}"),
        ),
        (
            vec!["reference/lammps_scaling_700.csv".into()],
            format!("set (b): LAMMPS run 0 on reference/scaling_700/dphi_<k> (Δφ = {SCALING_DPHI:?}): pressure from per-atom stresses over the arena's area, disk-disk contact count"),
        ),
        (
            vec!["reference/lammps_response_700.csv".into()],
            format!("set (c): reference/packing_700 under ring forcing r_in = {RESPONSE_R_IN}, dipolar and isotropic, ±{RESPONSE_AMPLITUDES:?}, LAMMPS min_style fire to max|F| < {RESPONSE_FTOL:e} × mean contact force (lammps_inputs/response_700/), final states measured with isojam's Eqs. A2–A3"),
        ),
    ]
}

/// The provenance records of every file `regenerate` wrote under `root`.
fn file_records(root: &Path, command: &str) -> Result<Vec<crate::provenance::FileRecord>> {
    set_protocols()
        .into_iter()
        .flat_map(|(files, protocol)| files.into_iter().map(move |f| (f, protocol.clone())))
        .map(|(f, protocol)| crate::provenance::record_of(root, &f, &protocol, command))
        .collect()
}

/// Δφ of reference set (b).
pub const SCALING_DPHI: [f64; 4] = [0.003, 0.01, 0.03, 0.1];

/// Set (b): one 700-disk Hertz jammed state (seed 7) compressed to each Δφ of
/// [`SCALING_DPHI`]; LAMMPS `run 0` pressure (from the per-atom stresses: `P = −Σ_i (S_xx +
/// S_yy)/(2 π r_a²)`, the arena's area, not LAMMPS's box) and disk–disk contact count, in
/// `reference/lammps_scaling_700.csv` (`dphi,pressure,n_contacts`, Δφ as measured), packings in
/// `reference/scaling_700/dphi_<k>/`.
fn regenerate_scaling(root: &Path, command: &str) -> Result<serde_json::Value> {
    let packings = scaling_packings(&SCALING_DPHI)?;
    let mut csv = String::from("dphi,pressure,n_contacts\n");
    for (k, p) in packings.iter().enumerate() {
        crate::packing::write_packing(&root.join(format!("reference/scaling_700/dphi_{k}")), p)?;
        let dir = scratch_dir(root, k)?;
        csv.push_str(&scaling_row(p, &dir, command)?);
        let _ = std::fs::remove_dir_all(&dir);
    }
    write_atomic(
        &root.join("reference/lammps_scaling_700.csv"),
        csv.as_bytes(),
    )?;
    Ok(serde_json::json!({
        "what": "pressure and disk-disk contact count of one 700-disk Hertz jammed state compressed to several Δφ, LAMMPS run 0",
        "files": ["reference/lammps_scaling_700.csv", "reference/scaling_700/"],
        "tolerance": "pressure within 1e-10 relative and equal contact counts: the same sums of the same closed form",
        "dphi": SCALING_DPHI,
    }))
}

/// The set-(b) packings at `dphis` as today's code makes them: one [`REFERENCE_N`]-disk Hertz
/// jammed state (seed [`REFERENCE_SEED`], φ_J resolution of a Δφ = 0.01 target) compressed to
/// each Δφ (each compression from the same state, so any subset gives the same packings).
pub fn scaling_packings(dphis: &[f64]) -> Result<Vec<Packing>> {
    let mut spec = PackingSpec::new(REFERENCE_N, Law::Hertz, Target::Dphi(0.01));
    spec.seed = REFERENCE_SEED;
    crate::packing::generate_series(&spec, dphis, &mut ())
}

/// One line of `lammps_scaling_700.csv` (`dphi,pressure,n_contacts`, newline-terminated): the
/// `run 0` deck of `p` run by LAMMPS in `dir`; pressure `P = −Σ_i (S_xx + S_yy)/(2 π r_a²)`
/// from the per-atom stresses over the arena's area (not LAMMPS's box), disk–disk contacts.
pub fn scaling_row(p: &Packing, dir: &Path, command: &str) -> Result<String> {
    let deck = static_contacts(p, command);
    deck.write(dir)?;
    run_lammps(dir, deck.input())?;
    let atoms = read_dump(&dir.join("atoms.dump"))?;
    let contacts = read_dump(&dir.join("contacts.dump"))?;
    let (sx, sy) = (atoms.column("c_st[1]")?, atoms.column("c_st[2]")?);
    let trace: f64 = atoms.rows.iter().map(|r| r[sx] + r[sy]).sum();
    let pressure = -trace / (2.0 * p.arena.area());
    // the measured Δφ (φ_J searched by the series), as a bare number (`{:?}` of the Option
    // wrote `Some(0.003…)`, which no reader of the CSV parses)
    let dphi = p
        .meta
        .state
        .jamming
        .dphi
        .ok_or_else(|| IsojamError::NotConverged {
            what: "reference scaling packing".into(),
            detail: "no measured Δφ (φ_J was not searched)".into(),
        })?;
    Ok(format!("{dphi:?},{pressure:?},{}\n", contacts.rows.len()))
}

/// Ring radius of set (c): r_out/r_in ≈ 2 on the reference packing (r_out ≈ 13.95).
pub const RESPONSE_R_IN: f64 = 7.0;
/// Forcing amplitudes of set (c), each sign: small enough for the linear regime.
pub const RESPONSE_AMPLITUDES: [f64; 2] = [1e-5, 3e-5];
/// Relative force tolerance of set (c) (isojam's default, 1e-9 of the mean contact force,
/// written into the deck as the absolute threshold of the reference packing).
pub const RESPONSE_FTOL: f64 = 1e-9;

/// The relaxations of set (c): `(kind, f0, f2)`, a dipolar and an isotropic sweep over both
/// signs of [`RESPONSE_AMPLITUDES`].
pub fn response_sweep() -> Vec<(&'static str, f64, f64)> {
    let mut out = Vec::new();
    for &a in &RESPONSE_AMPLITUDES {
        for sign in [-1.0, 1.0] {
            out.push(("dipolar", 0.0, sign * a));
            out.push(("isotropic", sign * a, 0.0));
        }
    }
    out
}

/// The response spec of one set-(c) relaxation (default edge rule and FIRE time step).
pub fn response_spec(f0: f64, f2: f64) -> ResponseSpec {
    ResponseSpec::new(Law::Hertz, RESPONSE_R_IN, f0, f2)
}

/// Set (c): the reference packing under [`response_sweep`], relaxed by LAMMPS FIRE to
/// `max|F| < RESPONSE_FTOL × mean contact force`, its final states measured with isojam's
/// observables, in `reference/lammps_response_700.csv`
/// (`kind,f0,f2,p_l,s_l,p_b,s_b,offdiag_ratio,n_l,iterations,max_force`).
fn regenerate_response(
    root: &Path,
    packing: &crate::packing::Packing,
) -> Result<serde_json::Value> {
    let threshold = RESPONSE_FTOL * packing.mean_contact_force();
    let mut csv = String::from(
        "kind,f0,f2,p_l,s_l,p_b,s_b,offdiag_ratio,n_l,iterations,max_force
",
    );
    let dir = root.join("lammps_inputs/response_700");
    for (kind, f0, f2) in response_sweep() {
        csv.push_str(&response_row(packing, (kind, f0, f2), threshold, &dir)?);
    }
    let _ = std::fs::remove_file(dir.join("log.lammps"));
    write_atomic(
        &root.join("reference/lammps_response_700.csv"),
        csv.as_bytes(),
    )?;
    Ok(serde_json::json!({
        "what": "relaxed ring responses (Eq. A1, dynamic-then-frozen edge) of the 700-disk reference packing, LAMMPS min_style fire, measured with isojam's Eqs. A2-A3",
        "files": ["reference/lammps_response_700.csv"],
        "deck": "lammps_inputs/response_700/ (in.<kind>_<amplitude>)",
        "r_in": RESPONSE_R_IN,
        "max_force_threshold": threshold,
        "tolerance": "S_b within 1 % and P_b within 5 % of isojam's relaxation of the same spec (both stop at max|F| < 1e-9 of the mean contact force; see tests/decks_response.rs)",
    }))
}

/// One line of `lammps_response_700.csv` (newline-terminated): the ring relaxation `(kind,
/// f0, f2)` of `packing` by LAMMPS FIRE to `max|F| < threshold`, its deck `in.<kind>_<f>` in
/// `dir` (the final dump removed after), the final state measured with isojam's Eqs. A2–A3.
pub fn response_row(
    packing: &Packing,
    (kind, f0, f2): (&str, f64, f64),
    threshold: f64,
    dir: &Path,
) -> Result<String> {
    let name = format!("{kind}_{:e}", f0 + f2);
    let r = lammps_response(packing, &response_spec(f0, f2), threshold, 1, dir, &name)?;
    let _ = std::fs::remove_file(dir.join(crate::decks::lammps::final_dump(&name)));
    Ok(format!(
        "{kind},{f0:?},{f2:?},{:?},{:?},{:?},{:?},{:?},{},{},{:?}\n",
        r.stress.p_l,
        r.stress.s_l,
        r.stress.p_b,
        r.stress.s_b,
        r.stress.offdiag_ratio,
        r.stress.n_l,
        r.iterations,
        r.max_force
    ))
}

/// The command that rewrites `lammps_inputs/` from `reference/packing_700` (no LAMMPS run).
pub const DECKS_COMMAND: &str = "isojam reference decks";

/// The committed decks of `lammps_inputs/`, as the generator writes them today for the
/// reference packing: `(folder under the repository root, deck)`. `static_700/`: the set-(a)
/// `run 0` scene ([`static_contacts`]); `response_700/`: the set-(c) ring relaxations of
/// [`response_sweep`], one `in.<kind>_<amplitude>` each ([`ring_deck`] at
/// [`RESPONSE_FTOL`] of the packing's mean contact force) sharing one `data.packing`.
///
/// [`ring_deck`]: super::response::ring_deck
pub fn committed_decks(
    packing: &crate::packing::Packing,
    command: &str,
) -> Result<Vec<(&'static str, super::Deck)>> {
    let threshold = RESPONSE_FTOL * packing.mean_contact_force();
    let mut response = super::Deck { files: Vec::new() };
    for (kind, f0, f2) in response_sweep() {
        let name = format!("{kind}_{:e}", f0 + f2);
        let deck =
            super::response::ring_deck(packing, &response_spec(f0, f2), threshold, &name, command)?;
        for (file, text) in deck.files {
            if !response.files.iter().any(|(f, _)| *f == file) {
                response.files.push((file, text));
            }
        }
    }
    Ok(vec![
        (
            "lammps_inputs/static_700",
            static_contacts(packing, command),
        ),
        ("lammps_inputs/response_700", response),
    ])
}

/// `isojam reference decks`: rewrites [`committed_decks`] under `root` from
/// `root/reference/packing_700`; returns the folders written and their file counts.
pub fn write_committed_decks(root: &Path, command: &str) -> Result<Vec<(String, usize)>> {
    let packing = crate::packing::read_packing(&root.join("reference/packing_700"))?;
    committed_decks(&packing, command)?
        .into_iter()
        .map(|(folder, deck)| {
            deck.write(&root.join(folder))?;
            Ok((folder.to_string(), deck.files.len()))
        })
        .collect()
}

/// A scratch folder for one LAMMPS run under `root/target/` (removed after use).
fn scratch_dir(root: &Path, k: usize) -> Result<std::path::PathBuf> {
    let dir = root.join(format!("target/reference-scratch/{k}"));
    std::fs::create_dir_all(&dir).map_err(|source| IsojamError::Io {
        path: dir.clone(),
        source,
    })?;
    Ok(dir)
}

/// Reads `reference/lammps_contacts_700.csv`.
pub fn read_reference_contacts(path: &Path) -> Result<Vec<EngineContact>> {
    let bad = |m: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message: m,
    };
    let mut rdr = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let num = |k: usize| -> Result<f64> {
            rec.get(k)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or_else(|| bad(format!("bad value in column {k}")))
        };
        out.push(EngineContact {
            i: num(0)? as usize,
            j: num(1)? as usize,
            dist: num(2)?,
            force: num(3)?,
        });
    }
    Ok(out)
}
