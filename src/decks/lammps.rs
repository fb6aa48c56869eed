//! LAMMPS decks (tested with Debian's LAMMPS 29 Sep 2021).
//!
//! Mapping of isojam's model (one place, see also [`crate::contact::law`]):
//! * `units lj`, `dimension 2`, `atom_style sphere`, `boundary f f p`, one atom type per disk
//!   size (atom-style variables cannot read `radius` in this build), masses from
//!   `set density/disc 1` (m = π r²).
//! * Hertz: `pair_style gran/hertz/history k NULL 0 NULL 0 0` — LAMMPS's Hertz force is
//!   `k sqrt(R_eff) δ^{3/2}`, frictionless (`xmu = 0`) and undamped (`γ_n = 0`); harmonic:
//!   `gran/hooke/history k NULL 0 NULL 0 0` (`F = k δ`).
//! * `comm_modify vel yes` (granular pairs need ghost velocities).
//! * Contacts: `compute pair/local dist force … cutoff radius` (without `cutoff radius` it lists
//!   non-touching neighbour pairs) with `compute property/local patom1 patom2 cutoff radius`.
//! * Per-atom stress: `compute stress/atom NULL pair`; LAMMPS's `−(1/2) Σ r_a F_b` per atom,
//!   so the paper's σ^μ (Appendix A) is 2 × this (pair part), up to LAMMPS's sign convention
//!   (its stress/atom is minus the per-atom virial: σ^μ = 2 × stress/atom here, tested).
//! * The arena wall is not part of the static contact scene: it adds no disk–disk contact.

use super::{header, Deck};
use crate::contact::Law;
use crate::forcing::EdgeRule;
use crate::packing::Packing;

/// Distinct radii of a packing, ascending: atom type `t` has radius `radii[t − 1]`.
pub fn radius_types(p: &Packing) -> Vec<f64> {
    let mut r: Vec<f64> = p.disks.radius.clone();
    r.sort_by(|a, b| a.total_cmp(b));
    r.dedup();
    r
}

/// The comment line of an isojam-written LAMMPS data file that carries what the data format has
/// no field for: `# isojam-packing arena_radius=R wall=W law=L protocol=P seed=S`.
pub const PACKING_TAG: &str = "# isojam-packing";

/// The [`PACKING_TAG`] line of a packing.
pub fn packing_tag(p: &Packing) -> String {
    format!(
        "{PACKING_TAG} arena_radius={:?} wall={} law={} protocol={} seed={}\n",
        p.arena.radius,
        p.meta.spec.wall.name(),
        p.meta.spec.law.name(),
        p.meta.spec.protocol.name(),
        p.meta.spec.seed
    )
}

/// The LAMMPS data file of a packing (ids are isojam ids + 1), with its [`PACKING_TAG`] line.
pub fn data_file(p: &Packing, command: &str) -> String {
    let radii = radius_types(p);
    let l = p.arena.radius + 1.0;
    let mut s = header("#", command);
    s.push_str(&packing_tag(p));
    s.push_str(&format!(
        "\n{} atoms\n{} atom types\n\n{:?} {l:?} xlo xhi\n{:?} {l:?} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n",
        p.disks.len(),
        radii.len(),
        -l,
        -l
    ));
    for i in 0..p.disks.len() {
        let r = p.disks.radius[i];
        let t = radii.iter().position(|&x| x == r).expect("radius listed") + 1;
        let x = p.disks.pos[i];
        s.push_str(&format!(
            "{} {t} {:?} 1.0 {:?} {:?} 0.0\n",
            i + 1,
            2.0 * r,
            x.x,
            x.y
        ));
    }
    s
}

/// `pair_style` line of a law with stiffness 1, frictionless and undamped.
pub fn pair_style(law: Law) -> String {
    format!("pair_style gran/{}", granular_model(law))
}

/// The granular contact model and its arguments (`kn kt γn γt μ dampflag`: k = 1, no damping,
/// no friction), shared by the pair style and `fix wall/gran`.
pub(crate) fn granular_model(law: Law) -> &'static str {
    match law {
        Law::Hertz => "hertz/history 1.0 NULL 0.0 NULL 0.0 0",
        Law::Harmonic => "hooke/history 1.0 NULL 0.0 NULL 0.0 0",
    }
}

