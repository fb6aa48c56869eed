//! The records of a batch: a scene's rows from its jobs and their outcomes, `relaxations.csv`,
//! and where the relaxation seconds went.

use super::super::response::Response;
use super::super::scene::Scene;
use super::execute::{PathStep, Step};
use super::plan::{Job, Placed};
use super::{FailedRelaxation, Kind, Row, DEFAULT_PATH};
use crate::minimise::Termination;
use crate::observables::ring_response::Tails;
use crate::packing::Packing;
use crate::units::Degrees;
use crate::RecordedError;
use crate::Result;
use serde::Serialize;
use std::collections::BTreeMap;

/// The row of `job` of scene `sc` on packing `p` (placed `at`) on relaxation path `path`,
/// from its response.
fn row(sc: &Scene, p: &Packing, job: &Job, r: Response, seconds: f64, path: String) -> Row {
    let at = job.place(sc, p);
    Row {
        seed: p.meta.spec.seed,
        f0: at.f0,
        f2: at.f2,
        theta0: job.theta0,
        seconds,
        n: p.meta.spec.n,
        dphi: p
            .meta
            .dphi_as(sc.packing.dphi_convention)
            .unwrap_or(f64::NAN),
        dphi_z: p.meta.state.dphi_from_z.unwrap_or(f64::NAN),
        r_in: at.r_in,
        ratio: at.ratio,
        ring: job.ring,
        kind: job.kind,
        converged: sc.relax.count.counts(&r),
        elastic: r.is_elastic(sc.relax.elastic_min_kept),
        response: r,
        engine: sc.relax.engine,
        path,
    }
}

/// The row of `job` of scene `sc` on packing `p` from what its relaxation gave, or its record
/// as a relaxation that could not be measured.
pub fn outcome_row(
    sc: &Scene,
    p: &Packing,
    job: &Job,
    step: &Step,
) -> std::result::Result<Row, FailedRelaxation> {
    on_path(sc, p, job, step, DEFAULT_PATH.into())
}

/// [`outcome_row`] of a path variant of `job` ([`PathStep`]).
pub fn path_row(
    sc: &Scene,
    p: &Packing,
    job: &Job,
    variant: &PathStep,
) -> std::result::Result<Row, FailedRelaxation> {
    on_path(sc, p, job, &variant.step, variant.name())
}

/// [`outcome_row`] on path `path`.
fn on_path(
    sc: &Scene,
    p: &Packing,
    job: &Job,
    step: &Step,
    path: String,
) -> std::result::Result<Row, FailedRelaxation> {
    match &step.response {
        Ok(r) => Ok(row(sc, p, job, r.clone(), step.seconds, path)),
        Err(e) => Err(failure(sc, p, job, e.clone())),
    }
}

/// The record of `job` of scene `sc` on packing `p` that could not be measured.
fn failure(sc: &Scene, p: &Packing, job: &Job, error: RecordedError) -> FailedRelaxation {
    let at: Placed = job.place(sc, p);
    FailedRelaxation {
        seed: p.meta.spec.seed,
        f0: at.f0,
        f2: at.f2,
        theta0: job.theta0,
        r_in: at.r_in,
        error,
    }
}

/// One row of `relaxations.csv`: the columns first, then the scene's context (serde
/// writes them in this order; columns added later go at the end, so that readers by header
/// and by position both keep working).
#[derive(Debug, Serialize)]
struct CsvRow<'a> {
    seed: u64,
    f0: f64,
    f2: f64,
    p_l: f64,
    s_l: f64,
    p_b: f64,
    s_b: f64,
    offdiag_ratio: f64,
    n_l: usize,
    z_cons: f64,
    iterations: usize,
    max_force: f64,
    seconds: f64,
    n: usize,
    dphi: f64,
    r_in: f64,
    ratio: f64,
    kind: Kind,
    kept_fraction: f64,
    termination: Termination,
    rotation: f64,
    elastic: bool,
    max_displacement: f64,
    displacement_kurtosis: f64,
    displacement_tails: Option<Tails>,
    ks_gaussian: Option<f64>,
    ks_laplace: Option<f64>,
    residual_displacement: Option<f64>,
    residual_p_b: Option<f64>,
    residual_s_b: Option<f64>,
    /// Degrees, written as the bare number.
    theta0: Degrees,
    dphi_z: f64,
    converged: bool,
    p_b_res: Option<f64>,
    s_b_res: Option<f64>,
    engine: &'static str,
    path: &'a str,
}

