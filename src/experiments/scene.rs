//! Scenes: experiments as data. A scene is a small versioned TOML file naming the packings
//! (N, Δφ and how Δφ is read, law, protocol, seeds), the ring geometry (r_out/r_in or r_in,
//! optional r_res), the forcing sweeps (amplitudes, both signs, dipole orientations) and the
//! relaxation settings. Its top level is the paper's setting (paper sizes); an optional
//! `[quick]` table gives small overrides for a one-minute look. Every key is read into its type
//! when the scene loads (the edge rule, the relaxation method, angles in [`Degrees`]); unknown
//! keys, names outside the allowed ones and values out of range are
//! [`IsojamError::Scene`] errors naming the key, the value and what is allowed.

use super::engine::Engine;
use super::response::{CountRule, Method};
use crate::contact::Law;
use crate::forcing::EdgeRule;
use crate::forcing::Ring;
use crate::geometry::WallCurvature;
use crate::packing::dphi::DphiConvention;
use crate::packing::Protocol;
use crate::units::Degrees;
use crate::{IsojamError, Result};
use serde::{Deserialize, Deserializer};

/// The scenes shipped in the binary, by name.
pub const EMBEDDED: &[(&str, &str)] = &[
    ("fig3b", include_str!("../scenes/fig3b.toml")),
    ("fig4a", include_str!("../scenes/fig4a.toml")),
    ("fig4b", include_str!("../scenes/fig4b.toml")),
    ("s4-s6", include_str!("../scenes/s4-s6.toml")),
    ("s7", include_str!("../scenes/s7.toml")),
    ("s9", include_str!("../scenes/s9.toml")),
];

/// A packing fraction below that of any jammed packing a scene makes: 50:50 bidisperse disks
/// (ratio 1.4) jam near φ_J ≈ 0.84, a few percent lower in a small arena whose wall leaves a
/// looser layer, and scenes make them above φ_J (Δφ > 0). 0.7 leaves a wide margin, so the
/// ring check built on it never refuses a ring that a packing could hold.
pub const PHI_LOWEST: f64 = 0.7;

/// An upper bound on the measurement radius r_out = r_a − D/2 of a jammed packing of `n`
/// disks: the arena `r_a = sqrt(Σ r²/φ)` (as [`crate::packing::initial::random_state`] sizes
/// it) at φ = [`PHI_LOWEST`].
pub fn r_out_bound(n: usize) -> f64 {
    let r2: f64 = crate::packing::initial::bidisperse_radii(n)
        .iter()
        .map(|r| r * r)
        .sum();
    (r2 / PHI_LOWEST).sqrt() - crate::units::MEAN_DIAMETER / 2.0
}

/// Packings of a scene.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PackingTable {
    /// Packing folders made elsewhere (`isojam pack`, `isojam import --lammps-data`, …) to run
    /// the scene on instead of generating its packings: each read as it is (N, seed, law and
    /// state its own), never written. Relative paths are from the scene file's folder. With
    /// folders, `n` and `seeds` are absent and `dphi` names the Δφ the packings are grouped
    /// under.
    #[serde(default)]
    pub folders: Vec<std::path::PathBuf>,
    /// Disk counts (one packing set per N).
    #[serde(default)]
    pub n: Vec<usize>,
    /// Distances above jamming, read by `dphi_convention`.
    pub dphi: Vec<f64>,
    /// What Δφ means: `paper` (the default: packings made at the paper's
    /// `P_init = 0.27 Δφ^{3/2}`, Appendix A) or `own-jamming-point` (`φ_J + Δφ` of each
    /// packing's own jamming point).
    #[serde(default)]
    pub dphi_convention: DphiConvention,
    #[serde(default)]
    pub law: Law,
    #[serde(default)]
    pub protocol: Protocol,
    #[serde(default)]
    pub wall: WallCurvature,
    /// Seeds of independent packings.
    #[serde(default)]
    pub seeds: Vec<u64>,
    /// The annealing schedule (`protocol = "anneal"`); the default's when absent.
    #[serde(default)]
    pub anneal: Option<AnnealTable>,
}

/// An annealing schedule ([`crate::packing::anneal::AnnealParams`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnnealTable {
    pub cycles: usize,
    pub hold_steps: usize,
    pub cool_steps: usize,
}

