//! What an audit run measures: the scenes (keyed by name), the packings behind them, the
//! scaling sweep, and the method studies the report draws. Collected once; every claim is a
//! function of it (its record's measurement in [`crate::audit::claims::table`]).

use super::engine::EngineSwitch;
pub use super::scenes::{SceneId, Variant};
use crate::contact::Law;
use crate::experiments::crosscheck::{self, PairRecord};
use crate::experiments::fire_step::{self, FireStepRow};
use crate::experiments::moduli::{measure_moduli, MeasuredModuli, ModuliSpec};
use crate::experiments::packing_cost::{self, CostRow, ScheduleRow};
use crate::experiments::response::{respond, CountRule, Response, ResponseSpec};
use crate::experiments::run::{
    assemble, execute, make_packings, rows_csv, GroupFit, Outcome, Packings, Plan, SceneResult,
};
use crate::experiments::scaling::{sweep_with, ScalingPoint};
use crate::experiments::scene::Scene;
use crate::experiments::speed_accuracy::{self, Point as SpeedPoint};
use crate::experiments::stability_map::{stability_map, MapSpec, StabilityMap};
use crate::forcing::ring::DEFAULT_FREEZE;
use crate::forcing::{EdgeRule, Ring};
use crate::geometry::Vec2;
use crate::minimise::System;
use crate::packing::{Packing, PackingMeta, PackingSpec, Target};
use crate::theory::continuum::alpha_from_moduli;
use crate::{IsojamError, Result};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// (edge rule, response) pairs.
pub type EdgeRuleResponses = Vec<(String, Response)>;

/// One disk–disk contact drawn as the segment between the two centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainSegment {
    pub from: Vec2,
    pub to: Vec2,
    /// Contact force magnitude (units of k).
    pub force: f64,
}

/// The disk–disk contacts of a packing before and after a dipolar forcing (Fig. 3a).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceChains {
    /// Wall radius r_a (the arena circle).
    pub arena_radius: f64,
    /// Forcing-ring radius.
    pub r_in: f64,
    /// Dipolar amplitude of the forced state.
    pub f2: f64,
    /// Contacts of the unforced packing.
    pub before: Vec<ChainSegment>,
    /// Contacts of the relaxed forced state.
    pub after: Vec<ChainSegment>,
}

impl ForceChains {
    /// The disk–disk contacts of `packing` and of `relaxed` (its state relaxed under the ring
    /// forcing of radius `r_in`, amplitude `f2`); wall contacts are left out.
    pub fn new(packing: &Packing, relaxed: &mut System, r_in: f64, f2: f64) -> ForceChains {
        let segments = |pos: &[Vec2], contacts: Vec<crate::contact::Contact>| {
            contacts
                .into_iter()
                .filter_map(|c| {
                    let j = usize::try_from(c.j).ok()?;
                    Some(ChainSegment {
                        from: pos[c.i],
                        to: pos[j],
                        force: c.force,
                    })
                })
                .collect()
        };
        let after = relaxed.contacts();
        ForceChains {
            arena_radius: packing.arena.radius,
            r_in,
            f2,
            before: segments(&packing.disks.pos, packing.contacts()),
            after: segments(&relaxed.disks.pos, after),
        }
    }
}

/// α of Eq. 4 from this engine's own measured moduli (`isojam moduli`) on one packing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwnModuliAlpha {
    pub seed: u64,
    pub ratio: f64,
    pub alpha: f64,
}

/// This engine's moduli on one packing of the scaling sweep (`isojam moduli`): Appendix B's
/// κ0 = K Δφ^s, μ0 = M Δφ^t and κ1, μ1 measured over Δφ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepModuli {
    /// The contact law of the packing (the scaling sweep's Hertz, or its harmonic twin).
    pub law: Law,
    pub seed: u64,
    /// Δφ = φ − φ_J of the packing's own jamming point.
    pub dphi: f64,
    /// The step δφ of its κ1, μ1 fit.
    pub dphi_step: f64,
    pub moduli: MeasuredModuli,
}

