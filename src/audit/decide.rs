//! `isojam audit --decide`: a two-stage design (Stein 1945) for the headline claims.
//!
//! The default audit is the pilot. From its between-packing scatter each undecided headline
//! claim (the records marked `decide` in [`super::claims::table`], [`decide_claims`]) has a number of
//! packings `k` that would decide it ([`super::claims::Judgement::packings_to_decide`]); the second
//! stage runs the largest such `k` the budget allows on **fresh** packings (seeds from
//! [`SECOND_STAGE_SEED`], never the pilot's, so that no claim is decided by optional
//! stopping), relaxes the scenes those claims read ([`second_stage_scenes`]: Fig. 3b, Figs.
//! S4–S6 and Fig. 4b's ratio 4) on them, and judges the claims on the second stage alone. A
//! claim whose `k` exceeds the budget is named with the `k` it would need.
//!
//! The pilot's scatter rests on three packings, so the `k` it projects for a precision target
//! (σ(α) ≤ 10 %, σ(B) ≤ 0.1 on Fig. 3b) is itself uncertain; when the second stage misses a
//! target and the rest of the budget reaches it, the stage is topped up with the next fresh
//! seeds, sized from its own scatter ([`top_up_packings`], [`top_up`]), and again while a
//! target is missed and the budget reaches it ([`run`]).
//!
//! This module is the top of the audit: it knows the claims (which ones decide, and their
//! precision targets), hands the run layer the scenes they read ([`Design`]), and judges and
//! writes what comes back.

use super::claims::{judge_all, measure_claims, AuditRow, Claim, MeasurementRecord};
use super::claims::{Precision, Record, RECORDS};
pub use super::report::decided::DECIDED_FILE;
use super::report::{write_report, Judged, RunRecord};
use super::run::shard::{merge_shards, run_second_stage_shard, ShardOf, ShardRecord};
pub use super::run::stage::{
    pilot_cost, second_stage, second_stage_scene, stage_cpu_seconds, top_up, Design,
    SECOND_STAGE_SEED,
};
use super::run::{AuditData, SceneId, Variant};
use crate::Result;
use std::path::{Path, PathBuf};

/// The claims the second stage decides, in the table's order.
pub fn decide_claims() -> impl Iterator<Item = &'static Record> {
    RECORDS.iter().filter(|r| r.decide)
}

/// The scenes the second stage runs: every scene a decide claim reads, in order of first
/// reading (the first is Fig. 3b, whose packings the claims' records read).
pub fn second_stage_scenes() -> Vec<SceneId> {
    let mut out: Vec<SceneId> = Vec::new();
    for r in decide_claims() {
        for e in r.reads {
            if !out.contains(&e.scene) {
                out.push(e.scene);
            }
        }
    }
    out
}

/// What the second stage will run, from the pilot.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Packings of the second stage.
    pub packings: usize,
    /// CPU seconds per packing of the second stage's scenes, from the pilot.
    pub cpu_seconds_per_packing: f64,
    /// Every decide claim with the packings the pilot says would decide it (`None`: decided
    /// already, or not projectable).
    pub wanted: Vec<(String, Option<usize>)>,
    /// Claims whose `k` the budget cannot reach.
    pub unreachable: Vec<(String, usize)>,
}

/// The second stage's size: the largest `k` any undecided decide claim needs (or any decide
/// claim with a precision to reach it, [`packings_for_precision`]), within
/// `budget_seconds` of wall time on `cores` cores at `cpu_seconds_per_packing` (see
/// [`pilot_cost`]).
pub fn plan(
    pilot: &[AuditRow],
    cpu_seconds_per_packing: f64,
    budget_seconds: f64,
    cores: usize,
) -> Plan {
    let find = |id: &str| pilot.iter().find(|r| r.claim.id == id);
    let wanted: Vec<(String, Option<usize>)> = decide_claims()
        .map(|c| {
            let row = find(c.id);
            let decide = row.and_then(|r| r.judgement.packings_to_decide);
            let precise = row.and_then(|r| packings_for_precision(r, c.precision?));
            (c.id.to_string(), decide.max(precise))
        })
        .collect();
    let affordable = if cpu_seconds_per_packing > 0.0 {
        (budget_seconds * cores as f64 / cpu_seconds_per_packing).floor() as usize
    } else {
        0
    };
    let unreachable: Vec<(String, usize)> = wanted
        .iter()
        .filter_map(|(id, k)| k.filter(|&k| k > affordable).map(|k| (id.clone(), k)))
        .collect();
    let needed = wanted.iter().filter_map(|(_, k)| *k).max().unwrap_or(0);
    // at least two packings: a scatter needs them
    let packings = needed.min(affordable);
    Plan {
        packings: if packings >= 2 { packings } else { 0 },
        cpu_seconds_per_packing,
        wanted,
        unreachable,
    }
}