/// Ring geometry: either ratios r_out/r_in or radii r_in.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingTable {
    #[serde(default)]
    pub ratio: Vec<f64>,
    #[serde(default)]
    pub r_in: Vec<f64>,
    /// Measurement radius in units of r_in (Fig. S8: 4), `r_out` when absent.
    #[serde(default)]
    pub r_res_over_r_in: Option<f64>,
}

/// Forcing sweeps; every amplitude is applied with both signs unless `positive_only`, and every
/// dipolar or combined one at each orientation of `orientations`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcingTable {
    /// Ring-edge rule (`dynamic`, `frozen`, `dynamic-then-frozen[:N]`,
    /// `dynamic-until-still[:N]`). Default
    /// `dynamic-then-frozen`: Eq. A1 forces the disks in the ring at the current positions
    /// (Fig. 2b: "some gray disks are now subject to the forcing, and some orange ones are
    /// not") until a disk chatters across the edge or 2e4 evaluations pass, then the membership
    /// is frozen so the relaxation can converge (with the dynamic rule alone, 5 of 6 paper-size
    /// relaxations from |f2| = 1e-4 ran 5e4 iterations and stagnated).
    #[serde(default, deserialize_with = "edge_rule")]
    pub edge: EdgeRule,
    /// Orientations θ0 of the dipole's axis in degrees (Eq. A1 with `cos 2(θ − θ0)`): more
    /// samples of one packing's disorder for the same estimand (θ0 and θ0 + 90° flip S_l).
    #[serde(default = "default_orientations")]
    pub orientations: Vec<Degrees>,
    /// Dipolar amplitudes f2 (f0 = 0).
    #[serde(default)]
    pub dipolar: Vec<f64>,
    /// Isotropic amplitudes f0 (f2 = 0).
    #[serde(default)]
    pub isotropic: Vec<f64>,
    /// Combined amplitudes f0 = f2.
    #[serde(default)]
    pub combined: Vec<f64>,
    #[serde(default)]
    pub positive_only: bool,
    /// Quasistatic: the dipolar amplitudes are applied in order, each relaxation starting from
    /// the previous relaxed state.
    #[serde(default)]
    pub ramp: bool,
    /// The amplitudes are multiples of each packing's initial pressure `P_init` (the paper
    /// applies "forces of the order of, or smaller than, P_init"), so that one sweep stays as
    /// gentle at every Δφ; `relaxations.csv` records the amplitudes applied.
    #[serde(default)]
    pub per_pressure: bool,
    /// Path variants (issue 34, item 3): force-evaluation counts at which each relaxation's
    /// membership is frozen on a second path, FIRE restarted from rest there
    /// ([`super::response::respond_sampled`]). A relaxation whose membership stopped being
    /// dynamic before a count (it converged, stopped early or froze on a stall) follows the
    /// same path there and is not repeated. Empty: one path. Each count below the edge rule's
    /// own freeze count; isojam's engine only (LAMMPS relaxations keep one path).
    #[serde(default)]
    pub path_freezes: Vec<usize>,
}

fn default_orientations() -> Vec<Degrees> {
    vec![Degrees(0.0)]
}

/// The keys read by [`named`].
const NAMED_KEYS: [&str; 2] = ["forcing.edge", "relax.method"];

/// A scene's string key read through `parse`; the error names the key, the value and the
/// allowed forms.
fn named<'de, D: Deserializer<'de>, T>(
    d: D,
    key: &str,
    allowed: &str,
    parse: fn(&str) -> Result<T>,
) -> std::result::Result<T, D::Error> {
    let text = String::deserialize(d)?;
    parse(&text).map_err(|_| {
        serde::de::Error::custom(format!(
            "invalid parameter `{key}` = {text}: allowed {allowed}"
        ))
    })
}

/// `forcing.edge`: `dynamic`, `frozen`, `dynamic-then-frozen[:N]` or `dynamic-until-still[:N]`
/// ([`EdgeRule::parse`]).
fn edge_rule<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<EdgeRule, D::Error> {
    named(d, "forcing.edge", EdgeRule::NAMES, EdgeRule::parse)
}

/// `relax.method`: `fire` or `damped` ([`Method::parse`]).
fn method<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Method, D::Error> {
    named(d, "relax.method", Method::NAMES, Method::parse)
}

