//! The record of a packing (`packing.json`), in four parts: what was asked ([`RecordSpec`]),
//! what was measured on the disks ([`PackingState`]), where they came from ([`Provenance`]) and
//! what making them cost ([`Cost`]). One function, [`PackingMeta::measure`], measures the
//! record of every packing, generated or read from elsewhere.
//!
//! On disk the parts are flattened into one JSON object with the keys of the flat record this
//! replaced, in the same order (`n`, `law`, … `version`), so records written before read as
//! they were and new ones are written with the same keys.

use super::dphi;
use super::files::disks_sha256;
use super::protocol::{Protocol, Target};
use crate::contact::{ForceField, Law};
use crate::geometry::{Arena, Disks, WallCurvature};
use crate::minimise::{NoExternal, System};
use crate::observables::{pressure, wall_pressure, NetworkStats};
use crate::{IsojamError, Result};
use serde::{Deserialize, Serialize};

/// Z convention written into every record.
pub const Z_CONVENTION: &str =
    "Z = 2 (N_disk_disk + N_wall)/N: a wall contact is one constraint like a disk-disk one, so Z_c = 4; rattlers: < 3 contacts (a wall contact counts), removed iteratively";

/// The record of a generated (or loaded) packing: the `packing.json` of the CLI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct PackingMeta {
    /// What was asked for.
    #[serde(flatten)]
    pub spec: RecordSpec,
    /// What the disks measure.
    #[serde(flatten)]
    pub state: PackingState,
    /// What the generation cost.
    #[serde(flatten)]
    pub cost: Cost,
    /// Where the disks came from.
    #[serde(flatten)]
    pub provenance: Provenance,
}

/// What was asked for: the packing's system and protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct RecordSpec {
    /// Number of disks.
    pub n: usize,
    pub law: Law,
    /// Stiffness k (always 1: internal units).
    pub stiffness: f64,
    /// Wall `R_eff` convention.
    pub wall: WallCurvature,
    pub protocol: Protocol,
    pub seed: u64,
    /// What the generation aimed at (absent in records written before this field existed and
    /// for imported disks without a target pressure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<Target>,
}

/// The jamming point of the generation, when it was searched (not a function of the disks: it
/// is kept when the rest of the state is measured again).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct JammingReadings {
    /// The packing's own jamming point (`None` for the paper's pressure-targeted protocol,
    /// which never needs it).
    pub phi_j: Option<f64>,
    /// Checks of φ_J on the compressed configuration (bracket tests, see
    /// [`super::generate::compress`]).
    pub phi_j_checks: usize,
    /// How far those moved φ_J from the first search's value.
    pub phi_j_shift: f64,
    /// Measured `φ − φ_J` (when φ_J was searched).
    pub dphi: Option<f64>,
}

/// What the disks measure, in their arena (all in internal units: k = 1, D = 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct PackingState {
    /// Arena radius `r_a`.
    pub arena_radius: f64,
    /// Measurement radius `r_out = r_a − D/2`.
    pub r_out: f64,
    /// Packing fraction: disk area over arena area.
    pub phi: f64,
    #[serde(flatten)]
    pub jamming: JammingReadings,
    /// `(P/0.27)^{2/3}` (Hertz only).
    pub dphi_from_pressure: Option<f64>,
    /// `((Z_nr − 4)/3.3)²`.
    pub dphi_from_z: Option<f64>,
    /// Disk–disk virial pressure over the arena area.
    pub pressure: f64,
    /// Total wall force over the circumference `2π r_a` (0 when read from a record written
    /// before this field existed).
    #[serde(default)]
    pub wall_pressure: f64,
    /// Elastic energy.
    pub energy: f64,
    pub z: f64,
    pub z_nonrattler: f64,
    pub n_rattlers: usize,
    pub n_contacts: usize,
    pub n_wall_contacts: usize,
    /// How Z counts contacts ([`Z_CONVENTION`]).
    pub z_convention: String,
    pub max_force: f64,
    pub mean_contact_force: f64,
    /// Final force threshold.
    pub force_threshold: f64,
}

/// What the generation cost (zero for disks isojam did not generate).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Cost {
    /// FIRE iterations over the whole generation.
    pub iterations: usize,
    /// Langevin steps of the annealing cycles (absent in records written before this field).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub langevin_steps: Option<usize>,
    /// Jamming-search probes.
    pub jamming_probes: usize,
    /// Wall-clock seconds of the generation (filled by the caller that timed it).
    pub seconds: f64,
}

