//! `isojam audit --decide`: a two-stage design (Stein 1945) for the headline claims.
//!
//! The default audit is the pilot. From its between-packing scatter each undecided headline
//! claim ([`DECIDE_CLAIMS`]) has a number of packings `k` that would decide it
//! ([`super::Judgement::packings_to_decide`]); the second stage runs the largest such `k` the
//! budget allows on **fresh** packings (seeds from [`SECOND_STAGE_SEED`], never the pilot's, so
//! that no claim is decided by optional stopping), relaxes the scenes those claims read (Fig.
//! 3b, Figs. S4–S6 and Fig. 4b's ratio 4) on them, and judges the claims on the second stage
//! alone. A claim whose `k` exceeds the budget is named with the `k` it would need.

use super::data::{AuditData, SceneId, Variant};
use super::report::AuditRow;
use crate::experiments::run::{packing_dirs, prepare_packings, run_scenes};
use crate::experiments::scene::Scene;
use crate::Result;
use std::collections::BTreeMap;
use std::path::Path;

/// The headline claims the second stage decides.
pub const DECIDE_CLAIMS: [&str; 8] = [
    "fig3b.alpha",
    "fig3b.b",
    "s4.alpha",
    "s4.b",
    "fig4b.theory_ratio2",
    "fig4b.theory_ratio4",
    "fig4b.theory_ratio8",
    "eq2.alpha_range_independent",
];

/// The scenes the second stage runs, with the claim whose spread records each one's cost per
/// packing in the pilot.
const SECOND_STAGE_SCENES: [(SceneId, &str); 3] = [
    (SceneId::Fig3b, "fig3b.alpha"),
    (SceneId::S4S6, "s4.alpha"),
    (SceneId::Fig4b, "fig4b.theory_ratio4"),
];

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

/// The second stage's size: the largest `k` any undecided decide claim needs, within
/// `budget_seconds` of wall time on `cores` cores at the pilot's cost per packing.
pub fn plan(pilot: &[AuditRow], budget_seconds: f64, cores: usize) -> Plan {
    let find = |id: &str| pilot.iter().find(|r| r.claim.id == id);
    let cpu_seconds_per_packing: f64 = SECOND_STAGE_SCENES
        .iter()
        .filter_map(|(_, id)| find(id)?.measured.as_ref()?.spread)
        .map(|s| s.cpu_seconds_per_packing)
        .sum();
    let wanted: Vec<(String, Option<usize>)> = DECIDE_CLAIMS
        .iter()
        .map(|id| {
            (
                id.to_string(),
                find(id).and_then(|r| r.judgement.packings_to_decide),
            )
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

/// Runs the second stage on `k` fresh packings under `out` (its own packing cache and
/// relaxations), and returns what the decide claims read.
pub fn second_stage(
    k: usize,
    out: &Path,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<AuditData> {
    let seeds: Vec<u64> = (SECOND_STAGE_SEED..SECOND_STAGE_SEED + k as u64).collect();
    let scenes: Vec<Scene> = SECOND_STAGE_SCENES
        .iter()
        .map(|(id, _)| {
            Scene::load(id.name()).map(|s| {
                let mut s = s.variant(false);
                s.packing.seeds = seeds.clone();
                s
            })
        })
        .collect::<Result<_>>()?;
    let cache = out.join("packings");
    step("second-stage packings", 0, 0);
    let failed = prepare_packings(&scenes, &cache)?;
    let mut failures: Vec<String> = failed
        .iter()
        .map(|(dir, e)| format!("packing {} could not be made: {e}", dir.display()))
        .collect();
    let progress = |done: usize, total: usize| step("second-stage relaxations", done, total);
    let results = run_scenes(&scenes, &cache, &progress);
    let mut scene_results = BTreeMap::new();
    for ((id, _), (sc, r)) in SECOND_STAGE_SCENES.iter().zip(scenes.iter().zip(results)) {
        super::data::file_scene(out, sc, *id, r, &mut scene_results, &mut failures)?;
    }
    let packings = packing_dirs(&scenes[0], &cache)
        .iter()
        .filter_map(|d| crate::packing::read_packing(d).ok())
        .map(|p| p.meta)
        .collect();
    Ok(AuditData::of_scenes(
        Variant::Paper,
        scene_results,
        packings,
        failures,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::{parse_claims, Judgement, Measured, Spread, CLAIMS_TOML};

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
                ..Judgement::unmeasured(String::new())
            },
        }
    }

    /// The largest k the claims need, capped by the budget; claims beyond it named.
    #[test]
    fn plan_takes_the_largest_k_within_the_budget() {
        let pilot = vec![
            row("fig3b.alpha", Some(12), 60.0),
            row("s4.alpha", Some(40), 30.0),
            row("fig4b.theory_ratio4", None, 10.0),
        ];
        // 100 CPU-s per packing; 1000 s on 2 cores buys 20 packings
        let p = plan(&pilot, 1000.0, 2);
        assert_eq!(p.cpu_seconds_per_packing, 100.0);
        assert_eq!(p.packings, 20);
        assert_eq!(p.unreachable, vec![("s4.alpha".to_string(), 40)]);
        let all = plan(&pilot, 10_000.0, 2);
        assert_eq!((all.packings, all.unreachable.len()), (40, 0));
    }
}