/// Relaxation settings.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelaxTable {
    /// Relative force tolerance.
    #[serde(default = "default_ftol")]
    pub ftol: f64,
    /// Relaxation method: `fire` (the default), `damped` (damped dynamics with the default
    /// time step and drag) or `overdamped` (the overdamped flow with its default tolerances;
    /// it needs `forcing.edge = "frozen"`).
    #[serde(default = "default_method", deserialize_with = "method")]
    pub method: Method,
    /// A relaxation counts as elastic when it converged and kept at least this fraction of the
    /// initial contacts (decided before any fit is looked at).
    #[serde(default = "default_kept")]
    pub elastic_min_kept: f64,
    /// Unload every relaxation and require it to return to its initial state (the
    /// reversibility part of the elastic rule, [`super::response::ResponseSpec::unload`]).
    #[serde(default = "default_unload")]
    pub unload: bool,
    /// Iteration limit of one relaxation; default 4e4 for FIRE (6 s at 6700 disks: in the
    /// first paper-size audit every converged relaxation with its ring intact took at most
    /// 2.5e4 iterations, 99th percentile 2.2e4, and the ones that ran longer were rings flowing
    /// to the wall), 1e6 for damped dynamics (which needs 10–50 times FIRE's iterations) and
    /// [`OVERDAMPED_STEPS`] steps for the overdamped flow.
    #[serde(default)]
    pub max_iterations: Option<usize>,
    /// End a relaxation as soon as it can no longer count toward the fits (default on): a
    /// disk forced by the ring of Eq. A1 more than D from r_in fails `ring_intact`
    /// ([`super::response::Response::converged`]), so the relaxation stops there as
    /// `ring_flowed` instead of running to the iteration limit. It enters no fit either way;
    /// relaxations it does not stop are bit for bit the same. `false` (CLI `--no-early-stop`)
    /// runs every relaxation as the paper writes it, for comparison. In a quasistatic ramp
    /// (`forcing.ramp`) a step that stops early starts the next step from where it stopped.
    #[serde(default = "default_early_stop")]
    pub early_stop: bool,
    /// Which relaxations count toward the fits: `ring-intact` (the default) or `converged`
    /// (every converged relaxation; it turns the early stop off).
    #[serde(default)]
    pub count: CountRule,
    /// FIRE's largest step `dt_max` as a multiple of its initial step `dt` (the law's,
    /// [`crate::minimise::FireParams::default_dt`]), LAMMPS's `min_modify tmax`; absent, the
    /// default 10 (`dt_max = 1` for Hertz, 0.4 harmonic). At least 1. isojam's engine only:
    /// the LAMMPS decks keep LAMMPS's default.
    #[serde(default)]
    pub fire_tmax: Option<f64>,
    /// The engine that relaxes the scene (isojam's own by default; CLI `--engine lammps`):
    /// not a key of the scene's TOML, set by the command that runs it.
    #[serde(skip)]
    pub engine: Engine,
}

/// The default step limit of an overdamped relaxation in a scene: 1e5 accepted steps, 2.6 times
/// the 38 270 steps scipy's BDF took for the slowest relaxation of the feasibility
/// probe (N = 700, f2 = 5e-4, a plastic rearrangement).
pub const OVERDAMPED_STEPS: usize = 100_000;

impl RelaxTable {
    /// The iteration limit of a relaxation by `method`.
    pub fn iteration_limit(&self, method: Method) -> usize {
        self.max_iterations.unwrap_or(match method {
            Method::Fire => 40_000,
            Method::Damped(_) => 1_000_000,
            Method::Overdamped(_) => OVERDAMPED_STEPS,
        })
    }
}

fn default_unload() -> bool {
    true
}

fn default_early_stop() -> bool {
    true
}

fn default_ftol() -> f64 {
    1e-9
}

fn default_method() -> Method {
    Method::Fire
}

fn default_kept() -> f64 {
    super::response::ELASTIC_MIN_KEPT
}

impl Default for RelaxTable {
    fn default() -> Self {
        RelaxTable {
            ftol: default_ftol(),
            method: default_method(),
            elastic_min_kept: default_kept(),
            unload: default_unload(),
            max_iterations: None,
            early_stop: default_early_stop(),
            count: CountRule::default(),
            fire_tmax: None,
            engine: Engine::default(),
        }
    }
}