/// The static contact scene: read the packing, `run 0`, dump per-contact forces, per-atom
/// forces and per-atom stresses at full precision.
pub fn static_contacts(p: &Packing, command: &str) -> Deck {
    let mut input = header("#", command);
    input.push_str(&format!(
        "# static contact forces and per-atom stresses of a {n}-disk {law} packing (seed {seed}, wall {wall})\n\
units lj\n\
dimension 2\n\
atom_style sphere\n\
boundary f f p\n\
comm_modify vel yes\n\
read_data data.packing\n\
set group all density/disc 1.0\n\
{pair}\n\
pair_coeff * *\n\
neighbor 0.2 bin\n\
compute pl all pair/local dist force cutoff radius\n\
compute pp all property/local patom1 patom2 cutoff radius\n\
compute st all stress/atom NULL pair\n\
dump contacts all local 1 contacts.dump c_pp[1] c_pp[2] c_pl[1] c_pl[2]\n\
dump_modify contacts format float %.17g\n\
dump atoms all custom 1 atoms.dump id fx fy c_st[1] c_st[2] c_st[4]\n\
dump_modify atoms format float %.17g sort id\n\
thermo_style custom step pe press\n\
thermo_modify format float %.17g\n\
run 0\n",
        n = p.disks.len(),
        law = p.meta.spec.law.name(),
        seed = p.meta.spec.seed,
        wall = p.meta.spec.wall.name(),
        pair = pair_style(p.meta.spec.law),
    ));
    Deck {
        files: vec![
            ("in.static".into(), input),
            ("data.packing".into(), data_file(p, command)),
        ],
    }
}

/// Freezes ring membership: the dynamic test evaluated once into the static group `group`
/// (`group … variable`), read back by the force variable through `gmask`.
pub(crate) fn freeze_ring(group: &str) -> String {
    format!("group {group} variable inring\nvariable member atom gmask({group})\n")
}

/// The relaxation commands of a deck: `stage(total)`, or under dynamic-then-frozen:N with
/// N < `total`, `stage(N)`, the freeze ([`freeze_ring`]) and `stage(total − N)` (the
/// relaxation's iterations or steps split at the freeze).
pub(crate) fn staged(
    ring: Option<&RingDeck>,
    total: usize,
    stage: impl Fn(usize) -> String,
) -> String {
    match ring.map(RingDeck::edge) {
        Some(EdgeRule::DynamicThenFrozen(n)) if n < total => format!(
            "{}# ring edge: freeze membership after {n} iterations\n{}{}",
            stage(n),
            freeze_ring("ring1"),
            stage(total - n)
        ),
        _ => stage(total),
    }
}

/// The columns of a relaxation deck's final dump: `id type x y radius` (what `isojam import
/// --lammps-dump` reads back into a packing), plus `v_member` (1 for a disk the ring forces)
/// with a ring (what `isojam respond --from-lammps-dump` needs to rebuild the applied forces).
pub fn final_columns(ring: bool) -> String {
    format!("id type x y radius{}", if ring { " v_member" } else { "" })
}

/// The final-state dump of relaxation deck `name`.
pub fn final_dump(name: &str) -> String {
    format!("final_{name}.dump")
}

/// The ring forcing of Eq. A1 in a relaxation deck, made by [`RingDeck::new`] (so its edge
/// rule is one a deck can carry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingDeck {
    pub r_in: f64,
    pub f0: f64,
    pub f2: f64,
    /// Membership rule: dynamic is an atom-style test on the current positions (dynamic groups
    /// are not re-evaluated during `minimize`, so the test lives in the force variable);
    /// frozen evaluates it once into a static group (`group … variable`, read back with `gmask`;
    /// `fix store/state 0` stores zeros for a variable in this build); dynamic-then-frozen:N runs a
    /// first `minimize` of N iterations with the dynamic test, stores it, and goes on.
    edge: EdgeRule,
}