/// Where the disks came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Provenance {
    /// SHA-256 of the disks' `disks.csv` text ([`super::files::disks_csv`]), absent in
    /// records written before this field existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disks_sha256: Option<String>,
    /// Where the disks came from when isojam did not generate them (`isojam import`: the file,
    /// its format and SHA-256); absent for generated packings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<String>,
    /// isojam version.
    pub version: String,
}

impl PackingMeta {
    /// The record of the disks of `sys` as they are: every reading of the state (packing
    /// fraction, pressures, energy, contact network, forces, the Δφ readings), the checksum of
    /// their `disks.csv`, and the version. The one measurement of a record, for generated
    /// packings and for disks made or moved elsewhere. `jamming` is the generation's jamming
    /// point (its `dphi` is recomputed as `φ − φ_J`); `force_threshold` the relaxation's, or
    /// `None` for disks isojam did not relax (the threshold is then the max|F| they have).
    ///
    /// Contacts come from the system's own neighbour list and the forces from one evaluation
    /// at the current positions: for a state a relaxation just ended in, the same numbers the
    /// relaxation's last evaluation gave.
    pub fn measure(
        sys: &mut System,
        spec: RecordSpec,
        jamming: JammingReadings,
        force_threshold: Option<f64>,
        cost: Cost,
        origin: Option<String>,
    ) -> PackingMeta {
        let contacts = sys.contacts();
        let stats = NetworkStats::of(sys.disks.len(), &contacts);
        let e = sys.evaluate(&mut NoExternal);
        let arena = sys.field.arena;
        let phi = sys.disks.total_area() / arena.area();
        let p = pressure(&sys.disks, &contacts, &arena);
        let state = PackingState {
            arena_radius: arena.radius,
            r_out: arena.r_out(),
            phi,
            jamming: JammingReadings {
                dphi: jamming.phi_j.map(|j| phi - j),
                ..jamming
            },
            dphi_from_pressure: dphi::from_pressure(spec.law, p),
            dphi_from_z: dphi::from_contacts(stats.z_nonrattler),
            pressure: p,
            wall_pressure: wall_pressure(&contacts, &arena),
            energy: e.summary.energy,
            z: stats.z,
            z_nonrattler: stats.z_nonrattler,
            n_rattlers: stats.n_rattlers,
            n_contacts: stats.n_contacts,
            n_wall_contacts: stats.n_wall,
            z_convention: Z_CONVENTION.into(),
            max_force: e.max_force,
            mean_contact_force: e.summary.mean_contact_force(),
            force_threshold: force_threshold.unwrap_or(e.max_force),
        };
        PackingMeta {
            spec,
            state,
            cost,
            provenance: Provenance {
                disks_sha256: Some(disks_sha256(&sys.disks)),
                origin,
                version: crate::VERSION.into(),
            },
        }
    }

    /// Δφ under `convention`, when the record has what it needs (from P: Hertz only; own: when
    /// φ_J was searched).
    pub fn dphi_as(&self, convention: dphi::DphiConvention) -> Option<f64> {
        match convention {
            dphi::DphiConvention::Paper => self.state.dphi_from_pressure,
            dphi::DphiConvention::Contacts => self.state.dphi_from_z,
            dphi::DphiConvention::OwnJammingPoint => self.state.jamming.dphi,
        }
    }

    /// The jamming point a measurement relative to it uses, `(φ_c, Δφ)`: the packing's own
    /// when it was searched, else the paper's reading, `φ_c = φ − Δφ(P_init)`.
    pub fn jamming_reference(&self) -> Result<(f64, f64)> {
        let s = &self.state;
        match (s.jamming.phi_j, s.jamming.dphi, s.dphi_from_pressure) {
            (Some(phi_j), Some(d), _) => Ok((phi_j, d)),
            (_, _, Some(d)) => Ok((s.phi - d, d)),
            _ => Err(IsojamError::invalid(
                "packing",
                format!("{} packing without a jamming point", self.spec.law.name()),
                "a packing whose φ_J was searched (pack --own-jamming-point) or a Hertz packing (Δφ from P_init)",
            )),
        }
    }
}

