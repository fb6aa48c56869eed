//! The fits of Eq. 2 per group of a scene's rows, under every reading ([`Fits`]).

use super::super::fit::{least_squares, mean_se};
use super::super::scene::Scene;
use super::{Kind, Row};
use crate::forcing::Ring;
use crate::theory::continuum::{alpha, PoissonMode, PowerLaw};
use crate::Result;
use serde::Serialize;

/// A fitted coefficient with its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    pub value: f64,
    pub stderr: f64,
}

/// The coefficients of Eq. 2 fitted on one set of rows, each from the rows of its kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Coefficients {
    /// Dipolar `α` of `P_b − P_l = [γ S_l +] α S_l²`.
    pub alpha: Option<Estimate>,
    /// The odd term γ (only with it free).
    pub gamma: Option<Estimate>,
    /// `S_b = (1 + B) S_l` over the dipolar rows.
    pub b: Option<Estimate>,
    /// Isotropic `β` of `P_b − P_l = [c P_l +] β P_l²`.
    pub beta: Option<Estimate>,
    /// The isotropic linear term c (only with it free).
    pub c_iso: Option<Estimate>,
    /// Combined (f0 = f2) `α'` of `P_b − P_l = [γ' S_l +] α' S_l²`.
    pub alpha_combined: Option<Estimate>,
}

/// One packing of a group fitted alone.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackingFit {
    pub seed: u64,
    pub relaxations: usize,
    pub coefficients: Coefficients,
}

/// The fits of one reading of a group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fits {
    /// Relaxations used.
    pub relaxations: usize,
    /// Pooled over the group's packings; α, B, β and α' carry [`pooled_uncertainty`].
    pub coefficients: Coefficients,
    /// The same with the regression's own standard errors.
    pub regression: Coefficients,
    /// Each packing fitted alone.
    pub per_packing: Vec<PackingFit>,
}

/// What groups a scene's relaxations: N, the scene's Δφ, and the ring as the scene gives it (a
/// ratio, exact for every packing, or an r_in).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GroupKey {
    pub n: usize,
    pub dphi_target: f64,
    pub ring: Ring,
}

/// Fits of one group (same N, Δφ and ring).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupFit {
    pub key: GroupKey,
    /// Mean Δφ of the group's packings under the scene's convention and from Z.
    pub dphi: f64,
    pub dphi_z: f64,
    pub r_in: f64,
    pub ratio: f64,
    pub packings: usize,
    pub relaxations: usize,
    pub converged: usize,
    pub elastic: usize,
    pub paper: Fits,
    pub odd_term: Fits,
    pub elastic_subset: Fits,
    pub at_r_res: Option<Fits>,
    /// Where the anisotropy `|S_b|/(|S_b| + |P_b|)` of the paper's fitted response falls to
    /// 1/2: `S_l = (1 + B)/α` (absent unless α > 0).
    pub s_l_half: Option<f64>,
    /// Eq. 4 with O'Hern's prefactors (Appendix B) at the group's Δφ and ratio, and at its Δφ
    /// from Z.
    pub alpha_theory: Option<f64>,
    pub alpha_theory_z: Option<f64>,
}

fn estimate(v: f64, se: f64) -> Estimate {
    Estimate {
        value: v,
        stderr: se,
    }
}

/// The uncertainty of a pooled coefficient: the larger of its regression standard error and
/// the standard error of the mean of the same coefficient fitted on each packing alone
/// (`SD/√k` over the k ≥ 2 packings that could be fitted). The regression's error treats every
/// relaxation as independent; relaxations of one packing share its disorder, so the scatter
/// between packings (the paper's Fig. 4 error bars: the spread across three simulations) is
/// usually the larger part. A group of `packings` ≥ 2 in which fewer than two packings could be
/// fitted alone has no estimate of that scatter, so its pooled coefficient is not reported
/// (`None`). A single packing keeps the regression's error.
pub fn pooled_uncertainty(
    pooled: Estimate,
    per_packing: &[Estimate],
    packings: usize,
) -> Option<Estimate> {
    match per_packing.len() {
        k if k >= 2 => {
            let values: Vec<f64> = per_packing.iter().map(|e| e.value).collect();
            Some(estimate(
                pooled.value,
                pooled.stderr.max(mean_se(&values).1),
            ))
        }
        _ if packings <= 1 => Some(pooled),
        _ => None,
    }
}

