//! Golden snapshots (insta, `snapshots/golden__*.snap`): the verdicts of `audit --quick` and
//! the trajectories of one tiny scene. Any change of a verdict, a measured value or a
//! trajectory shows as a snapshot diff, accepted only through `cargo insta review`.
//!
//! Under CI (`CI=true`, which `.ci/run` runs with; it also exports `INSTA_UPDATE=no`) insta
//! writes nothing and a mismatched or missing snapshot fails the test.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

mod common;

/// `x` to two significant digits as `{:.1e}` writes it (Rust's own exact decimal formatting of
/// the binary value, the same on every platform for the same bits), with one exception: a
/// value within 1e-10 of the second digit's unit of a rounding tie (1e-12 to 1e-11 relative:
/// its 16-digit expansion reads `d.d5000000000…` or `d.d4999999999…`) is rounded up in
/// magnitude. Such a value is one that
/// is a tie in exact arithmetic (a ratio of counts, a decimal input) reached through rounded
/// operations whose last bits may differ between compilers or libm versions (fused
/// multiply-add, `ln`, `powf`); `{:.1e}` alone would print it either side of the tie. Values
/// this close to a tie by chance are about 1 in 10^10, so the snap moves no genuine value.
fn two_digits(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let wide = format!("{:.15e}", x.abs());
    let digits: String = wide
        .split('e')
        .next()
        .unwrap()
        .chars()
        .filter(char::is_ascii_digit)
        .collect();
    let tail = &digits[2..];
    let near_tie = tail.starts_with("5000000000") || tail.starts_with("4999999999");
    // x·1e-11 ≥ 1e-10 of the unit (x ≥ 10 units): past the tie, far below the next boundary
    let v = if near_tie { x * (1.0 + 1e-11) } else { x };
    format!("{v:.1e}")
}

#[test]
fn two_digit_rounding_is_stable_at_ties() {
    // an exact binary tie and the same tie a few ulps either side print alike
    let tie = 0.125_f64;
    for x in [
        tie,
        f64::from_bits(tie.to_bits() - 3),
        f64::from_bits(tie.to_bits() + 3),
    ] {
        assert_eq!(two_digits(x), "1.3e-1", "{x:e}");
        assert_eq!(two_digits(-x), "-1.3e-1", "{x:e}");
    }
    // 3 × 0.1 is 0.30000000000000004: not a tie, ordinary rounding
    assert_eq!(two_digits(3.0 * 0.1), "3.0e-1");
    assert_eq!(two_digits(0.1234), "1.2e-1");
    assert_eq!(two_digits(9.96), "1.0e1");
    assert_eq!(two_digits(0.0), "0.0e0");
    assert_eq!(two_digits(f64::NAN), "NaN");
}

/// A field of claims.csv at two significant digits, `—` when empty (not measured).
fn rounded(field: &str) -> String {
    if field.is_empty() {
        return "—".into();
    }
    match field.parse::<f64>() {
        Ok(v) => two_digits(v),
        Err(_) => panic!("claims.csv holds a non-number {field:?}"),
    }
}

/// Guards the verdicts of `isojam audit --quick` (≈ 210 CPU-seconds, this suite's largest
/// test): per claim its id, test, verdict, measured value and σ at two significant digits
/// ([`two_digits`]). The quick audit is deterministic (same seeds, same bits), so on one
/// platform this snapshot changes only when the code changes what a claim measures or how it
/// is judged. A changed snapshot is a changed result: review it with `cargo insta review`
/// and say in the commit which claims moved and why.
#[test]
fn quick_audit_claims_change_only_by_review() {
    let out = quick_audit();
    let mut rdr = csv::Reader::from_path(out.join("claims.csv")).unwrap();
    let header = rdr.headers().unwrap().clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("claims.csv has no column {name}"))
    };
    let cols = ["id", "test", "verdict", "measured", "uncertainty"].map(col);
    let mut lines = vec!["id | test | verdict | measured | σ".to_string()];
    for rec in rdr.records() {
        let rec = rec.unwrap();
        let f = cols.map(|c| rec.get(c).unwrap());
        lines.push(format!(
            "{} | {} | {} | {} | {}",
            f[0],
            f[1],
            f[2],
            rounded(f[3]),
            rounded(f[4])
        ));
    }
    assert!(lines.len() > 60, "claims.csv has {} rows", lines.len() - 1);
    insta::assert_snapshot!("quick_audit_claims", lines.join("\n"));
}

/// The folder of one `isojam audit --quick` shared by the tests of this file (≈ 210
/// CPU-seconds, the suite's largest cost, paid once), under cargo's test scratch folder.
fn quick_audit() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("golden-quick-audit");
        let _ = std::fs::remove_dir_all(&out);
        let o = Command::new(env!("CARGO_BIN_EXE_isojam"))
            .args(["audit", "--quick", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    })
}

