//! Where the minimisers part (`isojam crosscheck`): every relaxation of a scene from the same
//! start state by isojam's FIRE and by a second engine ([`Against`]), and each pair classified
//! by where the two ended.
//!
//! Against LAMMPS, both engines relax the same packing with the same ring, amplitudes, edge
//! rule and absolute force threshold: isojam runs the scene as `isojam run` does, and LAMMPS
//! stops at the threshold isojam's relative tolerance resolved to in the same relaxation
//! ([`crate::forcing::RelaxationRecord::threshold`]). Each end state is measured with isojam's
//! observables ([`super::run::lammps_respond`]).
//!
//! Against the overdamped flow ([`crate::minimise::Overdamped`], the *inherent state* of each
//! start state, issue 37), both relax with the ring's membership frozen at the start state
//! ([`EdgeRule::Frozen`], the only edge rule the flow takes), so both minimise the same
//! energy, each to the scene's relative force tolerance; the flow runs with its default
//! tolerances and its tightened-tolerance check ([`crate::forcing::ToleranceCheck`]).
//!
//! A pair is classified by each engine's own counting (a relaxation counts when it converged
//! with the ring intact, [`super::run::Row::converged`]) and, when both count, by their end
//! states: the *same minimum* when P_b and S_b agree within [`SAME_RELATIVE`] relative or
//! [`SAME_ABSOLUTE`] absolute, a *different minimum* otherwise.

use super::engine::Engine;
use super::run::{
    group_fits, outcome_row, paper_alpha, paper_b, Estimate, FailedRelaxation, GroupFit, Kind, Row,
    SceneResult,
};
use super::scene::Scene;
use crate::forcing::{EdgeRule, Method, ToleranceCheck};
use crate::minimise::{OverdampedParams, Termination};
use crate::units::Degrees;
use crate::{IsojamError, Result};
use serde::Serialize;
use std::path::Path;

pub use super::run::{same_values, SAME_ABSOLUTE, SAME_RELATIVE};

mod committed;
mod starts;
pub use committed::{Committed, COMMITTED};
pub use starts::{process_cpu_seconds, Relaxed, Starts};

/// The engine isojam's FIRE is checked against (`--engines isojam,ENGINE`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Against {
    /// LAMMPS `min_style fire` on `ranks` MPI ranks, under the scene's edge rule.
    Lammps { ranks: usize },
    /// isojam's overdamped flow, both engines with the ring frozen ([`EdgeRule::Frozen`]).
    Overdamped,
}

impl Against {
    /// The engine lists [`Against::parse`] takes.
    pub const NAMES: &'static str = "isojam,lammps or isojam,overdamped";

    /// The second engine of `engines` ([`Against::NAMES`]); LAMMPS on `ranks` ≥ 1 ranks.
    pub fn parse(engines: &str, ranks: usize) -> Result<Against> {
        match engines {
            "isojam,lammps" => match Engine::parse("lammps", ranks)? {
                Engine::Lammps { ranks } => Ok(Against::Lammps { ranks }),
                Engine::Isojam => unreachable!("parsed as lammps"),
            },
            "isojam,overdamped" => Ok(Against::Overdamped),
            other => Err(IsojamError::invalid("engines", other, Against::NAMES)),
        }
    }

    /// `lammps` or `overdamped`: the suffix of its `crosscheck.csv` columns and its folder.
    pub fn name(self) -> &'static str {
        match self {
            Against::Lammps { .. } => "lammps",
            Against::Overdamped => "overdamped",
        }
    }

    /// `LAMMPS` or `overdamped`: its name in reports.
    pub fn label(self) -> &'static str {
        match self {
            Against::Lammps { .. } => "LAMMPS",
            Against::Overdamped => "overdamped",
        }
    }

    /// Checks, before any packing is made, that the engine can run here
    /// ([`Engine::check`]: LAMMPS's executable; the overdamped flow always can).
    pub fn check(self) -> Result<()> {
        match self {
            Against::Lammps { ranks } => Engine::Lammps { ranks }.check(),
            Against::Overdamped => Ok(()),
        }
    }

    /// The scenes of the pair from `scene` (already its variant): isojam's, and the second
    /// engine's, the same relaxations on one path each (the scene's path variants are not
    /// sampled: the pair compares engines from one start); against the overdamped flow, both
    /// with the ring frozen.
    pub fn scenes(self, scene: &Scene) -> (Scene, Scene) {
        let mut isojam = scene.clone();
        isojam.relax.engine = Engine::Isojam;
        isojam.forcing.path_freezes.clear();
        if self == Against::Overdamped {
            isojam.forcing.edge = EdgeRule::Frozen;
        }
        let mut other = isojam.clone();
        match self {
            Against::Lammps { ranks } => other.relax.engine = Engine::Lammps { ranks },
            Against::Overdamped => {
                other.relax.method = Method::Overdamped(OverdampedParams::default())
            }
        }
        (isojam, other)
    }
}