/// Which response a fit reads.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shell {
    Boundary,
    Res,
}

/// `(P_b, S_b)` of a row at `shell`.
fn shell_stress(r: &Row, shell: Shell) -> Option<(f64, f64)> {
    match shell {
        Shell::Boundary => Some((r.response.stress.p_b, r.response.stress.s_b)),
        Shell::Res => Some((r.response.stress.p_b_res?, r.response.stress.s_b_res?)),
    }
}

/// Least squares of `y` on `x²` (and `x` when `odd`): `(linear term, quadratic term)`.
fn quadratic(x: &[f64], y: &[f64], odd: bool) -> Option<(Option<Estimate>, Estimate)> {
    let sq: Vec<f64> = x.iter().map(|v| v * v).collect();
    if odd {
        let f = least_squares(&[x.to_vec(), sq], y).ok()?;
        Some((
            Some(estimate(f.coef[0], f.stderr[0])),
            estimate(f.coef[1], f.stderr[1]),
        ))
    } else {
        let f = least_squares(&[sq], y).ok()?;
        Some((None, estimate(f.coef[0], f.stderr[0])))
    }
}

/// The paper's dipolar fit `P_b − P_l = α S_l²` on `(S_l, P_b − P_l)` pairs (`None` when
/// under-determined).
pub fn paper_alpha(s_l: &[f64], dp: &[f64]) -> Option<Estimate> {
    quadratic(s_l, dp, false).map(|x| x.1)
}

/// The paper's `S_b = (1 + B) S_l` on `(S_l, S_b)` pairs, through the origin (`None` when
/// under-determined).
pub fn paper_b(s_l: &[f64], s_b: &[f64]) -> Option<Estimate> {
    least_squares(&[s_l.to_vec()], s_b)
        .ok()
        .map(|f| estimate(f.coef[0] - 1.0, f.stderr[0]))
}

/// Eq. 2 on one set of rows, each coefficient from the rows of its kind.
fn coefficients(rows: &[&Row], odd: bool, shell: Shell) -> Coefficients {
    let data = |k: Kind, x: fn(&Row) -> f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut out = (Vec::new(), Vec::new(), Vec::new());
        for r in rows.iter().filter(|r| r.kind == k) {
            if let Some((p_b, s_b)) = shell_stress(r, shell) {
                out.0.push(x(r));
                out.1.push(p_b - r.response.stress.p_l);
                out.2.push(s_b);
            }
        }
        out
    };
    let (s_l, dp, s_b) = data(Kind::Dipolar, |r| r.response.stress.s_l);
    let (gamma, alpha) = quadratic(&s_l, &dp, odd).unzip();
    let b = paper_b(&s_l, &s_b);
    let (p_l, dp_iso, _) = data(Kind::Isotropic, |r| r.response.stress.p_l);
    let (c_iso, beta) = quadratic(&p_l, &dp_iso, odd).unzip();
    let (s_c, dp_c, _) = data(Kind::Combined, |r| r.response.stress.s_l);
    let alpha_combined = quadratic(&s_c, &dp_c, odd).map(|x| x.1);
    Coefficients {
        alpha,
        gamma: gamma.flatten(),
        b,
        beta,
        c_iso: c_iso.flatten(),
        alpha_combined,
    }
}

/// Pooled fits of `rows` with [`pooled_uncertainty`], and each of `seeds` fitted alone.
fn fits(rows: &[&Row], seeds: &std::collections::BTreeSet<u64>, odd: bool, shell: Shell) -> Fits {
    let regression = coefficients(rows, odd, shell);
    let per_packing: Vec<PackingFit> = seeds
        .iter()
        .map(|&seed| {
            let own: Vec<&Row> = rows.iter().copied().filter(|r| r.seed == seed).collect();
            PackingFit {
                seed,
                relaxations: own.len(),
                coefficients: coefficients(&own, odd, shell),
            }
        })
        .collect();
    let pooled = |e: Option<Estimate>, pick: fn(&Coefficients) -> Option<Estimate>| {
        let each: Vec<Estimate> = per_packing
            .iter()
            .filter_map(|p| pick(&p.coefficients))
            .collect();
        e.and_then(|e| pooled_uncertainty(e, &each, seeds.len()))
    };
    Fits {
        relaxations: rows.len(),
        coefficients: Coefficients {
            alpha: pooled(regression.alpha, |c| c.alpha),
            b: pooled(regression.b, |c| c.b),
            beta: pooled(regression.beta, |c| c.beta),
            alpha_combined: pooled(regression.alpha_combined, |c| c.alpha_combined),
            ..regression
        },
        regression,
        per_packing,
    }
}

