//! Speed against accuracy of the α measurement: the Fig. 3b dipolar sweep (same
//! amplitudes, ring ratio and Δφ) rerun over settings of N, relative force tolerance, number of
//! packings and relaxation method; each point's CPU cost, its α and the error of that α
//! against the most accurate setting, and the Pareto front of cost against error.
//!
//! Cost is counted as the sum of the relaxations' seconds plus the generation seconds of the
//! packings the setting uses (as recorded when each packing was generated, so a packing shared
//! by several settings is charged to each of them).
//!
//! Settings relaxed by another engine ([`Engine::Lammps`]) are measured through an
//! [`ExternalEngine`] the caller supplies (the decks layer implements it for LAMMPS), so this
//! module does not depend on the decks.

use super::response::Method;
use super::run::run_scene;
use super::scene::Scene;
use crate::{IsojamError, Result};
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
}

impl Setting {
    /// A setting relaxed by isojam.
    pub fn isojam(n: usize, ftol: f64, packings: usize, method: Method) -> Self {
        Setting {
            n,
            ftol,
            packings,
            method,
            engine: Engine::Isojam,
        }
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
}

/// Measures a setting of another engine: the same dipolar sweep on the same packings (cached
/// under `out/packings/`), fitted as [`measure_setting`] does.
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
    /// Fitted α (NaN when no elastic dipolar relaxation was left to fit).
    pub alpha: f64,
    pub alpha_stderr: f64,
    /// Relaxation seconds plus packing-generation seconds.
    pub seconds: f64,
    /// `|α − α_ref|` against the [`reference`] point (NaN before [`judge`]).
    pub error: f64,
    /// Whether no other point is both cheaper and more accurate.
    pub pareto: bool,
}

/// The grid run for `reference/speed_accuracy.csv`: N ∈ {400, 700, 1700} × ftol ∈ {1e-6, 1e-9,
/// 1e-12} × packings ∈ {1, 3, 6} with FIRE; N ∈ {6700, 13000} (the paper's sizes) at ftol
/// 1e-9 with 1 and 3 packings (the packings of the S7 scene, shared in an audit); damped
/// dynamics at ftol 1e-6 with 3 packings at N ∈ {400, 700}; LAMMPS FIRE at ftol 1e-9 with 3
/// packings at N ∈ {400, 700} (run only where an [`ExternalEngine`] for it is given). Damped
/// dynamics is left out at 1e-9 and 1e-12: on the first N = 700 packing it did not reach
/// either within the 10⁶-iteration limit (17–32 s per relaxation, against ~0.02 s for FIRE),
/// so those points would only measure the iteration limit.
pub fn default_grid() -> Vec<Setting> {
    let mut out = Vec::new();
    for n in [400, 700, 1700] {
        for ftol in [1e-6, 1e-9, 1e-12] {
            for packings in [1, 3, 6] {
                out.push(Setting::isojam(n, ftol, packings, Method::Fire));
            }
        }
    }
    for n in [6700, 13000] {
        for packings in [1, 3] {
            out.push(Setting::isojam(n, 1e-9, packings, Method::Fire));
        }
    }
    for n in [400, 700] {
        out.push(Setting::isojam(
            n,
            1e-6,
            3,
            Method::parse("damped").expect("known method"),
        ));
    }
    for n in [400, 700] {
        out.push(Setting {
            engine: Engine::Lammps,
            ..Setting::isojam(n, 1e-9, 3, Method::Fire)
        });
    }
    out
}

/// A grid of a minute or so: N ∈ {300, 500}, ftol ∈ {1e-6, 1e-9}, 1 or 2 packings, FIRE,
/// damped dynamics at N = 500, ftol 1e-6, 2 packings, and LAMMPS FIRE at N = 300, ftol 1e-9,
/// 2 packings.
pub fn quick_grid() -> Vec<Setting> {
    let mut out = Vec::new();
    for n in [300, 500] {
        for ftol in [1e-6, 1e-9] {
            for packings in [1, 2] {
                out.push(Setting::isojam(n, ftol, packings, Method::Fire));
            }
        }
    }
    out.push(Setting::isojam(
        500,
        1e-6,
        2,
        Method::parse("damped").expect("known method"),
    ));
    out.push(Setting {
        engine: Engine::Lammps,
        ..Setting::isojam(300, 1e-9, 2, Method::Fire)
    });
    out
}

/// `base` (the Fig. 3b scene) with the setting's N, seeds 1..=packings, tolerance and method.
pub fn scene_for(base: &Scene, s: &Setting) -> Result<Scene> {
    if s.packings == 0 {
        return Err(IsojamError::invalid("packings", 0, ">= 1"));
    }
    let mut sc = base.clone();
    // α needs the dipolar sweep only
    sc.forcing.isotropic.clear();
    sc.forcing.combined.clear();
    sc.ring.r_res_over_r_in = None;
    sc.packing.n = vec![s.n];
    sc.packing.seeds = (1..=s.packings as u64).collect();
    sc.relax.ftol = s.ftol;
    sc.relax.method = s.method;
    sc.validate()?;
    Ok(sc)
}