/// Why a scene's result is not available to the claims.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SceneFailure {
    /// The scene belongs to another variant of the audit.
    #[error("the {scene} scene is not part of this audit (run `isojam audit --full`)")]
    NotInThisAudit { scene: SceneId },
    /// The scene ran and failed.
    #[error("the {scene} scene did not run: {why}")]
    Failed {
        scene: SceneId,
        why: Arc<IsojamError>,
    },
}

/// Two failures are the same when they name the same scene and say the same.
impl PartialEq for SceneFailure {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Self::NotInThisAudit { scene: a }, Self::NotInThisAudit { scene: b }) => a == b,
            (Self::Failed { scene: a, why: x }, Self::Failed { scene: b, why: y }) => {
                a == b && x.to_string() == y.to_string()
            }
            _ => false,
        }
    }
}

/// What an audit run measured (inputs of the claims, the plots and the findings).
pub struct AuditData {
    pub variant: Variant,
    /// The ring-edge rule of `--edge` the scenes ran under instead of their own.
    pub edge: Option<EdgeRule>,
    /// The counting rule of `--count` the scenes' fits used instead of their own.
    pub count: Option<CountRule>,
    /// Hertz packings over their own Δφ (several seeds): the Appendix A scalings.
    pub scaling: Vec<ScalingPoint>,
    /// N of the scaling sweep.
    pub scaling_n: usize,
    /// The moduli of the scaling sweep's packings (those where the measurement succeeded).
    pub sweep_moduli: Vec<SweepModuli>,
    /// Every scene run, by name; a scene that could not run holds the reason.
    pub scenes: BTreeMap<SceneId, std::result::Result<SceneResult, Arc<IsojamError>>>,
    /// The records of the Fig. 3b packings (shared by Figs. S4–S6, S8, S9 and 4b).
    pub packings: Vec<PackingMeta>,
    /// The largest converged-range dipolar forcing of Fig. 3b on its first packing under each
    /// ring-edge rule.
    pub edge_rules: EdgeRuleResponses,
    /// Where each method fails and whether the failure is seen.
    pub stability_map: StabilityMap,
    /// Speed against accuracy of α: the committed `reference/speed_accuracy.csv`.
    pub speed_accuracy: Vec<SpeedPoint>,
    /// FIRE's time step against cost: the committed `reference/fire_step.csv`.
    pub fire_step: Vec<FireStepRow>,
    /// FIRE's largest step against the overdamped flow: the committed
    /// `reference/fire_reference.csv`.
    pub fire_reference: Vec<crate::experiments::fire_reference::CapRow>,
    /// Packing cost over N and Δφ: the committed `reference/packing_cost.csv`.
    pub packing_cost: Vec<CostRow>,
    /// Annealing schedules downstream: the committed `reference/anneal_schedule.csv`.
    pub anneal_schedule: Vec<ScheduleRow>,
    /// The pairs of each committed crosscheck ([`crosscheck::COMMITTED`], in its order).
    pub crosschecks: Vec<Vec<PairRecord>>,
    /// Fig. 3a: the force chains of the first Fig. 3b packing before and after that forcing.
    pub force_chains: Option<ForceChains>,
    /// α of Eq. 4 from the engine's own moduli on the first Fig. 3b packing.
    pub own_moduli_alpha: Option<OwnModuliAlpha>,
    /// Packings that could not be made and scenes that could not run, with the reason.
    pub failures: Vec<IsojamError>,
}

/// The rings of Fig. 4b and the scene whose relaxation set is each one's estimand: ratios 2 and
/// 8 are Fig. S4's and Fig. 3b's (the same packings and relaxations, one α and one B each);
/// ratio 4 is the Fig. 4b scene's own.
pub const FIG4B_RINGS: [(f64, SceneId); 3] = [
    (2.0, SceneId::S4S6),
    (4.0, SceneId::Fig4b),
    (8.0, SceneId::Fig3b),
];

/// The scene whose ring-2 relaxation set is Fig. 4a's point at its Δφ (Fig. S4's, Δφ ≃ 0.03:
/// the same packings and ring, so one α, β and B there); the Fig. 4a scene relaxes only the
/// other Δφ.
pub const FIG4A_SHARED: (f64, SceneId) = (2.0, SceneId::S4S6);

