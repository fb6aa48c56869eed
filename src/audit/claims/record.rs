//! One claim's record ([`Record`]: where the report shows it, what it reads, how it is
//! measured) and what a measurement is given ([`Input`]: the data and its record) and gives
//! ([`Outcome`]: a [`Measured`] value, or why there is none).

use super::claim::{Absence, Claim, Measured};
use super::estimand::{At, Coefficient, Estimand, Precision, Reading, Section};
use crate::audit::figure::FigureId;
use crate::audit::run::{AuditData, SceneFailure, Variant};
use crate::experiments::run::{GroupFit, Kind, Row, SceneResult};
use crate::forcing::Ring;

/// The measurement of one claim, from the data and its record's estimands.
pub type Measure = fn(&Input) -> Outcome;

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
            At::Ring(ring) => group(s, ring)?,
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
            .filter(|r| r.kind == kind && r.converged && r.ring == f.key.ring)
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

/// Response claims are judged at the paper's sizes only: after a quick run, by the default
/// audit, or by `--full` for the claims on its scenes.
fn paper_size(d: &AuditData, record: &Record) -> std::result::Result<(), Unmeasured> {
    if d.variant == Variant::Quick {
        let command = if record.measured_by(Variant::Paper) {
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

/// One claim's record.
#[derive(Debug, Clone, Copy)]
pub struct Record {
    /// The claim's id in `reference/paper_claims.toml`.
    pub id: &'static str,
    pub section: Section,
    /// The figure that draws it (the report links its row there).
    pub figure: Option<FigureId>,
    /// One of the claims the report opens with.
    pub headline: bool,
    /// One of the claims `audit --decide` runs a second stage for.
    pub decide: bool,
    /// The precision the second stage is sized to reach on this claim, beside deciding it.
    pub precision: Option<Precision>,
    /// Judged at any scene size (a formula check on the relaxations); otherwise a claim that
    /// reads scenes is inconclusive on the quick ones.
    pub any_size: bool,
    /// The estimands it reads, in the order its measurement takes them.
    pub reads: &'static [Estimand],
    /// A claim whose paper value this measurement takes as an input (from the toml).
    pub paper_input: Option<&'static str>,
    pub measure: Measure,
}

impl Record {
    /// Whether a run of `variant` runs every scene this record reads.
    pub fn measured_by(&self, variant: Variant) -> bool {
        self.reads
            .iter()
            .all(|e| variant.scenes().contains(&e.scene))
    }

    pub(super) const fn new(id: &'static str, section: Section, measure: Measure) -> Record {
        Record {
            id,
            section,
            figure: None,
            headline: false,
            decide: false,
            precision: None,
            any_size: false,
            reads: &[],
            paper_input: None,
            measure,
        }
    }

    pub(super) const fn figure(mut self, f: FigureId) -> Record {
        self.figure = Some(f);
        self
    }

    pub(super) const fn reads(mut self, reads: &'static [Estimand]) -> Record {
        self.reads = reads;
        self
    }

    pub(super) const fn headline(mut self) -> Record {
        self.headline = true;
        self
    }

    pub(super) const fn decide(mut self) -> Record {
        self.decide = true;
        self
    }

    /// A decide claim whose second stage is also sized to measure it to `precision`.
    pub(super) const fn decide_to(mut self, precision: Precision) -> Record {
        self.decide = true;
        self.precision = Some(precision);
        self
    }

    pub(super) const fn any_size(mut self) -> Record {
        self.any_size = true;
        self
    }

    pub(super) const fn paper_input(mut self, id: &'static str) -> Record {
        self.paper_input = Some(id);
        self
    }
}

/// The group of `scene` at `ring` exactly (the ring as the scene states it), or why there is
/// none: a claim never measures at another ring than it names.
pub(super) fn group(scene: &SceneResult, ring: Ring) -> std::result::Result<&GroupFit, Unmeasured> {
    scene
        .fits
        .iter()
        .find(|f| f.key.ring == ring)
        .ok_or_else(|| {
            let have: Vec<String> = scene
                .fits
                .iter()
                .map(|f| format!("{:.3}", f.ratio))
                .collect();
            Unmeasured::from(format!(
                "scene {} has no group at r_out/r_in = {} (its groups: {})",
                scene.scene,
                ring.given(),
                have.join(", ")
            ))
        })
}
