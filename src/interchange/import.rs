//! A packing folder from a LAMMPS data file or dump.
//!
//! * Data file (`atom_style sphere`, LAMMPS, or `granular`, LIGGGHTS: `id type diameter density
//!   x y z …` in the `Atoms` section): radii are half the diameters. The arena radius and the
//!   record's law, wall, protocol and seed come from an isojam [`super::PACKING_TAG`] comment
//!   when the file has one, else from the spec.
//! * Dump (`dump custom … id … x y …`): radii from a `radius` or `diameter` column, or from the
//!   atom `type` through [`ImportSpec::type_radii`]; the arena radius must be given (a dump has
//!   no place for it).
//!
//! Disks are numbered by ascending LAMMPS id. Every measured field of the record (P, Z,
//! contacts, energy, max|F|) is recomputed from the disks ([`Packing::from_disks`]).

use super::PACKING_TAG;
use crate::contact::Law;
use crate::geometry::{Arena, Disks, Vec2, WallCurvature};
use crate::packing::{Packing, Protocol};
use crate::{IsojamError, Result};
use std::path::{Path, PathBuf};

/// What to read.
#[derive(Debug, Clone, PartialEq)]
pub enum ImportSource {
    /// A LAMMPS (or LIGGGHTS) data file.
    LammpsData(PathBuf),
    /// The last snapshot of a LAMMPS `dump custom` file.
    LammpsDump(PathBuf),
}

/// What the file does not say (a data file's isojam tag overrides none of these it states).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImportSpec {
    /// Arena radius r_a (units of D); required for dumps and untagged data files.
    pub arena_radius: Option<f64>,
    /// Wall `R_eff` convention (default: the tag's, else `lammps`).
    pub wall: Option<WallCurvature>,
    /// Contact law (default: the tag's, else Hertz).
    pub law: Option<Law>,
    /// How the disks were made, recorded only (default: the tag's, else quench).
    pub protocol: Option<Protocol>,
    /// Seed recorded (default: the tag's, else 0).
    pub seed: Option<u64>,
    /// The pressure the packing was generated for, recorded as its target (default: the
    /// tag's — a generation deck's —, else none).
    pub target_pressure: Option<f64>,
    /// Radius of atom type t at index t − 1, for dumps without a radius or diameter column.
    pub type_radii: Option<Vec<f64>>,
}

impl ImportSpec {
    /// Fills the fields left unset from the [`PACKING_TAG`] line of `path` (the `final.tag` a
    /// generation deck writes beside its dump).
    pub fn with_tag_file(mut self, path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| IsojamError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let line = text
            .lines()
            .find_map(|l| l.strip_prefix(PACKING_TAG))
            .ok_or_else(|| IsojamError::BadInput {
                path: path.to_path_buf(),
                message: format!("no `{PACKING_TAG}` line"),
            })?;
        let tag = parse_tag(line, path)?;
        self.arena_radius = self.arena_radius.or(tag.arena_radius);
        self.wall = self.wall.or(tag.wall);
        self.law = self.law.or(tag.law);
        self.protocol = self.protocol.or(tag.protocol);
        self.seed = self.seed.or(tag.seed);
        self.target_pressure = self.target_pressure.or(tag.target_pressure);
        Ok(self)
    }
}

/// Fields of a [`PACKING_TAG`] line.
#[derive(Debug, Default)]
struct Tag {
    arena_radius: Option<f64>,
    wall: Option<WallCurvature>,
    law: Option<Law>,
    protocol: Option<Protocol>,
    seed: Option<u64>,
    target_pressure: Option<f64>,
}

