//! Speed against accuracy of the audit's Fig. 3b estimand (α and B of Eq. 2, the paper's
//! reading: every converged relaxation with its ring intact, at r_out/r_in = 8, Δφ from
//! P_init, N = 6700 in the paper) rerun over settings of N, relative force tolerance, number
//! of packings, relaxation method and forcing design; each point's CPU cost, its α and B with
//! their standard errors (packing scatter included, as the audit's), the error of its α
//! against the most accurate setting, and the Pareto front of cost against error.
//!
//! Settings that differ only in their number of packings are one run: the run relaxes the
//! largest number, and a k-packing point is the fit on its first k seeds, costed with those
//! seeds' relaxations and packings only (what the k-packing setting alone would have spent).
//! Cost is the sum of the relaxations' seconds plus the generation seconds of the packings the
//! setting uses (as recorded when each packing was generated, so a packing shared by several
//! settings is charged to each of them).
//!
//! Settings relaxed by another engine ([`Engine::Lammps`]) are measured through an
//! [`ExternalEngine`] the caller supplies (the decks layer implements it for LAMMPS), so this
//! module does not depend on the decks.

use super::response::Method;
use super::run::{packing_dirs, paper_fits, run_scene, Kind};
use super::scene::Scene;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::path::Path;

/// Which engine relaxes a setting's responses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Engine {
    /// This crate's minimisers.
    #[default]
    Isojam,
    /// LAMMPS `min_style fire` on the generated ring decks (same packings, forcing, edge
    /// rule and absolute force threshold).
    Lammps,
}

/// What each packing of a setting relaxes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Design {
    /// The dipolar sweep of the Fig. 3b scene only, every amplitude with both signs: all that
    /// α and B read (what `audit --decide`'s second stage runs).
    #[default]
    Dipolar,
    /// The Fig. 3b scene's whole grid as the audit runs it (dipolar and isotropic sweeps, the
    /// shell at r_res): α and B read the same dipolar relaxations, the rest serves other claims.
    PaperGrid,
}

impl Design {
    /// The `design` column of the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Design::Dipolar => "dipolar",
            Design::PaperGrid => "paper-grid",
        }
    }

    fn parse(s: &str) -> Result<Design> {
        match s {
            "dipolar" => Ok(Design::Dipolar),
            "paper-grid" => Ok(Design::PaperGrid),
            _ => Err(IsojamError::invalid("design", s, "dipolar or paper-grid")),
        }
    }
}

/// One setting of the α measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    /// Disks per packing.
    pub n: usize,
    /// Relative force tolerance.
    pub ftol: f64,
    /// Packings (seeds 1..=packings).
    pub packings: usize,
    /// Relaxation method.
    pub method: Method,
    /// Engine that relaxes.
    pub engine: Engine,
    /// What each packing relaxes.
    pub design: Design,
}

impl Setting {
    /// A setting relaxed by isojam, dipolar design.
    pub fn isojam(n: usize, ftol: f64, packings: usize, method: Method) -> Self {
        Setting {
            n,
            ftol,
            packings,
            method,
            engine: Engine::Isojam,
            design: Design::Dipolar,
        }
    }

    /// A setting relaxed by isojam's damped dynamics, dipolar design.
    pub fn damped(n: usize, ftol: f64, packings: usize) -> Self {
        Setting::isojam(
            n,
            ftol,
            packings,
            Method::parse("damped").expect("known method"),
        )
    }

    /// A setting relaxed by LAMMPS FIRE, dipolar design.
    pub fn lammps(n: usize, ftol: f64, packings: usize) -> Self {
        Setting {
            engine: Engine::Lammps,
            ..Setting::isojam(n, ftol, packings, Method::Fire)
        }
    }

    /// The same setting with another design.
    pub fn with_design(self, design: Design) -> Self {
        Setting { design, ..self }
    }

