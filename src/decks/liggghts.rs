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

use super::lammps::{final_columns, final_dump, packing_wall, radius_types, staged, RingDeck};
use super::{header, Deck};
use crate::contact::Law;
use crate::minimise::DampedParams;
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

/// LIGGGHTS data file (`atom_style granular`: id type diameter density x y z), one atom type
/// per disk size as in the LAMMPS decks ([`radius_types`]: atom-style variables cannot read
/// `radius` in LIGGGHTS either).
pub fn data_file(p: &Packing, command: &str) -> String {
    let radii = radius_types(p);
    let l = p.arena.radius + 1.0;
    let mut s = header("#", command);
    s.push_str(&format!(
        "\n{} atoms\n{} atom types\n\n{:?} {l:?} xlo xhi\n{:?} {l:?} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms\n\n",
        p.disks.len(),
        radii.len(),
        -l,
        -l
    ));
    for i in 0..p.disks.len() {
        let (r, x) = (p.disks.radius[i], p.disks.pos[i]);
        let t = radii.iter().position(|&q| q == r).expect("radius listed") + 1;
        s.push_str(&format!(
            "{} {t} {:?} {:?} {:?} {:?} 0.0\n",
            i + 1,
            2.0 * r,
            disk_density(r),
            x.x,
            x.y
        ));
    }
    s
}

/// The set-up shared by every LIGGGHTS deck: units, the packing, the frictionless Hertz
/// material of every atom type (Y = 1.5 (1 − ν²) k), the pair style and the integrator.
fn preamble(p: &Packing) -> Result<String> {
    if p.meta.spec.law != Law::Hertz {
        return Err(IsojamError::invalid(
            "law",
            p.meta.spec.law.name(),
            "hertz (the only law mapped to LIGGGHTS)",
        ));
    }
    let types = radius_types(p).len();
    let per_type = |v: f64| vec![format!("{v:?}"); types].join(" ");
    let per_pair = |v: f64| vec![format!("{v:?}"); types * types].join(" ");
    Ok(format!(
        "atom_style granular\n\
atom_modify map array\n\
boundary f f p\n\
newton off\n\
communicate single vel yes\n\
units si\n\
read_data data.packing\n\
neighbor 0.2 bin\n\
neigh_modify delay 0\n\
soft_particles yes\n\
fix m1 all property/global youngsModulus peratomtype {y}\n\
fix m2 all property/global poissonsRatio peratomtype {nu}\n\
fix m3 all property/global coefficientRestitution peratomtypepair {types} {e}\n\
fix m4 all property/global coefficientFriction peratomtypepair {types} {mu}\n\
pair_style gran model hertz tangential no_history\n\
pair_coeff * *\n\
fix integr all nve/sphere\n",
        y = per_type(youngs_modulus(crate::units::STIFFNESS, POISSON)),
        nu = per_type(POISSON),
        e = per_pair(1.0),
        mu = per_pair(0.0),
    ))
}

/// The static force scene: read the packing, `run 0`, dump per-atom forces (disk–disk only).
pub fn static_forces(p: &Packing, command: &str) -> Result<Deck> {
    let mut input = header("#", command);
    input.push_str(&format!(
        "# static disk-disk forces of a {n}-disk hertz packing (seed {seed}); Y = 1.5 (1 - nu^2) k\n\
{pre}\
timestep 0.001\n\
dump d all custom 1 forces.dump id fx fy\n\
dump_modify d format \"%d %.17g %.17g\" sort id\n\
run 0\n",
        n = p.disks.len(),
        seed = p.meta.spec.seed,
        pre = preamble(p)?,
    ));
    Ok(Deck {
        files: vec![
            ("in.static".into(), input),
            ("data.packing".into(), data_file(p, command)),
        ],
    })
}

/// A damped-dynamics relaxation in a LIGGGHTS deck (LIGGGHTS has no FIRE): `fix nve/sphere`
/// with `fix viscous γ`, the drag on the half-step velocity as in isojam's
/// [`DampedDynamics`](crate::minimise::DampedDynamics), for a fixed number of steps (LIGGGHTS
/// 3.8 has no `fix halt`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedDeck {
    pub params: DampedParams,
    pub steps: usize,
    pub ring: Option<RingDeck>,
}

/// Damped dynamics of a packing (its positions as the start state) in the arena — the wall
/// and the ring forcing as the same atom-style `fix addforce` as the LAMMPS decks, so
/// LIGGGHTS's own flat `zcylinder` wall convention does not enter — for `steps` steps. Files
/// `in.NAME`, `data.packing`; LIGGGHTS writes the final state to
/// [`final_dump`]`(NAME)` (`id x y` and `v_member` with a ring). Under dynamic-then-frozen:N
/// the membership freezes after N steps.
pub fn damped_relax(p: &Packing, relax: &DampedDeck, name: &str, command: &str) -> Result<Deck> {
    relax.params.validate()?;
    let steps = relax.steps;
    let run = staged(relax.ring.as_ref(), steps, |k| format!("run {k}\n"));
    let columns = final_columns(relax.ring.is_some());
    let format = if relax.ring.is_some() {
        "%d %d %.17g %.17g %.17g %g"
    } else {
        "%d %d %.17g %.17g %.17g"
    };
    let mut input = header("#", command);
    input.push_str(&format!(
        "# damped dynamics (dt {dt:?}, gamma {g:?}, {steps} steps) of a {n}-disk hertz packing (seed {seed}); Y = 1.5 (1 - nu^2) k\n\
{pre}\
{external}\
fix drag all viscous {g:?}\n\
timestep {dt:?}\n\
thermo 1000\n\
{run}\
write_dump all custom {dump} {columns} modify format \"{format}\" sort id\n",
        dt = relax.params.dt,
        g = relax.params.gamma,
        n = p.disks.len(),
        seed = p.meta.spec.seed,
        pre = preamble(p)?,
        external = packing_wall(p, relax.ring.as_ref()),
        dump = final_dump(name),
    ));
    Ok(Deck {
        files: vec![
            (format!("in.{name}"), input),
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
