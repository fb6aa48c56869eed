//! The paper's claims (`reference/paper_claims.toml`, embedded) and how a measurement is
//! judged against one, as a replication study (README, "Reading a verdict").
//!
//! Each claim declares its `test`; `m ± σ_m` is the measurement, `p` the paper's value, `tol`
//! the claim's tolerance (fixed from the paper's stated precision before measuring):
//! * [`ClaimTest::Sampled`] — a number the paper measured on its own `paper_n` realisations.
//!   Its sampling error, under the hypothesis that its packings scatter like ours, is
//!   `σ_paper = SD/√paper_n` with `SD` this run's between-packing standard deviation of the
//!   same estimand. The 95 % prediction interval for the paper's value is
//!   `m ± [2√(σ_m² + σ_paper²) + tol/2]` (`tol` is one unit of the printed value's last digit,
//!   half of it the rounding; Patil, Peng & Leek 2016). *Not reproduced*: `p` outside it.
//!   *Reproduced*: `p` inside **and** `σ_m ≤ σ_paper` (a replication at least as precise as the
//!   original). *Inconclusive*: otherwise.
//! * [`ClaimTest::Band`] — the paper asserts agreement within a margin: the band `p ± tol`.
//!   Two one-sided tests (Lakens 2017): *reproduced* iff the whole `m ± 2σ_m` lies inside the
//!   band, *not reproduced* iff it lies wholly outside, *inconclusive* otherwise.
//! * [`ClaimTest::Bound`] — a sign or an inequality (`comparison` `at_most`: `m ≤ p`, `below`:
//!   `m < p`, `above`: `m > p`): holds when the whole `m ± 2σ_m` lies on the paper's side,
//!   fails when it lies wholly on the other, inconclusive when it straddles `p`.
//! * [`ClaimTest::Exact`] — a number the paper derives from its own formulae (closed forms,
//!   counts): `tol` is the printed rounding, and a numerical method's σ must bound its own
//!   error. *Not reproduced*: `|m − p| > tol + 2σ_m`; *reproduced*: within it and
//!   `2σ_m ≤ tol`; *inconclusive* otherwise.
//!
//! A claim of kind *formula* evaluates the paper's own formula (it can only test arithmetic or
//! rounding); its verdicts read "formula agrees" / "formula disagrees" and are counted apart
//! from the reproductions. A claim of kind *convention* is a calibration the paper takes from
//! the literature (O'Hern et al.'s prefactors, with which it determines Δφ): its value depends on
//! a unit or stiffness convention, which the claim names (`convention`); its verdicts read
//! "convention agrees" / "convention differs" and are counted apart too.
//!
//! Two verdicts are not the engine's: [`Verdict::NotMeasured`], a claim this run has no
//! measurement of (with why, and the command that measures it when another run does), and
//! [`Verdict::PaperInconsistent`], a claim whose reading the paper fails on its own numbers
//! (`paper_inconsistent` in the toml states how; `tests/paper_own_numbers.rs` evaluates every
//! claim on the paper's own values). Both are counted apart, never as "not reproduced".
//!
//! For an inconclusive sampled or band claim, [`Judgement::packings_to_decide`] is the number
//! of packings at which the measurement would decide it, with `σ_m ∝ 1/√k` from the packings
//! it rests on (and the measured value unchanged).

use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// The claims file shipped with the binary.
pub const CLAIMS_TOML: &str = include_str!("../../../reference/paper_claims.toml");

/// What a claim tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClaimKind {
    /// A value measured here by simulation or an independent numerical method.
    Reproduction,
    /// The paper's own formula evaluated here: a check of arithmetic and rounding.
    Formula,
    /// A calibration the paper takes from the literature, whose value depends on the unit
    /// convention the claim names.
    Convention,
}

impl ClaimKind {
    /// Name in `claims.csv`.
    pub fn name(self) -> &'static str {
        match self {
            ClaimKind::Reproduction => "reproduction",
            ClaimKind::Formula => "formula",
            ClaimKind::Convention => "convention",
        }
    }
}