const SHARD_SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/cluster/audit-shards.sh");

/// A relaxations.csv without its `seconds` column.
fn without_seconds(path: &Path) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let headers = r.headers().unwrap().clone();
    let col = headers.iter().position(|h| h == "seconds").unwrap();
    let mut rows = vec![headers.iter().map(String::from).collect::<Vec<_>>()];
    for rec in r.records() {
        rows.push(
            rec.unwrap()
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != col)
                .map(|(_, v)| v.to_string())
                .collect(),
        );
    }
    rows
}

#[test]
fn shard_script_is_valid_bash() {
    let o = Command::new("bash")
        .args(["-n", SHARD_SCRIPT])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The commands the shard script gives a stub `isojam` (and a stub `sbatch`), which logs its
/// arguments: for the audit, shards into ROOT/shard-K merged into ROOT/merged; with `--decide`,
/// the second stage's shards read the pilot in ROOT and merge from ROOT/decide/shard-K-of-N into
/// ROOT/decide; on Slurm, an array of N tasks and a merge that waits for it.
#[test]
fn shard_script_runs_audit_and_decide_shards() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log");
    for stub in ["isojam", "sbatch"] {
        let path = dir.path().join(stub);
        let reply = if stub == "sbatch" { "echo 42" } else { "true" };
        std::fs::write(
            &path,
            format!("#!/bin/bash\necho \"{stub} $*\" >> \"$LOG\"\n{reply}\n"),
        )
        .unwrap();
        Command::new("chmod").arg("+x").arg(&path).status().unwrap();
    }
    let run = |mode: &str, flags: &[&str]| -> Vec<String> {
        let _ = std::fs::remove_file(&log);
        let mut c = Command::new("bash");
        c.arg(SHARD_SCRIPT)
            .args(["2", "R"])
            .args(flags)
            .env("ISOJAM", dir.path().join("isojam"))
            .env("LOG", &log)
            .env("PATH", format!("{}:/usr/bin:/bin", dir.path().display()));
        match mode {
            "local" => c.env("LOCAL", "1"),
            "task 2" => c.env("SLURM_ARRAY_TASK_ID", "2"),
            _ => &mut c,
        };
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&log).unwrap();
        let stub = format!("{}/", dir.path().display());
        let mut lines: Vec<String> = text.lines().map(|l| l.replace(&stub, "")).collect();
        lines.sort();
        lines
    };
    assert_eq!(
        run("local", &["--quick"]),
        [
            "isojam audit --quick --shard 1/2 --out R/shard-1",
            "isojam audit --quick --shard 2/2 --out R/shard-2",
            "isojam report --from R/shard-1 R/shard-2 --out R/merged",
        ]
    );
    assert_eq!(
        run("local", &["--decide", "--budget", "20m"]),
        [
            "isojam audit --decide --budget 20m --shard 1/2 --out R",
            "isojam audit --decide --budget 20m --shard 2/2 --out R",
            "isojam report --from R/decide/shard-1-of-2 R/decide/shard-2-of-2 --out R/decide",
        ]
    );
    // the engine flags reach every shard as given; the merge reads them from the shards
    assert_eq!(
        run(
            "local",
            &["--quick", "--engine", "lammps", "--scenes", "fig3b"]
        ),
        [
            "isojam audit --quick --engine lammps --scenes fig3b --shard 1/2 --out R/shard-1",
            "isojam audit --quick --engine lammps --scenes fig3b --shard 2/2 --out R/shard-2",
            "isojam report --from R/shard-1 R/shard-2 --out R/merged",
        ]
    );
    assert_eq!(
        run("task 2", &["--decide"]),
        ["isojam audit --decide --shard 2/2 --out R"]
    );
    let slurm = run("submit", &["--decide"]);
    assert_eq!(slurm.len(), 2, "{slurm:?}");
    assert!(
        slurm[0].starts_with("sbatch --dependency=afterok:42 "),
        "{slurm:?}"
    );
    assert!(
        slurm[0]
            .ends_with("report --from R/decide/shard-1-of-2 R/decide/shard-2-of-2 --out R/decide "),
        "{slurm:?}"
    );
    assert!(
        slurm[1].starts_with("sbatch --parsable --array=1-2 "),
        "{slurm:?}"
    );
    assert!(slurm[1].ends_with(" 2 R --decide"), "{slurm:?}");
}

