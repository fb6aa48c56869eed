//! The packing cache of a batch: every packing a scene asks for, read from its cache folder
//! when it is there and matches the scene, else generated and written there.

use super::super::scene::Scene;
use crate::packing::dphi::DphiConvention;
use crate::packing::{generate, Packing, PackingSpec, Target};
use crate::Result;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// One packing of a batch: the scene that asks for it first (its packing table makes it), its
/// `(N, Δφ, seed)` and its cache folder.
#[derive(Debug, Clone, PartialEq)]
pub struct PackingKey {
    pub scene: usize,
    pub n: usize,
    pub dphi: f64,
    pub seed: u64,
    pub dir: PathBuf,
}

/// The `(N, Δφ, seed)` of every packing a scene (already a variant) uses, in the scene's order.
pub(super) fn packing_keys(sc: &Scene) -> Vec<(usize, f64, u64)> {
    let mut keys = Vec::new();
    for &n in &sc.packing.n {
        for &d in &sc.packing.dphi {
            for &seed in &sc.packing.seeds {
                keys.push((n, d, seed));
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
        for (n, dphi, seed) in packing_keys(sc) {
            let dir = packing_dir(sc, n, dphi, seed, cache);
            if !keys.iter().any(|k| k.dir == dir) {
                keys.push(PackingKey {
                    scene: i,
                    n,
                    dphi,
                    seed,
                    dir,
                });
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
    order.sort_by_key(|&k| std::cmp::Reverse(keys[k].n));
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

/// The cache folders of every packing a scene (a variant) uses.
pub fn packing_dirs(sc: &Scene, cache: &Path) -> Vec<PathBuf> {
    packing_keys(sc)
        .into_iter()
        .map(|(n, d, seed)| packing_dir(sc, n, d, seed, cache))
        .collect()
}

/// The packing of a scene's first `(N, Δφ, seed)` from `cache` (generated when missing).
pub fn first_packing(sc: &Scene, cache: &Path) -> Result<Option<Packing>> {
    packing_keys(sc)
        .first()
        .map(|&(n, dphi, seed)| {
            packing_for(
                sc,
                &PackingKey {
                    scene: 0,
                    n,
                    dphi,
                    seed,
                    dir: packing_dir(sc, n, dphi, seed, cache),
                },
            )
        })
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

/// The packing of `key` made as `sc` asks: read from its folder when it is there and matches,
/// else generated and written there.
fn packing_for(sc: &Scene, key: &PackingKey) -> Result<Packing> {
    let (n, seed) = (key.n, key.seed);
    let target = match sc.packing.dphi_convention {
        DphiConvention::OwnJammingPoint => Target::Dphi(key.dphi),
        _ => Target::Pressure(crate::packing::dphi::pressure_for(
            sc.packing.law,
            key.dphi,
        )?),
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
