//! FIRE against the reference (`isojam fire-reference`, issue 37 item 4): how FIRE's largest
//! step `dt_max` (`relax.fire_tmax`, a multiple of its initial step) and the moment its ring
//! freezes change the share of its relaxations that end in the inherent state — the overdamped
//! flow's end state from the same start ([`Against::Overdamped`], the ring frozen at the start
//! state) — and the α and B of Eq. 2 they give, against FIRE's cost per relaxation. The flow
//! relaxes every start state once; FIRE once per setting.
//!
//! With the ring frozen at the start ([`EdgeRule::Frozen`]) FIRE minimises the flow's energy, so
//! `same_minimum` says FIRE reached that energy's inherent state. Under a later freeze FIRE's
//! membership is the one of that moment of its own trajectory, which the flow does not share: it
//! ends in a minimum of another energy, and `same_minimum` then says whether its stresses still
//! agree with the frozen-ring reference (the flow takes only the frozen ring, so there is no
//! reference of that energy).

use super::crosscheck::{dipolar_fit, Against, Class, Counts, Pair, PairRecord, Starts};
use super::run::Estimate;
use super::scene::Scene;
use crate::forcing::EdgeRule;
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The committed run (`isojam fire-reference fig3b --quick --record .`).
pub const REFERENCE_FILE: &str = "reference/fire_reference.csv";

/// Its text.
pub const REFERENCE_CSV: &str = include_str!("../../reference/fire_reference.csv");

/// The caps the study runs unless told: no growth (1), 2.5, today's default (10) and 40
/// (`dt_max` = 0.1, 0.25, 1 and 4 for Hertz).
pub const DEFAULT_CAPS: [f64; 4] = [1.0, 2.5, 10.0, 40.0];

/// One FIRE setting: its cap `relax.fire_tmax` and its ring-edge rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FireSetting {
    pub tmax: f64,
    pub edge: EdgeRule,
}

/// The study's settings: each cap of `tmax` with the ring frozen at the start, then each edge
/// rule of `edges` at FIRE's default cap ([`crate::minimise::fire::DEFAULT_TMAX`]).
pub fn settings(tmax: &[f64], edges: &[EdgeRule]) -> Vec<FireSetting> {
    let frozen = tmax.iter().map(|&tmax| FireSetting {
        tmax,
        edge: EdgeRule::Frozen,
    });
    let freezes = edges.iter().map(|&edge| FireSetting {
        tmax: crate::minimise::fire::DEFAULT_TMAX,
        edge,
    });
    frozen.chain(freezes).collect()
}

/// The later freezes the study runs unless told: the path variants' moments (2000, 5000) and the
/// scene default's limit.
pub const DEFAULT_EDGES: &str =
    "dynamic-then-frozen:2000,dynamic-then-frozen:5000,dynamic-then-frozen:20000";

/// One FIRE setting against the flow, on every start state of the scene (one row of
/// `fire_reference.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CapRow {
    /// `relax.fire_tmax`: `dt_max` over the initial step.
    pub fire_tmax: f64,
    /// FIRE's largest step.
    pub dt_max: f64,
    /// FIRE's ring-edge rule (`frozen`: the flow's; else when its membership freezes).
    pub edge: String,
    /// Relaxation pairs (start states).
    pub relaxations: usize,
    /// Those FIRE counts (converged with the ring intact), those the flow counts.
    pub fire_counts: usize,
    pub flow_counts: usize,
    /// Pairs in which FIRE ends in the inherent state (`same_minimum`).
    pub inherent: usize,
    /// `inherent / relaxations`.
    pub share_inherent: f64,
    /// α and B of the paper's reading (through the origin) over the dipolar pairs both count,
    /// FIRE's and the flow's, with their regression standard errors; empty when fewer than two.
    pub alpha_fire: Option<f64>,
    pub alpha_fire_stderr: Option<f64>,
    pub alpha_flow: Option<f64>,
    pub b_fire: Option<f64>,
    pub b_flow: Option<f64>,
    /// Those dipolar pairs.
    pub dipolar_fitted: usize,
    /// FIRE's iterations per measured relaxation, mean and largest.
    pub iterations_mean: f64,
    pub iterations_max: usize,
    /// CPU seconds of the process per relaxation while FIRE ran (unloading included).
    pub cpu_seconds: f64,
}