/// The packings at which the pilot's σ of `row` would fall to `precision`, as
/// `⌈k₀ (σ/σ_wanted)²⌉` from its k₀ packings (σ ∝ 1/√k); `None` when the pilot is already as
/// precise or records no scatter.
fn packings_for_precision(row: &AuditRow, precision: Precision) -> Option<usize> {
    let m = row.measured.as_ref()?;
    let k0 = m.spread?.packings as f64;
    let wanted = precision.sigma(m.value);
    (wanted > 0.0 && m.uncertainty > wanted)
        .then(|| (k0 * (m.uncertainty / wanted).powi(2)).ceil() as usize)
}

/// Packings to add to a second stage of `have` packings so that every decide claim with a
/// precision reaches it ([`packings_for_precision`] on the stage's own rows), or 0 when one
/// does not fit in `budget_seconds` of wall time on `cores` cores at `cpu_seconds_per_packing`
/// (a top-up runs only to reach its targets). Only the precision targets size it, never a
/// verdict: re-estimating the sample size from the stage's own scatter (an internal pilot)
/// leaves the estimate unbiased, where adding packings until a verdict flips would not.
pub fn top_up_packings(
    stage: &[AuditRow],
    have: usize,
    cpu_seconds_per_packing: f64,
    budget_seconds: f64,
    cores: usize,
) -> usize {
    let needed = decide_claims()
        .filter_map(|c| {
            let row = stage.iter().find(|r| r.claim.id == c.id)?;
            packings_for_precision(row, c.precision?)
        })
        .max()
        .unwrap_or(0);
    let extra = needed.saturating_sub(have);
    let affordable = budget_seconds * cores as f64 / cpu_seconds_per_packing.max(f64::MIN_POSITIVE);
    if extra > 0 && (extra as f64) <= affordable {
        extra
    } else {
        0
    }
}

/// The scenes of the second stage at the paper's sizes ([`second_stage_scenes`]).
pub fn paper_design() -> Design {
    Design::paper(second_stage_scenes())
}

/// The pilot's judged claims, when `out` holds a default (paper-size) run (`run.json`).
pub fn pilot(out: &Path, claims: &[Claim]) -> Option<Vec<AuditRow>> {
    let text = std::fs::read_to_string(out.join("run.json")).ok()?;
    let run: RunRecord = serde_json::from_str(&text).ok()?;
    (run.variant == Variant::Paper.label()).then(|| judge_all(claims, &run.measurements))
}

/// What the second stage of `--decide` did: its plan, its top-up, its judged claims, its CPU
/// seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    pub plan: Plan,
    /// Fresh packings added after the planned ones to reach the precision targets.
    pub top_up: usize,
    pub rows: Vec<AuditRow>,
    pub cpu_seconds: f64,
}

impl Decision {
    /// Packings the stage ran on, planned and topped up.
    pub fn packings(&self) -> usize {
        self.plan.packings + self.top_up
    }
}