/// Where a pair of relaxations of one start state ended (`crosscheck.csv`'s `class`,
/// [`Class::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Class {
    /// Both count, P_b and S_b the same ([`same_values`]).
    SameMinimum,
    /// Both count, P_b or S_b not the same.
    DifferentMinimum,
    /// Only isojam's relaxation counts.
    CountedByIsojamOnly,
    /// Only the second engine's relaxation counts.
    CountedByOtherOnly,
    /// Neither counts (or neither could be measured).
    CountedByNeither,
}

impl Class {
    /// Every class, in the order of the report's table.
    pub const ALL: [Class; 5] = [
        Class::SameMinimum,
        Class::DifferentMinimum,
        Class::CountedByIsojamOnly,
        Class::CountedByOtherOnly,
        Class::CountedByNeither,
    ];

    /// Whether isojam's relaxation of the pair counts.
    pub fn isojam_counts(self) -> bool {
        matches!(
            self,
            Class::SameMinimum | Class::DifferentMinimum | Class::CountedByIsojamOnly
        )
    }

    /// Whether the second engine's relaxation of the pair counts.
    pub fn other_counts(self) -> bool {
        matches!(
            self,
            Class::SameMinimum | Class::DifferentMinimum | Class::CountedByOtherOnly
        )
    }

    /// Whether both relaxations of the pair count.
    pub fn both_count(self) -> bool {
        self.isojam_counts() && self.other_counts()
    }

    /// The name `crosscheck.csv` writes in a crosscheck against `against`
    /// (`counted_by_lammps_only` or `counted_by_overdamped_only` for the second engine's).
    pub fn name(self, against: Against) -> &'static str {
        match (self, against) {
            (Class::SameMinimum, _) => "same_minimum",
            (Class::DifferentMinimum, _) => "different_minimum",
            (Class::CountedByIsojamOnly, _) => "counted_by_isojam_only",
            (Class::CountedByOtherOnly, Against::Lammps { .. }) => "counted_by_lammps_only",
            (Class::CountedByOtherOnly, Against::Overdamped) => "counted_by_overdamped_only",
            (Class::CountedByNeither, _) => "counted_by_neither",
        }
    }
}

/// The class of a pair: each side's row when it could be measured.
pub fn classify(isojam: Option<&Row>, other: Option<&Row>) -> Class {
    match (
        isojam.filter(|r| r.converged),
        other.filter(|r| r.converged),
    ) {
        (Some(a), Some(b)) => {
            let (a, b) = (&a.response.stress, &b.response.stress);
            if same_values(a.p_b, b.p_b) && same_values(a.s_b, b.s_b) {
                Class::SameMinimum
            } else {
                Class::DifferentMinimum
            }
        }
        (Some(_), None) => Class::CountedByIsojamOnly,
        (None, Some(_)) => Class::CountedByOtherOnly,
        (None, None) => Class::CountedByNeither,
    }
}

/// One side of a pair: the row, or why the relaxation could not be measured.
pub type Side = std::result::Result<Row, FailedRelaxation>;

/// One relaxation of the scene by both engines (`other`: the second engine's).
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    pub seed: u64,
    pub f0: f64,
    pub f2: f64,
    pub theta0: Degrees,
    pub kind: Kind,
    pub isojam: Side,
    pub other: Side,
    pub class: Class,
}

impl Pair {
    /// The amplitude the pair is tabled under ([`amplitude`]).
    pub fn amplitude(&self) -> f64 {
        amplitude(self.kind, self.f0, self.f2)
    }