/// Runs one setting (packings cached under `out/packings/`, shared between settings) and
/// returns its α, stderr and cost; `error` and `pareto` are left for [`judge`].
pub fn measure_setting(base: &Scene, s: &Setting, out: &Path) -> Result<Point> {
    let sc = scene_for(base, s)?;
    let r = run_scene(&sc, false, out, &|_, _| {})?;
    let fit = r.fits.first().and_then(|f| f.paper.coefficients.alpha);
    let relax_seconds: f64 = r.rows.iter().map(|row| row.seconds).sum();
    Ok(Point {
        setting: *s,
        alpha: fit.map_or(f64::NAN, |e| e.value),
        alpha_stderr: fit.map_or(f64::NAN, |e| e.stderr),
        seconds: relax_seconds + r.packing_seconds,
        error: f64::NAN,
        pareto: false,
    })
}

/// Runs every setting in order, calling `progress(done, total)` after each, then [`judge`]s.
/// A setting of another engine is measured by the matching engine of `external`, and left out
/// when none is given (e.g. `lmp` is not installed).
pub fn run_grid(
    base: &Scene,
    settings: &[Setting],
    out: &Path,
    external: &[&dyn ExternalEngine],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Point>> {
    let runnable: Vec<&Setting> = settings
        .iter()
        .filter(|s| s.engine == Engine::Isojam || external.iter().any(|e| e.engine() == s.engine))
        .collect();
    let mut points = Vec::with_capacity(runnable.len());
    for (k, s) in runnable.iter().enumerate() {
        let other = external
            .iter()
            .find(|e| s.engine != Engine::Isojam && e.engine() == s.engine);
        points.push(match other {
            Some(e) => e.measure(base, s, out)?,
            None => measure_setting(base, s, out)?,
        });
        progress(k + 1, runnable.len());
    }
    judge(&mut points);
    Ok(points)
}

/// Index of the most accurate setting: largest N, then tightest tolerance, then most
/// packings, then isojam FIRE over damped dynamics and LAMMPS (the production method); among
/// fitted points only.
pub fn reference(points: &[Point]) -> Option<usize> {
    let key = |p: &Point| {
        (
            p.setting.n,
            -p.setting.ftol,
            p.setting.packings,
            p.setting.method == Method::Fire && p.setting.engine == Engine::Isojam,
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
pub const CSV_HEADER: &str = "n,ftol,packings,method,alpha,alpha_stderr,seconds,error,pareto";

/// `speed_accuracy.csv`: one row per point (values exact, seconds to the millisecond).
pub fn to_csv(points: &[Point]) -> String {
    let mut s = format!("{CSV_HEADER}\n");
    for p in points {
        s.push_str(&format!(
            "{},{:e},{},{},{:?},{:?},{:.3},{:?},{}\n",
            p.setting.n,
            p.setting.ftol,
            p.setting.packings,
            p.setting.method_name(),
            p.alpha,
            p.alpha_stderr,
            p.seconds,
            p.error,
            p.pareto
        ));
    }
    s
}

/// Reads [`to_csv`]'s format; `origin` names the source in errors.
pub fn from_csv(text: &str, origin: &str) -> Result<Vec<Point>> {
    let bad = |line: usize, message: String| IsojamError::BadInput {
        path: origin.into(),
        message: format!("line {line}: {message}"),
    };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == CSV_HEADER => {}
        _ => return Err(bad(1, format!("expected header `{CSV_HEADER}`"))),
    }
    let mut out = Vec::new();
    for (k, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != 9 {
            return Err(bad(k + 1, format!("{} fields, expected 9", f.len())));
        }
        let num = |i: usize| -> Result<f64> {
            f[i].parse().map_err(|_| {
                bad(
                    k + 1,
                    format!("field {} = {:?} is not a number", i + 1, f[i]),
                )
            })
        };
        let int = |i: usize| -> Result<usize> {
            f[i].parse().map_err(|_| {
                bad(
                    k + 1,
                    format!("field {} = {:?} is not a count", i + 1, f[i]),
                )
            })
        };
        let (method, engine) =
            Setting::parse_method(f[3]).map_err(|e| bad(k + 1, e.to_string()))?;
        out.push(Point {
            setting: Setting {
                n: int(0)?,
                ftol: num(1)?,
                packings: int(2)?,
                method,
                engine,
            },
            alpha: num(4)?,
            alpha_stderr: num(5)?,
            seconds: num(6)?,
            error: num(7)?,
            pareto: f[8]
                .parse()
                .map_err(|_| bad(k + 1, format!("pareto = {:?} is not true/false", f[8])))?,
        });
    }
    Ok(out)
}

/// The committed run (`reference/speed_accuracy.csv`).
pub const REFERENCE_CSV: &str = include_str!("../../reference/speed_accuracy.csv");

/// Short text of a setting: `N = 700, ftol 1e-9, 3 packings, fire`.
pub fn describe(s: &Setting) -> String {
    format!(
        "N = {}, ftol {:e}, {} packing{}, {}",
        s.n,
        s.ftol,
        s.packings,
        if s.packings == 1 { "" } else { "s" },
        s.method_name()
    )
}