impl AuditData {
    /// Data holding scenes and their packings only (no scaling sweep, stability map, reference
    /// tables or force chains): what a run of scenes alone measured.
    pub fn of_scenes(
        variant: Variant,
        scenes: BTreeMap<SceneId, std::result::Result<SceneResult, Arc<IsojamError>>>,
        packings: Vec<PackingMeta>,
        failures: Vec<IsojamError>,
    ) -> AuditData {
        AuditData {
            variant,
            edge: None,
            count: None,
            scaling: Vec::new(),
            scaling_n: 0,
            sweep_moduli: Vec::new(),
            scenes,
            packings,
            edge_rules: Vec::new(),
            stability_map: Default::default(),
            speed_accuracy: Vec::new(),
            fire_step: Vec::new(),
            fire_reference: Vec::new(),
            packing_cost: Vec::new(),
            anneal_schedule: Vec::new(),
            crosschecks: Vec::new(),
            force_chains: None,
            own_moduli_alpha: None,
            failures,
        }
    }

    /// The Fig. 4b groups, one per ring of [`FIG4B_RINGS`] that its scene measured.
    pub fn fig4b_rings(&self) -> Vec<(&SceneResult, &GroupFit)> {
        FIG4B_RINGS
            .iter()
            .filter_map(|&(ratio, id)| {
                let s = self.scene(id).ok()?;
                let f = s.fits.iter().find(|f| f.key.ring == Ring::Ratio(ratio))?;
                Some((s, f))
            })
            .collect()
    }

    /// Fig. 4a's series, by increasing Δφ: the Fig. 4a scene's groups and
    /// [`AuditData::fig4a_shared`] (it replaces a Fig. 4a group at the same target Δφ, so a Δφ
    /// has one estimate).
    pub fn fig4a_series(&self) -> std::result::Result<Vec<&GroupFit>, SceneFailure> {
        let mut series: Vec<&GroupFit> = self.scene(SceneId::Fig4a)?.fits.iter().collect();
        if let Some(f) = self.fig4a_shared() {
            series.retain(|g| g.key.dphi_target != f.key.dphi_target);
            series.push(f);
        }
        series.sort_by(|a, b| a.dphi.total_cmp(&b.dphi));
        Ok(series)
    }

    /// The group of [`FIG4A_SHARED`] that joins Fig. 4a's series: its ring of its scene, when
    /// that scene and Fig. 4a ran with the same N and ring (the same packings).
    pub fn fig4a_shared(&self) -> Option<&GroupFit> {
        let own = &self.scene(SceneId::Fig4a).ok()?.fits;
        let (ratio, id) = FIG4A_SHARED;
        self.scene(id).ok()?.fits.iter().find(|f| {
            f.key.ring == Ring::Ratio(ratio)
                && own
                    .iter()
                    .all(|g| g.key.n == f.key.n && g.key.ring == f.key.ring)
        })
    }

    /// The result of scene `name`, or why there is none.
    pub fn scene(&self, id: SceneId) -> std::result::Result<&SceneResult, SceneFailure> {
        match self.scenes.get(&id) {
            Some(Ok(s)) => Ok(s),
            Some(Err(why)) => Err(SceneFailure::Failed {
                scene: id,
                why: why.clone(),
            }),
            None => Err(SceneFailure::NotInThisAudit { scene: id }),
        }
    }
}

/// Seeds of the Fig. 3b packings with `--full`.
pub const FULL_FIG3B_SEEDS: [u64; 6] = [1, 2, 3, 4, 5, 6];

/// Dipole orientations of Fig. 3b with `--full` (degrees): a second orientation narrowed α's
/// uncertainty from 950 to 820 on the three default packings.
pub const FULL_FIG3B_ORIENTATIONS: [f64; 2] = [0.0, 45.0];

/// Δφ of the scaling sweep (own jamming points).
pub const SCALING_DPHI: [f64; 4] = [0.003, 0.01, 0.03, 0.1];

/// The dipolar amplitude of the edge-rule comparison and of Fig. 3a: within the range where
/// Fig. 3b's relaxations converge (with LAMMPS too, |f2| ≤ 5e-4 at ratio 8).
pub const CHAINS_F2: f64 = 4e-4;