    /// What `crosscheck.csv` records of the pair.
    pub fn record(&self) -> PairRecord {
        let stress = |s: &Side| {
            s.as_ref().ok().map(|r| {
                let q = &r.response.stress;
                [q.p_l, q.s_l, q.p_b, q.s_b]
            })
        };
        let converged = |s: &Side| {
            s.as_ref()
                .is_ok_and(|r| r.response.relaxation.termination == Termination::Converged)
        };
        PairRecord {
            seed: self.seed,
            kind: self.kind,
            amplitude: self.amplitude(),
            class: self.class,
            isojam: stress(&self.isojam),
            other: stress(&self.other),
            converged: (converged(&self.isojam), converged(&self.other)),
        }
    }
}

/// The amplitude a pair is tabled under: |f2| of a dipolar or combined forcing, |f0| of an
/// isotropic one.
pub fn amplitude(kind: Kind, f0: f64, f2: f64) -> f64 {
    match kind {
        Kind::Isotropic => f0.abs(),
        Kind::Dipolar | Kind::Combined => f2.abs(),
    }
}

/// A pair as `crosscheck.csv` records it: what the report's table, fits and figure read, from
/// a run ([`Pair::record`]) or from a committed file ([`read_crosscheck_csv`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PairRecord {
    pub seed: u64,
    pub kind: Kind,
    /// [`amplitude`].
    pub amplitude: f64,
    pub class: Class,
    /// `[P_l, S_l, P_b, S_b]` of isojam's end state and of the second engine's, when measured.
    pub isojam: Option<[f64; 4]>,
    pub other: Option<[f64; 4]>,
    /// Whether each side's relaxation converged (forces balanced, wherever its forced disks
    /// went: what `--count converged` counts), isojam's then the second engine's.
    pub converged: (bool, bool),
}

/// Picks one side's `[P_l, S_l, P_b, S_b]` from a pair's record.
pub type Pick = fn(&PairRecord) -> Option<[f64; 4]>;
/// Whether a pair's side counts under a reading.
pub type Counts = fn(&PairRecord) -> bool;

/// α and B of Eq. 2 as the paper reads it (through the origin) over the dipolar pairs that
/// count, on one side: `(α, B, relaxations fitted)`.
pub fn dipolar_fit(
    pairs: &[&PairRecord],
    pick: Pick,
    counts: Counts,
) -> (Option<Estimate>, Option<Estimate>, usize) {
    let got: Vec<[f64; 4]> = pairs
        .iter()
        .filter(|p| p.kind == Kind::Dipolar && counts(p))
        .filter_map(|p| pick(p))
        .collect();
    let s_l: Vec<f64> = got.iter().map(|x| x[1]).collect();
    let dp: Vec<f64> = got.iter().map(|x| x[2] - x[0]).collect();
    let s_b: Vec<f64> = got.iter().map(|x| x[3]).collect();
    (paper_alpha(&s_l, &dp), paper_b(&s_l, &s_b), got.len())
}

/// Pairs of each class, by kind and amplitude in increasing order: `(kind, amplitude, counts
/// in the order of [`Class::ALL`])`.
pub fn class_table(pairs: &[PairRecord]) -> Vec<(Kind, f64, [usize; 5])> {
    let mut out: Vec<(Kind, f64, [usize; 5])> = Vec::new();
    for p in pairs {
        let (k, a) = (p.kind, p.amplitude);
        let i = Class::ALL
            .iter()
            .position(|&c| c == p.class)
            .expect("listed");
        match out.iter_mut().find(|(kk, aa, _)| *kk == k && *aa == a) {
            Some(row) => row.2[i] += 1,
            None => {
                let mut counts = [0; 5];
                counts[i] = 1;
                out.push((k, a, counts));
            }
        }
    }
    out.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    out
}