/// The statistical test that judges a claim (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClaimTest {
    /// A number the paper measured on its own realisations, judged with its sampling error.
    Sampled,
    /// Agreement within a margin fixed before measuring: an equivalence test.
    Band,
    /// A sign or an inequality.
    Bound,
    /// A number the paper derives from its own formulae, to its printed rounding.
    Exact,
}

impl ClaimTest {
    /// Name in `claims.csv`.
    pub fn name(self) -> &'static str {
        match self {
            ClaimTest::Sampled => "sampled",
            ClaimTest::Band => "band",
            ClaimTest::Bound => "bound",
            ClaimTest::Exact => "exact",
        }
    }
}

/// How a bound compares the measurement with the paper's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Comparison {
    /// Not a bound: the test compares values.
    #[default]
    Value,
    /// The paper says `m ≤ p`.
    AtMost,
    /// The paper says `m < p`.
    Below,
    /// The paper says `m > p`.
    Above,
}

/// One quantitative claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    pub id: String,
    pub source: String,
    pub wording: String,
    pub paper_value: f64,
    /// Relative unless `absolute`. Sampled: one unit of the printed value's last digit; band:
    /// the margin; exact: the printed rounding; bound: unused.
    pub tolerance: f64,
    #[serde(default)]
    pub absolute: bool,
    pub kind: ClaimKind,
    pub test: ClaimTest,
    #[serde(default)]
    pub comparison: Comparison,
    /// Sampled: the paper's sample size (its realisations of the estimand).
    #[serde(default)]
    pub paper_n: Option<u32>,
    /// Sampled: the sentence `paper_n` comes from, or the stated assumption where the paper is
    /// silent.
    #[serde(default)]
    pub paper_n_source: Option<String>,
    /// Convention claims: the unit or stiffness convention the paper's value depends on.
    #[serde(default)]
    pub convention: Option<String>,
    /// How the paper fails this claim's reading on its own numbers (its verdict is then
    /// [`Verdict::PaperInconsistent`], whatever the engine measures).
    #[serde(default)]
    pub paper_inconsistent: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ClaimsFile {
    version: u32,
    claim: Vec<Claim>,
}

/// Parses a claims file and checks that every claim's fields fit its test.
pub fn parse_claims(text: &str) -> Result<Vec<Claim>> {
    let f: ClaimsFile = toml::from_str(text).map_err(|e| IsojamError::BadInput {
        path: "paper_claims.toml".into(),
        message: e.to_string(),
    })?;
    if f.version != 3 {
        return Err(IsojamError::invalid("version", f.version, "3"));
    }
    for c in &f.claim {
        c.check()?;
    }
    Ok(f.claim)
}

impl Claim {
    /// The fields a claim's test needs are there, and no others.
    fn check(&self) -> Result<()> {
        let bad = |message: String| {
            Err(IsojamError::BadInput {
                path: "paper_claims.toml".into(),
                message: format!("claim `{}`: {message}", self.id),
            })
        };
        let bound = self.comparison != Comparison::Value;
        if (self.test == ClaimTest::Bound) != bound {
            return bad(format!(
                "test `{}` with comparison {:?}: a bound needs `comparison` (at_most, below, above), other tests none",
                self.test.name(),
                self.comparison
            ));
        }
        let sampled = self.test == ClaimTest::Sampled;
        match (sampled, self.paper_n, &self.paper_n_source) {
            (true, Some(n), Some(_)) if n >= 1 => {}
            (true, _, _) => {
                return bad("a sampled claim needs paper_n ≥ 1 and paper_n_source".into())
            }
            (false, None, None) => {}
            (false, _, _) => return bad("paper_n belongs to sampled claims only".into()),
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return bad(format!("tolerance {} must be ≥ 0", self.tolerance));
        }
        if (self.kind == ClaimKind::Convention) != self.convention.is_some() {
            return bad("a convention claim names its `convention`, other kinds none".into());
        }
        if self
            .paper_inconsistent
            .as_deref()
            .is_some_and(str::is_empty)
        {
            return bad("`paper_inconsistent` must say how the paper fails its own numbers".into());
        }
        Ok(())
    }
}