/// How an audit relaxes beside its scenes' own settings: the measured switches
/// `--no-early-stop` and `--edge` (each deviation from the default measured beside it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switches {
    /// Every scene's `relax.early_stop`: stop a relaxation once it can no longer count (off:
    /// the paper as written).
    pub early_stop: bool,
    /// Every scene's ring-edge rule `forcing.edge` instead of its own (`None`: the scenes'
    /// own, [`EdgeRule::default`]); docs/verdicts.md measures the freeze count's path noise.
    pub edge: Option<EdgeRule>,
    /// `--engine` and `--scenes`: the engine that relaxes which scenes (isojam's own by
    /// default).
    pub engine: EngineSwitch,
    /// `--count`: which relaxations every scene counts toward its fits (`None`: the scenes'
    /// own, [`CountRule::default`]).
    pub count: Option<CountRule>,
}

impl Default for Switches {
    fn default() -> Self {
        Switches {
            early_stop: true,
            edge: None,
            engine: EngineSwitch::default(),
            count: None,
        }
    }
}

impl Switches {
    /// Sets `scene`'s early stop and, when given, its edge rule and counting rule.
    pub fn apply(&self, scene: &mut Scene) {
        scene.relax.early_stop = self.early_stop;
        if let Some(edge) = self.edge {
            scene.set_edge(edge);
        }
        if let Some(count) = self.count {
            scene.relax.count = count;
        }
    }
}

/// The scenes of `variant` with their ids, as the audit runs them: each its variant, with
/// the `switches` applied, and `--full`'s wider Fig. 3b.
pub(super) fn audit_scenes(variant: Variant, switches: Switches) -> Result<Vec<(SceneId, Scene)>> {
    variant
        .scenes()
        .iter()
        .map(|&id| {
            let mut sc = Scene::load(id.name())?.variant(variant.quick());
            switches.apply(&mut sc);
            switches.engine.apply(id, &mut sc);
            if variant == Variant::Full && id == SceneId::Fig3b {
                // the packing scatter of the first paper-size audit (α = 4120 ± 820 over
                // three packings, two orientations each) puts α's 15 % target at six packings
                sc.packing.seeds = FULL_FIG3B_SEEDS.to_vec();
                sc.forcing.orientations =
                    FULL_FIG3B_ORIENTATIONS.map(crate::units::Degrees).to_vec();
            }
            Ok((id, sc))
        })
        .collect()
}

/// N of the scaling sweep.
const SCALING_N: usize = 700;

/// The measurements beside the batch that need no scene packing: the Appendix A scaling
/// sweep (with this engine's moduli on each of its packings) and the stability map.
pub(super) type Sweeps = (Vec<ScalingPoint>, Vec<SweepModuli>, StabilityMap);

/// [`Sweeps`]: the Hertz scaling sweep with its moduli, and the same packings (N, seeds, own
/// Δφ) with harmonic contacts for their moduli alone (Appendix B's harmonic K, s, M, t). The
/// moduli's κ1, μ1 fit steps by δφ = min(0.003, Δφ/6) (`isojam moduli`'s default, or less
/// where five compressions k δφ, k = −2…2, must stay well inside Δφ): at N = 700 about 1 s of
/// CPU per packing.
pub(super) fn sweeps() -> Result<Sweeps> {
    let sweep = |law| {
        let spec = PackingSpec::new(SCALING_N, law, Target::Dphi(0.01));
        sweep_with(&spec, &[1, 2, 3], &SCALING_DPHI, |p, point| {
            Ok(point_moduli(p, point, law))
        })
    };
    let (hertz, harmonic) = rayon::join(|| sweep(Law::Hertz), || sweep(Law::Harmonic));
    let points = hertz?;
    let scaling = points.iter().map(|(p, _)| *p).collect();
    let moduli = points
        .into_iter()
        .chain(harmonic?)
        .filter_map(|(_, m)| m)
        .collect();
    Ok((scaling, moduli, stability_map(&MapSpec::default())?))
}

/// This engine's moduli on packing `p` of a sweep at `point`, when their measurement succeeds.
fn point_moduli(p: &Packing, point: &ScalingPoint, law: Law) -> Option<SweepModuli> {
    let dphi_step = (point.dphi / 6.0).min(ModuliSpec::default().dphi_step);
    let spec = ModuliSpec {
        dphi_step,
        ..ModuliSpec::default()
    };
    measure_moduli(p, &spec).ok().map(|moduli| SweepModuli {
        law,
        seed: point.seed,
        dphi: point.dphi,
        dphi_step,
        moduli,
    })
}