/// The pairs of a `crosscheck.csv` against `against` (`origin` names it in errors): the
/// columns by name, the second engine's with its suffix ([`Against::name`]); the kind from
/// which of f0 and f2 is non-zero.
pub fn read_crosscheck_csv(text: &str, origin: &str, against: Against) -> Result<Vec<PairRecord>> {
    let bad = |message: String| IsojamError::BadInput {
        path: origin.into(),
        message,
    };
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header = r.headers().map_err(|e| bad(e.to_string()))?.clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| bad(format!("no column {name}")))
    };
    let side = |who: &str| -> Result<[usize; 4]> {
        Ok([
            col(&format!("p_l_{who}"))?,
            col(&format!("s_l_{who}"))?,
            col(&format!("p_b_{who}"))?,
            col(&format!("s_b_{who}"))?,
        ])
    };
    let (seed, f0, f2, class) = (col("seed")?, col("f0")?, col("f2")?, col("class")?);
    let (mine, theirs) = (side("isojam")?, side(against.name())?);
    let ends = (
        col("termination_isojam")?,
        col(&format!("termination_{}", against.name()))?,
    );
    let mut out = Vec::new();
    for (k, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| bad(format!("row {}: {e}", k + 1)))?;
        let field = |i: usize| rec.get(i).unwrap_or("");
        let number = |i: usize| -> Result<f64> {
            field(i)
                .parse()
                .map_err(|_| bad(format!("row {}: `{}` is not a number", k + 1, field(i))))
        };
        let stress = |cols: [usize; 4]| -> Result<Option<[f64; 4]>> {
            if field(cols[0]).is_empty() {
                return Ok(None);
            }
            Ok(Some([
                number(cols[0])?,
                number(cols[1])?,
                number(cols[2])?,
                number(cols[3])?,
            ]))
        };
        let (a0, a2) = (number(f0)?, number(f2)?);
        let kind = match (a0 != 0.0, a2 != 0.0) {
            (true, false) => Kind::Isotropic,
            (false, _) => Kind::Dipolar,
            (true, true) => Kind::Combined,
        };
        let c = Class::ALL
            .into_iter()
            .find(|c| c.name(against) == field(class))
            .ok_or_else(|| bad(format!("row {}: no class `{}`", k + 1, field(class))))?;
        out.push(PairRecord {
            seed: field(seed)
                .parse()
                .map_err(|_| bad(format!("row {}: bad seed", k + 1)))?,
            kind,
            amplitude: amplitude(kind, a0, a2),
            class: c,
            isojam: stress(mine)?,
            other: stress(theirs)?,
            converged: (
                field(ends.0) == Termination::Converged.name(),
                field(ends.1) == Termination::Converged.name(),
            ),
        });
    }
    Ok(out)
}

/// A scene relaxed by both engines.
#[derive(Debug, Clone, PartialEq)]
pub struct Crosscheck {
    pub scene: String,
    pub quick: bool,
    /// The second engine.
    pub against: Against,
    /// Every relaxation pair, in the scene's order.
    pub pairs: Vec<Pair>,
    /// Each engine's run of the scene: its rows, failures and fits (each counting its own).
    pub isojam: SceneResult,
    pub other: SceneResult,
    /// Each engine's fits over the relaxations both count (the same start states and
    /// amplitudes on both sides).
    pub both_isojam: Vec<GroupFit>,
    pub both_other: Vec<GroupFit>,
    /// CPU seconds of the process (its threads and waited-for children, e.g. LAMMPS) while
    /// each engine relaxed, isojam's then the second's ([`process_cpu_seconds`]); `None`
    /// where the system does not say.
    pub cpu_seconds: Option<(f64, f64)>,
}

impl Crosscheck {
    /// Pairs of each class, by kind and amplitude ([`class_table`]).
    pub fn table(&self) -> Vec<(Kind, f64, [usize; 5])> {
        class_table(&self.records())
    }

    /// What `crosscheck.csv` records of every pair ([`Pair::record`]).
    pub fn records(&self) -> Vec<PairRecord> {
        self.pairs.iter().map(Pair::record).collect()
    }

    /// The second engine's wall seconds per relaxation over isojam's, on the same start
    /// states (each engine's relaxations run side by side on the same cores; unloading
    /// included).
    pub fn cost_ratio(&self) -> Option<f64> {
        let (a, b) = (
            seconds_per_relaxation(&self.isojam),
            seconds_per_relaxation(&self.other),
        );
        (a > 0.0).then(|| b / a)
    }

    /// The second engine's CPU seconds per relaxation over isojam's ([`Self::cpu_seconds`]
    /// over each engine's relaxations).
    pub fn cpu_ratio(&self) -> Option<f64> {
        let (a, b) = self.cpu_seconds?;
        let per = |s: f64, r: &SceneResult| s / r.rows.len().max(1) as f64;
        let (a, b) = (per(a, &self.isojam), per(b, &self.other));
        (a > 0.0).then(|| b / a)
    }
}

/// Wall seconds per measured relaxation of a run (its rows: the seconds of a relaxation that
/// could not be measured are not recorded), 0 without any.
pub fn seconds_per_relaxation(s: &SceneResult) -> f64 {
    s.seconds / s.rows.len().max(1) as f64
}

