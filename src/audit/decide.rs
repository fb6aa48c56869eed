//! `isojam audit --decide`: a two-stage design (Stein 1945) for the headline claims.
//!
//! The default audit is the pilot. From its between-packing scatter each undecided headline
//! claim (the records marked `decide` in [`super::table`], [`decide_claims`]) has a number of
//! packings `k` that would decide it ([`super::Judgement::packings_to_decide`]); the second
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
//! target is missed and the budget reaches it.

use super::data::{AuditData, SceneId, Variant};
use super::report::AuditRow;
use super::table::{Precision, Record, RECORDS};
use crate::experiments::run::{packing_dirs, prepare_packings, run_scenes, SceneResult};
use crate::experiments::scene::Scene;
use crate::packing::PackingMeta;
use crate::{IsojamError, Result};
use std::collections::BTreeMap;
use std::path::Path;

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

/// The second stage's design: on each fresh packing, the dipolar relaxations of its scenes
/// only, every amplitude with both signs at the scenes' orientation. Every decide claim reads
/// α and B of the dipolar fits (`P_b − P_l = α S_l²`, `S_b = (1 + B) S_l`), which no
/// isotropic or combined relaxation enters, so dropping those leaves each estimand as the
/// pilot's and saves their seconds.
pub fn second_stage_scene(id: SceneId, seeds: &[u64]) -> Result<Scene> {
    let mut s = Scene::load(id.name())?.variant(false);
    s.packing.seeds = seeds.to_vec();
    s.forcing.isotropic.clear();
    s.forcing.combined.clear();
    Ok(s)
}

/// CPU seconds a second stage spent: its distinct relaxations' seconds and the generation
/// seconds of its packings (each once: every scene of the stage relaxes the same packings).
pub fn stage_cpu_seconds(data: &AuditData) -> f64 {
    let scenes: Vec<&crate::experiments::run::SceneResult> = data
        .scenes
        .values()
        .filter_map(|s| s.as_ref().ok())
        .collect();
    let relaxations =
        crate::experiments::run::RelaxationTime::of(scenes.iter().flat_map(|s| &s.rows)).seconds;
    relaxations + data.packings.iter().map(|m| m.cost.seconds).sum::<f64>()
}

/// One relaxation of the pilot as [`pilot_cost`] reads it from a relaxations.csv.
#[derive(Debug, serde::Deserialize)]
struct CostRow {
    seed: u64,
    kind: String,
    seconds: f64,
}

/// CPU seconds per fresh packing of the second stage, from the pilot's folder `out`: the mean
/// over the pilot's Fig. 3b packings of each one's generation seconds (its record) plus the
/// seconds of its dipolar relaxations in the second stage's scenes (their relaxations.csv,
/// which hold each scene's own relaxations once). The pilot ran the same relaxations on
/// packings of the same protocol, so this is what the second stage costs per packing on a
/// machine loaded as the pilot's was.
pub fn pilot_cost(out: &Path) -> Result<f64> {
    let fig3b = Scene::load(SceneId::Fig3b.name())?.variant(false);
    let mut per_seed: BTreeMap<u64, f64> = BTreeMap::new();
    for dir in packing_dirs(&fig3b, &out.join("packings")) {
        let meta = crate::packing::read_packing(&dir)?.meta;
        per_seed.insert(meta.spec.seed, meta.cost.seconds);
    }
    for id in second_stage_scenes() {
        let path = out.join(id.name()).join("relaxations.csv");
        let text = std::fs::read_to_string(&path).map_err(|e| IsojamError::Io {
            path: path.clone(),
            source: e,
        })?;
        let rows: Vec<CostRow> = crate::io::csv_rows(&text, &path.display().to_string())?;
        for r in rows.iter().filter(|r| r.kind == "dipolar") {
            if let Some(s) = per_seed.get_mut(&r.seed) {
                *s += r.seconds;
            }
        }
    }
    Ok(per_seed.values().sum::<f64>() / per_seed.len().max(1) as f64)
}

/// The first seed of the second stage's packings (the pilot's are 1–3, `--full`'s 1–6).
pub const SECOND_STAGE_SEED: u64 = 1001;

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

/// The seeds of the second stage's packings `from..from + k` (0-based within the stage).
fn stage_seeds(from: usize, k: usize) -> Vec<u64> {
    let first = SECOND_STAGE_SEED + from as u64;
    (first..first + k as u64).collect()
}

/// One scene of a stage with its result.
pub type Relaxed = (SceneId, Scene, Result<SceneResult>);

/// The second stage's scenes ([`second_stage_scenes`]) on `seeds`.
fn stage_scenes(seeds: &[u64]) -> Result<Vec<(SceneId, Scene)>> {
    second_stage_scenes()
        .into_iter()
        .map(|id| Ok((id, second_stage_scene(id, seeds)?)))
        .collect()
}

/// The scenes of a second stage of `k` packings (seeds from [`SECOND_STAGE_SEED`]), what a
/// shard of it slices.
pub fn second_stage_batch(k: usize) -> Result<Vec<(SceneId, Scene)>> {
    stage_scenes(&stage_seeds(0, k))
}