/// Small overrides (`--quick`): a one-minute look at the same scene.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct QuickTable {
    pub n: Option<Vec<usize>>,
    pub seeds: Option<Vec<u64>>,
    pub dphi: Option<Vec<f64>>,
    pub ratio: Option<Vec<f64>>,
    pub r_in: Option<Vec<f64>>,
    /// Replace `forcing.dipolar`, `forcing.isotropic`, `forcing.combined`,
    /// `forcing.orientations`, `forcing.per_pressure`.
    pub dipolar: Option<Vec<f64>>,
    pub isotropic: Option<Vec<f64>>,
    pub combined: Option<Vec<f64>>,
    pub orientations: Option<Vec<Degrees>>,
    pub per_pressure: Option<bool>,
}

/// A scene.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Schema version (1).
    pub version: u32,
    pub name: String,
    /// The paper figure or claim it reproduces.
    pub paper: String,
    pub description: String,
    pub packing: PackingTable,
    pub ring: RingTable,
    pub forcing: ForcingTable,
    #[serde(default)]
    pub relax: RelaxTable,
    #[serde(default)]
    pub quick: QuickTable,
}

impl Scene {
    /// Parses and validates a scene; `origin` names it in errors ([`IsojamError::Scene`]).
    pub fn parse(text: &str, origin: &str) -> Result<Scene> {
        let scene: Scene = toml::from_str(text).map_err(|e| IsojamError::Scene {
            scene: origin.into(),
            // a name refused by one of the typed keys' readers ([`named`]) names its key
            key: NAMED_KEYS
                .into_iter()
                .find(|k| e.message().contains(&format!("`{k}` = "))),
            message: e.to_string(),
        })?;
        scene.validate().map_err(|e| match e {
            IsojamError::InvalidParameter { name, .. } => IsojamError::Scene {
                scene: origin.into(),
                key: Some(name),
                message: e.to_string(),
            },
            other => other,
        })?;
        Ok(scene)
    }

    /// An embedded scene by name, or a file by path.
    pub fn load(name_or_path: &str) -> Result<Scene> {
        if let Some((_, text)) = EMBEDDED.iter().find(|(n, _)| *n == name_or_path) {
            return Scene::parse(text, name_or_path);
        }
        let path = std::path::Path::new(name_or_path);
        let text = std::fs::read_to_string(path).map_err(|source| {
            if source.kind() == std::io::ErrorKind::NotFound {
                // neither a scene of the binary nor a file: say which names exist
                let names: Vec<&str> = EMBEDDED.iter().map(|(n, _)| *n).collect();
                IsojamError::invalid(
                    "scene",
                    name_or_path,
                    format!(
                        "an embedded scene ({}; see `isojam scenes`) or the path of a scene TOML file (no file {name_or_path} here)",
                        names.join(", ")
                    ),
                )
            } else {
                IsojamError::Io {
                    path: path.to_path_buf(),
                    source,
                }
            }
        })?;
        let mut scene = Scene::parse(&text, name_or_path)?;
        // a scene's own packing folders are found from where the scene file lies
        let base = path.parent().unwrap_or(std::path::Path::new(""));
        for dir in &mut scene.packing.folders {
            if dir.is_relative() {
                *dir = base.join(&*dir);
            }
        }
        Ok(scene)
    }

    /// The scene as run: itself, or with its `[quick]` overrides applied when `quick`.
    pub fn variant(&self, quick: bool) -> Scene {
        let mut s = self.clone();
        if !quick {
            return s;
        }
        let f = &self.quick;
        let set = |dst: &mut Vec<f64>, src: &Option<Vec<f64>>| {
            if let Some(v) = src {
                dst.clone_from(v);
            }
        };
        if let Some(v) = &f.n {
            s.packing.n = v.clone();
        }
        if let Some(v) = &f.seeds {
            s.packing.seeds = v.clone();
        }
        set(&mut s.packing.dphi, &f.dphi);
        if let Some(v) = &f.ratio {
            s.ring.ratio = v.clone();
            s.ring.r_in.clear();
        }
        if let Some(v) = &f.r_in {
            s.ring.r_in = v.clone();
            s.ring.ratio.clear();
        }
        set(&mut s.forcing.dipolar, &f.dipolar);
        set(&mut s.forcing.isotropic, &f.isotropic);
        set(&mut s.forcing.combined, &f.combined);
        if let Some(v) = &f.orientations {
            s.forcing.orientations.clone_from(v);
        }
        if let Some(v) = f.per_pressure {
            s.forcing.per_pressure = v;
        }
        s
    }

