//! LAMMPS as a scene engine (`isojam run --engine lammps`) and `isojam crosscheck` (issue 34).
//!
//! The live tests run a small scene on the committed 700-disk reference packing
//! (`[packing] folders`, r_in = 7, r_out/r_in ≈ 2; dipolar ±1e-5 at θ0 = 0° and 45°,
//! isotropic ±1e-5: six relaxations per engine). They cover the whole path of the paper-size
//! commands `isojam run fig3b --engine lammps` and `isojam crosscheck fig3b` — the scene's plan,
//! the ring deck run by LAMMPS, its end state measured back with isojam's observables, the
//! LAMMPS unloading, the turn of the packing for θ0 ≠ 0, `relaxations.csv`'s `engine` and
//! `path` columns, the pairing and classification, `crosscheck.csv` and its report section —
//! on one small packing: `crosscheck fig3b --quick` itself (3 × 1700 disks, 48 relaxations per
//! engine) took 45 minutes on the loaded 2-core machine (LAMMPS 53–106× isojam's CPU seconds
//! per relaxation), beyond a test's budget (docs/lammps.md).
//!
//! Tolerance: at |f| = 1e-5 the reference packing's response is elastic and both engines stop
//! within 1e-9 of the mean contact force, so their end states are one minimum (reference set
//! (c): P_b and S_b agree to ≤ 4e-6 relative): every pair must be `same_minimum` (P_b and S_b
//! within 1e-3 relative).

mod common;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The forcing of the small scene: six relaxations.
const FORCING: &str = "dipolar = [1e-5]\nisotropic = [1e-5]\norientations = [0.0, 45.0]\n";

/// The small scene on `reference/packing_700` with the forcing table `forcing`, written into
/// `dir`.
fn scene(dir: &Path, forcing: &str) -> PathBuf {
    let path = dir.join("ref700.toml");
    let text = format!(
        r#"version = 2
name = "ref700"
paper = "test"
description = "the reference packing, ratio 2"
[packing]
folders = ["{}"]
dphi = [0.03]
[ring]
r_in = [7.0]
[forcing]
{forcing}"#,
        root().join("reference/packing_700").display()
    );
    std::fs::write(&path, text).unwrap();
    path
}

fn isojam(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_isojam"))
        .args(args)
        .output()
        .unwrap()
}