/// The scatter between packings of the estimand a measurement reads, and what a packing
/// costs: what [`ClaimTest::Sampled`] needs for the paper's sampling error, and what
/// [`Judgement::packings_to_decide`] projects from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Standard deviation of the estimand between packings (each fitted or averaged alone).
    pub sd: f64,
    /// Packings the measurement rests on.
    pub packings: usize,
    /// CPU seconds per packing of the scene that measured it (its generation and its
    /// relaxations), as this run spent them.
    pub cpu_seconds_per_packing: f64,
}

/// A measured value with its standard uncertainty and where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    pub value: f64,
    pub uncertainty: f64,
    pub evidence: String,
    /// The between-packing scatter, where the measurement rests on packings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread: Option<Spread>,
    /// The part of `uncertainty` the relaxation path leaves, where the run sampled path
    /// variants of the relaxations it rests on ([`crate::experiments::run::PathNoise`]);
    /// `uncertainty` is at least this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_path: Option<f64>,
}

impl Measured {
    /// The same with `sigma_path` set (to a part of the uncertainty, in its units).
    pub fn with_sigma_path(self, sigma_path: Option<f64>) -> Measured {
        Measured { sigma_path, ..self }
    }
}

/// Why a run has no measurement of a claim.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Absence {
    /// Another run measures it: the command (`isojam audit --full` for the scenes of `--full`,
    /// `isojam audit` for a claim the quick scenes cannot measure).
    OtherRun(String),
    /// The protocol this run follows cannot measure it (the reason says why, with the evidence).
    Protocol,
    /// Its measurement failed in this run (a scene that did not run, too few converged
    /// relaxations for a fit, …).
    Failed,
}

/// The verdict on a claim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Verdict {
    Reproduced,
    NotReproduced,
    /// A measurement the test could not decide; the reason.
    Inconclusive(String),
    /// No measurement in this run: why, and what would measure it.
    NotMeasured {
        why: String,
        absence: Absence,
    },
    /// The paper fails this claim's reading on its own numbers: how (from the toml), and the
    /// engine's measurement judged by the claim's test.
    PaperInconsistent(String),
}

impl Verdict {
    /// Label used in reports for a claim of `kind`.
    pub fn label(&self, kind: ClaimKind) -> &'static str {
        match (self, kind) {
            (Verdict::Reproduced, ClaimKind::Reproduction) => "reproduced",
            (Verdict::NotReproduced, ClaimKind::Reproduction) => "not reproduced",
            (Verdict::Reproduced, ClaimKind::Formula) => "formula agrees",
            (Verdict::NotReproduced, ClaimKind::Formula) => "formula disagrees",
            (Verdict::Reproduced, ClaimKind::Convention) => "convention agrees",
            (Verdict::NotReproduced, ClaimKind::Convention) => "convention differs",
            (Verdict::Inconclusive(_), _) => "inconclusive",
            (Verdict::NotMeasured { .. }, _) => "not measured",
            (Verdict::PaperInconsistent(_), _) => "paper inconsistent",
        }
    }

    /// The reason an undecided verdict gives (inconclusive, not measured, paper inconsistent).
    pub fn reason(&self) -> Option<&str> {
        match self {
            Verdict::Inconclusive(why)
            | Verdict::NotMeasured { why, .. }
            | Verdict::PaperInconsistent(why) => Some(why),
            _ => None,
        }
    }
}

/// A verdict with the numbers its test computed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judgement {
    pub verdict: Verdict,
    /// Sampled: the paper's sampling error `SD/√paper_n`.
    pub sigma_paper: Option<f64>,
    /// The interval the test compares: sampled, the prediction interval for the paper's value;
    /// otherwise `m ± 2σ_m`.
    pub interval: Option<(f64, f64)>,
    /// Inconclusive sampled or band claims: the packings at which σ_m would decide it.
    pub packings_to_decide: Option<usize>,
}