    /// Refuses a plan with a ring no packing of the scene can hold, before any packing is made
    /// (`r_in = [500.0]` on 300 disks ran "0 relaxations" and exited 0): every relaxation
    /// needs `r_in < r_out − D` ([`super::response::ResponseSpec::validate`]), and r_out is
    /// bounded above by the arena of N disks at the lowest packing fraction a jammed packing
    /// can have, [`PHI_LOWEST`]. A ring that fails against this bound fails against every
    /// packing of that N; one that passes may still miss a packing by a little, which the run
    /// then reports as failed relaxations.
    pub fn check_rings_fit(&self) -> Result<()> {
        for &n in &self.packing.n {
            let r_out = r_out_bound(n);
            for &r_in in &self.ring.r_in {
                if r_in >= r_out - crate::units::MEAN_DIAMETER {
                    return Err(IsojamError::invalid(
                        "ring.r_in",
                        r_in,
                        format!(
                            "< r_out − D for every packing: the ring lies beyond the arena of N = {n} disks (r_out < {r_out:.2} at any jammed φ ≥ {PHI_LOWEST}), so the scene would run no relaxation"
                        ),
                    ));
                }
            }
            for &q in &self.ring.ratio {
                if Ring::Ratio(q).r_in(r_out) >= r_out - crate::units::MEAN_DIAMETER {
                    return Err(IsojamError::invalid(
                        "ring.ratio",
                        q,
                        format!(
                            "> r_out/(r_out − D): at N = {n} disks (r_out < {r_out:.2} at any jammed φ ≥ {PHI_LOWEST}) the ring r_in = r_out/{q} cannot lie D inside the arena, so the scene would run no relaxation"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// A scene on its own packing folders: no `n` or `seeds` (each folder's packing has its
    /// own), and no folder named twice.
    fn validate_folders(&self) -> Result<()> {
        let p = &self.packing;
        for (key, empty) in [
            ("packing.n", p.n.is_empty()),
            ("packing.seeds", p.seeds.is_empty()),
        ] {
            if !empty {
                return Err(IsojamError::invalid(
                    key,
                    "given with packing.folders",
                    "absent with packing.folders (each folder's packing has its own N and seed; a [quick] table must not set them either)",
                ));
            }
        }
        let mut dirs = p.folders.clone();
        dirs.sort();
        dirs.dedup();
        if dirs.len() != p.folders.len() {
            return Err(IsojamError::invalid(
                "packing.folders",
                format!("{:?}", p.folders),
                "distinct folders (a folder named twice is the same packing counted twice)",
            ));
        }
        Ok(())
    }

    /// Relaxes under ring-edge rule `edge` instead of its own, its path variants those that
    /// still follow another path under it (counts below its freeze; none under a frozen edge):
    /// a freeze after the membership is already frozen is the same path.
    pub fn set_edge(&mut self, edge: EdgeRule) {
        self.forcing.edge = edge;
        self.forcing
            .path_freezes
            .retain(|&n| n < edge.dynamic_limit());
    }

    /// `forcing.path_freezes`: distinct counts ≥ 1, each below the edge rule's own freeze count
    /// (a later one would freeze a membership already frozen: the same path).
    fn validate_path_freezes(&self) -> Result<()> {
        let f = &self.forcing;
        if f.path_freezes.is_empty() {
            return Ok(());
        }
        if f.edge == EdgeRule::Frozen {
            return Err(IsojamError::invalid(
                "forcing.path_freezes",
                format!("{:?} with forcing.edge = frozen", f.path_freezes),
                "empty under a frozen edge (a freeze moment is a path of a dynamic membership)",
            ));
        }
        let limit = f.edge.dynamic_limit();
        let mut distinct = f.path_freezes.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() != f.path_freezes.len()
            || f.path_freezes.iter().any(|&n| n == 0 || n >= limit)
        {
            return Err(IsojamError::invalid(
                "forcing.path_freezes",
                format!("{:?}", f.path_freezes),
                format!(
                    "distinct force-evaluation counts in [1, {}) (below forcing.edge = {}'s own freeze)",
                    limit, f.edge
                ),
            ));
        }
        Ok(())
    }

    /// Checks every key's range.
    pub fn validate(&self) -> Result<()> {
        if self.version != 2 {
            return Err(IsojamError::invalid(
                "version",
                self.version,
                "2 (version 1 scenes were small by default with a [full] table: the top level is now the paper size, small overrides go in [quick])",
            ));
        }
        let p = &self.packing;
        if !p.folders.is_empty() {
            self.validate_folders()?;
        }
        let max = crate::packing::generate::MAX_DISKS;
        let made = p.folders.is_empty();
        if made && (p.n.is_empty() || p.n.iter().any(|&n| !(2..=max).contains(&n))) {
            return Err(IsojamError::invalid(
                "packing.n",
                format!("{:?}", p.n),
                format!("a non-empty list of integers in [2, {max}]"),
            ));
        }
        if p.dphi.is_empty() || p.dphi.iter().any(|&d| !(d > 0.0 && d < 0.5)) {
            return Err(IsojamError::invalid(
                "packing.dphi",
                format!("{:?}", p.dphi),
                "a non-empty list in (0, 0.5)",
            ));
        }
        if p.dphi_convention == DphiConvention::Contacts {
            return Err(IsojamError::invalid(
                "packing.dphi_convention",
                "contacts",
                "paper or own-jamming-point (Δφ from Z is a reading recorded for every packing, not a target)",
            ));
        }
        if p.dphi_convention == DphiConvention::Paper && p.law != Law::Hertz {
            return Err(IsojamError::invalid(
                "packing.dphi_convention",
                format!("paper with law {}", p.law.name()),
                "own-jamming-point for harmonic packings (the paper's P_init relation is for Hertz contacts)",
            ));
        }
        if made && p.seeds.is_empty() {
            return Err(IsojamError::invalid(
                "packing.seeds",
                "[]",
                "at least one seed",
            ));
        }
        let r = &self.ring;
        if r.ratio.is_empty() == r.r_in.is_empty() {
            return Err(IsojamError::invalid(
                "ring",
                "ratio and r_in",
                "exactly one of ring.ratio or ring.r_in",
            ));
        }
        if r.ratio.iter().any(|&x| !(x > 1.0 && x.is_finite())) {
            return Err(IsojamError::invalid(
                "ring.ratio",
                format!("{:?}", r.ratio),
                "r_out/r_in > 1 (r_in < r_out)",
            ));
        }
        for &x in &r.r_in {
            crate::forcing::check_r_in("ring.r_in", x)?;
        }
        if let Some(q) = r.r_res_over_r_in {
            if !(q > 1.0 && q.is_finite()) {
                return Err(IsojamError::invalid("ring.r_res_over_r_in", q, "> 1"));
            }
        }
        let f = &self.forcing;
        if f.dipolar.is_empty() && f.isotropic.is_empty() && f.combined.is_empty() {
            return Err(IsojamError::invalid(
                "forcing",
                "no amplitudes",
                "at least one of forcing.dipolar, forcing.isotropic, forcing.combined",
            ));
        }
        for (key, v) in [
            ("forcing.dipolar", &f.dipolar),
            ("forcing.isotropic", &f.isotropic),
            ("forcing.combined", &f.combined),
        ] {
            if v.iter().any(|x| !(x.is_finite() && *x != 0.0)) {
                return Err(IsojamError::invalid(
                    key,
                    format!("{v:?}"),
                    "finite, non-zero amplitudes",
                ));
            }
        }
        if f.orientations.is_empty() || f.orientations.iter().any(|x| !x.0.is_finite()) {
            return Err(IsojamError::invalid(
                "forcing.orientations",
                format!("{:?}", f.orientations),
                "a non-empty list of finite angles in degrees",
            ));
        }
        let mut seeds = p.seeds.clone();
        seeds.sort_unstable();
        seeds.dedup();
        if seeds.len() != p.seeds.len() {
            return Err(IsojamError::invalid(
                "packing.seeds",
                format!("{:?}", p.seeds),
                "distinct seeds (a repeated seed is the same packing counted twice)",
            ));
        }
        self.check_rings_fit()?;
        if !(self.relax.ftol > 0.0 && self.relax.ftol.is_finite()) {
            return Err(IsojamError::invalid(
                "relax.ftol",
                self.relax.ftol,
                "finite and > 0",
            ));
        }
        if self.relax.max_iterations == Some(0) {
            return Err(IsojamError::invalid("relax.max_iterations", 0, ">= 1"));
        }
        if !(self.relax.elastic_min_kept > 0.0 && self.relax.elastic_min_kept <= 1.0) {
            return Err(IsojamError::invalid(
                "relax.elastic_min_kept",
                self.relax.elastic_min_kept,
                "in (0, 1]",
            ));
        }
        self.validate_path_freezes()?;
        if let Some(tmax) = self.relax.fire_tmax {
            if !(tmax.is_finite() && tmax >= 1.0) {
                return Err(IsojamError::invalid(
                    "relax.fire_tmax",
                    tmax,
                    "finite and >= 1 (dt_max / dt)",
                ));
            }
            if self.relax.engine != Engine::Isojam {
                return Err(IsojamError::invalid(
                    "relax.fire_tmax",
                    tmax,
                    "unset with the LAMMPS engine (its decks keep LAMMPS's tmax = 10)",
                ));
            }
        }
        // before any packing is made: the scene's engine can carry its relaxations
        self.relax
            .engine
            .accepts(self.forcing.edge, self.relax.method)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "version = 2\nname = \"t\"\npaper = \"t\"\ndescription = \"t\"\n[packing]\nn = [100]\ndphi = [0.04]\nseeds = [1]\n[ring]\nratio = [2.0]\n[forcing]\ndipolar = [1e-5]\n";

    /// The scene error of `text`, its key and message.
    fn refusal(text: &str) -> (Option<&'static str>, String) {
        match Scene::parse(text, "t.toml") {
            Err(IsojamError::Scene {
                scene,
                key,
                message,
            }) => {
                assert_eq!(scene, "t.toml");
                (key, message)
            }
            other => panic!("expected a scene error, got {other:?}"),
        }
    }

    /// The edge rule, the method and the orientations are typed when the scene loads, from the
    /// same strings and numbers as before.
    #[test]
    fn keys_are_read_into_their_types_at_load() {
        let s = Scene::parse(
            &format!("{BASE}edge = \"dynamic-then-frozen:500\"\norientations = [0.0, 45.0]\n[relax]\nmethod = \"damped\"\n"),
            "t",
        )
        .unwrap();
        assert_eq!(s.forcing.edge, EdgeRule::DynamicThenFrozen(500));
        assert_eq!(s.forcing.orientations, [Degrees(0.0), Degrees(45.0)]);
        assert_eq!(s.relax.method.name(), "damped");
        let d = Scene::parse(BASE, "t").unwrap();
        assert_eq!(d.forcing.edge, EdgeRule::default());
        assert_eq!(d.relax.method, Method::Fire);
        assert_eq!(d.forcing.orientations, [Degrees(0.0)]);
    }

    /// A name outside the allowed ones is refused at load, naming the key, the value and the
    /// allowed names; a value out of range names its key; a syntax error has no key.
    #[test]
    fn refusals_name_the_key_the_value_and_the_allowed_ones() {
        let (key, m) = refusal(&format!("{BASE}edge = \"sticky\"\n"));
        assert_eq!(key, Some("forcing.edge"));
        assert!(
            m.contains("`forcing.edge` = sticky") && m.contains(EdgeRule::NAMES),
            "{m}"
        );
        let (key, m) = refusal(&format!("{BASE}[relax]\nmethod = \"verlet\"\n"));
        assert_eq!(key, Some("relax.method"));
        assert!(
            m.contains("`relax.method` = verlet") && m.contains(Method::NAMES),
            "{m}"
        );
        let (key, m) = refusal(&format!("{BASE}orientations = []\n"));
        assert_eq!(key, Some("forcing.orientations"));
        assert!(m.contains("finite angles in degrees"), "{m}");
        assert_eq!(refusal(&format!("{BASE}edge = \n")).0, None);
        for tmax in ["0.5", "nan", "inf"] {
            let (key, m) = refusal(&format!("{BASE}[relax]\nfire_tmax = {tmax}\n"));
            assert_eq!(key, Some("relax.fire_tmax"));
            assert!(m.contains(">= 1 (dt_max / dt)"), "{m}");
        }
        let mut lammps = Scene::parse(&format!("{BASE}[relax]\nfire_tmax = 4.0\n"), "t").unwrap();
        lammps.relax.engine = Engine::Lammps { ranks: 1 };
        let e = lammps.validate().unwrap_err().to_string();
        assert!(e.contains("relax.fire_tmax") && e.contains("LAMMPS"), "{e}");
    }
}
