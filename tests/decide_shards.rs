//! `audit --decide`'s second stage through the library, on the second stage's scenes made
//! tiny (N = 300 quenched packings, two dipolar amplitudes: a few seconds). Sliced by
//! `--shard K/N`, its shards merged (`report --from`) measure every decide claim as the
//! unsharded stage does: the same value, uncertainty, evidence and between-packing scatter,
//! bit for bit, and the same relaxations (all but their seconds). Planned and run as
//! `--decide` runs it ([`decide::run_planned`]), it judges the decide claims alone and writes
//! its report under `OUT/decide`.

use isojam::audit::decide::{
    self, decide_claims, paper_design, second_stage, second_stage_scene, Design, Plan,
};
use isojam::audit::run::shard::{merge_shards, run_second_stage_shard, ShardOf};
use isojam::audit::{measure_claims, parse_claims, AuditData, SceneId, CLAIMS_TOML};
use isojam::experiments::scene::Scene;
use isojam::packing::Protocol;
use std::path::{Path, PathBuf};

/// A second-stage scene of the paper's design made tiny.
fn tiny_scene(id: SceneId, seeds: &[u64]) -> isojam::Result<Scene> {
    let mut s = second_stage_scene(id, seeds)?;
    s.packing.n = vec![300];
    s.packing.protocol = Protocol::Quench;
    s.forcing.dipolar = vec![1e-5, 1e-4];
    Ok(s)
}

fn tiny() -> Design {
    Design {
        make: tiny_scene,
        ..paper_design()
    }
}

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
fn second_stage_shards_merge_to_the_unsharded_stage() {
    let t = tempfile::tempdir().unwrap();
    let whole_dir = t.path().join("whole");
    let design = tiny();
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

/// The planned second stage judges the decide claims alone, on its own packings, and writes
/// its report under `OUT/decide`; a plan of no packings runs nothing.
#[test]
fn a_planned_second_stage_judges_the_decide_claims_and_writes_their_report() {
    let t = tempfile::tempdir().unwrap();
    let claims = parse_claims(CLAIMS_TOML).unwrap();
    let plan = Plan {
        packings: 2,
        cpu_seconds_per_packing: 1.0,
        wanted: Vec::new(),
        unreachable: Vec::new(),
    };
    let d = decide::run_planned(&tiny(), t.path(), &claims, plan.clone(), 0.0, 2, &noop).unwrap();
    let ids: Vec<&str> = d.rows.iter().map(|r| r.claim.id.as_str()).collect();
    let want: Vec<&str> = decide_claims().map(|r| r.id).collect();
    assert_eq!(ids, want);
    assert_eq!((d.packings(), d.top_up), (2, 0), "no budget, no top-up");
    assert!(d.cpu_seconds > 0.0);
    assert!(d.rows.iter().any(|r| r.measured.is_some()), "{:?}", d.rows);
    let csv = std::fs::read_to_string(t.path().join("decide").join("claims.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + want.len(), "{csv}");
    let none = Plan {
        packings: 0,
        ..plan
    };
    let e = tempfile::tempdir().unwrap();
    let d = decide::run_planned(&tiny(), e.path(), &claims, none, 1e6, 2, &noop).unwrap();
    assert!(d.rows.is_empty() && !e.path().join("decide").exists());
}
