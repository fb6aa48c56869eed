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
    /// How the relaxation path moved the coefficients, when the scene sampled path variants
    /// (`forcing.path_freezes`); then every coefficient above, pooled and per packing, is the
    /// mean over the paths.
    pub paths: Option<PathNoise>,
}

/// The path noise of a reading: the same relaxations on K paths (the scene's own and each
/// variant, a relaxation that did not run again on a variant taking its own path's row there).
/// With `c_{p,k}` a coefficient of packing p fitted alone on path k and k_p the packings with
/// every path fitted, σ_path² = Σ_p Var_k(c_{p,k}) / (K k_p²): the variance the path leaves in
/// the mean over packings of the path-averaged `c_p`. The pooled coefficient's uncertainty is
/// the largest of its regression error, the scatter of the path-averaged packings and σ_path
/// ([`pooled_uncertainty`]): the first two as before, the third so that three packings whose
/// path-averaged values happen to agree do not hide a path noise measured inside each.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathNoise {
    /// The paths, as `relaxations.csv` names them (`default` first).
    pub paths: Vec<String>,
    /// Relaxations of the reading's group run again on at least one variant (the others
    /// followed the same path on every variant).
    pub repeated: usize,
    /// Of those, relaxations whose outcome changed on some path: counted on one path and not
    /// on another, or counted on both with P_b or S_b apart by more than 1e-3 relative (and
    /// 1e-9 absolute: `crosscheck`'s rule for another minimum).
    pub changed: usize,
    /// σ_path of each coefficient (`None` where fewer than one packing had every path fitted).
    pub sigma: PathSigma,
    /// Each packing fitted alone on each path (`by_path[k]` in the order of `paths`).
    pub by_path: Vec<Vec<PackingFit>>,
}

/// The parts of a pooled coefficient's uncertainty with path variants ([`PathNoise`]):
/// σ = max(regression, packings, path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaSplit {
    pub sigma: f64,
    pub regression: f64,
    /// The standard error of the mean of the path-averaged packings (`None` below two).
    pub packings: Option<f64>,
    pub path: f64,
}

impl Fits {
    /// How the uncertainty of the coefficient `pick` reads splits, where path variants were
    /// sampled (`path` reads its σ_path); `None` on one path or where it was not fitted.
    pub fn sigma_split(
        &self,
        pick: impl Fn(&Coefficients) -> Option<Estimate>,
        path: impl Fn(&PathSigma) -> Option<f64>,
    ) -> Option<SigmaSplit> {
        let path = path(&self.paths.as_ref()?.sigma)?;
        let each: Vec<f64> = self
            .per_packing
            .iter()
            .filter_map(|p| pick(&p.coefficients).map(|e| e.value))
            .collect();
        Some(SigmaSplit {
            sigma: pick(&self.coefficients)?.stderr,
            regression: pick(&self.regression)?.stderr,
            packings: (each.len() >= 2).then(|| mean_se(&each).1),
            path,
        })
    }
}

/// σ_path of the coefficients of Eq. 2 ([`PathNoise`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct PathSigma {
    pub alpha: Option<f64>,
    pub b: Option<f64>,
    pub beta: Option<f64>,
    pub alpha_combined: Option<f64>,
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
    sampled_fits(&[rows.to_vec()], seeds, odd, shell, &Sampling::default())
}

/// Eq. 2 on `rows` pooled and on each of `seeds` alone.
fn fitted(
    rows: &[&Row],
    seeds: &std::collections::BTreeSet<u64>,
    odd: bool,
    shell: Shell,
) -> (Coefficients, Vec<PackingFit>) {
    let per_packing = seeds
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
    (coefficients(rows, odd, shell), per_packing)
}

/// Every coefficient slot of [`Coefficients`], for field-wise means.
const SLOTS: [fn(&Coefficients) -> Option<Estimate>; 6] = [
    |c| c.alpha,
    |c| c.gamma,
    |c| c.b,
    |c| c.beta,
    |c| c.c_iso,
    |c| c.alpha_combined,
];

/// The field-wise mean of `cs` (value and standard error; `None` where any is `None`).
fn mean_coefficients(cs: &[Coefficients]) -> Coefficients {
    let mean = |slot: fn(&Coefficients) -> Option<Estimate>| {
        let each: Option<Vec<Estimate>> = cs.iter().map(slot).collect();
        each.filter(|e| !e.is_empty()).map(|e| {
            if let [one] = e[..] {
                return one;
            }
            let n = e.len() as f64;
            estimate(
                e.iter().map(|x| x.value).sum::<f64>() / n,
                e.iter().map(|x| x.stderr).sum::<f64>() / n,
            )
        })
    };
    let [alpha, gamma, b, beta, c_iso, alpha_combined] = SLOTS.map(mean);
    Coefficients {
        alpha,
        gamma,
        b,
        beta,
        c_iso,
        alpha_combined,
    }
}

