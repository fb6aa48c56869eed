//! Pressure and contact scaling with Δφ over independent packings (Appendix A's
//! `P/k ≈ 0.27 Δφ^{3/2}` and `Z − 4 ≈ 3.3 √Δφ`, O'Hern et al. 2003).

use crate::packing::{dphi::Z_ISOSTATIC, generate_series, Packing, PackingSpec};
use crate::theory::fit::{fit_power_law, PowerFit};
use crate::Result;
use rayon::prelude::*;
use serde::Serialize;

/// One packing of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScalingPoint {
    pub seed: u64,
    /// `φ − φ_J` of the packing's own jamming point.
    pub dphi: f64,
    /// That jamming point.
    pub phi_j: f64,
    pub pressure: f64,
    pub z_nonrattler: f64,
    pub n_rattlers: usize,
}

/// Fits of a sweep: `P = A Δφ^a` and `Z_nr − 4 = C Δφ^b`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScalingFit {
    pub pressure: PowerFit,
    pub contacts: PowerFit,
}

/// Packings of `spec` for every seed (in parallel) at every Δφ; one jamming search per seed.
pub fn sweep(spec: &PackingSpec, seeds: &[u64], dphis: &[f64]) -> Result<Vec<ScalingPoint>> {
    let points = sweep_with(spec, seeds, dphis, |_, _| Ok(()))?;
    Ok(points.into_iter().map(|(p, ())| p).collect())
}

/// [`sweep`], with `measure` run on every packing beside its point (on the seed's thread).
pub fn sweep_with<T: Send>(
    spec: &PackingSpec,
    seeds: &[u64],
    dphis: &[f64],
    measure: impl Fn(&Packing, &ScalingPoint) -> Result<T> + Sync,
) -> Result<Vec<(ScalingPoint, T)>> {
    let per_seed: Vec<Result<Vec<(ScalingPoint, T)>>> = seeds
        .par_iter()
        .map(|&seed| {
            let s = PackingSpec { seed, ..*spec };
            let packings = generate_series(&s, dphis, &mut ())?;
            packings
                .iter()
                .map(|p| {
                    let point = ScalingPoint {
                        seed,
                        dphi: p.meta.jamming_reference()?.1,
                        phi_j: p.meta.jamming_reference()?.0,
                        pressure: p.meta.state.pressure,
                        z_nonrattler: p.meta.state.z_nonrattler,
                        n_rattlers: p.meta.state.n_rattlers,
                    };
                    let m = measure(p, &point)?;
                    Ok((point, m))
                })
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    for r in per_seed {
        out.extend(r?);
    }
    Ok(out)
}

/// Pooled log–log fits of a sweep (points with `Z_nr ≤ 4` cannot enter the contact fit).
pub fn fit(points: &[ScalingPoint]) -> Result<ScalingFit> {
    let x: Vec<f64> = points.iter().map(|p| p.dphi).collect();
    let p: Vec<f64> = points.iter().map(|p| p.pressure).collect();
    let (xz, z): (Vec<f64>, Vec<f64>) = points
        .iter()
        .filter(|p| p.z_nonrattler > Z_ISOSTATIC)
        .map(|p| (p.dphi, p.z_nonrattler - Z_ISOSTATIC))
        .unzip();
    Ok(ScalingFit {
        pressure: fit_power_law(&x, &p)?,
        contacts: fit_power_law(&xz, &z)?,
    })
}