    /// The `method` column of the CSV: `fire`, `damped`, or `lammps-fire`.
    pub fn method_name(&self) -> &'static str {
        match self.engine {
            Engine::Isojam => self.method.name(),
            Engine::Lammps => "lammps-fire",
        }
    }

    /// Reads [`Setting::method_name`] back as (method, engine).
    pub fn parse_method(s: &str) -> Result<(Method, Engine)> {
        match s {
            "lammps-fire" => Ok((Method::Fire, Engine::Lammps)),
            other => Method::parse(other)
                .map(|m| (m, Engine::Isojam))
                .map_err(|_| IsojamError::invalid("method", s, "fire, damped or lammps-fire")),
        }
    }

    /// The setting of the run that measures it: the same with `packings` packings.
    fn with_packings(self, packings: usize) -> Self {
        Setting { packings, ..self }
    }
}

/// Measures a setting of another engine: the same dipolar sweep on the same packings (cached
/// under `out/packings/`), fitted as [`measure_run`] does.
pub trait ExternalEngine {
    /// The engine measured.
    fn engine(&self) -> Engine;
    /// The setting's point (`error` and `pareto` left for [`judge`]).
    fn measure(&self, base: &Scene, setting: &Setting, out: &Path) -> Result<Point>;
}

/// One measured setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub setting: Setting,
    /// Fitted α (NaN when no converged dipolar relaxation was left to fit).
    pub alpha: f64,
    pub alpha_stderr: f64,
    /// Fitted B of `S_b = (1 + B) S_l` (NaN when none was left to fit).
    pub b: f64,
    pub b_stderr: f64,
    /// Relaxation seconds plus packing-generation seconds.
    pub seconds: f64,
    /// `|α − α_ref|` against the [`reference`] point (NaN before [`judge`]).
    pub error: f64,
    /// Whether no other point is both cheaper and more accurate.
    pub pareto: bool,
}

impl Point {
    /// A point of `setting` with the fitted (α, B), before [`judge`].
    pub fn fitted(
        setting: Setting,
        alpha: Option<super::run::Estimate>,
        b: Option<super::run::Estimate>,
        seconds: f64,
    ) -> Point {
        Point {
            setting,
            alpha: alpha.map_or(f64::NAN, |e| e.value),
            alpha_stderr: alpha.map_or(f64::NAN, |e| e.stderr),
            b: b.map_or(f64::NAN, |e| e.value),
            b_stderr: b.map_or(f64::NAN, |e| e.stderr),
            seconds,
            error: f64::NAN,
            pareto: false,
        }
    }

    /// `σ(α) √(CPU seconds)`: the standard error the setting's design would reach in one CPU
    /// second (σ ∝ 1/√cost when packings are added); smaller is a better design.
    pub fn sigma_root_cost(&self) -> f64 {
        self.alpha_stderr * self.seconds.sqrt()
    }
}

/// The grid run for `reference/speed_accuracy.csv`, all at the Fig. 3b scene's ring ratio and
/// Δφ from P_init. At the paper's N = 6700: isojam FIRE at the scenes' tolerance 1e-9 with the
/// dipolar design on 1, 3, 6 and 10 packings and with the paper's grid on 1 and 3; tolerances
/// 1e-6 and 1e-12 on 1 and 3 packings (the same packings, so their effect is free of sample
/// noise). Smaller systems, N = 700 and 1700, FIRE 1e-9 on 1, 3, 6 and 10 packings; damped
/// dynamics at N = 700, ftol 1e-6 on 3 packings (at 1e-9 it did not converge within its
/// 10⁶-iteration limit on the first 700-disk packing, 17–32 s per relaxation against ~0.02 s
/// for FIRE) and LAMMPS FIRE at N = 700, 1e-9, 3 packings (run only where an
/// [`ExternalEngine`] for it is given; at N = 300 it spent 4 s per relaxation, 40 times
/// isojam's, so a 6700-disk LAMMPS sweep does not fit beside the rest).
pub fn default_grid() -> Vec<Setting> {
    let fire = |n, ftol, k| Setting::isojam(n, ftol, k, Method::Fire);
    let mut out: Vec<Setting> = [1, 3, 6, 10].map(|k| fire(6700, 1e-9, k)).to_vec();
    out.extend([1, 3].map(|k| fire(6700, 1e-9, k).with_design(Design::PaperGrid)));
    for ftol in [1e-6, 1e-12] {
        out.extend([1, 3].map(|k| fire(6700, ftol, k)));
    }
    for n in [700, 1700] {
        out.extend([1, 3, 6, 10].map(|k| fire(n, 1e-9, k)));
    }
    out.push(Setting::damped(700, 1e-6, 3));
    out.push(Setting::lammps(700, 1e-9, 3));
    out
}

