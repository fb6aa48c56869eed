//! Shards of an audit for a cluster: `isojam audit --shard K/N` runs the K-th of N
//! deterministic slices of the relaxation batch ([`Plan::shard`]) and only the packings that
//! slice needs, writing `DIR/shard.json`; `isojam report --from DIR1 DIR2 …` merges the shards
//! (every one of 1..N exactly once, of the same plan) and judges them as one run. The
//! measurements beside the batch (scaling sweep, stability map, the first Fig. 3b packing's
//! studies) run in the merge, on the packings the shards made.

use super::data::{
    audit_scenes, finish, first_of, first_packing_studies, scene_metas, sweeps, AuditData, SceneId,
    Setup, Switches, Variant,
};
use super::engine::EngineSwitch;
use super::stage::{second_stage_batch, stage_data, Design};
use crate::experiments::response::CountRule;
use crate::experiments::run::{assemble, execute, make_packings, Outcome, Packings, Plan};
use crate::experiments::scene::Scene;
use crate::forcing::EdgeRule;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The file a shard writes in its folder.
pub const SHARD_FILE: &str = "shard.json";

/// Which slice of a batch: the K-th (1-based) of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardOf {
    pub k: usize,
    pub n: usize,
}

impl std::str::FromStr for ShardOf {
    type Err = String;

    /// `K/N` with 1 ≤ K ≤ N.
    fn from_str(text: &str) -> std::result::Result<ShardOf, String> {
        let bad = || format!("`{text}`: K/N with integers 1 ≤ K ≤ N (e.g. 2/8)");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(ShardOf { k, n })
    }
}

impl std::fmt::Display for ShardOf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// What identifies the plan a shard belongs to: the audit's variant and switches (early stop,
/// edge rule, engine),
/// and the plan's packings (by folder name) and task count, so that shards of different
/// audits, or of different versions of the scenes, are never merged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanId {
    pub variant: String,
    pub early_stop: bool,
    /// The ring-edge rule of `--edge` ([`EdgeRule`]'s form), absent for the scenes' own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<String>,
    /// `--engine` and `--scenes`, absent for isojam's own on every scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineSwitch>,
    /// `--count` ([`CountRule`]'s name), absent for the scenes' own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<String>,
    pub packings: Vec<String>,
    pub tasks: usize,
    /// The packings of `--decide`'s second stage, when the shards slice it (absent for an
    /// audit's shards).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub second_stage: Option<usize>,
}

/// The `variant` of a second stage's plan.
const SECOND_STAGE: &str = "decide";

impl PlanId {
    fn of(variant: Variant, switches: Switches, plan: &Plan) -> PlanId {
        PlanId {
            variant: variant.label().into(),
            early_stop: switches.early_stop,
            edge: switches.edge.map(|e| e.to_string()),
            engine: (!switches.engine.is_default()).then_some(switches.engine),
            count: switches.count.map(|c| c.name().to_string()),
            packings: plan.packings.iter().map(|k| folder_name(&k.dir)).collect(),
            tasks: plan.tasks.len(),
            second_stage: None,
        }
    }

    /// The plan of a second stage of `k` packings on `scenes` (with their early stop).
    fn of_second_stage(k: usize, scenes: &[Scene], plan: &Plan) -> PlanId {
        let switches = Switches {
            early_stop: scenes.iter().all(|s| s.relax.early_stop),
            ..Switches::default()
        };
        PlanId {
            variant: SECOND_STAGE.into(),
            second_stage: Some(k),
            ..PlanId::of(Variant::Paper, switches, plan)
        }
    }

    /// The switches this plan ran under (an unreadable edge rule is refused naming `from`).
    fn switches(&self) -> Result<Switches> {
        Ok(Switches {
            early_stop: self.early_stop,
            edge: self.edge.as_deref().map(EdgeRule::parse).transpose()?,
            engine: self.engine.unwrap_or_default(),
            count: self.count.as_deref().map(CountRule::parse).transpose()?,
        })
    }
}