/// σ_path of one coefficient ([`PathNoise`]) from each packing's values on every path
/// (`by_packing[p][k]`).
fn sigma_path(by_packing: &[Vec<Option<f64>>]) -> Option<f64> {
    let full: Vec<Vec<f64>> = by_packing
        .iter()
        .filter_map(|v| v.iter().copied().collect::<Option<Vec<f64>>>())
        .filter(|v| v.len() >= 2)
        .collect();
    if full.is_empty() {
        return None;
    }
    let k = full[0].len() as f64;
    // Var_k with the k − 1 denominator: (SE of the mean)² · k
    let var: f64 = full.iter().map(|v| mean_se(v).1.powi(2) * k).sum();
    Some((var / k).sqrt() / full.len() as f64)
}

/// [`fits`] over the same relaxations on several paths (`paths[0]` the scene's own), with the
/// `(repeated, changed)` counts of [`PathNoise`]: every coefficient the mean over paths, the
/// pooled ones with the uncertainty of [`PathNoise`]. One path is [`fits`] as it always was.
fn sampled_fits(
    paths: &[Vec<&Row>],
    seeds: &std::collections::BTreeSet<u64>,
    odd: bool,
    shell: Shell,
    sampling: &Sampling,
) -> Fits {
    let each: Vec<(Coefficients, Vec<PackingFit>)> = paths
        .iter()
        .map(|rows| fitted(rows, seeds, odd, shell))
        .collect();
    let regression = mean_coefficients(&each.iter().map(|e| e.0).collect::<Vec<_>>());
    let per_packing: Vec<PackingFit> = (0..seeds.len())
        .map(|i| PackingFit {
            coefficients: mean_coefficients(
                &each.iter().map(|e| e.1[i].coefficients).collect::<Vec<_>>(),
            ),
            ..each[0].1[i].clone()
        })
        .collect();
    let path_sigma = |slot: fn(&Coefficients) -> Option<Estimate>| {
        sigma_path(
            &(0..seeds.len())
                .map(|i| {
                    each.iter()
                        .map(|e| slot(&e.1[i].coefficients).map(|x| x.value))
                        .collect()
                })
                .collect::<Vec<_>>(),
        )
    };
    let by_path = || each.iter().map(|e| e.1.clone()).collect();
    let noise = (paths.len() > 1).then(|| PathNoise {
        by_path: by_path(),
        paths: sampling.names.clone(),
        repeated: sampling.repeated,
        changed: sampling.changed,
        sigma: PathSigma {
            alpha: path_sigma(|c| c.alpha),
            b: path_sigma(|c| c.b),
            beta: path_sigma(|c| c.beta),
            alpha_combined: path_sigma(|c| c.alpha_combined),
        },
    });
    let pooled =
        |e: Option<Estimate>, pick: fn(&Coefficients) -> Option<Estimate>, path: Option<f64>| {
            let each: Vec<Estimate> = per_packing
                .iter()
                .filter_map(|p| pick(&p.coefficients))
                .collect();
            e.and_then(|e| pooled_uncertainty(e, &each, seeds.len()))
                .map(|e| match path {
                    Some(p) => estimate(e.value, e.stderr.max(p)),
                    None => e,
                })
        };
    let sigma = noise.as_ref().map(|n| n.sigma).unwrap_or_default();
    Fits {
        relaxations: paths[0].len(),
        coefficients: Coefficients {
            alpha: pooled(regression.alpha, |c| c.alpha, sigma.alpha),
            b: pooled(regression.b, |c| c.b, sigma.b),
            beta: pooled(regression.beta, |c| c.beta, sigma.beta),
            alpha_combined: pooled(
                regression.alpha_combined,
                |c| c.alpha_combined,
                sigma.alpha_combined,
            ),
            ..regression
        },
        regression,
        per_packing,
        paths: noise,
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

/// Fits of Eq. 2 per group, under every reading, on the scene's own path.
pub fn group_fits(sc: &Scene, rows: &[Row]) -> Result<Vec<GroupFit>> {
    group_fits_sampled(sc, rows, &[])
}

/// What identifies one relaxation across paths: its packing, kind, ring and forcing.
fn relaxation_id(r: &Row) -> (u64, Kind, [u64; 4]) {
    (
        r.seed,
        r.kind,
        [r.f0, r.f2, r.theta0.0, r.r_in].map(f64::to_bits),
    )
}

/// How a group's relaxations were sampled over paths ([`PathNoise`]).
#[derive(Debug, Clone, Default)]
struct Sampling {
    names: Vec<String>,
    repeated: usize,
    changed: usize,
}

/// Whether two rows of one relaxation on two paths ended alike: both not counted, or both
/// counted in the same minimum ([`super::same_values`] of P_b and S_b).
fn same_outcome(a: &Row, b: &Row) -> bool {
    let near = super::same_values;
    match (a.converged, b.converged) {
        (false, false) => true,
        (true, true) => {
            let (p, q) = (&a.response.stress, &b.response.stress);
            near(p.p_b, q.p_b) && near(p.s_b, q.s_b)
        }
        _ => false,
    }
}

/// The rows of group `g` (the scene's own path) on each path: the own path first, then each
/// variant of `path_rows` in order of first appearance, a relaxation not run again there
/// taking its own row.
fn paths_of<'a>(g: &[&'a Row], path_rows: &'a [Row]) -> (Vec<Vec<&'a Row>>, Sampling) {
    let ids: std::collections::BTreeSet<_> = g.iter().map(|r| relaxation_id(r)).collect();
    let mine: Vec<&Row> = path_rows
        .iter()
        .filter(|r| ids.contains(&relaxation_id(r)))
        .collect();
    let mut names: Vec<String> = Vec::new();
    for r in &mine {
        if !names.contains(&r.path) {
            names.push(r.path.clone());
        }
    }
    let mut paths = vec![g.to_vec()];
    for name in &names {
        let on: std::collections::BTreeMap<_, &Row> = mine
            .iter()
            .filter(|r| &r.path == name)
            .map(|r| (relaxation_id(r), *r))
            .collect();
        paths.push(
            g.iter()
                .map(|r| on.get(&relaxation_id(r)).copied().unwrap_or(r))
                .collect(),
        );
    }
    let repeated: std::collections::BTreeSet<_> = mine.iter().map(|r| relaxation_id(r)).collect();
    let changed = g
        .iter()
        .enumerate()
        .filter(|(i, r)| paths[1..].iter().any(|p| !same_outcome(r, p[*i])))
        .count();
    let mut all = vec![super::DEFAULT_PATH.to_string()];
    all.extend(names);
    (
        paths,
        Sampling {
            names: all,
            repeated: repeated.len(),
            changed,
        },
    )
}

