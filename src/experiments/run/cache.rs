//! The packing cache of a batch: every packing a scene asks for, read from its cache folder
//! when it is there and matches the scene, else generated and written there.

use super::super::scene::Scene;
use crate::packing::dphi::DphiConvention;
use crate::packing::{generate, Packing, PackingSpec, Target};
use crate::Result;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// One packing of a batch: the scene that asks for it first (its packing table makes it),
/// where it comes from and its folder.
#[derive(Debug, Clone, PartialEq)]
pub struct PackingKey {
    pub scene: usize,
    pub source: Source,
    pub dir: PathBuf,
}

/// Where a packing of a batch comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Source {
    /// Made by the scene's packing table at `(N, Δφ, seed)`, cached in its folder.
    Made { n: usize, dphi: f64, seed: u64 },
    /// A packing folder the scene names (`packing.folders`): read as it is, never made or
    /// written.
    Given,
}

impl PackingKey {
    /// N of a packing to be made (0 for a given folder): the larger, the sooner it starts.
    fn size(&self) -> usize {
        match self.source {
            Source::Made { n, .. } => n,
            Source::Given => 0,
        }
    }
}

/// Every packing scene `i` (already a variant) uses, in the scene's order: the folders it names
/// (`packing.folders`), or each `(N, Δφ, seed)` of its packing table with its folder under
/// `cache`.
pub(super) fn scene_keys(i: usize, sc: &Scene, cache: &Path) -> Vec<PackingKey> {
    if !sc.packing.folders.is_empty() {
        return sc
            .packing
            .folders
            .iter()
            .map(|dir| PackingKey {
                scene: i,
                source: Source::Given,
                dir: dir.clone(),
            })
            .collect();
    }
    let mut keys = Vec::new();
    for &n in &sc.packing.n {
        for &dphi in &sc.packing.dphi {
            for &seed in &sc.packing.seeds {
                keys.push(PackingKey {
                    scene: i,
                    source: Source::Made { n, dphi, seed },
                    dir: packing_dir(sc, n, dphi, seed, cache),
                });
            }
        }
    }
    keys
}

/// Generates every packing that `scenes` (already variants) need, or finds it under `cache`,
/// in one parallel batch. A packing that cannot be made does not stop the others: the failures
/// come back as (cache folder, error) pairs.
pub fn prepare_packings(scenes: &[Scene], cache: &Path) -> Result<Vec<(PathBuf, String)>> {
    let mut keys: Vec<PackingKey> = Vec::new();
    for (i, sc) in scenes.iter().enumerate() {
        sc.validate()?;
        for key in scene_keys(i, sc, cache) {
            if !keys.iter().any(|k| k.dir == key.dir) {
                keys.push(key);
            }
        }
    }
    let all: Vec<usize> = (0..keys.len()).collect();
    Ok(make_packings(scenes, &keys, &all)
        .into_iter()
        .zip(&keys)
        .filter_map(|(p, k)| p?.err().map(|e| (k.dir.clone(), e.to_string())))
        .collect())
}

/// The packings `which` of `keys` (indices), read or made in parallel, largest first (the
/// batch ends sooner when the long jobs start early), each its own rayon leaf (a leaf runs its
/// items one after another); `None` for a packing not asked for.
pub fn make_packings(
    scenes: &[Scene],
    keys: &[PackingKey],
    which: &[usize],
) -> Vec<Option<Result<Packing>>> {
    let mut order: Vec<usize> = which.to_vec();
    order.sort_by_key(|&k| std::cmp::Reverse(keys[k].size()));
    let made: Vec<(usize, Result<Packing>)> = order
        .par_iter()
        .with_max_len(1)
        .map(|&k| {
            let key = &keys[k];
            (k, packing_for(&scenes[key.scene], key))
        })
        .collect();
    let mut out: Vec<Option<Result<Packing>>> = (0..keys.len()).map(|_| None).collect();
    for (k, p) in made {
        out[k] = Some(p);
    }
    out
}

/// The folders of every packing a scene (a variant) uses: its own (`packing.folders`) or
/// their cache folders under `cache`.
pub fn packing_dirs(sc: &Scene, cache: &Path) -> Vec<PathBuf> {
    scene_keys(0, sc, cache)
        .into_iter()
        .map(|k| k.dir)
        .collect()
}

/// The scene's first packing: its first folder, or its first `(N, Δφ, seed)` from `cache`
/// (generated when missing).
pub fn first_packing(sc: &Scene, cache: &Path) -> Result<Option<Packing>> {
    scene_keys(0, sc, cache)
        .first()
        .map(|key| packing_for(sc, key))
        .transpose()
}

/// Where the packing of `(n, dphi, seed)` of a scene is cached.
pub(super) fn packing_dir(sc: &Scene, n: usize, dphi: f64, seed: u64, cache: &Path) -> PathBuf {
    let schedule = sc.packing.anneal.map_or(String::new(), |a| {
        format!("_c{}h{}k{}", a.cycles, a.hold_steps, a.cool_steps)
    });
    cache.join(format!(
        "{}_{}{schedule}_{}_n{n}_dphi{dphi}_seed{seed}",
        sc.packing.law.name(),
        sc.packing.protocol.name(),
        sc.packing.dphi_convention.name()
    ))
}

/// The packing of `key` as `sc` asks: a given folder read as it is; a packing to be made read
/// from its folder when it is there and matches, else generated and written there.
fn packing_for(sc: &Scene, key: &PackingKey) -> Result<Packing> {
    let (n, dphi, seed) = match key.source {
        Source::Given => return crate::packing::read_packing(&key.dir),
        Source::Made { n, dphi, seed } => (n, dphi, seed),
    };
    let target = match sc.packing.dphi_convention {
        DphiConvention::OwnJammingPoint => Target::Dphi(dphi),
        _ => Target::Pressure(crate::packing::dphi::pressure_for(sc.packing.law, dphi)?),
    };
    if let Ok(p) = crate::packing::read_packing(&key.dir) {
        let m = &p.meta;
        if m.spec.n == n
            && m.spec.seed == seed
            && m.spec.law == sc.packing.law
            && m.spec.protocol == sc.packing.protocol
            && m.spec.wall == sc.packing.wall
            && m.spec.target == Some(target)
        {
            return Ok(p);
        }
    }
    let mut spec = PackingSpec::new(n, sc.packing.law, target);
    spec.seed = seed;
    spec.protocol = sc.packing.protocol;
    spec.wall = sc.packing.wall;
    if let Some(a) = sc.packing.anneal {
        spec.anneal.cycles = a.cycles;
        spec.anneal.hold_steps = a.hold_steps;
        spec.anneal.cool_steps = a.cool_steps;
    }
    let t0 = std::time::Instant::now();
    let mut p = generate(&spec, &mut ())?;
    p.meta.cost.seconds = t0.elapsed().as_secs_f64();
    crate::packing::write_packing(&key.dir, &p)?;
    Ok(p)
}
