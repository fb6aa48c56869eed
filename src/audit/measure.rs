//! What a measurement is given ([`Input`]: the data and its claim's record, whose estimands
//! it reads) and the helpers every claims module shares. Response claims read the fits of the
//! paper's reading ([`crate::experiments::run::Fits`]: every converged relaxation, Eq. 2 as
//! written), whose uncertainty includes the scatter between packings.

use super::claims::{Absence, Claim, Measured, Spread};
use super::data::{AuditData, SceneFailure, Variant};
use super::table::{At, Coefficient, Estimand, Reading, Record};
pub(super) use crate::experiments::fit::mean_se;
use crate::experiments::run::{Estimate, GroupFit, Kind, Row, SceneResult};

/// A measurement, or why there is none.
pub type Outcome = std::result::Result<Measured, Unmeasured>;

/// Why a claim has no honest measurement: its verdict is inconclusive and says this.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Unmeasured {
    /// A scene the claim needs is not there.
    #[error(transparent)]
    Scene(#[from] SceneFailure),
    /// The measurement itself could not be made or is not honest here (too few fits, a
    /// theory solver that failed, …).
    #[error("{0}")]
    Because(String),
    /// Another run measures it: why not this one, and the command that does.
    #[error("{why}")]
    OtherRun { why: String, command: &'static str },
    /// The protocol this run follows cannot measure it: why, with the evidence.
    #[error("{0}")]
    Protocol(String),
}

impl Unmeasured {
    /// What kind of absence this is, for the verdict and the tally.
    pub fn absence(&self) -> Absence {
        match self {
            Unmeasured::Scene(SceneFailure::NotInThisAudit { .. }) => {
                Absence::OtherRun("isojam audit --full".into())
            }
            Unmeasured::OtherRun { command, .. } => Absence::OtherRun((*command).into()),
            Unmeasured::Protocol(_) => Absence::Protocol,
            Unmeasured::Scene(SceneFailure::Failed { .. }) | Unmeasured::Because(_) => {
                Absence::Failed
            }
        }
    }
}

impl From<&str> for Unmeasured {
    fn from(why: &str) -> Self {
        Unmeasured::Because(why.into())
    }
}

impl From<String> for Unmeasured {
    fn from(why: String) -> Self {
        Unmeasured::Because(why)
    }
}

/// What one claim's measurement reads: the run's data, through the estimands of its record.
pub struct Input<'a> {
    pub data: &'a AuditData,
    pub record: &'static Record,
    /// The claims being judged (for a record's [`Record::paper_input`]).
    claims: &'a [Claim],
}

impl<'a> Input<'a> {
    /// The `k`-th estimand the record reads.
    pub fn read(&self, k: usize) -> std::result::Result<&'static Estimand, Unmeasured> {
        self.record.reads.get(k).ok_or_else(|| {
            Unmeasured::from(format!(
                "the claim table's record of `{}` reads no estimand {k}",
                self.record.id
            ))
        })
    }

    /// The scene of estimand `k`.
    pub fn scene(&self, k: usize) -> std::result::Result<&'a SceneResult, Unmeasured> {
        Ok(self.data.scene(self.read(k)?.scene)?)
    }

    /// The group estimand `k` names, found by its exact key.
    pub fn group(
        &self,
        k: usize,
    ) -> std::result::Result<(&'a SceneResult, &'a GroupFit), Unmeasured> {
        let e = self.read(k)?;
        let s = self.data.scene(e.scene)?;
        let f = match e.at {
            At::Ring(ratio) => group(s, ratio)?,
            At::Disks(n) => s.fits.iter().find(|f| f.key.n == n).ok_or_else(|| {
                Unmeasured::from(format!("scene {} has no group at N = {n}", e.scene))
            })?,
            At::Every => {
                return Err(Unmeasured::from(format!(
                    "`{}` reads every group of {}, not one",
                    self.record.id, e.scene
                )))
            }
        };
        Ok((s, f))
    }

    /// The coefficient estimand `k` reads.
    pub fn coefficient(&self, k: usize) -> std::result::Result<Coefficient, Unmeasured> {
        let id = self.record.id;
        self.read(k)?
            .coefficient
            .ok_or_else(|| Unmeasured::from(format!("`{id}` reads no coefficient at {k}")))
    }

    /// The converged relaxations estimand `k` reads (its kind, at its group's ring).
    pub fn rows(
        &self,
        k: usize,
    ) -> std::result::Result<(&'a SceneResult, Vec<&'a Row>), Unmeasured> {
        let kind = self.kind(k)?;
        let (scene, f) = self.group(k)?;
        let rows: Vec<&Row> = scene
            .rows
            .iter()
            .filter(|r| r.kind == kind && r.converged && (r.ratio - f.ratio).abs() < 1e-6 * f.ratio)
            .collect();
        if rows.is_empty() {
            return Err(Unmeasured::from(format!(
                "no converged {kind:?} relaxation in scene {} at r_out/r_in = {:.1}",
                scene.scene, f.ratio
            )));
        }
        Ok((scene, rows))
    }

    /// The kind of relaxations estimand `k` reads.
    pub fn kind(&self, k: usize) -> std::result::Result<Kind, Unmeasured> {
        match self.read(k)?.reading {
            Reading::Relaxations(kind) => Ok(kind),
            other => Err(Unmeasured::from(format!(
                "`{}` reads {other:?} at {k}, not relaxations",
                self.record.id
            ))),
        }
    }

    /// The paper's value of the record's [`Record::paper_input`] claim.
    pub fn paper_input(&self) -> std::result::Result<f64, Unmeasured> {
        let id = self.record.paper_input.ok_or_else(|| {
            Unmeasured::from(format!("`{}` takes no paper value", self.record.id))
        })?;
        self.claims
            .iter()
            .find(|c| c.id == id)
            .map(|c| c.paper_value)
            .ok_or_else(|| Unmeasured::from(format!("the claims judged have no `{id}`")))
    }
}