/// The study's result: the scene, its size and each cap's row; the flow's CPU seconds per
/// relaxation.
#[derive(Debug, Clone, PartialEq)]
pub struct FireReference {
    pub scene: String,
    pub quick: bool,
    pub rows: Vec<CapRow>,
    pub flow_cpu_seconds: f64,
}

/// Runs the study on `scene` (its `[quick]` variant when `quick`, packings under `cache`) for
/// each FIRE setting (caps ≥ 1, as `relax.fire_tmax`; [`settings`]).
pub fn fire_reference(
    scene: &Scene,
    quick: bool,
    cache: &Path,
    settings: &[FireSetting],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<FireReference> {
    if settings.is_empty() {
        return Err(IsojamError::invalid(
            "tmax",
            "(none)",
            "at least one cap ≥ 1 or edge rule",
        ));
    }
    let mut fires = Vec::with_capacity(settings.len());
    for f in settings {
        let mut s = scene.variant(quick);
        s.relax.fire_tmax = Some(f.tmax);
        let (mut fire, _) = Against::Overdamped.scenes(&s);
        fire.set_edge(f.edge);
        // the scene's own checks of the cap (finite, ≥ 1) and of the edge rule
        fire.validate()?;
        fires.push(fire);
    }
    let (_, flow) = Against::Overdamped.scenes(&scene.variant(quick));
    let starts = Starts::of(&flow, quick, cache)?;
    let stages = settings.len() + 1;
    let flow_run = starts.relax(&flow, &|_| None, &|d, n| progress(d, stages * n));
    let per = |cpu: Option<f64>| cpu.unwrap_or(0.0) / starts.relaxations().max(1) as f64;
    let mut rows = Vec::with_capacity(settings.len());
    for (k, (fire, f)) in fires.iter().zip(settings).enumerate() {
        let own = starts.relax(fire, &|_| None, &|d, n| {
            progress((k + 1) * n + d, stages * n)
        });
        let pairs = starts.pairs((fire, &own), (&flow, &flow_run))?;
        let spec = super::run::response_spec(fire, starts.law(), 1.0, 0.0, 0.0);
        rows.push(cap_row(f, spec.fire.dt_max, &pairs, per(own.cpu_seconds)));
    }
    Ok(FireReference {
        scene: scene.name.clone(),
        quick,
        rows,
        flow_cpu_seconds: per(flow_run.cpu_seconds),
    })
}

/// One setting's row from its pairs against the flow.
fn cap_row(f: &FireSetting, dt_max: f64, pairs: &[Pair], cpu_seconds: f64) -> CapRow {
    let count = |f: fn(Class) -> bool| pairs.iter().filter(|p| f(p.class)).count();
    let iterations: Vec<usize> = pairs
        .iter()
        .filter_map(|p| p.isojam.as_ref().ok())
        .map(|r| r.response.relaxation.iterations)
        .collect();
    let records: Vec<PairRecord> = pairs.iter().map(Pair::record).collect();
    let all: Vec<&PairRecord> = records.iter().collect();
    let both: Counts = |p| p.class.both_count();
    let (alpha_fire, b_fire, dipolar_fitted) = dipolar_fit(&all, |p| p.isojam, both);
    let (alpha_flow, b_flow, _) = dipolar_fit(&all, |p| p.other, both);
    let value = |e: Option<Estimate>| e.map(|e| e.value);
    let inherent = count(|c| c == Class::SameMinimum);
    CapRow {
        fire_tmax: f.tmax,
        dt_max,
        edge: f.edge.to_string(),
        relaxations: pairs.len(),
        fire_counts: count(Class::isojam_counts),
        flow_counts: count(Class::other_counts),
        inherent,
        share_inherent: inherent as f64 / pairs.len().max(1) as f64,
        alpha_fire: value(alpha_fire),
        alpha_fire_stderr: alpha_fire.map(|e| e.stderr),
        alpha_flow: value(alpha_flow),
        b_fire: value(b_fire),
        b_flow: value(b_flow),
        dipolar_fitted,
        iterations_mean: iterations.iter().sum::<usize>() as f64 / iterations.len().max(1) as f64,
        iterations_max: iterations.iter().copied().max().unwrap_or(0),
        cpu_seconds,
    }
}
