//! The cluster recipe of docs/cluster.md: its Slurm script is valid bash, and (live, when
//! `lmp` and `mpirun` are installed) the relaxation deck of `reference/packing_700` at r_in = 7
//! (r_out/r_in ≈ 2), f2 = 1e-5, run by that script on 2 MPI ranks and measured by `respond
//! --from-lammps-dump`, agrees with isojam's own `respond`.

mod common;
use isojam::decks::runner::running_as_root;
use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The Slurm script of docs/cluster.md: the first ```bash block that starts with `#!/bin/bash`.
fn slurm_script() -> String {
    let doc = std::fs::read_to_string(root().join("docs/cluster.md")).unwrap();
    let start = doc
        .find("```bash\n#!/bin/bash\n")
        .expect("docs/cluster.md has a ```bash block starting with #!/bin/bash")
        + "```bash\n".len();
    let len = doc[start..].find("```").expect("the block is closed");
    let script = doc[start..start + len].to_string();
    assert!(script.contains("#SBATCH --ntasks"), "{script}");
    script
}

fn bash_n(script: &str) -> std::process::Output {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("relax.slurm");
    std::fs::write(&path, script).unwrap();
    Command::new("bash").arg("-n").arg(&path).output().unwrap()
}

#[test]
fn slurm_script_in_docs_is_valid_bash() {
    let script = slurm_script();
    let o = bash_n(&script);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the check bites: an unclosed `if` is a syntax error
    assert!(!bash_n(&format!("{script}\nif true; then\n"))
        .status
        .success());
}

fn isojam(args: &[&str]) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_isojam"))
        .current_dir(root())
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn live_cluster_loop_agrees_with_isojam() {
    if !common::live(&["lmp", "mpirun"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let deck = tmp.path().join("cluster_700");
    let deck_s = deck.to_str().unwrap();
    let forcing = [
        "--packing",
        "reference/packing_700",
        "--r-in",
        "7",
        "--f2",
        "1e-5",
    ];
    // 1. the deck
    let mut args = vec!["decks"];
    args.extend(forcing);
    args.extend(["--out", deck_s]);
    let written = isojam(&args);
    // the measure step as `decks` prints it
    let printed: Vec<String> = written["measure"]
        .as_str()
        .expect("decks --r-in prints the measure step")
        .split_whitespace()
        .map(String::from)
        .collect();
    assert_eq!(printed[0], "isojam");
    // 2. the Slurm script, run outside Slurm on 2 Open MPI ranks as the doc shows
    std::fs::write(deck.join("relax.slurm"), slurm_script()).unwrap();
    let launch = if running_as_root() {
        "mpirun --allow-run-as-root --oversubscribe -np 2"
    } else {
        "mpirun -np 2"
    };
    let run = Command::new("bash")
        .arg("relax.slurm")
        .current_dir(&deck)
        .env("LAUNCH", launch)
        .env("ISOJAM_LMP", "lmp")
        .output()
        .unwrap();
    let log = std::fs::read_to_string(deck.join("log.lammps")).unwrap_or_default();
    assert!(
        run.status.success(),
        "{}\n{}\n{log}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(log.contains("on 2 procs"), "ran on 2 ranks: {log}");
    println!("{}", String::from_utf8_lossy(&run.stdout).trim());
    // 3. the measure step, 4. isojam's own relaxation
    let args: Vec<&str> = printed[1..].iter().map(String::as_str).collect();
    assert!(args.contains(&"--from-lammps-dump"), "{args:?}");
    let l = isojam(&args);
    let mut args = vec!["respond"];
    args.extend(forcing);
    let i = isojam(&args);
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"));
    // the same JSON keys as respond --json for the stresses and the displacement statistics
    for k in [
        "p_l",
        "s_l",
        "p_b",
        "s_b",
        "offdiag_ratio",
        "q_b",
        "n_l",
        "n_b",
        "dn_over_a",
        "z_cons",
        "kept_fraction",
        "rotation",
        "max_force",
    ] {
        assert!(i.get(k).is_some(), "respond --json lacks {k}");
        assert!(l[k].is_number(), "--from-lammps-dump lacks {k}: {l}");
    }
    let (s_b, p_b) = (
        relative(f(&l, "s_b"), f(&i, "s_b")),
        f(&l, "p_b") - f(&i, "p_b"),
    );
    println!(
        "LAMMPS (2 ranks) S_b {:e} P_b {:e} | isojam S_b {:e} P_b {:e} | rel. diff S_b {s_b:.2e} P_b {:.2e}",
        f(&l, "s_b"),
        f(&l, "p_b"),
        f(&i, "s_b"),
        f(&i, "p_b"),
        relative(f(&l, "p_b"), f(&i, "p_b"))
    );
    // the issue's criterion: S_b within 2 %, P_b within max(10 %, 0.05 |S_b|). Both engines
    // stop at max|F| < 1e-9 of the mean contact force on a response of ~1e-5: in a shared
    // minimum they agree to ~1e-7 (measured 1.4e-7, 2.1e-7); the tolerance admits two FIRE
    // trajectories ending a small rearrangement apart, not a wrong sign, factor or frame.
    assert!(s_b < 0.02, "S_b: {l} vs {i}");
    let p_tol = (0.1 * f(&i, "p_b").abs()).max(0.05 * f(&i, "s_b").abs());
    assert!(p_b.abs() < p_tol, "P_b: {l} vs {i}");
    // LAMMPS stopped on its force tolerance: isojam sees the dumped state balanced too (the
    // deck's threshold; 1 % over it allowed for the order of summation of the two codes)
    assert!(f(&l, "max_force") < 1.01 * f(&l, "threshold"), "{l}");
    assert_eq!(f(&l, "n_l"), f(&i, "n_l"));
}

/// A dump of another packing is refused, naming the mismatch.
#[test]
fn from_lammps_dump_refuses_another_packing() {
    let tmp = tempfile::tempdir().unwrap();
    let dump = tmp.path().join("final_relax.dump");
    let p = isojam::packing::read_packing(&root().join("reference/packing_700")).unwrap();
    let mut text = String::from(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n700\nITEM: BOX BOUNDS ff ff pp\n-1 1\n-1 1\n-1 1\nITEM: ATOMS id type x y radius v_member\n",
    );
    for i in 0..p.disks.len() {
        // every radius doubled: not this packing
        text.push_str(&format!(
            "{} 1 {:?} {:?} {:?} 0\n",
            i + 1,
            p.disks.pos[i].x,
            p.disks.pos[i].y,
            2.0 * p.disks.radius[i]
        ));
    }
    std::fs::write(&dump, text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_isojam"))
        .current_dir(root())
        .args([
            "respond",
            "--packing",
            "reference/packing_700",
            "--r-in",
            "7",
            "--f2",
            "1e-5",
            "--from-lammps-dump",
        ])
        .arg(&dump)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("not of this packing"), "{err}");
}