impl Judgement {
    fn new(verdict: Verdict, interval: (f64, f64)) -> Self {
        Judgement {
            verdict,
            sigma_paper: None,
            interval: Some(interval),
            packings_to_decide: None,
        }
    }

    /// Without a measurement: not measured, for `why`.
    pub fn unmeasured(why: String, absence: Absence) -> Self {
        Judgement {
            verdict: Verdict::NotMeasured { why, absence },
            sigma_paper: None,
            interval: None,
            packings_to_decide: None,
        }
    }

    /// Inconclusive for `why`, without an interval.
    fn undecided(why: String) -> Self {
        Judgement {
            verdict: Verdict::Inconclusive(why),
            sigma_paper: None,
            interval: None,
            packings_to_decide: None,
        }
    }
}

/// Packings at which an uncertainty `sigma` on `k` packings, falling as `1/√k`, reaches
/// `target` (`None` when it never can).
fn packings_for(spread: Option<Spread>, sigma: f64, target: f64) -> Option<usize> {
    let s = spread?;
    if !(target > 0.0 && s.packings > 0) {
        return None;
    }
    let k = (s.packings as f64 * (sigma / target).powi(2)).ceil();
    (k.is_finite() && k < 1e9).then(|| (k as usize).max(s.packings + 1))
}

impl Claim {
    /// The tolerance in the claim's units.
    pub fn absolute_tolerance(&self) -> f64 {
        if self.absolute {
            self.tolerance
        } else {
            self.tolerance * self.paper_value.abs()
        }
    }

    /// Judges a measurement by the claim's test (module documentation); a claim the paper fails
    /// on its own numbers is [`Verdict::PaperInconsistent`], with the test's verdict on the
    /// engine's measurement in its reason.
    pub fn judge(&self, m: &Measured) -> Judgement {
        let j = self.judge_engine(m);
        self.on_paper(j)
    }

    /// Without a measurement (`why`, `absence`): not measured, or paper inconsistent.
    pub fn unmeasured(&self, why: String, absence: Absence) -> Judgement {
        self.on_paper(Judgement::unmeasured(why, absence))
    }

    /// `j`, or paper inconsistent with `j`'s verdict named when the paper fails this reading.
    fn on_paper(&self, j: Judgement) -> Judgement {
        let Some(how) = &self.paper_inconsistent else {
            return j;
        };
        let engine = match j.verdict.reason() {
            Some(why) => format!("{} ({why})", j.verdict.label(self.kind)),
            None => j.verdict.label(self.kind).to_string(),
        };
        Judgement {
            verdict: Verdict::PaperInconsistent(format!(
                "the paper fails this reading on its own numbers: {how}. This run's measurement, by the claim's test: {engine}"
            )),
            ..j
        }
    }

    /// The claim's test on the engine's measurement alone (module documentation).
    pub fn judge_engine(&self, m: &Measured) -> Judgement {
        if !(m.value.is_finite() && m.uncertainty.is_finite() && m.uncertainty >= 0.0) {
            return Judgement::unmeasured(
                format!(
                    "the measurement is not finite: {} ± {}",
                    m.value, m.uncertainty
                ),
                Absence::Failed,
            );
        }
        let two_sigma = 2.0 * m.uncertainty;
        let interval = (m.value - two_sigma, m.value + two_sigma);
        let shown = crate::audit::rounding::pm(m.value, m.uncertainty);
        let (p, tol) = (self.paper_value, self.absolute_tolerance());
        match self.test {
            ClaimTest::Bound => {
                let holds = |v: f64| match self.comparison {
                    Comparison::AtMost => v <= p,
                    Comparison::Below => v < p,
                    _ => v > p,
                };
                let verdict = match (holds(interval.0), holds(interval.1)) {
                    (true, true) => Verdict::Reproduced,
                    (false, false) => Verdict::NotReproduced,
                    _ => Verdict::Inconclusive(format!(
                        "the 95 % interval of {shown} straddles the bound {p}"
                    )),
                };
                Judgement::new(verdict, interval)
            }
            ClaimTest::Exact => {
                let verdict = if (m.value - p).abs() > tol + two_sigma {
                    Verdict::NotReproduced
                } else if two_sigma <= tol {
                    Verdict::Reproduced
                } else {
                    Verdict::Inconclusive(format!(
                        "not decisive: 2σ = {two_sigma:.2e} exceeds the printed rounding {tol:.2e} ({shown})"
                    ))
                };
                Judgement::new(verdict, interval)
            }
            ClaimTest::Band => self.band(m, interval, &shown),
            ClaimTest::Sampled => self.sampled(m, &shown),
        }
    }