/// Reads `source` into a packing (not yet written anywhere).
pub fn import(source: &ImportSource, spec: &ImportSpec) -> Result<Packing> {
    let (path, kind) = match source {
        ImportSource::LammpsData(p) => (p, "lammps-data"),
        ImportSource::LammpsDump(p) => (p, "lammps-dump"),
    };
    let bytes = std::fs::read(path).map_err(|source| IsojamError::Io {
        path: path.clone(),
        source,
    })?;
    let text = String::from_utf8_lossy(&bytes);
    let (rows, tag) = match source {
        ImportSource::LammpsData(_) => read_data(&text, path)?,
        ImportSource::LammpsDump(_) => (read_dump(path, spec)?, Tag::default()),
    };
    let radius = spec.arena_radius.or(tag.arena_radius).ok_or_else(|| {
        IsojamError::invalid(
            "arena-radius",
            "missing",
            format!(
                "the arena radius r_a > 0 ({kind} {} does not record it)",
                path.display()
            ),
        )
    })?;
    let wall = spec.wall.or(tag.wall).unwrap_or_default();
    let arena = Arena::new(radius, wall)?;
    let disks = disks_of(rows, path)?;
    if let Some(i) = (0..disks.len()).find(|&i| disks.pos[i].norm() >= arena.radius) {
        return Err(IsojamError::BadInput {
            path: path.clone(),
            message: format!(
                "disk {i} (by ascending id) at distance {} from the origin lies outside the arena of radius {radius} (the arena is centred at the origin)",
                disks.pos[i].norm()
            ),
        });
    }
    let origin = format!(
        "{kind} {} (sha256 {})",
        path.display(),
        crate::io::sha256_hex(&bytes)
    );
    let mut packing = Packing::from_disks(
        disks,
        arena,
        spec.law.or(tag.law).unwrap_or(Law::Hertz),
        spec.protocol.or(tag.protocol).unwrap_or_default(),
        spec.seed.or(tag.seed).unwrap_or(0),
        origin,
    );
    packing.meta.spec.target = spec
        .target_pressure
        .or(tag.target_pressure)
        .map(crate::packing::Target::Pressure);
    Ok(packing)
}

/// `(LAMMPS id, position, radius)` of one atom.
type Row = (i64, Vec2, f64);

/// Disks by ascending id, ids unique.
fn disks_of(mut rows: Vec<Row>, path: &Path) -> Result<Disks> {
    if rows.len() < 2 {
        return Err(IsojamError::BadInput {
            path: path.to_path_buf(),
            message: format!("{} atoms: a packing needs at least 2", rows.len()),
        });
    }
    rows.sort_by_key(|r| r.0);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(IsojamError::BadInput {
            path: path.to_path_buf(),
            message: format!("duplicate atom id {}", w[0].0),
        });
    }
    Disks::new(
        rows.iter().map(|r| r.1).collect(),
        rows.iter().map(|r| r.2).collect(),
    )
}

/// The `Atoms` section of a data file, and its isojam tag.
fn read_data(text: &str, path: &Path) -> Result<(Vec<Row>, Tag)> {
    let bad = |message: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message,
    };
    let mut tag = Tag::default();
    let mut declared = None;
    let mut rows = Vec::new();
    let mut in_atoms = false;
    for (k, line) in text.lines().enumerate() {
        if let Some(rest) = line.strip_prefix(PACKING_TAG) {
            tag = parse_tag(rest, path)?;
            continue;
        }
        let body = line.split('#').next().unwrap_or("").trim();
        if body.is_empty() {
            continue;
        }
        let first = body.split_whitespace().next().unwrap_or("");
        if first
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic())
        {
            // a section keyword: Atoms, Velocities, Masses, …
            in_atoms = first == "Atoms";
            continue;
        }
        if !in_atoms {
            if let Some(n) = body.strip_suffix("atoms") {
                declared = Some(
                    n.trim()
                        .parse::<usize>()
                        .map_err(|_| bad(format!("line {}: {body:?} is not `N atoms`", k + 1)))?,
                );
            }
            continue;
        }
        let v: Vec<&str> = body.split_whitespace().collect();
        if v.len() < 7 {
            return Err(bad(format!(
                "line {}: an Atoms line has {} fields; atom_style sphere/granular has `id type diameter density x y z`",
                k + 1,
                v.len()
            )));
        }
        let num = |i: usize, name: &str| -> Result<f64> {
            v[i].parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "line {}: `{name}` = {:?} is not a finite number",
                        k + 1,
                        v[i]
                    ))
                })
        };
        let id: i64 = v[0].parse().map_err(|_| {
            bad(format!(
                "line {}: atom id {:?} is not an integer",
                k + 1,
                v[0]
            ))
        })?;
        rows.push((
            id,
            Vec2::new(num(4, "x")?, num(5, "y")?),
            num(2, "diameter")? / 2.0,
        ));
    }
    match declared {
        Some(n) if n == rows.len() => Ok((rows, tag)),
        Some(n) => Err(bad(format!(
            "the header declares {n} atoms, the Atoms section has {}",
            rows.len()
        ))),
        None => Err(bad("no `N atoms` line in the header".into())),
    }
}