/// The group of a row: N, the scene's Δφ nearest its measured Δφ, and the ring as the scene
/// gives it.
fn group_key(sc: &Scene, r: &Row) -> GroupKey {
    let dphi_target = sc
        .packing
        .dphi
        .iter()
        .cloned()
        .min_by(|a, b| (a - r.dphi).abs().total_cmp(&(b - r.dphi).abs()))
        .unwrap_or(r.dphi);
    GroupKey {
        n: r.n,
        dphi_target,
        ring: r.ring,
    }
}

impl GroupKey {
    fn same(&self, o: &GroupKey) -> bool {
        self.n == o.n && self.dphi_target == o.dphi_target && self.ring == o.ring
    }
}

/// Fits of Eq. 2 per group, under every reading.
pub fn group_fits(sc: &Scene, rows: &[Row]) -> Result<Vec<GroupFit>> {
    let keys: Vec<GroupKey> = rows.iter().map(|r| group_key(sc, r)).collect();
    let mut groups: Vec<GroupKey> = Vec::new();
    for k in &keys {
        if !groups.iter().any(|g| g.same(k)) {
            groups.push(*k);
        }
    }
    let law = PowerLaw::of(sc.packing.law);
    let mut out = Vec::new();
    for key in groups {
        let g: Vec<&Row> = rows
            .iter()
            .zip(&keys)
            .filter(|(_, k)| k.same(&key))
            .map(|(r, _)| r)
            .collect();
        let seeds: std::collections::BTreeSet<u64> = g.iter().map(|r| r.seed).collect();
        let converged: Vec<&Row> = g.iter().copied().filter(|r| r.converged).collect();
        let elastic: Vec<&Row> = g.iter().copied().filter(|r| r.elastic).collect();
        let paper = fits(&converged, &seeds, false, Shell::Boundary);
        let at_r_res = sc
            .ring
            .r_res_over_r_in
            .map(|_| fits(&converged, &seeds, false, Shell::Res));
        let s_l_half = match (paper.coefficients.alpha, paper.coefficients.b) {
            (Some(a), Some(b)) if a.value > 0.0 => Some((1.0 + b.value) / a.value),
            _ => None,
        };
        let mean = |f: fn(&Row) -> f64| g.iter().map(|r| f(r)).sum::<f64>() / g.len() as f64;
        let (dphi, dphi_z, ratio) = (mean(|r| r.dphi), mean(|r| r.dphi_z), mean(|r| r.ratio));
        let theory = |d: f64| {
            alpha(&law, d, ratio * ratio, PoissonMode::Exact)
                .ok()
                .map(|a| a.alpha)
        };
        out.push(GroupFit {
            key,
            dphi,
            dphi_z,
            r_in: mean(|r| r.r_in),
            ratio,
            packings: seeds.len(),
            relaxations: g.len(),
            converged: converged.len(),
            elastic: elastic.len(),
            odd_term: fits(&converged, &seeds, true, Shell::Boundary),
            elastic_subset: fits(&elastic, &seeds, false, Shell::Boundary),
            paper,
            at_r_res,
            s_l_half,
            alpha_theory: theory(dphi),
            alpha_theory_z: theory(dphi_z),
        });
    }
    Ok(out)
}

/// The paper's reading of `rows` (Eq. 2 as written on every row given): pooled over `seeds`
/// with [`pooled_uncertainty`], and each packing alone.
pub fn paper_fits(rows: &[&Row], seeds: &std::collections::BTreeSet<u64>) -> Fits {
    fits(rows, seeds, false, Shell::Boundary)
}