/// The second stage of `--decide` of `design` with the pilot in `out` (`pilot`: its judged
/// claims; its relaxations give the cost per packing, [`pilot_cost`]), planned within `budget`
/// seconds on `cores` cores and run ([`run_planned`]).
pub fn run(
    design: &Design,
    out: &Path,
    claims: &[Claim],
    pilot: &[AuditRow],
    budget: f64,
    cores: usize,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<Decision> {
    let plan = plan(pilot, pilot_cost(&design.scenes, out)?, budget, cores);
    run_planned(design, out, claims, plan, budget, cores, step)
}

/// The second stage of `plan`: run on fresh packings under `OUT/decide`, topped up from its own
/// scatter while a precision target is missed and the rest of `budget` (seconds on `cores`
/// cores) reaches it, judged on its own (the decide claims only) and written there.
pub fn run_planned(
    design: &Design,
    out: &Path,
    claims: &[Claim],
    plan: Plan,
    budget: f64,
    cores: usize,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<Decision> {
    let dir = out.join("decide");
    if plan.packings == 0 {
        return Ok(Decision {
            plan,
            top_up: 0,
            rows: Vec::new(),
            cpu_seconds: 0.0,
        });
    }
    let started = std::time::Instant::now();
    let mut data = second_stage(design, plan.packings, &dir, step)?;
    let (mut measurements, mut rows) = judge_second_stage(claims, &data);
    // topped up from its own scatter while a precision target is missed and the rest of the
    // budget reaches it (each round adds packings and spends budget, so this ends)
    let mut have = plan.packings;
    loop {
        let per_packing = stage_cpu_seconds(&data) / have as f64;
        let left = budget - started.elapsed().as_secs_f64();
        let extra = if data.failures.is_empty() {
            top_up_packings(&rows, have, per_packing, left, cores)
        } else {
            0
        };
        if extra == 0 {
            break;
        }
        data = top_up(design, data, have, extra, &dir, step)?;
        have += extra;
        (measurements, rows) = judge_second_stage(claims, &data);
    }
    write_report(
        &dir,
        &rows,
        &measurements,
        &data,
        started.elapsed().as_secs_f64(),
    )?;
    Ok(Decision {
        top_up: have - plan.packings,
        plan,
        rows,
        cpu_seconds: stage_cpu_seconds(&data),
    })
}

/// Records decision `d` (whose report [`run_planned`] wrote under `out/decide`) as the
/// repository's decided claims: its `claims.csv` copied to [`DECIDED_FILE`] under `root`, with
/// the provenance record of the `command` that made it.
pub fn record(d: &Decision, out: &Path, root: &Path, command: &str) -> Result<()> {
    let from = out.join("decide").join("claims.csv");
    let csv = std::fs::read(&from).map_err(|source| crate::IsojamError::Io {
        path: from.clone(),
        source,
    })?;
    crate::io::write_atomic(&root.join(DECIDED_FILE), &csv)?;
    let ids: Vec<&str> = decide_claims().map(|r| r.id).collect();
    let first = SECOND_STAGE_SEED;
    let protocol = format!(
        "the second stage of isojam audit --decide: the decide claims ({}) judged on its own {} fresh packings (seeds {first}–{}; {} planned from the pilot's scatter, {} topped up) of the paper's design (the scenes {}, N ≈ 6700 annealed at the paper's P_init, every relaxation by isojam's FIRE, ring-intact counting rule), {:.0} CPU-s of relaxation on {} cores; the pilot is the default audit in the same --out",
        ids.join(", "),
        d.packings(),
        first + d.packings() as u64 - 1,
        d.plan.packings,
        d.top_up,
        second_stage_scenes()
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(", "),
        d.cpu_seconds,
        rayon::current_num_threads()
    );
    let record = crate::provenance::FileRecord {
        packings: Some(d.packings()),
        engine: Some("isojam".into()),
        ..crate::provenance::record_of(root, DECIDED_FILE, &protocol, command)?
    };
    crate::provenance::record_files(root, None, vec![record])
}

/// The decide claims measured and judged on a second stage's data.
pub fn judge_second_stage(
    claims: &[Claim],
    data: &AuditData,
) -> (Vec<MeasurementRecord>, Vec<AuditRow>) {
    let chosen: Vec<Claim> = claims
        .iter()
        .filter(|c| decide_claims().any(|r| r.id == c.id))
        .cloned()
        .collect();
    let measurements = measure_claims(&chosen, data);
    let rows = judge_all(&chosen, &measurements);
    (measurements, rows)
}

/// One shard of a second stage: where it went, the packings of the whole stage, and its record.
#[derive(Debug, Clone, PartialEq)]
pub struct StageShard {
    pub dir: PathBuf,
    pub packings: usize,
    pub record: ShardRecord,
}

/// `--decide --shard K/N`: the K-th slice of the second stage of `design` that the pilot in
/// `out` (judged as `pilot`) plans on `cores` cores in all, into `OUT/decide/shard-K-of-N`
/// (only that folder is written and locked, so the N shards can share the pilot's folder);
/// `None` when the pilot decides every decide claim.
pub fn run_shard(
    design: &Design,
    out: &Path,
    pilot: &[AuditRow],
    budget: f64,
    cores: usize,
    shard: ShardOf,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<Option<StageShard>> {
    let plan = plan(pilot, pilot_cost(&design.scenes, out)?, budget, cores);
    if plan.packings == 0 {
        return Ok(None);
    }
    let dir = out
        .join("decide")
        .join(format!("shard-{}-of-{}", shard.k, shard.n));
    crate::io::check_writable_dir(&dir)?;
    let _lock = crate::io::DirLock::acquire(&dir, "isojam audit")?;
    let record = run_second_stage_shard(design, plan.packings, &dir, shard, step)?;
    Ok(Some(StageShard {
        dir,
        packings: plan.packings,
        record,
    }))
}

/// The shards in `dirs` (of an audit, or of a second stage of `design`) merged into `out`,
/// judged as one run (a second stage: its decide claims only) and written there.
pub fn merge(
    design: &Design,
    dirs: &[PathBuf],
    out: &Path,
    claims: &[Claim],
    start: std::time::Instant,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<Judged> {
    let merged = merge_shards(dirs, out, design, step)?;
    if merged.second_stage.is_some() {
        let (measurements, rows) = judge_second_stage(claims, &merged.data);
        let seconds = start.elapsed().as_secs_f64();
        write_report(out, &rows, &measurements, &merged.data, seconds)?;
        Ok(Judged { rows, time: None })
    } else {
        super::report::judge_and_write(claims, &merged.data, out, start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::claims::{parse_claims, Absence, Judgement, Measured, Spread, CLAIMS_TOML};

    fn row(id: &str, k: Option<usize>, cost: f64) -> AuditRow {
        let claim = parse_claims(CLAIMS_TOML)
            .unwrap()
            .into_iter()
            .find(|c| c.id == id)
            .unwrap();
        AuditRow {
            claim,
            measured: Some(Measured {
                value: 1.0,
                uncertainty: 0.1,
                evidence: String::new(),
                spread: Some(Spread {
                    sd: 0.1,
                    packings: 3,
                    cpu_seconds_per_packing: cost,
                }),
                sigma_path: None,
            }),
            judgement: Judgement {
                packings_to_decide: k,
                ..Judgement::unmeasured(String::new(), Absence::Failed)
            },
        }
    }

    /// The second stage relaxes Fig. 3b first (its packings are the ones the claims' records
    /// read), then Figs. S4–S6 and Fig. 4b's ring 4.
    #[test]
    fn the_second_stage_runs_the_scenes_its_claims_read() {
        assert_eq!(
            second_stage_scenes(),
            [SceneId::Fig3b, SceneId::S4S6, SceneId::Fig4b]
        );
    }

    /// The largest k the claims need, capped by the budget; claims beyond it named.
    #[test]
    fn plan_takes_the_largest_k_within_the_budget() {
        let ids: Vec<&str> = decide_claims().map(|r| r.id).collect();
        let (a, b, c) = (ids[0], ids[1], ids[2]);
        let pilot = vec![
            row(a, Some(12), 60.0),
            row(b, Some(40), 30.0),
            row(c, None, 10.0),
        ];
        // 100 CPU-s per packing; 1000 s on 2 cores buys 20 packings
        let p = plan(&pilot, 100.0, 1000.0, 2);
        assert_eq!(p.cpu_seconds_per_packing, 100.0);
        assert_eq!(p.packings, 20);
        assert_eq!(p.unreachable, vec![(b.to_string(), 40)]);
        let all = plan(&pilot, 100.0, 10_000.0, 2);
        assert_eq!((all.packings, all.unreachable.len()), (40, 0));
    }

    /// A top-up adds what the stage's own σ says the precision targets need, only when the
    /// rest of the budget affords all of it: σ(B) 0.11 on 16 packings to 0.1 needs
    /// ⌈16 × 1.21⌉ = 20, so 4 more (280 CPU-s at 70 each: 140 s on 2 cores).
    #[test]
    fn a_top_up_reaches_the_precision_target_or_is_not_run() {
        let mut r = row("fig3b.b", None, 70.0);
        let m = r.measured.as_mut().unwrap();
        (m.value, m.uncertainty) = (0.8, 0.11);
        m.spread.as_mut().unwrap().packings = 16;
        let stage = vec![r];
        assert_eq!(top_up_packings(&stage, 16, 70.0, 140.0, 2), 4);
        assert_eq!(
            top_up_packings(&stage, 16, 70.0, 139.0, 2),
            0,
            "not affordable"
        );
        assert_eq!(
            top_up_packings(&stage, 20, 70.0, 1e4, 2),
            0,
            "already there"
        );
    }

    /// A claim with a precision asks for the packings that reach it: σ 950 on α = 4180 from 3
    /// packings, to 10 %: ⌈3 × (950/418)²⌉ = 16; none when already as precise.
    #[test]
    fn precision_asks_for_the_packings_that_reach_it() {
        let mut r = row("fig3b.alpha", None, 60.0);
        let m = r.measured.as_mut().unwrap();
        (m.value, m.uncertainty) = (4180.0, 950.0);
        assert_eq!(
            packings_for_precision(&r, Precision::Relative(0.1)),
            Some(16)
        );
        assert_eq!(
            packings_for_precision(&r, Precision::Absolute(1000.0)),
            None
        );
    }
}