fn parse_tag(rest: &str, path: &Path) -> Result<Tag> {
    let bad = |message: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message,
    };
    let mut tag = Tag::default();
    for kv in rest.split_whitespace() {
        let Some((key, value)) = kv.split_once('=') else {
            return Err(bad(format!("{PACKING_TAG}: {kv:?} is not key=value")));
        };
        match key {
            "arena_radius" => {
                tag.arena_radius = Some(value.parse().map_err(|_| {
                    bad(format!(
                        "{PACKING_TAG}: arena_radius={value:?} is not a number"
                    ))
                })?)
            }
            "wall" => tag.wall = Some(WallCurvature::parse(value)?),
            "law" => tag.law = Some(Law::parse(value)?),
            "protocol" => tag.protocol = Some(Protocol::parse(value)?),
            "seed" => {
                tag.seed =
                    Some(value.parse().map_err(|_| {
                        bad(format!("{PACKING_TAG}: seed={value:?} is not an integer"))
                    })?)
            }
            "target_pressure" => {
                tag.target_pressure = Some(value.parse().map_err(|_| {
                    bad(format!(
                        "{PACKING_TAG}: target_pressure={value:?} is not a number"
                    ))
                })?)
            }
            _ => {} // later keys are for later readers
        }
    }
    Ok(tag)
}

/// The radius of a dump row.
type RadiusOf = Box<dyn Fn(&[f64]) -> Result<f64>>;

/// The last snapshot of a dump.
fn read_dump(path: &Path, spec: &ImportSpec) -> Result<Vec<Row>> {
    let t = crate::decks::parse::read_dump(path)?;
    let (ci, cx, cy) = (t.column("id")?, t.column("x")?, t.column("y")?);
    let radius_of: RadiusOf = if let Ok(c) = t.column("radius") {
        Box::new(move |row: &[f64]| Ok(row[c]))
    } else if let Ok(c) = t.column("diameter") {
        Box::new(move |row: &[f64]| Ok(row[c] / 2.0))
    } else {
        let c = t.column("type")?;
        let radii = spec.type_radii.clone().ok_or_else(|| {
            IsojamError::invalid(
                "type-radii",
                "missing",
                "the radius of each atom type (the dump has no radius or diameter column)",
            )
        })?;
        Box::new(move |row: &[f64]| {
            let ty = row[c];
            usize::try_from(ty as i64)
                .ok()
                .filter(|&k| ty.fract() == 0.0 && k >= 1 && k <= radii.len())
                .map(|k| radii[k - 1])
                .ok_or_else(|| {
                    IsojamError::invalid(
                        "type-radii",
                        format!("{} radii", radii.len()),
                        format!("a radius for every atom type of the dump (it has type {ty})"),
                    )
                })
        })
    };
    t.rows
        .iter()
        .map(|row| {
            let id = row[ci];
            if id.fract() != 0.0 {
                return Err(IsojamError::BadInput {
                    path: path.to_path_buf(),
                    message: format!("atom id {id} is not an integer"),
                });
            }
            Ok((id as i64, Vec2::new(row[cx], row[cy]), radius_of(row)?))
        })
        .collect()
}