/// Measures the claim of `record` on `d`; `claims` are the claims being judged. A claim that
/// reads scenes is judged at the paper's sizes only, unless its record says any size.
pub fn measure(record: &'static Record, d: &AuditData, claims: &[Claim]) -> Outcome {
    if !record.reads.is_empty() && !record.any_size {
        paper_size(d, record)?;
    }
    (record.measure)(&Input {
        data: d,
        record,
        claims,
    })
}

/// An error as the text of an inconclusive verdict.
pub(super) fn err_text<E: std::fmt::Display>(e: E) -> Unmeasured {
    Unmeasured::Because(e.to_string())
}

/// A value with its uncertainty and evidence.
pub(super) fn measured(value: f64, uncertainty: f64, evidence: String) -> Outcome {
    Ok(Measured {
        value,
        uncertainty,
        evidence,
        spread: None,
    })
}

/// A value resting on packings: with the scatter between them (`spread`).
pub(super) fn measured_over(
    value: f64,
    uncertainty: f64,
    evidence: String,
    spread: Option<Spread>,
) -> Outcome {
    Ok(Measured {
        value,
        uncertainty,
        evidence,
        spread,
    })
}

/// CPU seconds per packing of one group of `scene`: its packings' generation and its
/// relaxations, as this run spent them, shared evenly between the scene's groups.
pub(super) fn cost_per_packing(scene: &SceneResult) -> f64 {
    let seeds: std::collections::BTreeSet<u64> = scene.rows.iter().map(|r| r.seed).collect();
    let shares = (seeds.len() * scene.fits.len()).max(1) as f64;
    (scene.seconds + scene.packing_seconds) / shares
}

/// The scatter of `values`, one per packing of `scene` (`None` below two).
pub(super) fn spread_of(scene: &SceneResult, values: &[f64]) -> Option<Spread> {
    (values.len() >= 2).then(|| Spread {
        sd: mean_se(values).1 * (values.len() as f64).sqrt(),
        packings: values.len(),
        cpu_seconds_per_packing: cost_per_packing(scene),
    })
}

/// Coefficient `c` of each packing of `f` fitted alone (the paper's reading).
pub(super) fn per_packing_values(f: &GroupFit, c: Coefficient) -> Vec<f64> {
    f.paper
        .per_packing
        .iter()
        .filter_map(|p| c.pick(&p.coefficients).map(|e| e.value))
        .collect()
}