/// A grid of a minute or so: N ∈ {300, 500}, ftol ∈ {1e-6, 1e-9}, 1 or 2 packings, FIRE,
/// dipolar; the paper's grid at N = 300, ftol 1e-9, 2 packings; damped dynamics at N = 500,
/// ftol 1e-6, 2 packings; LAMMPS FIRE at N = 300, ftol 1e-9, 2 packings.
pub fn quick_grid() -> Vec<Setting> {
    let mut out = Vec::new();
    for n in [300, 500] {
        for ftol in [1e-6, 1e-9] {
            for packings in [1, 2] {
                out.push(Setting::isojam(n, ftol, packings, Method::Fire));
            }
        }
    }
    out.push(Setting::isojam(300, 1e-9, 2, Method::Fire).with_design(Design::PaperGrid));
    out.push(Setting::damped(500, 1e-6, 2));
    out.push(Setting::lammps(300, 1e-9, 2));
    out
}

/// `base` (the Fig. 3b scene) with the setting's N, seeds 1..=packings, tolerance, method and
/// design, on the scene's own path only.
pub fn scene_for(base: &Scene, s: &Setting) -> Result<Scene> {
    if s.packings == 0 {
        return Err(IsojamError::invalid("packings", 0, ">= 1"));
    }
    let mut sc = base.clone();
    // a setting is one method on one relaxation path (the path variants are the audit's)
    sc.forcing.path_freezes.clear();
    if s.design == Design::Dipolar {
        sc.forcing.isotropic.clear();
        sc.forcing.combined.clear();
        sc.ring.r_res_over_r_in = None;
    }
    sc.packing.n = vec![s.n];
    sc.packing.seeds = (1..=s.packings as u64).collect();
    sc.relax.ftol = s.ftol;
    sc.relax.method = s.method;
    sc.validate()?;
    Ok(sc)
}

/// Runs `run` (packings cached under `out/packings/`, shared between settings) and returns
/// the point of each of `ks` packings (each ≤ `run.packings`): the paper's fits on the
/// converged rows of seeds 1..=k, costed with those seeds' relaxations and packings;
/// `error` and `pareto` are left for [`judge`].
pub fn measure_run(base: &Scene, run: &Setting, ks: &[usize], out: &Path) -> Result<Vec<Point>> {
    let sc = scene_for(base, run)?;
    let r = run_scene(&sc, false, out, &|_, _| {})?;
    let generation: Vec<(u64, f64)> = sc
        .packing
        .seeds
        .iter()
        .zip(packing_dirs(&sc, &out.join("packings")))
        .map(|(&seed, dir)| Ok((seed, crate::packing::read_packing(&dir)?.meta.cost.seconds)))
        .collect::<Result<_>>()?;
    Ok(ks
        .iter()
        .map(|&k| {
            let seeds: BTreeSet<u64> = sc.packing.seeds.iter().copied().take(k).collect();
            let own: Vec<&super::run::Row> = r
                .rows
                .iter()
                .filter(|row| seeds.contains(&row.seed))
                .collect();
            let counted: Vec<&super::run::Row> = own
                .iter()
                .copied()
                .filter(|row| row.converged && row.kind == Kind::Dipolar)
                .collect();
            let fit = paper_fits(&counted, &seeds).coefficients;
            let seconds = own.iter().map(|row| row.seconds).sum::<f64>()
                + generation
                    .iter()
                    .filter(|(s, _)| seeds.contains(s))
                    .map(|(_, t)| t)
                    .sum::<f64>();
            Point::fitted(run.with_packings(k), fit.alpha, fit.b, seconds)
        })
        .collect())
}

