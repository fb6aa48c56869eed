//! LIGGGHTS decks (tested with Debian's LIGGGHTS 3.8).
//!
//! Mapping of isojam's Hertz contact (one place, see also [`crate::contact::law`]):
//! * LIGGGHTS `model hertz` has `F = (4/3) Y* sqrt(R_eff δ) δ` with
//!   `1/Y* = (1 − ν1²)/Y1 + (1 − ν2²)/Y2`; two identical materials give
//!   `F = (2/3) Y/(1 − ν²) sqrt(R_eff) δ^{3/2}`, so `Y = 1.5 (1 − ν²) k` ([`youngs_modulus`]).
//! * Masses: LIGGGHTS uses spheres, `m = (4/3) π r³ ρ`; `ρ = 3/(4r)` gives isojam's
//!   `m = π r²` ([`disk_density`]).
//! * `units si` with `soft_particles yes` (otherwise LIGGGHTS rejects a Young's modulus this
//!   small), frictionless (`coefficientFriction 0`), `tangential no_history`.
//! * LIGGGHTS's harmonic model derives its stiffness from Y and the overlap history; only the
//!   Hertz law is mapped.

use super::{header, Deck};
use crate::contact::Law;
use crate::packing::Packing;
use crate::{IsojamError, Result};

/// Poisson's ratio written into the decks (any value works once Y is mapped).
pub const POISSON: f64 = 0.1;

/// Young's modulus giving LIGGGHTS's Hertz force `k sqrt(R_eff) δ^{3/2}`: `Y = 1.5 (1 − ν²) k`.
pub fn youngs_modulus(k: f64, nu: f64) -> f64 {
    1.5 * (1.0 - nu * nu) * k
}

/// Sphere density that gives a disk of radius `r` the mass `π r²`: `ρ = 3/(4r)`.
pub fn disk_density(r: f64) -> f64 {
    3.0 / (4.0 * r)
}

/// LIGGGHTS data file (`atom_style granular`: id type diameter density x y z).
fn data_file(p: &Packing, command: &str) -> String {
    let l = p.arena.radius + 1.0;
    let mut s = header("#", command);
    s.push_str(&format!(
        "\n{} atoms\n1 atom types\n\n{:?} {l:?} xlo xhi\n{:?} {l:?} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms\n\n",
        p.disks.len(),
        -l,
        -l
    ));
    for i in 0..p.disks.len() {
        let (r, x) = (p.disks.radius[i], p.disks.pos[i]);
        s.push_str(&format!(
            "{} 1 {:?} {:?} {:?} {:?} 0.0\n",
            i + 1,
            2.0 * r,
            disk_density(r),
            x.x,
            x.y
        ));
    }
    s
}

/// The static force scene: read the packing, `run 0`, dump per-atom forces (disk–disk only).
pub fn static_forces(p: &Packing, command: &str) -> Result<Deck> {
    if p.meta.law != Law::Hertz {
        return Err(IsojamError::invalid(
            "law",
            p.meta.law.name(),
            "hertz (the only law mapped to LIGGGHTS)",
        ));
    }
    let mut input = header("#", command);
    input.push_str(&format!(
        "# static disk-disk forces of a {n}-disk hertz packing (seed {seed}); Y = 1.5 (1 - nu^2) k\n\
atom_style granular\n\
atom_modify map array\n\
boundary f f p\n\
newton off\n\
communicate single vel yes\n\
units si\n\
read_data data.packing\n\
neighbor 0.2 bin\n\
neigh_modify delay 0\n\
soft_particles yes\n\
fix m1 all property/global youngsModulus peratomtype {y:?}\n\
fix m2 all property/global poissonsRatio peratomtype {nu:?}\n\
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.9\n\
fix m4 all property/global coefficientFriction peratomtypepair 1 0.0\n\
pair_style gran model hertz tangential no_history\n\
pair_coeff * *\n\
timestep 0.001\n\
fix integr all nve/sphere\n\
dump d all custom 1 forces.dump id fx fy\n\
dump_modify d format \"%d %.17g %.17g\" sort id\n\
run 0\n",
        n = p.disks.len(),
        seed = p.meta.seed,
        y = youngs_modulus(crate::units::STIFFNESS, POISSON),
        nu = POISSON,
    ));
    Ok(Deck {
        files: vec![
            ("in.static".into(), input),
            ("data.packing".into(), data_file(p, command)),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapping_gives_unit_stiffness_and_disk_masses() {
        let (k, nu) = (1.0, POISSON);
        let y = youngs_modulus(k, nu);
        // two identical materials: Y* = Y/(2(1 − ν²)); F = (4/3) Y* sqrt(R δ) δ
        let y_star = y / (2.0 * (1.0 - nu * nu));
        assert!((4.0 / 3.0 * y_star - k).abs() < 1e-15);
        let r: f64 = 0.4166;
        let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * disk_density(r);
        assert!((m - crate::units::disk_mass(r)).abs() < 1e-15);
    }
}
