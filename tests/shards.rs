//! Shards of an audit (`isojam audit --shard K/N`, merged by `isojam report --from DIR1 DIR2 …`):
//! the quick audit run in two shards, as two processes through the committed Slurm script's
//! local mode, merges to the claims.csv of the unsharded run byte for byte and to the same
//! relaxations (every column but `seconds`); a merge missing a shard, or given one twice, is
//! refused naming it; the script is valid bash.

use std::path::Path;
use std::process::Command;

fn isojam() -> Command {
    Command::new(env!("CARGO_BIN_EXE_isojam"))
}

const SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/cluster/audit-shards.sh");

fn ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{cmd:?} failed: {text}");
    text
}

/// A relaxations.csv without its `seconds` column.
fn without_seconds(path: &Path) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let headers = r.headers().unwrap().clone();
    let col = headers.iter().position(|h| h == "seconds").unwrap();
    let mut rows = vec![headers.iter().map(String::from).collect::<Vec<_>>()];
    for rec in r.records() {
        let rec = rec.unwrap();
        rows.push(
            rec.iter()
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
    ok(Command::new("bash").args(["-n", SCRIPT]));
}

#[test]
fn quick_audit_in_two_shards_merges_to_the_unsharded_claims() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    let root = dir.path().join("sharded");
    // the unsharded run and the two shards side by side
    let mut unsharded = isojam()
        .args(["audit", "--quick", "--out", whole.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let merged = ok(Command::new("bash")
        .arg(SCRIPT)
        .args(["2", root.to_str().unwrap(), "--quick"])
        .env("LOCAL", "1")
        .env("ISOJAM", env!("CARGO_BIN_EXE_isojam")));
    assert!(unsharded.wait().unwrap().success());
    assert!(merged.contains("reproductions"), "{merged}");
    for k in 1..=2 {
        assert!(root.join(format!("shard-{k}/shard.json")).is_file());
    }
    let m = root.join("merged");
    assert_eq!(
        std::fs::read(m.join("claims.csv")).unwrap(),
        std::fs::read(whole.join("claims.csv")).unwrap(),
        "the merged claims.csv differs from the unsharded run's"
    );
    let mut scenes = 0;
    for e in std::fs::read_dir(&whole).unwrap() {
        let csv = e.unwrap().path().join("relaxations.csv");
        if csv.is_file() {
            let name = csv.parent().unwrap().file_name().unwrap().to_owned();
            let other = m.join(&name).join("relaxations.csv");
            assert_eq!(
                without_seconds(&csv),
                without_seconds(&other),
                "{name:?}: relaxations differ"
            );
            scenes += 1;
        }
    }
    assert!(scenes >= 4, "{scenes} scenes compared");

    // a merge missing a shard, or with one twice, names it
    let s1 = root.join("shard-1");
    for from in [vec![&s1], vec![&s1, &s1]] {
        let out = isojam()
            .arg("report")
            .arg("--from")
            .args(&from)
            .arg("--out")
            .arg(dir.path().join("bad"))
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
