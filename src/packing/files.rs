//! The files of a packing folder: `disks.csv` (`id,x,y,radius`, shortest round-trip f64) and
//! `packing.json` ([`PackingMeta`]), each written atomically ([`crate::io::write_atomic`]).

use super::{Packing, PackingMeta};
use crate::geometry::{Arena, Disks, Vec2};
use crate::io::{read_bytes, read_text, sha256_hex, write_atomic};
use crate::{IsojamError, Result};
use std::collections::BTreeSet;
use std::path::Path;

/// `disks.csv` text: header `id,x,y,radius`, one row per disk, f64 in Rust's shortest
/// round-trip form (parsing gives back the same bits).
pub fn disks_csv(disks: &Disks) -> String {
    let mut s = String::from("id,x,y,radius\n");
    for i in 0..disks.len() {
        let p = disks.pos[i];
        s.push_str(&format!("{i},{:?},{:?},{:?}\n", p.x, p.y, disks.radius[i]));
    }
    s
}

/// The SHA-256 of the disks' `disks.csv` text, as [`write_packing`] writes it: the checksum a
/// record carries ([`super::PackingMeta::measure`] computes it).
pub fn disks_sha256(disks: &Disks) -> String {
    sha256_hex(disks_csv(disks).as_bytes())
}

/// Writes `DIR/disks.csv` and `DIR/packing.json`. The record carries the checksum of the disks
/// file (so a half-replaced pair, or a disks file cut or edited, is found on reading): it must
/// describe the disks it is written with ([`Packing::refresh_record`] after moving them).
pub fn write_packing(dir: &Path, packing: &Packing) -> Result<()> {
    let csv = disks_csv(&packing.disks);
    write_atomic(&dir.join("disks.csv"), csv.as_bytes())?;
    let json = serde_json::to_string_pretty(&packing.meta).map_err(|e| IsojamError::BadInput {
        path: dir.join("packing.json"),
        message: e.to_string(),
    })?;
    write_atomic(&dir.join("packing.json"), json.as_bytes())
}

/// Parses `disks.csv`, checking the header, finiteness, radii and unique, complete ids
/// `0..N` (rows may come in any order; disks are stored by id).
pub fn read_disks_csv(path: &Path) -> Result<Disks> {
    let bad = |message: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message,
    };
    let mut rdr = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let headers = rdr.headers().map_err(|e| bad(e.to_string()))?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| {
                bad(format!(
                    "missing column `{name}` (header must be id,x,y,radius)"
                ))
            })
    };
    let (ci, cx, cy, cr) = (col("id")?, col("x")?, col("y")?, col("radius")?);
    let mut rows: Vec<(usize, Vec2, f64)> = Vec::new();
    let mut seen = BTreeSet::new();
    for (line, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let row = line + 2;
        let field = |c: usize, name: &str| -> Result<f64> {
            let txt = rec
                .get(c)
                .ok_or_else(|| bad(format!("row {row}: missing `{name}`")))?;
            let v: f64 = txt
                .trim()
                .parse()
                .map_err(|_| bad(format!("row {row}: `{name}` = {txt:?} is not a number")))?;
            if !v.is_finite() {
                return Err(bad(format!("row {row}: `{name}` = {txt} is not finite")));
            }
            Ok(v)
        };
        let id_txt = rec.get(ci).unwrap_or("").trim();
        let id: usize = id_txt.parse().map_err(|_| {
            bad(format!(
                "row {row}: `id` = {id_txt:?} is not a non-negative integer"
            ))
        })?;
        if !seen.insert(id) {
            return Err(bad(format!("row {row}: duplicate id {id}")));
        }
        let (x, y, r) = (field(cx, "x")?, field(cy, "y")?, field(cr, "radius")?);
        if r <= 0.0 {
            return Err(bad(format!("row {row}: `radius` = {r} must be > 0")));
        }
        rows.push((id, Vec2::new(x, y), r));
    }
    let n = rows.len();
    if let Some(&missing) = (0..n).collect::<BTreeSet<_>>().difference(&seen).next() {
        return Err(bad(format!("ids must be 0..{n}; id {missing} is missing")));
    }
    rows.sort_by_key(|r| r.0);
    Disks::new(
        rows.iter().map(|r| r.1).collect(),
        rows.iter().map(|r| r.2).collect(),
    )
}

/// Reads `DIR/disks.csv` and `DIR/packing.json`, checking that every disk lies inside the
/// arena (`|x| < r_a`) and that the record matches the disks: its N, the checksum of the disks
/// file (records written before it existed have none), and the pressure recomputed from the
/// contacts (to 1e-6: a disk moved or a packing swapped for another shows).
pub fn read_packing(dir: &Path) -> Result<Packing> {
    let dpath = dir.join("disks.csv");
    let disks = read_disks_csv(&dpath)?;
    let jpath = dir.join("packing.json");
    let text = read_text(&jpath)?;
    let meta: PackingMeta = serde_json::from_str(&text).map_err(|e| IsojamError::BadInput {
        path: jpath.clone(),
        message: e.to_string(),
    })?;
    if meta.spec.n != disks.len() {
        return Err(IsojamError::BadInput {
            path: jpath,
            message: format!(
                "n = {} but disks.csv has {} disks",
                meta.spec.n,
                disks.len()
            ),
        });
    }
    let arena = Arena::new(meta.state.arena_radius, meta.spec.wall)?;
    if let Some(i) = (0..disks.len()).find(|&i| disks.pos[i].norm() >= arena.radius) {
        return Err(IsojamError::BadInput {
            path: dir.join("disks.csv"),
            message: format!(
                "disk {i} at distance {} lies outside the arena of radius {}",
                disks.pos[i].norm(),
                arena.radius
            ),
        });
    }
    if let Some(sum) = &meta.provenance.disks_sha256 {
        let bytes = read_bytes(&dpath)?;
        if &sha256_hex(&bytes) != sum {
            return Err(IsojamError::BadInput {
                path: dpath,
                message: "does not match the checksum recorded in packing.json (cut, edited or replaced without its record): regenerate the packing".into(),
            });
        }
    }
    let packing = Packing { disks, arena, meta };
    let c = packing.contacts();
    let p = crate::observables::pressure(&packing.disks, &c, &packing.arena);
    let recorded = packing.meta.state.pressure;
    if (p - recorded).abs() > 1e-6 * recorded.abs() + 1e-300 {
        return Err(IsojamError::BadInput {
            path: jpath,
            message: format!(
                "records P = {recorded:e} but the disks give P = {p:e}: the record belongs to another state"
            ),
        });
    }
    Ok(packing)
}