/// The measurements on the first Fig. 3b packing beside the batch: the edge rules, Fig. 3a's
/// force chains and α from the engine's own moduli.
pub(super) type FirstPackingStudies = (
    EdgeRuleResponses,
    Option<ForceChains>,
    Option<OwnModuliAlpha>,
);

/// [`FirstPackingStudies`] on `first` (none without it).
pub(super) fn first_packing_studies(
    first: Option<&Packing>,
    fig3b: &Scene,
) -> Result<FirstPackingStudies> {
    let Some(p) = first else {
        return Ok((Vec::new(), None, None));
    };
    let (edge_rules, force_chains) = edge_rule_comparison(p, fig3b)?;
    Ok((edge_rules, force_chains, own_alpha(p, fig3b)))
}

/// Runs the simulations the claims need; `step(label, done, total)` reports progress (`total`
/// 0 for a step without a count). `switches` set every scene's early stop and edge rule.
pub fn collect(
    variant: Variant,
    out: &Path,
    switches: Switches,
    step: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<AuditData> {
    let setup = Setup::of(variant, switches, out)?;
    let (plan, batch, fig3b) = (&setup.plan, &setup.batch, setup.fig3b);
    // independent stages side by side, so that both cores stay busy: the sweeps beside the
    // packings and the batch (which need nothing from them), the first packing's studies
    // beside the batch
    step("scaling sweep, stability map and packings", 0, 0);
    let all: Vec<usize> = (0..plan.packings.len()).collect();
    let progress = |done: usize, total: usize| step("relaxations", done, total);
    let (side, (packings, outcomes, studies)) = rayon::join(sweeps, || {
        let packings = Packings::made(make_packings(batch, &plan.packings, &all));
        let tasks: Vec<usize> = (0..plan.tasks.len())
            .filter(|&t| packings.have[plan.tasks[t].packing()].is_some())
            .collect();
        let first = first_of(plan, &packings, fig3b);
        let (outcomes, studies) = rayon::join(
            || execute(plan, batch, &tasks, &packings.have, &progress),
            || first_packing_studies(first, &batch[fig3b]),
        );
        (packings, outcomes, studies)
    });
    finish(setup, packings, outcomes, (side?, studies?))
}

/// What an audit runs, fixed by its variant and switches: its scenes (with Fig. 3b's position)
/// and their plan, the packings under `out`.
pub(super) struct Setup<'a> {
    pub variant: Variant,
    pub switches: Switches,
    pub out: &'a Path,
    pub scenes: Vec<(SceneId, Scene)>,
    /// The scenes alone, as the batch runs them.
    pub batch: Vec<Scene>,
    pub plan: Plan,
    pub fig3b: usize,
}

impl<'a> Setup<'a> {
    /// The scenes of `variant` under `switches` and their plan with packings under `out`.
    pub fn of(variant: Variant, switches: Switches, out: &'a Path) -> Result<Self> {
        let scenes = audit_scenes(variant, switches)?;
        let batch: Vec<Scene> = scenes.iter().map(|(_, s)| s.clone()).collect();
        let plan = Plan::of(&batch, &out.join("packings"));
        let fig3b = fig3b_index(&scenes)?;
        Ok(Setup {
            variant,
            switches,
            out,
            scenes,
            batch,
            plan,
            fig3b,
        })
    }
}

/// The position of Fig. 3b among an audit's scenes.
pub(super) fn fig3b_index(scenes: &[(SceneId, Scene)]) -> Result<usize> {
    scenes
        .iter()
        .position(|(id, _)| *id == SceneId::Fig3b)
        .ok_or_else(|| {
            crate::IsojamError::invalid("audit scenes", "without fig3b", "fig3b among them")
        })
}

/// The first packing of scene `i` of `plan`, when it is had.
pub(super) fn first_of<'a>(plan: &Plan, packings: &'a Packings, i: usize) -> Option<&'a Packing> {
    let share = plan.scenes.get(i)?.as_ref().ok()?;
    packings.have.get(*share.packings.first()?)?.as_ref()
}