impl RingDeck {
    /// The ring of Eq. A1 at `r_in` with `f0`, `f2` under membership rule `edge`: every rule
    /// but [`EdgeRule::DynamicUntilStill`], whose freeze waits on the packing's displacements
    /// over a window, which a `minimize` cannot watch.
    pub fn new(r_in: f64, f0: f64, f2: f64, edge: EdgeRule) -> crate::Result<Self> {
        match edge {
            EdgeRule::DynamicUntilStill(_) => Err(crate::IsojamError::invalid(
                "forcing",
                edge,
                "dynamic, frozen or dynamic-then-frozen[:N] in a LAMMPS or LIGGGHTS deck (dynamic-until-still freezes when the packing stands still, which a deck cannot watch)",
            )),
            _ => Ok(RingDeck { r_in, f0, f2, edge }),
        }
    }

    /// The membership rule.
    pub fn edge(&self) -> EdgeRule {
        self.edge
    }
}

/// What a relaxation deck relaxes: the packing in its arena, optionally forced by a ring, to
/// `max_i |F_i| < ftol` (absolute).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxDeck {
    pub ftol: f64,
    pub max_iterations: usize,
    /// FIRE's initial time step (`timestep`).
    pub dt: f64,
    pub ring: Option<RingDeck>,
}

/// Atom-style variables and `fix addforce` implementing the circular wall with isojam's
/// `R_eff` convention, plus the ring forcing when given: `fix wall/gran/region` does not act
/// during `minimize` in LAMMPS, and `fix addforce` under `minimize` needs an `energy`
/// variable. The ring force has no potential; its `energy` entry `−f_r ρ` is only reported
/// (`etol 0`: FIRE stops on forces).
///
/// One fix per atom type (group `tT`), its radius and `R_eff` written into the formulas:
/// LAMMPS evaluates every `v_` reference to another atom-style variable as a whole pass over
/// the atoms, so the formulas are written out rather than chained through named variables
/// (the same arithmetic in the same order: the same bits). `reff(r)` is the `R_eff`
/// expression of a disk of radius `r` against the wall (a number, or a formula in `v_ra` when
/// the arena changes size).
pub(crate) fn external_fix(
    p: &Packing,
    ring: Option<&RingDeck>,
    reff: impl Fn(f64) -> String,
) -> String {
    let mut s = format!(
        "# circular wall of radius r_a = {ra:?} ({wall} R_eff), as atom-style forces, one fix per type\n\
variable ra equal {ra:?}\n",
        ra = p.arena.radius,
        wall = p.meta.spec.wall.name(),
    );
    let ring_energy = match ring {
        None => "",
        Some(g) => {
            s.push_str(&format!(
                "# ring forcing (Eq. A1): r_in = {r_in:?}, f0 = {f0:?}, f2 = {f2:?}, edge {edge}\n\
variable rho atom sqrt(x*x+y*y)\n\
variable inring atom abs(v_rho-{r_in:?})<=0.5\n",
                r_in = g.r_in,
                f0 = g.f0,
                f2 = g.f2,
                edge = g.edge,
            ));
            if g.edge == EdgeRule::Frozen {
                s.push_str(&freeze_ring("ring0"));
            } else {
                s.push_str("variable member atom v_inring\n");
            }
            s.push_str(&format!(
                "variable fr atom v_member*({f0:?}+2.0*{f2:?}*(x*x-y*y)/(v_rho*v_rho))\n",
                f0 = g.f0,
                f2 = g.f2
            ));
            "-v_fr*sqrt(x*x+y*y)"
        }
    };
    for (i, r) in radius_types(p).iter().enumerate() {
        let t = i + 1;
        // δ₊ = max(ρ + r − r_a, 0), written as (δ>0)*δ
        let d = format!("(sqrt(x*x+y*y)+{r:?}-v_ra)");
        let dp = format!("(({d}>0)*{d})");
        let (force, energy) = match p.meta.spec.law {
            Law::Hertz => {
                let k = format!("sqrt({})", reff(*r));
                (format!("(-({k}*{dp}^1.5))"), format!("0.4*{k}*{dp}^2.5"))
            }
            Law::Harmonic => (format!("(-{dp})"), format!("0.5*{dp}^2")),
        };
        let radial = match ring {
            None => force,
            Some(_) => format!("({force}+v_fr)"),
        };
        s.push_str(&format!(
            "group t{t} type {t}\n\
variable fx{t} atom {radial}*x/sqrt(x*x+y*y)\n\
variable fy{t} atom {radial}*y/sqrt(x*x+y*y)\n\
variable ew{t} atom {energy}{ring_energy}\n"
        ));
    }
    s.push_str(&wall_fixes(p));
    s
}