    /// Two one-sided tests against the band `p ± tol`.
    fn band(&self, m: &Measured, interval: (f64, f64), shown: &str) -> Judgement {
        let tol = self.absolute_tolerance();
        let (lo, hi) = (self.paper_value - tol, self.paper_value + tol);
        let verdict = if interval.0 >= lo && interval.1 <= hi {
            Verdict::Reproduced
        } else if interval.1 < lo || interval.0 > hi {
            Verdict::NotReproduced
        } else {
            Verdict::Inconclusive(format!(
                "the 95 % interval of {shown} is not wholly inside or outside the band [{}, {}]",
                crate::audit::rounding::sig(lo, 3),
                crate::audit::rounding::sig(hi, 3)
            ))
        };
        let decide = matches!(verdict, Verdict::Inconclusive(_))
            .then(|| {
                let distance = (m.value - lo).abs().min((m.value - hi).abs());
                packings_for(m.spread, m.uncertainty, distance / 2.0)
            })
            .flatten();
        Judgement {
            packings_to_decide: decide,
            ..Judgement::new(verdict, interval)
        }
    }

    /// The prediction interval for the paper's value, with its sampling error.
    fn sampled(&self, m: &Measured, shown: &str) -> Judgement {
        let Some(spread) = m.spread else {
            return Judgement::undecided(format!(
                "{shown}, but the run recorded no scatter between packings, which a sampled claim needs for the paper's own sampling error"
            ));
        };
        let n = self.paper_n.unwrap_or(1) as f64;
        let sigma_paper = spread.sd / n.sqrt();
        let half = 2.0 * m.uncertainty.hypot(sigma_paper) + self.absolute_tolerance() / 2.0;
        let interval = (m.value - half, m.value + half);
        let inside = (self.paper_value - m.value).abs() <= half;
        let precise = m.uncertainty <= sigma_paper * (1.0 + 1e-9);
        let verdict = match (inside, precise) {
            (false, _) => Verdict::NotReproduced,
            (true, true) => Verdict::Reproduced,
            (true, false) => Verdict::Inconclusive(format!(
                "the paper's value lies in the 95 % prediction interval, but σ_m = {} exceeds the paper's sampling error σ_paper = {} (SD {} between {} packings over √{})",
                crate::audit::rounding::sig(m.uncertainty, 2),
                crate::audit::rounding::sig(sigma_paper, 2),
                crate::audit::rounding::sig(spread.sd, 2),
                spread.packings,
                n
            )),
        };
        let decide = matches!(verdict, Verdict::Inconclusive(_))
            .then(|| packings_for(Some(spread), m.uncertainty, sigma_paper))
            .flatten();
        Judgement {
            verdict,
            sigma_paper: Some(sigma_paper),
            interval: Some(interval),
            packings_to_decide: decide,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rstest::rstest;

    fn claim(test: ClaimTest, comparison: Comparison) -> Claim {
        Claim {
            id: "t".into(),
            source: "test".into(),
            wording: "test".into(),
            paper_value: 100.0,
            tolerance: 10.0,
            absolute: true,
            kind: ClaimKind::Reproduction,
            test,
            comparison,
            paper_n: (test == ClaimTest::Sampled).then_some(4),
            paper_n_source: (test == ClaimTest::Sampled).then(|| "test".into()),
            convention: None,
            paper_inconsistent: None,
        }
    }

    fn m(value: f64, uncertainty: f64, sd: Option<f64>) -> Measured {
        Measured {
            value,
            uncertainty,
            evidence: String::new(),
            spread: sd.map(|sd| Spread {
                sd,
                packings: 4,
                cpu_seconds_per_packing: 10.0,
            }),
            sigma_path: None,
        }
    }

    fn label(test: ClaimTest, c: Comparison, value: f64, sigma: f64, sd: Option<f64>) -> String {
        let j = claim(test, c).judge(&m(value, sigma, sd));
        j.verdict.label(ClaimKind::Reproduction).to_string()
    }

    /// Sampled, p = 100, last digit 10 (rounding ±5), paper_n = 4: with SD = 8 between
    /// packings σ_paper = 4; the half-width is 2√(σ_m² + 16) + 5.
    #[rstest]
    #[case::inside_and_as_precise(108.0, 4.0, Some(8.0), "reproduced")]
    #[case::just_inside(116.3, 4.0, Some(8.0), "reproduced")]
    #[case::just_outside(116.4, 4.0, Some(8.0), "not reproduced")]
    #[case::inside_but_less_precise(105.0, 4.5, Some(8.0), "inconclusive")]
    #[case::far_outside_even_imprecise(300.0, 20.0, Some(8.0), "not reproduced")]
    #[case::no_spread_recorded(100.0, 1.0, None, "inconclusive")]
    #[case::not_finite(f64::NAN, 1.0, Some(8.0), "not measured")]
    fn sampled_claims(
        #[case] value: f64,
        #[case] sigma: f64,
        #[case] sd: Option<f64>,
        #[case] verdict: &str,
    ) {
        // 2√(4² + 4²) + 5 = 16.31
        assert_eq!(
            label(ClaimTest::Sampled, Comparison::Value, value, sigma, sd),
            verdict
        );
    }

    /// Band 100 ± 10 = [90, 110]: the whole m ± 2σ inside, wholly outside, or neither.
    #[rstest]
    #[case::inside(100.0, 4.9, "reproduced")]
    #[case::touching_inside(105.0, 2.5, "reproduced")]
    #[case::straddling_the_edge(105.0, 2.6, "inconclusive")]
    #[case::the_old_rule_passed_this(114.0, 2.0, "inconclusive")]
    #[case::wholly_above(120.0, 4.9, "not reproduced")]
    #[case::touching_outside(120.0, 5.0, "inconclusive")]
    #[case::wholly_below(70.0, 1.0, "not reproduced")]
    fn band_claims(#[case] value: f64, #[case] sigma: f64, #[case] verdict: &str) {
        assert_eq!(
            label(ClaimTest::Band, Comparison::Value, value, sigma, Some(5.0)),
            verdict
        );
    }

    /// Exact, 100 to its rounding ±10: decisive only when 2σ ≤ 10.
    #[rstest]
    #[case::within_rounding(108.0, 0.0, "reproduced")]
    #[case::within_with_decisive_sigma(112.0, 5.0, "reproduced")]
    #[case::sigma_too_large(105.0, 5.1, "inconclusive")]
    #[case::beyond_rounding_and_sigma(121.0, 5.0, "not reproduced")]
    fn exact_claims(#[case] value: f64, #[case] sigma: f64, #[case] verdict: &str) {
        assert_eq!(
            label(ClaimTest::Exact, Comparison::Value, value, sigma, None),
            verdict
        );
    }

    #[rstest]
    #[case::well_below(50.0, 10.0, "reproduced", "not reproduced")]
    #[case::straddling(95.0, 10.0, "inconclusive", "inconclusive")]
    #[case::well_above(150.0, 10.0, "not reproduced", "reproduced")]
    fn bound_claims(
        #[case] value: f64,
        #[case] sigma: f64,
        #[case] upper: &str,
        #[case] lower: &str,
    ) {
        for (c, verdict) in [
            (Comparison::AtMost, upper),
            (Comparison::Below, upper),
            (Comparison::Above, lower),
        ] {
            assert_eq!(
                label(ClaimTest::Bound, c, value, sigma, None),
                verdict,
                "{c:?}"
            );
        }
    }

    /// σ_m ∝ 1/√k: a band claim 2 from its edge with σ_m = 2 on 4 packings needs 2σ ≤ 2,
    /// σ = 1, k = 4 × 4 = 16; a sampled one with σ_m = 6 against σ_paper = 4 needs
    /// 4 × (6/4)² = 9.
    #[test]
    fn packings_to_decide_scale_as_one_over_root_k() {
        let band = claim(ClaimTest::Band, Comparison::Value).judge(&m(108.0, 2.0, Some(4.0)));
        assert_eq!(band.packings_to_decide, Some(16));
        let sampled = claim(ClaimTest::Sampled, Comparison::Value).judge(&m(104.0, 6.0, Some(8.0)));
        assert_eq!(sampled.sigma_paper, Some(4.0));
        assert_eq!(sampled.packings_to_decide, Some(9));
        let decided = claim(ClaimTest::Band, Comparison::Value).judge(&m(100.0, 1.0, Some(4.0)));
        assert_eq!(decided.packings_to_decide, None);
    }

    #[test]
    fn formula_verdicts_have_their_own_labels() {
        assert_eq!(
            Verdict::Reproduced.label(ClaimKind::Formula),
            "formula agrees"
        );
        assert_eq!(
            Verdict::NotReproduced.label(ClaimKind::Formula),
            "formula disagrees"
        );
        assert_eq!(
            Verdict::NotReproduced.label(ClaimKind::Convention),
            "convention differs"
        );
    }

    /// A claim marked `paper_inconsistent` is that whatever the engine measures, measured or
    /// not, and its reason keeps the test's verdict on the engine's measurement.
    #[test]
    fn a_claim_the_paper_fails_is_paper_inconsistent_whatever_the_engine_measures() {
        let mut c = claim(ClaimTest::Band, Comparison::Value);
        c.paper_inconsistent = Some("its own fit gives 120".into());
        for (value, engine) in [(100.0, "reproduced"), (200.0, "not reproduced")] {
            let j = c.judge(&m(value, 1.0, None));
            assert_eq!(j.verdict.label(c.kind), "paper inconsistent");
            let why = j.verdict.reason().unwrap();
            assert!(why.contains("its own fit gives 120"), "{why}");
            assert!(why.ends_with(engine), "{why}");
            assert!(j.interval.is_some(), "the engine's interval is kept");
        }
        let j = c.unmeasured(
            "no scene".into(),
            Absence::OtherRun("isojam audit --full".into()),
        );
        assert_eq!(j.verdict.label(c.kind), "paper inconsistent");
        assert!(j
            .verdict
            .reason()
            .unwrap()
            .contains("not measured (no scene)"));
        c.paper_inconsistent = Some(String::new());
        assert!(c.check().is_err(), "a marking says how");
    }

    #[test]
    fn a_convention_names_its_convention() {
        let mut c = claim(ClaimTest::Band, Comparison::Value);
        c.kind = ClaimKind::Convention;
        assert!(c.check().is_err());
        c.convention = Some("P in units of k".into());
        assert!(c.check().is_ok());
        c.kind = ClaimKind::Reproduction;
        assert!(c.check().is_err());
    }

    #[test]
    fn a_sampled_claim_without_its_sample_size_is_refused() {
        let mut c = claim(ClaimTest::Sampled, Comparison::Value);
        c.paper_n = None;
        assert!(c.check().is_err());
        let mut b = claim(ClaimTest::Band, Comparison::Above);
        assert!(b.check().is_err(), "a band with a comparison");
        b.test = ClaimTest::Bound;
        assert!(b.check().is_ok());
    }

    #[test]
    fn shipped_claims_parse_with_unique_ids() {
        let claims = parse_claims(CLAIMS_TOML).unwrap();
        let mut ids: Vec<&str> = claims.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        let n = ids.len();
        ids.dedup();
        assert_eq!(ids.len(), n, "duplicate claim ids");
    }
}