/// Runs `scene` (its `[quick]` variant when `quick`; packings under `cache`) with isojam and
/// with the engine `against` ([`Against::scenes`]) and pairs every relaxation. A quasistatic
/// ramp is refused (its steps start from each engine's own previous state, not the same one).
/// The second engine is checked before any packing is made.
pub fn crosscheck(
    scene: &Scene,
    quick: bool,
    cache: &Path,
    against: Against,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Crosscheck> {
    against.check()?;
    let (isojam, theirs) = against.scenes(&scene.variant(quick));
    let starts = Starts::of(&isojam, quick, cache)?;
    let own = starts.relax(&isojam, &|_| None, &|d, t| progress(d, 2 * t));
    let threshold = |t: usize| own.threshold(t);
    let other = starts.relax(&theirs, &threshold, &|d, t| progress(t + d, 2 * t));
    let pairs = starts.pairs((&isojam, &own), (&theirs, &other))?;
    let both = |pick: fn(&Pair) -> &Side| -> Vec<Row> {
        pairs
            .iter()
            .filter(|p| p.class.both_count())
            .filter_map(|p| pick(p).as_ref().ok().cloned())
            .collect()
    };
    Ok(Crosscheck {
        scene: isojam.name.clone(),
        quick,
        against,
        both_isojam: group_fits(&isojam, &both(|p| &p.isojam))?,
        both_other: group_fits(&theirs, &both(|p| &p.other))?,
        cpu_seconds: own.cpu_seconds.zip(other.cpu_seconds),
        isojam: starts.result(&isojam, own)?,
        other: starts.result(&theirs, other)?,
        pairs,
    })
}

impl Starts {
    /// Every relaxation pair of isojam's scene and the second engine's, classified, in the
    /// scene's order.
    pub fn pairs(
        &self,
        isojam: (&Scene, &Relaxed),
        other: (&Scene, &Relaxed),
    ) -> Result<Vec<Pair>> {
        let mut pairs = Vec::new();
        for (job, t) in &self.share.jobs {
            let p = self.have[job.packing].as_ref().expect("every packing had");
            let side = |(sc, r): (&Scene, &Relaxed)| -> Result<Side> {
                let s = r.steps[*t]
                    .as_ref()
                    .ok_or_else(|| IsojamError::MissingOutcomes {
                        scene: sc.name.clone(),
                        missing: 1,
                    })?;
                Ok(outcome_row(sc, p, job, s))
            };
            let (a, b) = (side(isojam)?, side(other)?);
            let key = match &a {
                Ok(r) => (r.seed, r.f0, r.f2, r.theta0),
                Err(f) => (f.seed, f.f0, f.f2, f.theta0),
            };
            pairs.push(Pair {
                seed: key.0,
                f0: key.1,
                f2: key.2,
                theta0: key.3,
                kind: job.kind,
                class: classify(a.as_ref().ok(), b.as_ref().ok()),
                isojam: a,
                other: b,
            });
        }
        Ok(pairs)
    }
}

/// One row of `crosscheck.csv` (serde writes the columns in this order; the second engine's
/// columns are named here for LAMMPS, [`crosscheck_csv`] renames them).
#[derive(Debug, Serialize)]
struct CsvPair {
    seed: u64,
    f0: f64,
    f2: f64,
    theta0: Degrees,
    p_l_isojam: Option<f64>,
    s_l_isojam: Option<f64>,
    p_b_isojam: Option<f64>,
    s_b_isojam: Option<f64>,
    termination_isojam: &'static str,
    ring_intact_isojam: Option<bool>,
    p_l_lammps: Option<f64>,
    s_l_lammps: Option<f64>,
    p_b_lammps: Option<f64>,
    s_b_lammps: Option<f64>,
    termination_lammps: &'static str,
    ring_intact_lammps: Option<bool>,
    class: &'static str,
    /// The overdamped flow's own convergence ([`tolerance_check`]); no column against LAMMPS.
    #[serde(
        rename = "tolerance_check_overdamped",
        skip_serializing_if = "Option::is_none"
    )]
    tolerance_check: Option<Option<&'static str>>,
}

/// The termination a side records: its relaxation's, or `failed` (could not be measured).
pub const FAILED: &str = "failed";

/// The `tolerance_check_overdamped` of an overdamped relaxation's record
/// ([`ToleranceCheck`]): `same` (converged in its tolerances), `changed`, `off` or
/// `unconverged` (not made); `None` when the relaxation records no check.
pub fn tolerance_check(c: Option<&ToleranceCheck>) -> Option<&'static str> {
    c.map(|c| match c {
        ToleranceCheck::Made { same: true, .. } => "same",
        ToleranceCheck::Made { same: false, .. } => "changed",
        ToleranceCheck::Off => "off",
        ToleranceCheck::Unconverged => "unconverged",
    })
}