/// The `fix addforce` lines of [`external_fix`]'s wall (its variables defined), one per type.
pub(crate) fn wall_fixes(p: &Packing) -> String {
    (1..=radius_types(p).len())
        .map(|t| {
            format!(
                "fix wall{t} t{t} addforce v_fx{t} v_fy{t} 0.0 energy v_ew{t}\n\
fix_modify wall{t} energy yes\n"
            )
        })
        .collect()
}

/// Removes [`wall_fixes`].
pub(crate) fn unfix_walls(p: &Packing) -> String {
    (1..=radius_types(p).len())
        .map(|t| format!("unfix wall{t}\n"))
        .collect()
}

/// [`external_fix`] for a packing's fixed arena (`R_eff` numbers from [`crate::geometry::Arena::wall_reff`]).
pub(crate) fn packing_wall(p: &Packing, ring: Option<&RingDeck>) -> String {
    external_fix(p, ring, |r| format!("{:?}", p.arena.wall_reff(r)))
}

/// The opening of a FIRE deck: 2D granular disks read from `data`, the law's pair style, a
/// neighbour list rebuilt whenever needed.
pub(crate) fn fire_setup(law: Law, data: &str) -> String {
    format!(
        "units lj\n\
dimension 2\n\
atom_style sphere\n\
boundary f f p\n\
comm_modify vel yes\n\
atom_modify map array\n\
read_data {data}\n\
set group all density/disc 1.0\n\
{pair}\n\
pair_coeff * *\n\
neighbor 0.1 bin\n\
neigh_modify every 1 delay 0 check yes\n",
        pair = pair_style(law)
    )
}

/// The minimiser lines of a FIRE deck at initial step `dt`: 2D, LAMMPS `min_style fire`
/// stopping on the largest force component (`min_modify norm max`, isojam's max|F|).
pub fn fire_minimiser(dt: f64) -> String {
    format!("fix e2d all enforce2d\ntimestep {dt:?}\nmin_style fire\nmin_modify norm max\n")
}

/// FIRE relaxation of a packing (its positions as the start state) in the arena, with the
/// ring forcing when given, to `max|F| < ftol` (`min_modify norm max`; `etol 0` since granular
/// pairs report no energy). Files: `in.NAME` and `data.packing`; LAMMPS writes the final state
/// to [`final_dump`]`(NAME)` ([`final_columns`]: `id type x y radius`, plus `v_member` with a
/// ring: what `isojam import --lammps-dump` and `isojam respond --from-lammps-dump` read).
pub fn fire_relax(p: &Packing, relax: &RelaxDeck, name: &str, command: &str) -> Deck {
    let ftol = relax.ftol;
    let max = relax.max_iterations;
    let minimise = staged(relax.ring.as_ref(), max, |k| {
        format!("minimize 0.0 {ftol:e} {k} {k}\n")
    });
    let what = relax.ring.map_or(String::new(), |g| {
        format!(
            ", ring r_in = {} f0 = {:e} f2 = {:e} ({})",
            g.r_in, g.f0, g.f2, g.edge
        )
    });
    let mut input = header("#", command);
    input.push_str(&format!(
        "# FIRE relaxation of a {n}-disk {law} packing (seed {seed}, wall {wall_name}){what} to max|F| < {ftol:e}\n\
{setup}\
{external}\
{fire}\
thermo 1000\n\
{minimise}\
write_dump all custom {dump} {columns} modify format float %.17g sort id\n",
        dump = final_dump(name),
        columns = final_columns(relax.ring.is_some()),
        n = p.disks.len(),
        law = p.meta.spec.law.name(),
        setup = fire_setup(p.meta.spec.law, "data.packing"),
        external = packing_wall(p, relax.ring.as_ref()),
        seed = p.meta.spec.seed,
        wall_name = p.meta.spec.wall.name(),
        fire = fire_minimiser(relax.dt),
    ));
    Deck {
        files: vec![
            (format!("in.{name}"), input),
            ("data.packing".into(), data_file(p, command)),
        ],
    }
}
