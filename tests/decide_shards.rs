//! `audit --decide --shard K/N` slices the second stage; its shards merged (`report --from`)
//! measure every decide claim as the unsharded stage does: the same value, uncertainty,
//! evidence and between-packing scatter, bit for bit, and the same relaxations (all but their
//! seconds). Paper size (the second stage's scenes at N = 6700 on two fresh packings, each
//! relaxed twice: about 4 minutes on 2 cores), so `#[ignore]`d: run with
//! `cargo test --release --test decide_shards -- --ignored`.

use isojam::audit::decide::{decide_claims, paper_design, second_stage};
use isojam::audit::run::shard::{merge_shards, run_second_stage_shard, ShardOf};
use isojam::audit::{measure_claims, parse_claims, AuditData, CLAIMS_TOML};
use std::path::{Path, PathBuf};

fn noop(_: &str, _: usize, _: usize) {}

/// Each decide claim's measurement without the run's own CPU seconds per packing.
fn measured(data: &AuditData) -> Vec<String> {
    let claims: Vec<_> = parse_claims(CLAIMS_TOML)
        .unwrap()
        .into_iter()
        .filter(|c| decide_claims().any(|r| r.id == c.id))
        .collect();
    measure_claims(&claims, data)
        .into_iter()
        .map(|mut m| {
            if let Some(s) = m.measured.as_mut().and_then(|m| m.spread.as_mut()) {
                s.cpu_seconds_per_packing = 0.0;
            }
            format!("{m:?}")
        })
        .collect()
}

/// A scene's relaxations.csv under `dir` with the `seconds` column blanked.
fn timeless_rows(dir: &Path, scene: &str) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join(scene).join("relaxations.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "seconds").unwrap();
    lines
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f[at] = "";
            f.join(",")
        })
        .collect()
}

#[test]
#[ignore = "paper size: two 6700-disk packings relaxed twice (about 4 minutes on 2 cores)"]
fn second_stage_shards_merge_to_the_unsharded_stage() {
    let t = tempfile::tempdir().unwrap();
    let whole_dir = t.path().join("whole");
    let design = paper_design();
    let whole = second_stage(&design, 2, &whole_dir, &noop).unwrap();
    let dirs: Vec<PathBuf> = (1..=2)
        .map(|k| {
            let d = t.path().join(format!("shard{k}"));
            run_second_stage_shard(&design, 2, &d, ShardOf { k, n: 2 }, &noop).unwrap();
            d
        })
        .collect();
    let merged_dir = t.path().join("merged");
    let merged = merge_shards(&dirs, &merged_dir, &design, &noop).unwrap();
    assert_eq!(merged.second_stage, Some(2));
    assert_eq!(measured(&merged.data), measured(&whole));
    for scene in ["fig3b", "s4-s6", "fig4b"] {
        assert_eq!(
            timeless_rows(&merged_dir, scene),
            timeless_rows(&whole_dir, scene),
            "{scene}"
        );
    }
    // one shard given twice is refused, naming the missing one
    let twice = [dirs[0].clone(), dirs[0].clone()];
    let e = merge_shards(&twice, &t.path().join("twice"), &design, &noop)
        .err()
        .expect("a merge without shard 2/2")
        .to_string();
    assert!(e.contains("shard 1/2") || e.contains("shard 2/2"), "{e}");
}
