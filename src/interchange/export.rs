//! A packing and its per-disk observables as a LAMMPS dump or an extended-XYZ file.
//!
//! Columns, per disk (by isojam id; LAMMPS ids are id + 1): type (1 = small, 2 = large, by
//! ascending radius), x, y, z = 0, radius, the per-disk stress σ^μ of Appendix A (xx, yy, xy;
//! disk–disk contacts, units k·D, compression negative), the disk's contact count (a wall contact
//! counts one), the rattler flag (< 3 contacts, removed iteratively) and, with a ring radius,
//! the ring-membership flag of Eq. A1 (centre within D/2 of r_in).

use super::packing_tag;
use crate::forcing::ring::in_ring;
use crate::observables::{per_disk_stress, WallTerm};
use crate::packing::{rattlers, Packing};
use crate::{IsojamError, Result};
use nalgebra::Matrix2;

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// LAMMPS `dump custom` text (OVITO and `read_dump` read it).
    LammpsDump,
    /// Extended XYZ (OVITO, ASE).
    Extxyz,
}

impl ExportFormat {
    /// Parses `lammps-dump` or `extxyz`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "lammps-dump" => Ok(ExportFormat::LammpsDump),
            "extxyz" => Ok(ExportFormat::Extxyz),
            _ => Err(IsojamError::invalid("format", s, "lammps-dump or extxyz")),
        }
    }
}

/// The per-disk observables an export carries.
#[derive(Debug, Clone, PartialEq)]
pub struct PerDisk {
    pub kind: Vec<usize>,
    pub stress: Vec<Matrix2<f64>>,
    pub contacts: Vec<usize>,
    pub rattler: Vec<bool>,
    /// `None` without a ring radius.
    pub ring: Option<Vec<bool>>,
}

impl PerDisk {
    /// Measures them on `p`; `r_in` adds ring membership.
    pub fn of(p: &Packing, r_in: Option<f64>) -> Result<Self> {
        if let Some(r) = r_in {
            if !(r > 0.0 && r < p.arena.radius) {
                return Err(IsojamError::invalid(
                    "r-in",
                    r,
                    format!("in (0, r_a = {})", p.arena.radius),
                ));
            }
        }
        let contacts = p.contacts();
        let n = p.disks.len();
        let mut count = vec![0usize; n];
        for c in &contacts {
            count[c.i] += 1;
            if c.j != crate::contact::WALL {
                count[c.j as usize] += 1;
            }
        }
        let radii = crate::decks::lammps::radius_types(p);
        Ok(PerDisk {
            kind: (0..n)
                .map(|i| {
                    radii
                        .iter()
                        .position(|&r| r == p.disks.radius[i])
                        .unwrap_or(0)
                        + 1
                })
                .collect(),
            stress: per_disk_stress(&p.disks, &contacts, WallTerm::Exclude),
            contacts: count,
            rattler: rattlers(n, &contacts),
            ring: r_in.map(|r| p.disks.pos.iter().map(|x| in_ring(x.norm(), r)).collect()),
        })
    }
}

/// The file text of `p` in `format`.
pub fn export(p: &Packing, per: &PerDisk, format: ExportFormat) -> String {
    let l = p.arena.radius + 1.0;
    let ring = |i: usize| per.ring.as_ref().map_or(0, |r| r[i] as u8);
    let row = |i: usize| {
        let (x, s) = (p.disks.pos[i], per.stress[i]);
        format!(
            "{:?} {:?} 0 {:?} {:?} {:?} {:?} {} {} {}",
            x.x,
            x.y,
            p.disks.radius[i],
            s[(0, 0)],
            s[(1, 1)],
            s[(0, 1)],
            per.contacts[i],
            per.rattler[i] as u8,
            ring(i)
        )
    };
    let n = p.disks.len();
    let mut out = String::new();
    match format {
        ExportFormat::LammpsDump => {
            out.push_str(&format!(
                "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS ff ff pp\n{:?} {l:?}\n{:?} {l:?}\n-0.5 0.5\n\
                 ITEM: ATOMS id type x y z radius sxx syy sxy contacts rattler ring\n",
                -l, -l
            ));
            for i in 0..n {
                out.push_str(&format!("{} {} {}\n", i + 1, per.kind[i], row(i)));
            }
        }
        ExportFormat::Extxyz => {
            let tag = packing_tag(p);
            let tag = tag.trim_start_matches("# ").trim_end();
            out.push_str(&format!(
                "{n}\nLattice=\"{w:?} 0 0 0 {w:?} 0 0 0 1\" Origin=\"{o:?} {o:?} -0.5\" pbc=\"F F T\" \
                 Properties=species:S:1:pos:R:3:radius:R:1:sxx:R:1:syy:R:1:sxy:R:1:contacts:I:1:rattler:I:1:ring:I:1 \
                 comment=\"{tag}\"\n",
                w = 2.0 * l,
                o = -l
            ));
            for i in 0..n {
                out.push_str(&format!("T{} {}\n", per.kind[i], row(i)));
            }
        }
    }
    out
}