/// `relaxations.csv`.
pub fn rows_csv<'a>(rows: impl IntoIterator<Item = &'a Row>) -> Result<String> {
    let records: Vec<CsvRow> = rows
        .into_iter()
        .map(|r| {
            let q = &r.response;
            CsvRow {
                seed: r.seed,
                f0: r.f0,
                f2: r.f2,
                p_l: q.stress.p_l,
                s_l: q.stress.s_l,
                p_b: q.stress.p_b,
                s_b: q.stress.s_b,
                offdiag_ratio: q.stress.offdiag_ratio,
                n_l: q.stress.n_l,
                z_cons: q.displacement.z_cons,
                iterations: q.relaxation.iterations,
                max_force: q.relaxation.max_force,
                seconds: r.seconds,
                n: r.n,
                dphi: r.dphi,
                r_in: r.r_in,
                ratio: r.ratio,
                kind: r.kind,
                kept_fraction: q.displacement.kept_fraction,
                termination: q.relaxation.termination,
                rotation: q.displacement.rotation,
                elastic: r.elastic,
                max_displacement: q.displacement.max_displacement,
                displacement_kurtosis: q.displacement.displacement_kurtosis,
                displacement_tails: q.displacement.displacement_tails.map(|t| t.verdict),
                ks_gaussian: q.displacement.displacement_tails.map(|t| t.ks_gaussian),
                ks_laplace: q.displacement.displacement_tails.map(|t| t.ks_laplace),
                residual_displacement: q.unloading.residual_displacement,
                residual_p_b: q.unloading.residual_p_b,
                residual_s_b: q.unloading.residual_s_b,
                theta0: r.theta0,
                dphi_z: r.dphi_z,
                converged: r.converged,
                p_b_res: q.stress.p_b_res,
                s_b_res: q.stress.s_b_res,
                engine: r.engine.name(),
                path: &r.path,
            }
        })
        .collect();
    crate::io::csv_string(&records)
}

/// Where the relaxation seconds of a run went: over its distinct relaxations (one shared by
/// several scenes counted once), the seconds of those that count ([`Row::converged`]: they
/// enter the fits) and of those that do not, by [`Termination`].
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct RelaxationTime {
    /// Distinct relaxations.
    pub relaxations: usize,
    /// Their seconds (summed over relaxations run side by side: CPU seconds).
    pub seconds: f64,
    /// Relaxations that do not count and their seconds.
    pub not_counting: usize,
    pub not_counting_seconds: f64,
    /// `(termination, relaxations, seconds)`, by termination name; a converged relaxation
    /// whose ring flowed is listed as `converged` and counted as not counting.
    pub by_termination: Vec<(String, usize, f64)>,
}

impl RelaxationTime {
    /// Of `rows` (of one or several scenes): rows with the same packing, ring, amplitudes,
    /// orientation and seconds are one relaxation shared by several scenes.
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a Row>) -> RelaxationTime {
        let mut seen = std::collections::BTreeSet::new();
        let mut by: BTreeMap<&'static str, (usize, f64)> = BTreeMap::new();
        let mut t = RelaxationTime::default();
        for r in rows {
            let key = (
                r.seed,
                r.n,
                [r.r_in, r.f0, r.f2, r.theta0.0, r.seconds, r.dphi].map(f64::to_bits),
            );
            if !seen.insert(key) {
                continue;
            }
            t.relaxations += 1;
            t.seconds += r.seconds;
            if !r.converged {
                t.not_counting += 1;
                t.not_counting_seconds += r.seconds;
            }
            let e = by
                .entry(r.response.relaxation.termination.name())
                .or_default();
            e.0 += 1;
            e.1 += r.seconds;
        }
        t.by_termination = by
            .into_iter()
            .map(|(k, (n, s))| (k.to_string(), n, s))
            .collect();
        t
    }

    /// Fraction of the seconds spent on relaxations that do not count (0 without any).
    pub fn not_counting_fraction(&self) -> f64 {
        if self.seconds > 0.0 {
            self.not_counting_seconds / self.seconds
        } else {
            0.0
        }
    }
}

impl std::fmt::Display for RelaxationTime {
    /// One line: `relaxation time: 192 distinct, 799.0 s; 411.0 s (51.4 %) on 80 that do not
    /// count; by termination: converged 150 (500.0 s), ...`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "relaxation time: {} distinct, {:.1} s; {:.1} s ({:.1} %) on {} that do not count; by termination:",
            self.relaxations,
            self.seconds,
            self.not_counting_seconds,
            100.0 * self.not_counting_fraction(),
            self.not_counting
        )?;
        for (k, n, s) in &self.by_termination {
            write!(f, " {k} {n} ({s:.1} s)")?;
        }
        Ok(())
    }
}
