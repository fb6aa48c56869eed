//! The second stage of `audit --decide` as work to run: the given scenes (those its claims
//! read, [`crate::audit::decide::second_stage_scenes`]) on fresh packings, seeds from
//! [`SECOND_STAGE_SEED`], dipolar relaxations only, relaxed, filed and gathered as the data
//! the claims read; topped up with further fresh packings on request.

use super::data::{file_scene, packing_failures, AuditData, SceneId, Variant};
use crate::experiments::run::{packing_dirs, prepare_packings, run_scenes, SceneResult};
use crate::experiments::scene::Scene;
use crate::packing::PackingMeta;
use crate::{IsojamError, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// The first seed of the second stage's packings (the pilot's are 1–3, `--full`'s 1–6).
pub const SECOND_STAGE_SEED: u64 = 1001;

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
    let scenes: Vec<&SceneResult> = data
        .scenes
        .values()
        .filter_map(|s| s.as_ref().ok())
        .collect();
    let relaxations =
        crate::experiments::run::RelaxationTime::of(scenes.iter().flat_map(|s| s.all_rows()))
            .seconds;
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
pub fn pilot_cost(ids: &[SceneId], out: &Path) -> Result<f64> {
    let fig3b = Scene::load(SceneId::Fig3b.name())?.variant(false);
    let mut per_seed: BTreeMap<u64, f64> = BTreeMap::new();
    for dir in packing_dirs(&fig3b, &out.join("packings")) {
        let meta = crate::packing::read_packing(&dir)?.meta;
        per_seed.insert(meta.spec.seed, meta.cost.seconds);
    }
    for &id in ids {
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

/// The seeds of the second stage's packings `from..from + k` (0-based within the stage).
fn stage_seeds(from: usize, k: usize) -> Vec<u64> {
    let first = SECOND_STAGE_SEED + from as u64;
    (first..first + k as u64).collect()
}

/// One scene of a stage with its result.
pub type Relaxed = (SceneId, Scene, Result<SceneResult>);

/// What a second stage runs: its scenes, in order (the first one's packings are the stage's
/// records), and how each is made on given seeds.
#[derive(Debug, Clone)]
pub struct Design {
    pub scenes: Vec<SceneId>,
    pub make: fn(SceneId, &[u64]) -> Result<Scene>,
}

impl Design {
    /// The scenes `scenes` as [`second_stage_scene`] makes them (the paper's sizes).
    pub fn paper(scenes: Vec<SceneId>) -> Design {
        Design {
            scenes,
            make: second_stage_scene,
        }
    }
}

/// The scenes of `design` on `seeds`.
fn stage_scenes(design: &Design, seeds: &[u64]) -> Result<Vec<(SceneId, Scene)>> {
    design
        .scenes
        .iter()
        .map(|&id| Ok((id, (design.make)(id, seeds)?)))
        .collect()
}

/// The scenes of a second stage of `k` packings (seeds from [`SECOND_STAGE_SEED`]), what a
/// shard of it slices.
pub fn second_stage_batch(design: &Design, k: usize) -> Result<Vec<(SceneId, Scene)>> {
    stage_scenes(design, &stage_seeds(0, k))
}

/// The second stage's scenes on `seeds`, relaxed under `out/packings`, with the packings that
/// could not be made.
fn relax_stage(
    design: &Design,
    seeds: &[u64],
    out: &Path,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<(Vec<Relaxed>, Vec<IsojamError>)> {
    let (ids, scenes): (Vec<SceneId>, Vec<Scene>) =
        stage_scenes(design, seeds)?.into_iter().unzip();
    let cache = out.join("packings");
    step("second-stage packings", 0, 0);
    let failed = prepare_packings(&scenes, &cache)?;
    let failures = packing_failures(failed.iter().map(|(dir, e)| (dir.as_path(), e)));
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
    mut failures: Vec<IsojamError>,
    packings: Vec<PackingMeta>,
    out: &Path,
) -> Result<AuditData> {
    let mut scene_results = BTreeMap::new();
    for (id, sc, r) in relaxed {
        file_scene(out, &sc, id, r, &mut scene_results, &mut failures)?;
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
    design: &Design,
    k: usize,
    out: &Path,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<AuditData> {
    let (relaxed, failures) = relax_stage(design, &stage_seeds(0, k), out, step)?;
    let metas = cached_metas(&relaxed, out);
    stage_data(relaxed, failures, metas, out)
}

/// A second stage `first` of `have` packings with `extra` more fresh packings (the next
/// seeds) relaxed under `out` and joined in: the same data as one stage of `have + extra`
/// packings ([`SceneResult::joined`]). Refused when a scene of `first` failed.
pub fn top_up(
    design: &Design,
    mut first: AuditData,
    have: usize,
    extra: usize,
    out: &Path,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<AuditData> {
    let all = stage_seeds(0, have + extra);
    let (more, new_failures) = relax_stage(design, &stage_seeds(have, extra), out, step)?;
    let mut failures = std::mem::take(&mut first.failures);
    failures.extend(new_failures);
    // the earlier packings' records as read then, the new ones from the cache
    let mut metas = std::mem::take(&mut first.packings);
    metas.extend(cached_metas(&more, out));
    let joined = more
        .into_iter()
        .map(|(id, _, r)| {
            let sc = (design.make)(id, &all)?;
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

    const STAGE: [SceneId; 3] = [SceneId::Fig3b, SceneId::S4S6, SceneId::Fig4b];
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
        for id in STAGE {
            let d = dir.path().join(id.name());
            std::fs::create_dir_all(&d).unwrap();
            let mut csv = String::from("seed,kind,seconds\n");
            for seed in &fig3b.packing.seeds {
                csv.push_str(&format!("{seed},dipolar,2.5\n{seed},isotropic,100\n"));
            }
            std::fs::write(d.join("relaxations.csv"), csv).unwrap();
        }
        // 40 s of generation and 3 × 2.5 s of dipolar relaxations per packing
        assert_eq!(pilot_cost(&STAGE, dir.path()).unwrap(), 47.5);
    }

    /// The second stage relaxes only what the decide claims read.
    #[test]
    fn second_stage_scenes_are_dipolar_only() {
        for id in STAGE {
            let s = second_stage_scene(id, &[1001, 1002]).unwrap();
            let full = Scene::load(id.name()).unwrap();
            assert_eq!(s.forcing.dipolar, full.forcing.dipolar);
            assert!(s.forcing.isotropic.is_empty() && s.forcing.combined.is_empty());
            assert_eq!(s.packing.seeds, vec![1001, 1002]);
            s.validate().unwrap();
        }
    }
}