/// Response claims are judged at the paper's sizes only: after a quick run, by the default
/// audit, or by `--full` for the claims on its scenes.
fn paper_size(d: &AuditData, record: &Record) -> std::result::Result<(), Unmeasured> {
    if d.variant == Variant::Quick {
        let command = if Variant::Paper.measures(record) {
            "isojam audit"
        } else {
            "isojam audit --full"
        };
        Err(Unmeasured::OtherRun {
            why: format!("measured on the quick scenes (smaller N and ring than the paper's): run `{command}` for the paper's sizes"),
            command,
        })
    } else {
        Ok(())
    }
}

/// What a group fit rests on, for the evidence column.
pub(super) fn describe(scene: &SceneResult, f: &GroupFit) -> String {
    format!(
        "scene {}: N = {}, Δφ = {:.4} (from P_init; {:.4} from Z), r_out/r_in = {:.1}, r_in = {:.2}, {} packings, {} of {} relaxations converged (paper's reading: all of them fitted)",
        scene.scene,
        f.key.n,
        f.dphi,
        f.dphi_z,
        f.ratio,
        f.r_in,
        f.packings,
        f.converged,
        f.relaxations
    )
}

/// The group of `scene` at r_out/r_in = `ratio` exactly (to 1e-6), or why there is none: a
/// claim never measures at another ring than it names.
pub(super) fn group(scene: &SceneResult, ratio: f64) -> std::result::Result<&GroupFit, Unmeasured> {
    scene
        .fits
        .iter()
        .find(|f| (f.ratio - ratio).abs() <= 1e-6 * ratio)
        .ok_or_else(|| {
            let have: Vec<String> = scene
                .fits
                .iter()
                .map(|f| format!("{:.3}", f.ratio))
                .collect();
            Unmeasured::from(format!(
                "scene {} has no group at r_out/r_in = {ratio} (its groups: {})",
                scene.scene,
                have.join(", ")
            ))
        })
}

/// The coefficient of estimand `k` in the paper's reading of its group, with what it rests on.
pub(super) fn paper_estimate(
    i: &Input,
    k: usize,
) -> std::result::Result<(Estimate, String), Unmeasured> {
    let (s, f) = i.group(k)?;
    let c = i.coefficient(k)?;
    let e = c.pick(&f.paper.coefficients).ok_or_else(|| {
        format!(
            "{} could not be fitted with an uncertainty: too few converged relaxations (two of its kind in each of at least two packings, to estimate the scatter between packings; {})",
            c.symbol(),
            describe(s, f)
        )
    })?;
    Ok((e, describe(s, f)))
}

/// The coefficient the record's first estimand names, as a measurement with the scatter of the
/// packings fitted alone.
pub(super) fn coefficient(i: &Input) -> Outcome {
    let (e, why) = paper_estimate(i, 0)?;
    let (s, f) = i.group(0)?;
    let c = i.coefficient(0)?;
    let each = per_packing_values(f, c);
    measured_over(
        e.value,
        e.stderr,
        format!(
            "{} = {} (packings alone: {}); {why}",
            c.symbol(),
            super::rounding::pm(e.value, e.stderr),
            each.iter()
                .map(|v| super::rounding::sig(*v, 3))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        spread_of(s, &each),
    )
}

/// `a/b` with first-order error propagation.
pub(super) fn ratio_of(a: Estimate, b: Estimate) -> Estimate {
    let r = a.value / b.value;
    Estimate {
        value: r,
        stderr: r.abs() * ((a.stderr / a.value).powi(2) + (b.stderr / b.value).powi(2)).sqrt(),
    }
}

/// The mean of `f` over each packing's rows, packing by packing (by seed).
pub(super) fn packing_means(rows: &[&Row], f: impl Fn(&Row) -> f64) -> Vec<f64> {
    let seeds: std::collections::BTreeSet<u64> = rows.iter().map(|r| r.seed).collect();
    seeds
        .iter()
        .map(|&s| {
            let v: Vec<f64> = rows.iter().filter(|r| r.seed == s).map(|r| f(r)).collect();
            v.iter().sum::<f64>() / v.len() as f64
        })
        .collect()
}

/// [`per_packing_mean`] of the rows of `scene` as a measurement with its scatter.
pub(super) fn packing_mean_measured(
    scene: &SceneResult,
    rows: &[&Row],
    f: impl Fn(&Row) -> f64,
    evidence: impl FnOnce(usize) -> String,
) -> Outcome {
    let means = packing_means(rows, f);
    let (m, se) = mean_se(&means);
    measured_over(m, se, evidence(means.len()), spread_of(scene, &means))
}