/// Shards (`isojam audit --shard K/N`, merged by `isojam report --from DIR1 DIR2 …`): the quick
/// audit in two shards, run as two processes through the committed Slurm script's local mode,
/// merges to the unsharded run's claims.csv byte for byte and to the same relaxations (every
/// column but `seconds`); a merge missing a shard, or given one twice, is refused naming it.
#[test]
fn quick_audit_in_two_shards_merges_to_the_unsharded_claims() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("golden-quick-shards");
    let _ = std::fs::remove_dir_all(&root);
    // the two shards side by side with the unsharded run
    let script = Command::new("bash")
        .arg(SHARD_SCRIPT)
        .arg("2")
        .arg(&root)
        .arg("--quick")
        .env("LOCAL", "1")
        .env("ISOJAM", env!("CARGO_BIN_EXE_isojam"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let whole = quick_audit();
    let merged = script.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&merged.stdout);
    assert!(
        merged.status.success() && text.contains("reproductions"),
        "{text}{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    let m = root.join("merged");
    assert_eq!(
        std::fs::read(m.join("claims.csv")).unwrap(),
        std::fs::read(whole.join("claims.csv")).unwrap(),
        "the merged claims.csv differs from the unsharded run's"
    );
    let mut scenes = 0;
    for e in std::fs::read_dir(whole).unwrap() {
        let csv = e.unwrap().path().join("relaxations.csv");
        if csv.is_file() {
            let name = csv.parent().unwrap().file_name().unwrap().to_owned();
            assert_eq!(
                without_seconds(&csv),
                without_seconds(&m.join(&name).join("relaxations.csv")),
                "{name:?}: relaxations differ"
            );
            scenes += 1;
        }
    }
    assert!(scenes >= 4, "{scenes} scenes compared");
    let s1 = root.join("shard-1");
    for from in [vec![&s1], vec![&s1, &s1]] {
        let out = Command::new(env!("CARGO_BIN_EXE_isojam"))
            .arg("report")
            .arg("--from")
            .args(&from)
            .arg("--out")
            .arg(root.join("bad"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success());
        assert!(
            err.contains("exactly once") && err.contains("/2"),
            "{from:?}: {err}"
        );
    }
}

/// SHA-256 of the positions' f64 bits (x then y of each disk, little-endian).
fn positions_hash(pos: &[isojam::geometry::disks::Vec2]) -> String {
    let bytes: Vec<u8> = pos
        .iter()
        .flat_map(|p| [p.x.to_le_bytes(), p.y.to_le_bytes()])
        .flatten()
        .collect();
    isojam::io::sha256_hex(&bytes)
}

/// Guards the trajectories of the tiny scene `common::MINI` (one 300-disk quenched packing,
/// eight ring relaxations): the packing's positions hash, then per relaxation its kind and
/// amplitudes, the SHA-256 of its final positions' f64 bits, its iterations, P_b and S_b at
/// full precision (bit-determinism is a project rule: same seed, same bits). Each relaxation
/// is the scene runner's (its iterations, P_b and S_b are checked bit for bit against
/// `run_scene`'s rows) redone by `respond` to reach its final positions. A changed snapshot
/// means a changed trajectory (packing generation, contact law, FIRE, forcing): review it
/// with `cargo insta review` and name the change in the commit.
#[test]
fn tiny_scene_trajectories_change_only_by_review() {
    use isojam::experiments::response::respond;
    use isojam::experiments::run::{first_packing, response_spec, run_scene};
    let dir = tempfile::tempdir().unwrap();
    let scene = isojam::experiments::scene::Scene::parse(common::MINI, "mini").unwrap();
    let result = run_scene(&scene, false, dir.path(), &|_, _| {}).unwrap();
    assert!(result.failed.is_empty(), "{:?}", result.failed);
    let packing = first_packing(&scene, &dir.path().join("packings"))
        .unwrap()
        .unwrap();
    let mut lines = vec![
        format!(
            "packing n {} seed {} positions {}",
            packing.meta.spec.n,
            packing.meta.spec.seed,
            positions_hash(&packing.disks.pos)
        ),
        "kind | f0 | f2 | positions sha256 | iterations | P_b | S_b".into(),
    ];
    assert_eq!(result.rows.len(), 8);
    for row in &result.rows {
        let mut spec = response_spec(&scene, packing.meta.spec.law, row.r_in, row.f0, row.f2);
        spec.theta0 = row.theta0.to_radians();
        let (r, state) = respond(&packing, &spec).unwrap();
        let (s, t) = (&r.stress, &row.response.stress);
        assert_eq!(
            (r.relaxation.iterations, s.p_b.to_bits(), s.s_b.to_bits()),
            (
                row.response.relaxation.iterations,
                t.p_b.to_bits(),
                t.s_b.to_bits()
            ),
            "respond and the scene runner disagree on {:?} f0 {} f2 {}",
            row.kind,
            row.f0,
            row.f2
        );
        lines.push(format!(
            "{:?} | {:?} | {:?} | {} | {} | {:?} | {:?}",
            row.kind,
            row.f0,
            row.f2,
            positions_hash(&state.system.disks.pos),
            r.relaxation.iterations,
            s.p_b,
            s.s_b
        ));
    }
    insta::assert_snapshot!("tiny_scene_trajectories", lines.join("\n"));
}