/// The second stage's scenes on `seeds`, relaxed under `out/packings`, with the packings that
/// could not be made.
fn relax_stage(
    seeds: &[u64],
    out: &Path,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<(Vec<Relaxed>, Vec<String>)> {
    let (ids, scenes): (Vec<SceneId>, Vec<Scene>) = stage_scenes(seeds)?.into_iter().unzip();
    let cache = out.join("packings");
    step("second-stage packings", 0, 0);
    let failures: Vec<String> = prepare_packings(&scenes, &cache)?
        .iter()
        .map(|(dir, e)| format!("packing {} could not be made: {e}", dir.display()))
        .collect();
    let progress = |done: usize, total: usize| step("second-stage relaxations", done, total);
    let results = run_scenes(&scenes, &cache, &progress);
    let relaxed = ids
        .into_iter()
        .zip(scenes)
        .zip(results)
        .map(|((id, sc), r)| (id, sc, r))
        .collect();
    Ok((relaxed, failures))
}

/// The records of the packings of the stage's first scene cached under `out/packings`.
fn cached_metas(relaxed: &[Relaxed], out: &Path) -> Vec<PackingMeta> {
    relaxed
        .first()
        .map(|(_, sc, _)| packing_dirs(sc, &out.join("packings")))
        .unwrap_or_default()
        .iter()
        .filter_map(|d| crate::packing::read_packing(d).ok())
        .map(|p| p.meta)
        .collect()
}

/// Files each scene's relaxations under `out` and gathers what the decide claims read, with
/// the records of the stage's packings.
pub fn stage_data(
    relaxed: Vec<Relaxed>,
    mut failures: Vec<String>,
    packings: Vec<PackingMeta>,
    out: &Path,
) -> Result<AuditData> {
    let mut scene_results = BTreeMap::new();
    for (id, sc, r) in relaxed {
        super::data::file_scene(out, &sc, id, r, &mut scene_results, &mut failures)?;
    }
    Ok(AuditData::of_scenes(
        Variant::Paper,
        scene_results,
        packings,
        failures,
    ))
}

/// Runs the second stage on `k` fresh packings under `out` (its own packing cache and
/// relaxations), and returns what the decide claims read.
pub fn second_stage(
    k: usize,
    out: &Path,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<AuditData> {
    let (relaxed, failures) = relax_stage(&stage_seeds(0, k), out, step)?;
    let metas = cached_metas(&relaxed, out);
    stage_data(relaxed, failures, metas, out)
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

/// A second stage `first` of `have` packings with `extra` more fresh packings (the next
/// seeds) relaxed under `out` and joined in: the same data as one stage of `have + extra`
/// packings ([`SceneResult::joined`]). Refused when a scene of `first` failed.
pub fn top_up(
    mut first: AuditData,
    have: usize,
    extra: usize,
    out: &Path,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<AuditData> {
    let all = stage_seeds(0, have + extra);
    let (more, new_failures) = relax_stage(&stage_seeds(have, extra), out, step)?;
    let mut failures = std::mem::take(&mut first.failures);
    failures.extend(new_failures);
    // the earlier packings' records as read then, the new ones from the cache
    let mut metas = std::mem::take(&mut first.packings);
    metas.extend(cached_metas(&more, out));
    let joined = more
        .into_iter()
        .map(|(id, _, r)| {
            let sc = second_stage_scene(id, &all)?;
            let earlier = match first.scenes.remove(&id) {
                Some(Ok(e)) => e,
                other => {
                    return Err(IsojamError::MissingOutcomes {
                        scene: format!("{} ({:?})", id.name(), other.and_then(|o| o.err())),
                        missing: have,
                    })
                }
            };
            let joined = r.and_then(|r| earlier.joined(r, &sc));
            Ok((id, sc, joined))
        })
        .collect::<Result<Vec<Relaxed>>>()?;
    stage_data(joined, failures, metas, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::{parse_claims, Absence, Judgement, Measured, Spread, CLAIMS_TOML};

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

    /// Regression (the pilot's cost was the sum of three scenes' costs per packing, each with
    /// the shared packing's generation seconds, isotropic and combined relaxations included:
    /// 1340 CPU-s projected against 186 measured): one generation per packing, the dipolar
    /// relaxations of the second stage's scenes only.
    #[test]
    fn pilot_cost_counts_each_packing_once_and_dipolar_relaxations_only() {
        let dir = tempfile::tempdir().unwrap();
        let fig3b = Scene::load("fig3b").unwrap().variant(false);
        // a small packing stands in for each pilot packing: only its record is read
        let spec = crate::packing::PackingSpec::new(
            30,
            crate::contact::Law::Hertz,
            crate::packing::Target::Pressure(1e-3),
        );
        let mut p = crate::packing::generate(&spec, &mut ()).unwrap();
        for (k, d) in packing_dirs(&fig3b, &dir.path().join("packings"))
            .iter()
            .enumerate()
        {
            p.meta.spec.seed = fig3b.packing.seeds[k];
            p.meta.cost.seconds = 40.0;
            crate::packing::write_packing(d, &p).unwrap();
        }
        for id in second_stage_scenes() {
            let d = dir.path().join(id.name());
            std::fs::create_dir_all(&d).unwrap();
            let mut csv = String::from("seed,kind,seconds\n");
            for seed in &fig3b.packing.seeds {
                csv.push_str(&format!("{seed},dipolar,2.5\n{seed},isotropic,100\n"));
            }
            std::fs::write(d.join("relaxations.csv"), csv).unwrap();
        }
        // 40 s of generation and 3 × 2.5 s of dipolar relaxations per packing
        assert_eq!(pilot_cost(dir.path()).unwrap(), 47.5);
    }

    /// The second stage relaxes only what the decide claims read.
    #[test]
    fn second_stage_scenes_are_dipolar_only() {
        for id in second_stage_scenes() {
            let s = second_stage_scene(id, &[1001, 1002]).unwrap();
            let full = Scene::load(id.name()).unwrap();
            assert_eq!(s.forcing.dipolar, full.forcing.dipolar);
            assert!(s.forcing.isotropic.is_empty() && s.forcing.combined.is_empty());
            assert_eq!(s.packing.seeds, vec![1001, 1002]);
            s.validate().unwrap();
        }
    }
}