impl RecordSpec {
    /// The record of `n` disks of `law` in a `wall` arena made by `protocol` from `seed`, in
    /// internal units (k = [`crate::units::STIFFNESS`]), no target.
    pub fn of(n: usize, law: Law, wall: WallCurvature, protocol: Protocol, seed: u64) -> Self {
        RecordSpec {
            n,
            law,
            stiffness: crate::units::STIFFNESS,
            wall,
            protocol,
            seed,
            target: None,
        }
    }
}

/// A relaxed packing with its record.
#[derive(Debug, Clone)]
pub struct Packing {
    pub disks: Disks,
    pub arena: Arena,
    pub meta: PackingMeta,
}

impl Packing {
    /// The force field of this packing (its law in its arena).
    pub fn field(&self) -> ForceField {
        ForceField {
            law: self.meta.spec.law,
            arena: self.arena,
        }
    }

    /// Every contact of the packing as stored (disk–disk from an exact pair list, then wall).
    pub fn contacts(&self) -> Vec<crate::contact::Contact> {
        self.field().contacts(&self.disks, &self.exact_candidates())
    }

    /// Every touching pair and wall contact, from a skin-free neighbour list.
    fn exact_candidates(&self) -> crate::geometry::Candidates {
        let mut nl = crate::geometry::VerletList::new(0.0);
        nl.build(&self.disks, self.arena.radius);
        nl.candidates().clone()
    }

    /// A packing of disks made elsewhere (`origin` says where), its record measured from the
    /// disks as they are ([`PackingMeta::measure`]): no target, no jamming point, no cost, and
    /// the force threshold is the max|F| the disks have (isojam did not relax them).
    pub fn from_disks(
        disks: Disks,
        arena: Arena,
        law: Law,
        protocol: Protocol,
        seed: u64,
        origin: String,
    ) -> Packing {
        let spec = RecordSpec::of(disks.len(), law, arena.wall, protocol, seed);
        let mut sys = System::new(ForceField { law, arena }, disks);
        let meta = PackingMeta::measure(
            &mut sys,
            spec,
            JammingReadings::default(),
            None,
            Cost::default(),
            Some(origin),
        );
        Packing {
            disks: sys.disks,
            arena,
            meta,
        }
    }

    /// Measures the record's state again ([`PackingMeta::measure`]) from the disks as they
    /// are now, for a state that is no longer the one generated (a relaxed response written
    /// out): the record then describes the disks it is stored with. What was asked, the
    /// jamming point, the force threshold, the cost and the origin are kept.
    pub fn refresh_record(&mut self) {
        let mut sys = System::new(self.field(), self.disks.clone());
        let m = &mut self.meta;
        *m = PackingMeta::measure(
            &mut sys,
            m.spec,
            m.state.jamming,
            Some(m.state.force_threshold),
            m.cost,
            m.provenance.origin.take(),
        );
    }

    /// Mean disk–disk contact force (wall contacts when there are none): the scale a relative
    /// force tolerance multiplies ([`crate::minimise::Tolerance::Relative`]).
    pub fn mean_contact_force(&self) -> f64 {
        let mut forces = vec![crate::geometry::Vec2::zeros(); self.disks.len()];
        self.field()
            .compute(&self.disks, &self.exact_candidates(), &mut forces)
            .mean_contact_force()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed reference record (regenerated 2026-12-23 by `isojam reference
    /// regenerate`: 21 jamming probes, 1506 contacts) reads into the parts and writes back with
    /// the same keys, in the same order, and the same values.
    #[test]
    fn reference_record_round_trips_key_for_key() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/reference/packing_700/packing.json"
        );
        let text = std::fs::read_to_string(path).unwrap();
        let meta: PackingMeta = serde_json::from_str(&text).unwrap();
        assert_eq!(meta.spec.n, 700);
        assert_eq!(meta.state.n_contacts, 1506);
        assert_eq!(meta.cost.jamming_probes, 21);
        let written = serde_json::to_string_pretty(&meta).unwrap();
        let keys = |t: &str| -> Vec<String> {
            let v: serde_json::Map<String, serde_json::Value> = serde_json::from_str(t).unwrap();
            v.keys().cloned().collect()
        };
        assert_eq!(keys(&written), keys(&text));
        let value = |t: &str| serde_json::from_str::<serde_json::Value>(t).unwrap();
        assert_eq!(value(&written), value(&text));
        assert_eq!(written.trim_end(), text.trim_end());
    }
}