/// [`group_fits`] with the rows of path variants (`path_rows`, [`PathNoise`]).
pub fn group_fits_sampled(sc: &Scene, rows: &[Row], path_rows: &[Row]) -> Result<Vec<GroupFit>> {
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
        let (paths, sampling) = paths_of(&g, path_rows);
        let only = |keep: fn(&Row) -> bool| -> Vec<Vec<&Row>> {
            paths
                .iter()
                .map(|p| p.iter().copied().filter(|r| keep(r)).collect())
                .collect()
        };
        let (converged, elastic) = (only(|r| r.converged), only(|r| r.elastic));
        let read = |rows: &[Vec<&Row>], odd: bool, shell: Shell| {
            sampled_fits(rows, &seeds, odd, shell, &sampling)
        };
        let paper = read(&converged, false, Shell::Boundary);
        let at_r_res = sc
            .ring
            .r_res_over_r_in
            .map(|_| read(&converged, false, Shell::Res));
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
            converged: converged[0].len(),
            elastic: elastic[0].len(),
            odd_term: read(&converged, true, Shell::Boundary),
            elastic_subset: read(&elastic, false, Shell::Boundary),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// σ_path² = Σ_p Var_k / (K k_p²): packings with values (1, 3) and (2, 2) on two paths
    /// give Var 2 and 0, so σ_path = √(2/2)/2 = 0.5; a packing missing a path is left out,
    /// and with no full packing there is none.
    #[test]
    fn sigma_path_is_the_path_variance_of_the_mean_over_packings() {
        let v = |x: &[Option<f64>]| x.to_vec();
        let s = sigma_path(&[v(&[Some(1.0), Some(3.0)]), v(&[Some(2.0), Some(2.0)])]).unwrap();
        assert!((s - 0.5).abs() < 1e-15, "{s}");
        let t = sigma_path(&[
            v(&[Some(1.0), Some(3.0)]),
            v(&[Some(2.0), Some(2.0)]),
            v(&[Some(9.0), None]),
        ])
        .unwrap();
        assert_eq!(s, t);
        assert_eq!(sigma_path(&[v(&[Some(1.0), None])]), None);
    }

    /// The field-wise mean of one set of coefficients is that set, bit for bit (a scene with one
    /// path fits as it always did).
    #[test]
    fn the_mean_of_one_path_is_that_path() {
        let c = Coefficients {
            alpha: Some(estimate(4180.3, 950.1)),
            b: Some(estimate(-0.0, 0.1)),
            ..Coefficients::default()
        };
        let m = mean_coefficients(&[c]);
        assert_eq!(m.alpha, c.alpha);
        assert!(m.b.unwrap().value.is_sign_negative());
        assert_eq!(m.beta, None);
    }
}
