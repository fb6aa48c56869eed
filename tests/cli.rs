//! The CLI contract: `pack` and `contacts` outputs, `--json`, and errors naming the bad
//! parameter with its allowed range (non-zero exit, message on stderr, no panic).

use std::path::Path;
use std::process::{Command, Output};

mod common;

fn isojam(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_isojam"))
        .args(args)
        .output()
        .expect("run isojam")
}

fn fails_naming(out: &Output, words: &[&str]) {
    assert!(!out.status.success(), "should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    for w in words {
        assert!(err.contains(w), "stderr {err:?} should contain {w:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn pack_writes_contract_files_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p");
    let o = isojam(&[
        "pack",
        "--n",
        "80",
        "--dphi",
        "0.04",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "n",
        "law",
        "stiffness",
        "seed",
        "arena_radius",
        "r_out",
        "phi",
        "dphi_from_pressure",
        "dphi_from_z",
        "pressure",
        "z",
        "z_nonrattler",
        "n_rattlers",
        "max_force",
        "mean_contact_force",
        "iterations",
        "seconds",
        "version",
        "wall",
    ] {
        common::non_null(&v, key);
    }
    // without --own-jamming-point no jamming point is searched: φ_J and φ − φ_J are recorded
    // as null (and a reader must not take them for 0)
    for key in ["phi_j", "dphi"] {
        common::null(&v, key);
    }
    for key in ["phi", "pressure", "z", "dphi_from_z", "max_force"] {
        assert!(
            v[key].as_f64().is_some_and(f64::is_finite),
            "{key} = {}",
            v[key]
        );
    }
    assert_eq!(v["n"], 80);
    assert_eq!(v["law"], "hertz");
    assert_eq!(v["wall"], "lammps");
    let csv = std::fs::read_to_string(out.join("disks.csv")).unwrap();
    assert!(csv.starts_with("id,x,y,radius\n"));
    assert_eq!(csv.lines().count(), 81);
    let on_disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("packing.json")).unwrap()).unwrap();
    assert_eq!(on_disk, v);

    let table = dir.path().join("c.csv");
    let o = isojam(&[
        "contacts",
        "--packing",
        out.to_str().unwrap(),
        "--out",
        table.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&table).unwrap();
    assert!(text.starts_with("i,j,nx,ny,overlap,force\n"));
    assert!(
        text.lines().any(|l| l.split(',').nth(1) == Some("-1")),
        "wall contacts listed"
    );
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        s["n_contacts"].as_u64().unwrap() + s["n_wall_contacts"].as_u64().unwrap(),
        text.lines().count() as u64 - 1
    );
}

#[test]
fn bad_pack_arguments_name_the_parameter_and_range() {
    fails_naming(
        &isojam(&["pack", "--n", "1", "--out", "/tmp/x"]),
        &["`n`", "[2, 4000000]"],
    );
    fails_naming(&isojam(&["pack", "--n=-3"]), &["--n"]);
    fails_naming(
        &isojam(&["pack", "--dphi", "0"]),
        &["`dphi`", "0 < dphi < 0.5"],
    );
    fails_naming(
        &isojam(&["pack", "--dphi", "0.5"]),
        &["`dphi`", "0 < dphi < 0.5"],
    );
    fails_naming(
        &isojam(&["pack", "--pressure", "-1e-3"]),
        &["`pressure`", "> 0"],
    );
    fails_naming(
        &isojam(&["pack", "--law", "lj"]),
        &["`law`", "hertz or harmonic"],
    );
    fails_naming(
        &isojam(&["pack", "--wall", "round"]),
        &["`wall`", "lammps, concave or flat"],
    );
}

fn write_packing_dir(dir: &Path, csv: &str) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("disks.csv"), csv).unwrap();
    let meta = serde_json::json!({
        "n": 2, "law": "hertz", "stiffness": 1.0, "wall": "lammps", "protocol": "quench", "phi_j_checks": 0, "phi_j_shift": 0.0,
        "seed": 1, "arena_radius": 3.0, "r_out": 2.5, "phi": 0.1, "phi_j": 0.1, "dphi": 0.0,
        "dphi_from_pressure": null, "dphi_from_z": null, "pressure": 0.0, "wall_pressure": 0.0, "energy": 0.0,
        "z": 0.0, "z_nonrattler": 0.0, "n_rattlers": 2, "n_contacts": 0,
        "n_wall_contacts": 0, "z_convention": "", "max_force": 0.0,
        "mean_contact_force": 0.0, "force_threshold": 0.0, "iterations": 0,
        "jamming_probes": 0, "seconds": 0.0, "version": "test"
    });
    std::fs::write(dir.join("packing.json"), meta.to_string()).unwrap();
}

#[test]
fn malformed_disks_csv_is_a_clear_error() {
    let cases = [
        ("id,x,radius\n0,0,0.5\n1,1,0.5\n", "missing column `y`"),
        ("id,x,y,radius\n0,NaN,0,0.5\n1,1,0,0.5\n", "not finite"),
        ("id,x,y,radius\n0,0,0,0.5\n1,9,0,0.5\n", "outside the arena"),
        ("id,x,y,radius\n0,0,0,0.5\n0,1,0,0.5\n", "duplicate id 0"),
        ("id,x,y,radius\n0,0,0,0.5\n1,1,0,-0.5\n", "`radius`"),
        ("id,x,y,radius\n0,0,0,0.5\n1,abc,0,0.5\n", "not a number"),
    ];
    let root = tempfile::tempdir().unwrap();
    for (k, (csv, msg)) in cases.iter().enumerate() {
        let dir = root.path().join(format!("case{k}"));
        write_packing_dir(&dir, csv);
        let o = isojam(&[
            "contacts",
            "--packing",
            dir.to_str().unwrap(),
            "--out",
            root.path().join("c.csv").to_str().unwrap(),
        ]);
        fails_naming(&o, &[msg, "disks.csv"]);
    }
}