/// The records of scene `i`'s packings, each as `read(k)` gives packing `k` of the plan.
pub(super) fn scene_metas(
    plan: &Plan,
    i: usize,
    read: impl Fn(usize) -> Option<Packing>,
) -> Vec<PackingMeta> {
    let Some(Ok(share)) = plan.scenes.get(i) else {
        return Vec::new();
    };
    share
        .packings
        .iter()
        .filter_map(|&k| read(k))
        .map(|p| p.meta)
        .collect()
}

/// The audit's data from a batch and the measurements beside it: every scene assembled and
/// filed (its relaxations.csv under `out`), the reference tables read, the `switches`' edge
/// rule recorded.
pub(super) fn finish(
    setup: Setup,
    packings: Packings,
    outcomes: Vec<(usize, Outcome)>,
    ((scaling, sweep_moduli, stability_map), (edge_rules, force_chains, own_moduli_alpha)): (
        Sweeps,
        FirstPackingStudies,
    ),
) -> Result<AuditData> {
    let (variant, out, plan) = (setup.variant, setup.out, setup.plan);
    let packings_meta = scene_metas(&plan, setup.fig3b, |k| packings.have[k].clone());
    let mut failures: Vec<IsojamError> = packing_failures(packings.failures(&plan));
    let results = assemble(plan, &setup.batch, packings, outcomes);
    let mut filed: BTreeMap<SceneId, std::result::Result<SceneResult, Arc<IsojamError>>> =
        BTreeMap::new();
    for ((id, sc), r) in setup.scenes.iter().zip(results) {
        let r = r.map(|mut r| {
            r.quick = variant.quick();
            r
        });
        file_scene(out, sc, *id, r, &mut filed, &mut failures)?;
    }
    Ok(AuditData {
        variant,
        edge: setup.switches.edge,
        count: setup.switches.count,
        scaling,
        scaling_n: SCALING_N,
        sweep_moduli,
        scenes: filed,
        packings: packings_meta,
        edge_rules,
        stability_map,
        speed_accuracy: speed_accuracy::from_csv(
            speed_accuracy::REFERENCE_CSV,
            "reference/speed_accuracy.csv",
        )?,
        fire_step: fire_step::from_csv(fire_step::REFERENCE_CSV, "reference/fire_step.csv")?,
        fire_reference: crate::io::csv_rows(
            crate::experiments::fire_reference::REFERENCE_CSV,
            crate::experiments::fire_reference::REFERENCE_FILE,
        )?,
        packing_cost: crate::io::csv_rows(packing_cost::COST_CSV, "reference/packing_cost.csv")?,
        anneal_schedule: crate::io::csv_rows(
            packing_cost::SCHEDULE_CSV,
            "reference/anneal_schedule.csv",
        )?,
        crosschecks: crosscheck::COMMITTED
            .iter()
            .map(|c| c.read())
            .collect::<Result<_>>()?,
        force_chains,
        own_moduli_alpha,
        failures,
    })
}

/// The packings that could not be made (their folder and why) as the run's failures.
pub(super) fn packing_failures<'a>(
    failed: impl Iterator<Item = (&'a Path, impl ToString)>,
) -> Vec<IsojamError> {
    failed
        .map(|(dir, why)| IsojamError::PackingUnavailable {
            dir: dir.to_path_buf(),
            why: why.to_string(),
        })
        .collect()
}

/// Files the result of scene `sc` under `id`: its `relaxations.csv` written under `out`, or its
/// failure noted in `failures`.
pub(super) fn file_scene(
    out: &Path,
    sc: &Scene,
    id: SceneId,
    result: Result<SceneResult>,
    results: &mut BTreeMap<SceneId, std::result::Result<SceneResult, Arc<IsojamError>>>,
    failures: &mut Vec<IsojamError>,
) -> Result<()> {
    match result {
        Ok(r) => {
            crate::io::write_atomic(
                &out.join(&sc.name).join("relaxations.csv"),
                rows_csv(r.all_rows())?.as_bytes(),
            )?;
            results.insert(id, Ok(r));
        }
        Err(e) => {
            let e = Arc::new(e);
            failures.push(IsojamError::SceneFailed {
                scene: sc.name.clone(),
                source: e.clone(),
            });
            results.insert(id, Err(e));
        }
    }
    Ok(())
}