/// `crosscheck.csv`: one row per pair, in the scene's order; a side that could not be measured
/// has its stresses and `ring_intact` empty and the termination [`FAILED`]. The second
/// engine's columns end in `_lammps` or `_overdamped` ([`Against::name`]); against the
/// overdamped flow a last column `tolerance_check_overdamped` ([`tolerance_check`], empty when
/// that side failed).
pub fn crosscheck_csv(c: &Crosscheck) -> Result<String> {
    type Columns = (
        Option<f64>,
        Option<f64>,
        Option<f64>,
        Option<f64>,
        &'static str,
        Option<bool>,
    );
    let side = |s: &Side| -> Columns {
        match s {
            Ok(r) => {
                let q = &r.response;
                (
                    Some(q.stress.p_l),
                    Some(q.stress.s_l),
                    Some(q.stress.p_b),
                    Some(q.stress.s_b),
                    q.relaxation.termination.name(),
                    Some(q.relaxation.ring_intact),
                )
            }
            Err(_) => (None, None, None, None, FAILED, None),
        }
    };
    let rows: Vec<CsvPair> = c
        .pairs
        .iter()
        .map(|p| {
            let a = side(&p.isojam);
            let b = side(&p.other);
            CsvPair {
                seed: p.seed,
                f0: p.f0,
                f2: p.f2,
                theta0: p.theta0,
                p_l_isojam: a.0,
                s_l_isojam: a.1,
                p_b_isojam: a.2,
                s_b_isojam: a.3,
                termination_isojam: a.4,
                ring_intact_isojam: a.5,
                p_l_lammps: b.0,
                s_l_lammps: b.1,
                p_b_lammps: b.2,
                s_b_lammps: b.3,
                termination_lammps: b.4,
                ring_intact_lammps: b.5,
                class: p.class.name(c.against),
                tolerance_check: (c.against == Against::Overdamped).then(|| {
                    p.other.as_ref().ok().and_then(|r| {
                        tolerance_check(r.response.relaxation.tolerance_check.as_ref())
                    })
                }),
            }
        })
        .collect();
    let text = crate::io::csv_string(&rows)?;
    let Some((header, body)) = text.split_once('\n') else {
        return Ok(text);
    };
    let suffix = format!("_{}", c.against.name());
    let header: Vec<String> = header
        .split(',')
        .map(|h| match h.strip_suffix("_lammps") {
            Some(stem) => format!("{stem}{suffix}"),
            None => h.to_string(),
        })
        .collect();
    Ok(format!("{}\n{body}", header.join(",")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_the_same_within_the_relative_or_the_absolute_tolerance() {
        assert!(same_values(1.0, 1.0 + 0.9e-3));
        assert!(!same_values(1.0, 1.0 + 1.1e-3));
        assert!(same_values(0.0, 0.9e-9));
        assert!(!same_values(0.0, 1.1e-9));
        assert!(!same_values(-1e-5, 1e-5));
    }

    #[test]
    fn class_names_are_the_csv_values() {
        let names = |a| Class::ALL.iter().map(|c| c.name(a)).collect::<Vec<_>>();
        assert_eq!(
            names(Against::Lammps { ranks: 1 }),
            [
                "same_minimum",
                "different_minimum",
                "counted_by_isojam_only",
                "counted_by_lammps_only",
                "counted_by_neither"
            ]
        );
        assert_eq!(names(Against::Overdamped)[3], "counted_by_overdamped_only");
    }

    #[test]
    fn engine_lists_parse_and_bad_ones_name_the_parameter() {
        assert_eq!(
            Against::parse("isojam,lammps", 2).unwrap(),
            Against::Lammps { ranks: 2 }
        );
        assert_eq!(
            Against::parse("isojam,overdamped", 1).unwrap(),
            Against::Overdamped
        );
        let e = Against::parse("lammps,isojam", 1).unwrap_err().to_string();
        assert!(e.contains("`engines`") && e.contains(Against::NAMES), "{e}");
        let e = Against::parse("isojam,lammps", 0).unwrap_err().to_string();
        assert!(e.contains("`ranks` = 0"), "{e}");
    }
}