fn folder_name(dir: &Path) -> String {
    dir.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// `DIR/shard.json`: one shard's outcomes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardRecord {
    pub version: String,
    pub shard: ShardOf,
    pub plan: PlanId,
    /// `(task, outcome)` for every task of the slice whose packing could be made.
    pub outcomes: Vec<(usize, Outcome)>,
    /// Wall-clock seconds of the shard.
    pub seconds: f64,
}

/// Runs shard `shard` of the audit `variant` into `out` (packings under `out/packings`) and
/// writes `out/shard.json`.
pub fn run_shard(
    variant: Variant,
    out: &Path,
    switches: Switches,
    shard: ShardOf,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<ShardRecord> {
    let scenes: Vec<Scene> = audit_scenes(variant, switches)?
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    run_slice(&scenes, out, shard, step, |plan| {
        PlanId::of(variant, switches, plan)
    })
}

/// Runs shard `shard` of `--decide`'s second stage of `k` packings into `out` (packings under
/// `out/packings`) and writes `out/shard.json`.
pub fn run_second_stage_shard(
    design: &Design,
    k: usize,
    out: &Path,
    shard: ShardOf,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<ShardRecord> {
    let scenes: Vec<Scene> = second_stage_batch(design, k)?
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    run_slice(&scenes, out, shard, step, |plan| {
        PlanId::of_second_stage(k, &scenes, plan)
    })
}

/// The K-th slice of the batch of `scenes` ([`Plan::shard`]) and the packings it needs, run
/// into `out`; the record, identified by `id`, written to `out/shard.json`.
fn run_slice(
    scenes: &[Scene],
    out: &Path,
    shard: ShardOf,
    step: &(dyn Fn(&str, usize, usize) + Sync),
    id: impl Fn(&Plan) -> PlanId,
) -> Result<ShardRecord> {
    let t0 = std::time::Instant::now();
    let plan = Plan::of(scenes, &out.join("packings"));
    let tasks = plan.shard(shard.k, shard.n);
    step(&format!("shard {shard}: packings"), 0, 0);
    let packings = Packings::made(make_packings(
        scenes,
        &plan.packings,
        &plan.packings_for(&tasks),
    ));
    let runnable: Vec<usize> = tasks
        .into_iter()
        .filter(|&t| packings.have[plan.tasks[t].packing()].is_some())
        .collect();
    let progress =
        |done: usize, total: usize| step(&format!("shard {shard}: relaxations"), done, total);
    let outcomes = execute(&plan, scenes, &runnable, &packings.have, &progress);
    let record = ShardRecord {
        version: crate::VERSION.into(),
        shard,
        plan: id(&plan),
        outcomes,
        seconds: t0.elapsed().as_secs_f64(),
    };
    let json = serde_json::to_string(&record).map_err(|e| IsojamError::BadInput {
        path: out.join(SHARD_FILE),
        message: e.to_string(),
    })?;
    crate::io::write_atomic(&out.join(SHARD_FILE), json.as_bytes())?;
    Ok(record)
}

/// Whether `dir` holds a shard.
pub fn is_shard(dir: &Path) -> bool {
    dir.join(SHARD_FILE).is_file()
}

/// Reads a shard record.
fn read_record(dir: &Path) -> Result<ShardRecord> {
    let path = dir.join(SHARD_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| IsojamError::Io {
        path: path.clone(),
        source: e,
    })?;
    serde_json::from_str(&text).map_err(|e| IsojamError::BadInput {
        path,
        message: format!("not a shard record: {e}"),
    })
}

/// Every shard of `records` (read from `dirs`) of one plan, and every K of 1..N exactly once.
fn check_shards(dirs: &[PathBuf], records: &[ShardRecord]) -> Result<()> {
    let first = &records[0];
    let n = first.shard.n;
    for (d, r) in dirs.iter().zip(records) {
        if r.plan != first.plan || r.shard.n != n {
            return Err(IsojamError::invalid(
                "from",
                d.display(),
                format!(
                    "shards of one audit: {} is shard {} of another plan than {}",
                    d.display(),
                    r.shard,
                    dirs[0].display()
                ),
            ));
        }
    }
    for k in 1..=n {
        let holders: Vec<String> = dirs
            .iter()
            .zip(records)
            .filter(|(_, r)| r.shard.k == k)
            .map(|(d, _)| d.display().to_string())
            .collect();
        if holders.len() != 1 {
            return Err(IsojamError::invalid(
                "from",
                format!("shard {k}/{n} in {holders:?}"),
                format!("every shard of 1..{n} exactly once"),
            ));
        }
    }
    Ok(())
}

/// What a merge of shards gives: the data to judge, and the size of the second stage when the
/// shards sliced `--decide`'s (only the decide claims are then judged).
pub struct Merged {
    pub data: AuditData,
    pub second_stage: Option<usize>,
}

/// The second stage of `k` packings merged from its shards (checked by [`check_shards`]); each
/// scene's relaxations.csv written under `out`.
fn merge_second_stage(
    design: &Design,
    k: usize,
    dirs: &[PathBuf],
    records: Vec<ShardRecord>,
    out: &Path,
) -> Result<AuditData> {
    let (ids, scenes): (Vec<SceneId>, Vec<Scene>) =
        second_stage_batch(design, k)?.into_iter().unzip();
    let plan = Plan::of(&scenes, &out.join("packings"));
    if PlanId::of_second_stage(k, &scenes, &plan) != records[0].plan {
        return Err(stale_plan(dirs));
    }
    let packings = read_packings(&plan, dirs)?;
    let metas = scene_metas(&plan, 0, |p| packings.have[p].clone());
    let outcomes = records.into_iter().flat_map(|r| r.outcomes).collect();
    let relaxed = ids
        .into_iter()
        .zip(scenes.clone())
        .zip(assemble(plan, &scenes, packings, outcomes))
        .map(|((id, sc), r)| (id, sc, r))
        .collect();
    stage_data(relaxed, Vec::new(), metas, out)
}

/// The error of shards whose plan is not today's.
fn stale_plan(dirs: &[PathBuf]) -> IsojamError {
    IsojamError::invalid(
        "from",
        dirs[0].display(),
        "shards of this version's scenes (the plan they record differs from today's)",
    )
}

/// Each packing of `plan` from the first shard folder of `dirs` that made it, also written
/// under `out/packings` (where its cache folder lies), so that the merged folder holds its
/// packings as an unsharded run's does (`--decide` reads its pilot's there).
fn read_packings(plan: &Plan, dirs: &[PathBuf]) -> Result<Packings> {
    let read = |k: usize| -> Result<Option<crate::packing::Packing>> {
        let name = folder_name(&plan.packings[k].dir);
        let found = dirs
            .iter()
            .find_map(|d| crate::packing::read_packing(&d.join("packings").join(&name)).ok());
        if let Some(p) = &found {
            crate::packing::write_packing(&plan.packings[k].dir, p)?;
        }
        Ok(found)
    };
    Ok(Packings::read(
        (0..plan.packings.len()).map(read).collect::<Result<_>>()?,
    ))
}

/// The audit's data merged from the shards in `dirs` (each `isojam audit --shard K/N`, every K
/// of 1..N exactly once, of one plan; shards of a second stage are of `second_stage`), with the measurements beside the batch run here; every
/// scene's relaxations.csv is written under `out`.
pub fn merge_shards(
    dirs: &[PathBuf],
    out: &Path,
    second_stage: &Design,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<Merged> {
    let records: Vec<ShardRecord> = dirs.iter().map(|d| read_record(d)).collect::<Result<_>>()?;
    let first = &records[0];
    check_shards(dirs, &records)?;
    if let Some(k) = first.plan.second_stage {
        return Ok(Merged {
            data: merge_second_stage(second_stage, k, dirs, records, out)?,
            second_stage: Some(k),
        });
    }
    let variant = Variant::of_label(&first.plan.variant).ok_or_else(|| {
        IsojamError::invalid(
            "from",
            &first.plan.variant,
            "a shard of a known audit variant",
        )
    })?;
    let switches = first.plan.switches()?;
    let setup = Setup::of(variant, switches, out)?;
    if PlanId::of(variant, switches, &setup.plan) != first.plan {
        return Err(stale_plan(dirs));
    }
    let packings = read_packings(&setup.plan, dirs)?;
    step(
        "scaling sweep, stability map and the first packing's studies",
        0,
        0,
    );
    let (side, studies) = rayon::join(sweeps, || {
        let first = first_of(&setup.plan, &packings, setup.fig3b);
        first_packing_studies(first, &setup.batch[setup.fig3b])
    });
    let outcomes = records.into_iter().flat_map(|r| r.outcomes).collect();
    let data = finish(setup, packings, outcomes, (side?, studies?))?;
    Ok(Merged {
        data,
        second_stage: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--edge` is part of the plan a shard belongs to: shards run under another edge rule are
    /// not the same plan (the merge refuses them), and the plan gives its switches back.
    #[test]
    fn the_edge_rule_is_part_of_the_plan() {
        let scenes: Vec<Scene> = audit_scenes(Variant::Quick, Switches::default())
            .unwrap()
            .into_iter()
            .map(|(_, s)| s)
            .collect();
        let plan = Plan::of(&scenes, Path::new("packings"));
        let edge = Switches {
            edge: Some(EdgeRule::DynamicThenFrozen(3000)),
            ..Switches::default()
        };
        let own = PlanId::of(Variant::Quick, Switches::default(), &plan);
        let other = PlanId::of(Variant::Quick, edge, &plan);
        assert_ne!(own, other);
        assert_eq!(other.edge.as_deref(), Some("dynamic-then-frozen:3000"));
        assert_eq!(other.switches().unwrap(), edge);
        assert_eq!(own.switches().unwrap(), Switches::default());
        // an older shard.json without the key reads as the scenes' own rule
        let json = serde_json::to_string(&own).unwrap();
        assert!(!json.contains("edge"), "{json}");
        assert_eq!(serde_json::from_str::<PlanId>(&json).unwrap(), own);
    }

    /// `--engine` and `--scenes` are part of the plan: only the scenes named run on LAMMPS,
    /// the plan gives its engine back, and an older shard.json without the key is isojam's.
    #[test]
    fn the_engine_is_part_of_the_plan() {
        let switches = Switches {
            engine: EngineSwitch::new(
                crate::experiments::engine::Engine::Lammps { ranks: 2 },
                Some("fig3b"),
                Variant::Quick,
            )
            .unwrap(),
            ..Switches::default()
        };
        for (id, sc) in audit_scenes(Variant::Quick, switches).unwrap() {
            assert_eq!(
                sc.relax.engine.name() == "lammps",
                id == SceneId::Fig3b,
                "{id}"
            );
        }
        let scenes: Vec<Scene> = audit_scenes(Variant::Quick, switches)
            .unwrap()
            .into_iter()
            .map(|(_, s)| s)
            .collect();
        let plan = Plan::of(&scenes, Path::new("packings"));
        let id = PlanId::of(Variant::Quick, switches, &plan);
        assert_ne!(id, PlanId::of(Variant::Quick, Switches::default(), &plan));
        assert_eq!(id.switches().unwrap(), switches);
        let json = serde_json::to_string(&id).unwrap();
        assert_eq!(serde_json::from_str::<PlanId>(&json).unwrap(), id);
        let own = PlanId::of(Variant::Quick, Switches::default(), &plan);
        assert!(!serde_json::to_string(&own).unwrap().contains("engine"));
    }
}