/// Fig. 3b's ring on `packing` at [`CHAINS_F2`] under each edge rule, and the force chains
/// before and after it under the scene's rule.
fn edge_rule_comparison(
    packing: &Packing,
    sc: &Scene,
) -> Result<(EdgeRuleResponses, Option<ForceChains>)> {
    let Some(&ratio) = sc.ring.ratio.first() else {
        return Ok((Vec::new(), None));
    };
    let r_in = Ring::Ratio(ratio).r_in(packing.arena.r_out());
    let mut out = Vec::new();
    let mut chains = None;
    let scene_rule = sc.forcing.edge;
    for rule in [
        EdgeRule::Dynamic,
        EdgeRule::Frozen,
        EdgeRule::default(),
        EdgeRule::DynamicUntilStill(DEFAULT_FREEZE),
    ] {
        let mut spec = ResponseSpec::new(packing.meta.spec.law, r_in, 0.0, CHAINS_F2);
        spec.edge = rule;
        spec.unload = false;
        spec.max_iterations = sc.relax.iteration_limit(spec.method);
        let (r, mut state) = respond(packing, &spec)?;
        if rule == scene_rule {
            chains = Some(ForceChains::new(
                packing,
                &mut state.system,
                r_in,
                CHAINS_F2,
            ));
        }
        out.push((rule.to_string(), r));
    }
    Ok((out, chains))
}

/// α of Eq. 4 from the packing's own κ0, μ0, κ1, μ1 at the scene's first ratio.
fn own_alpha(p: &Packing, sc: &Scene) -> Option<OwnModuliAlpha> {
    let ratio = *sc.ring.ratio.first()?;
    let m = measure_moduli(p, &ModuliSpec::default()).ok()?.moduli;
    let a = alpha_from_moduli(m.kappa0, m.mu0, m.kappa1, m.mu1, ratio * ratio).ok()?;
    Some(OwnModuliAlpha {
        seed: p.meta.spec.seed,
        ratio,
        alpha: a.alpha,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (the edge-rule table built its spec with `ResponseSpec::new` and so relaxed
    /// every packing at the Hertz FIRE step, a harmonic one too): on a harmonic packing each
    /// of its relaxations is the one a spec built for the harmonic law gives, bit for bit.
    #[test]
    fn the_edge_rule_table_relaxes_a_harmonic_packing_at_its_own_step() {
        let mut spec = PackingSpec::new(160, Law::Harmonic, Target::Pressure(1.4e-3));
        spec.seed = 3;
        let p = crate::packing::generate(&spec, &mut ()).unwrap();
        let mut sc = Scene::load(SceneId::Fig3b.name()).unwrap().variant(true);
        sc.ring.ratio = vec![4.0];
        let (table, _) = edge_rule_comparison(&p, &sc).unwrap();
        let r_in = Ring::Ratio(4.0).r_in(p.arena.r_out());
        for (rule, got) in &table {
            let mut want = ResponseSpec::new(Law::Harmonic, r_in, 0.0, CHAINS_F2);
            want.edge = EdgeRule::parse(rule).unwrap();
            want.unload = false;
            want.max_iterations = sc.relax.iteration_limit(want.method);
            let (want, _) = respond(&p, &want).unwrap();
            assert_eq!(
                (got.relaxation.iterations, got.stress.p_b.to_bits()),
                (want.relaxation.iterations, want.stress.p_b.to_bits()),
                "{rule}"
            );
        }
    }

    /// `--edge` sets every scene's ring-edge rule; without it the scenes keep their own (the
    /// default rule).
    #[test]
    fn switches_set_every_scene() {
        let edge = EdgeRule::DynamicThenFrozen(3000);
        for (switches, want) in [
            (Switches::default(), EdgeRule::default()),
            (
                Switches {
                    early_stop: false,
                    edge: Some(edge),
                    ..Switches::default()
                },
                edge,
            ),
        ] {
            for variant in Variant::ALL {
                for (id, sc) in audit_scenes(variant, switches).unwrap() {
                    assert_eq!(sc.forcing.edge, want, "{id}");
                    assert_eq!(sc.relax.early_stop, switches.early_stop, "{id}");
                }
            }
        }
    }
}