/// Runs every setting, calling `progress(done, total)` after each run, then [`judge`]s; the
/// points come back in the order of `settings`. Isojam settings that differ only in their
/// packings are one run ([`measure_run`]). A setting of another engine is measured by the
/// matching engine of `external`, and left out when none is given (e.g. `lmp` is not
/// installed).
pub fn run_grid(
    base: &Scene,
    settings: &[Setting],
    out: &Path,
    external: &[&dyn ExternalEngine],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Point>> {
    let runnable: Vec<Setting> = settings
        .iter()
        .copied()
        .filter(|s| s.engine == Engine::Isojam || external.iter().any(|e| e.engine() == s.engine))
        .collect();
    // one run per setting but for its packings, measured at the largest
    let mut runs: Vec<(Setting, Vec<usize>)> = Vec::new();
    for s in &runnable {
        let key = s.with_packings(0);
        match runs.iter_mut().find(|(r, _)| r.with_packings(0) == key) {
            Some((r, ks)) => {
                r.packings = r.packings.max(s.packings);
                ks.push(s.packings);
            }
            None => runs.push((*s, vec![s.packings])),
        }
    }
    let mut measured: Vec<Point> = Vec::with_capacity(runnable.len());
    for (done, (run, ks)) in runs.iter().enumerate() {
        if run.engine == Engine::Isojam {
            measured.extend(measure_run(base, run, ks, out)?);
        } else {
            let e = external
                .iter()
                .find(|e| e.engine() == run.engine)
                .expect("runnable settings have an engine");
            for &k in ks {
                measured.push(e.measure(base, &run.with_packings(k), out)?);
            }
        }
        progress(done + 1, runs.len());
    }
    let mut points: Vec<Point> = runnable
        .iter()
        .filter_map(|s| measured.iter().find(|p| p.setting == *s).copied())
        .collect();
    judge(&mut points);
    Ok(points)
}

/// Index of the most accurate setting: largest N, then most packings, then tightest
/// tolerance, then isojam FIRE over damped dynamics and LAMMPS (the production method), then
/// the dipolar design (the same α as the paper's grid on the same packings); among fitted
/// points only.
pub fn reference(points: &[Point]) -> Option<usize> {
    let key = |p: &Point| {
        (
            p.setting.n,
            p.setting.packings,
            -p.setting.ftol,
            p.setting.method == Method::Fire && p.setting.engine == Engine::Isojam,
            p.setting.design == Design::Dipolar,
        )
    };
    (0..points.len())
        .filter(|&i| points[i].alpha.is_finite())
        .max_by(|&a, &b| {
            key(&points[a])
                .partial_cmp(&key(&points[b]))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
}

/// Pareto optimality of `(cost, error)` pairs: a pair is optimal when no other pair has cost
/// and error both no larger and at least one smaller. Pairs with a non-finite value are never
/// optimal and dominate nothing.
pub fn pareto_front(cost_error: &[(f64, f64)]) -> Vec<bool> {
    let ok = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    cost_error
        .iter()
        .map(|a| {
            ok(a)
                && !cost_error
                    .iter()
                    .any(|b| ok(b) && b.0 <= a.0 && b.1 <= a.1 && (b.0 < a.0 || b.1 < a.1))
        })
        .collect()
}

/// Fills `error` (against the [`reference`] point) and `pareto` of every point.
pub fn judge(points: &mut [Point]) {
    let Some(r) = reference(points) else {
        return;
    };
    let a_ref = points[r].alpha;
    for p in points.iter_mut() {
        p.error = (p.alpha - a_ref).abs();
    }
    let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p.seconds, p.error)).collect();
    for (p, on) in points.iter_mut().zip(pareto_front(&pairs)) {
        p.pareto = on;
    }
}

/// The default chosen from the front: the cheapest Pareto point that is as precise as the
/// reference (its own standard error no larger than the reference's) and within the
/// reference's standard error of it. A point with a larger stderr that lands near the
/// reference does so by chance and is not chosen.
pub fn chosen_default(points: &[Point]) -> Option<&Point> {
    let noise = points[reference(points)?].alpha_stderr;
    points
        .iter()
        .filter(|p| p.pareto && p.error <= noise && p.alpha_stderr <= noise)
        .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
}

/// The CSV header of [`to_csv`].
pub const CSV_HEADER: &str =
    "n,ftol,packings,method,design,alpha,alpha_stderr,b,b_stderr,seconds,error,pareto";

/// One line of `speed_accuracy.csv`.
#[derive(Debug, Serialize, Deserialize)]
struct CsvPoint {
    n: usize,
    ftol: f64,
    packings: usize,
    method: String,
    design: String,
    alpha: f64,
    alpha_stderr: f64,
    b: f64,
    b_stderr: f64,
    seconds: f64,
    error: f64,
    pareto: bool,
}

/// `speed_accuracy.csv`: one row per point (values exact, seconds to the millisecond).
pub fn to_csv(points: &[Point]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for p in points {
        w.serialize(CsvPoint {
            n: p.setting.n,
            ftol: p.setting.ftol,
            packings: p.setting.packings,
            method: p.setting.method_name().into(),
            design: p.setting.design.name().into(),
            alpha: p.alpha,
            alpha_stderr: p.alpha_stderr,
            b: p.b,
            b_stderr: p.b_stderr,
            seconds: (p.seconds * 1e3).round() / 1e3,
            error: p.error,
            pareto: p.pareto,
        })
        .map_err(|e| IsojamError::invalid("speed_accuracy.csv", e.to_string(), "a CSV row"))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| IsojamError::invalid("speed_accuracy.csv", e.to_string(), "a CSV"))?;
    Ok(String::from_utf8(bytes).expect("the csv writer writes UTF-8"))
}

/// Reads [`to_csv`]'s format; `origin` names the source in errors.
pub fn from_csv(text: &str, origin: &str) -> Result<Vec<Point>> {
    let bad = |line: usize, message: String| IsojamError::BadInput {
        path: origin.into(),
        message: format!("line {line}: {message}"),
    };
    if text.lines().next().map(str::trim) != Some(CSV_HEADER) {
        return Err(bad(1, format!("expected header `{CSV_HEADER}`")));
    }
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let mut out = Vec::new();
    for (k, row) in r.deserialize::<CsvPoint>().enumerate() {
        let line = k + 2;
        let c = row.map_err(|e| bad(line, e.to_string()))?;
        let (method, engine) =
            Setting::parse_method(&c.method).map_err(|e| bad(line, e.to_string()))?;
        let design = Design::parse(&c.design).map_err(|e| bad(line, e.to_string()))?;
        out.push(Point {
            setting: Setting {
                n: c.n,
                ftol: c.ftol,
                packings: c.packings,
                method,
                engine,
                design,
            },
            alpha: c.alpha,
            alpha_stderr: c.alpha_stderr,
            b: c.b,
            b_stderr: c.b_stderr,
            seconds: c.seconds,
            error: c.error,
            pareto: c.pareto,
        });
    }
    Ok(out)
}

/// The committed run (`reference/speed_accuracy.csv`).
pub const REFERENCE_CSV: &str = include_str!("../../reference/speed_accuracy.csv");

/// Short text of a setting: `N = 700, ftol 1e-9, 3 packings, fire, dipolar`.
pub fn describe(s: &Setting) -> String {
    format!(
        "N = {}, ftol {:e}, {} packing{}, {}, {}",
        s.n,
        s.ftol,
        s.packings,
        if s.packings == 1 { "" } else { "s" },
        s.method_name(),
        s.design.name()
    )
}