/// The rows of a CSV file as (header, records).
fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn run_engine_lammps_measures_its_relaxations_into_relaxations_csv() {
    if !common::live(&["lmp"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let sc = scene(tmp.path(), FORCING);
    let out = tmp.path().join("lammps");
    let o = isojam(&[
        "run",
        sc.to_str().unwrap(),
        "--engine",
        "lammps",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = csv_rows(&out.join("relaxations.csv"));
    // the new columns are the last two: readers by position keep their columns
    assert_eq!(&header[header.len() - 2..], ["engine", "path"]);
    assert_eq!(rows.len(), 6);
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    for r in &rows {
        assert_eq!(r[col("engine")], "lammps");
        assert_eq!(r[col("path")], "default");
        assert_eq!(r[col("termination")], "converged", "{r:?}");
        assert_eq!(r[col("converged")], "true", "{r:?}");
        // LAMMPS unloaded it and the offsets were measured
        assert!(!r[col("residual_p_b")].is_empty(), "{r:?}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["engine"], "lammps");
}

#[test]
fn crosscheck_pairs_the_engines_and_classifies_every_pair() {
    if !common::live(&["lmp"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let sc = scene(tmp.path(), FORCING);
    let out = tmp.path().join("cc");
    let o = isojam(&[
        "crosscheck",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = csv_rows(&out.join("crosscheck.csv"));
    assert_eq!(
        header.join(","),
        "seed,f0,f2,theta0,p_l_isojam,s_l_isojam,p_b_isojam,s_b_isojam,termination_isojam,ring_intact_isojam,p_l_lammps,s_l_lammps,p_b_lammps,s_b_lammps,termination_lammps,ring_intact_lammps,class"
    );
    assert_eq!(rows.len(), 6);
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let mut thetas: Vec<&str> = rows.iter().map(|r| r[col("theta0")].as_str()).collect();
    thetas.sort_unstable();
    thetas.dedup();
    assert_eq!(thetas, ["0.0", "45.0"]);
    for r in &rows {
        let v = |n: &str| r[col(n)].parse::<f64>().unwrap();
        // the forcing side is the same function of the end positions in both
        let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs());
        assert!(rel(v("s_l_isojam"), v("s_l_lammps")) < 1e-3, "{r:?}");
        assert_eq!(r[col("class")], "same_minimum", "{r:?}");
    }
    for f in [
        "isojam/relaxations.csv",
        "lammps/relaxations.csv",
        "crosscheck.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let md = std::fs::read_to_string(out.join("crosscheck.md")).unwrap();
    assert!(
        md.contains("Where the minimisers part")
            && md.contains("| dipolar | 1e-5 | 4 | 4 | 0 | 0 | 0 | 0 |"),
        "{md}"
    );
    let html = std::fs::read_to_string(out.join("crosscheck.html")).unwrap();
    assert!(html.contains("<svg"), "the figure is inline");
}

/// A quasistatic ramp runs on LAMMPS (each step from LAMMPS's previous end state), every step
/// in isojam's minimum (P_b, S_b within 1e-3 relative): at these elastic amplitudes a step
/// ends in the same minimum from either start, so this checks the ramp's steps, not where
/// each one started.
#[test]
fn a_ramp_on_lammps_lands_in_isojams_minima_step_by_step() {
    if !common::live(&["lmp"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let sc = scene(
        tmp.path(),
        "dipolar = [1e-5, 2e-5]\nramp = true\npositive_only = true\n",
    );
    let mut rows = Vec::new();
    for engine in ["isojam", "lammps"] {
        let out = tmp.path().join(engine);
        let o = isojam(&[
            "run",
            sc.to_str().unwrap(),
            "--engine",
            engine,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        rows.push(csv_rows(&out.join("relaxations.csv")));
    }
    let (header, iso) = &rows[0];
    let (_, lmp) = &rows[1];
    assert_eq!(iso.len(), 2);
    assert_eq!(lmp.len(), 2);
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    for (a, b) in iso.iter().zip(lmp) {
        for c in ["p_b", "s_b"] {
            let (x, y) = (
                a[col(c)].parse::<f64>().unwrap(),
                b[col(c)].parse::<f64>().unwrap(),
            );
            assert!(
                (x - y).abs() <= 1e-3 * x.abs().max(y.abs()),
                "{c}: {a:?} {b:?}"
            );
        }
    }
}

/// A LAMMPS that cannot be found is refused before anything is made, naming ISOJAM_LMP (no
/// `lmp` needed: the program named does not exist).
#[test]
fn a_missing_lammps_is_refused_before_any_packing_naming_isojam_lmp() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o_str = out.to_str().unwrap();
    let bad = tmp.path().join("no-such-lmp");
    for args in [
        vec![
            "run", "fig3b", "--quick", "--engine", "lammps", "--out", o_str,
        ],
        vec!["crosscheck", "fig3b", "--quick", "--out", o_str],
        vec![
            "audit", "--quick", "--engine", "lammps", "--scenes", "fig3b", "--out", o_str,
        ],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_isojam"))
            .args(&args)
            .env("ISOJAM_LMP", &bad)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("`ISOJAM_LMP`") && err.contains("no-such-lmp"),
            "{args:?}: {err}"
        );
        assert!(!out.exists(), "{args:?} made {}", out.display());
    }
}

/// An edge rule a deck cannot carry is refused before any packing is made, naming the key
/// (`ISOJAM_LMP` names an existing program, so the LAMMPS check passes without LAMMPS).
#[test]
fn lammps_refuses_an_edge_rule_a_deck_cannot_carry_before_any_packing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_isojam"))
        .args(["run", "fig3b", "--quick", "--engine", "lammps"])
        .args(["--edge", "dynamic-until-still", "--out"])
        .arg(&out)
        .env("ISOJAM_LMP", "/bin/true")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`forcing`") && err.contains("dynamic-until-still"),
        "{err}"
    );
    assert!(!out
        .join("packings")
        .read_dir()
        .is_ok_and(|mut d| d.next().is_some()));
}

/// Scene packing folders: `n`/`seeds` beside them, and two folders of one seed, are refused
/// naming the key.
#[test]
fn scene_folders_refuse_generation_keys_and_repeated_seeds() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = root().join("reference/packing_700");
    let copy = tmp.path().join("copy_700");
    std::fs::create_dir(&copy).unwrap();
    for f in ["disks.csv", "packing.json"] {
        std::fs::copy(reference.join(f), copy.join(f)).unwrap();
    }
    let write = |name: &str, packing: &str| {
        let path = tmp.path().join(name);
        std::fs::write(
            &path,
            format!("version = 2\nname = \"t\"\npaper = \"t\"\ndescription = \"t\"\n[packing]\n{packing}dphi = [0.03]\n[ring]\nr_in = [7.0]\n[forcing]\ndipolar = [1e-5]\npositive_only = true\n"),
        )
        .unwrap();
        path
    };
    let with_n = write(
        "n.toml",
        &format!("folders = [\"{}\"]\nn = [700]\n", reference.display()),
    );
    let twice = write(
        "twice.toml",
        &format!("folders = [\"{}\", \"copy_700\"]\n", reference.display()),
    );
    let out = tmp.path().join("out");
    for (scene, key) in [(&with_n, "`packing.n`"), (&twice, "`packing.folders`")] {
        let o = isojam(&[
            "run",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{scene:?}");
        assert!(err.contains(key), "{scene:?}: {err}");
    }
}
