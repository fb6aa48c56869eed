//! A LAMMPS deck that makes a packing by the protocol of `isojam pack` (Appendix A, the
//! pressure-targeted protocol of [`crate::packing::pressure`]), for sizes one process cannot
//! hold: it starts from isojam's random state of the same seed (`data.start`), grows it to the
//! target pressure P_init by a secant on `y = P^{1/a}` against φ (the arena and the positions
//! scaled together, `change_box … remap`, the disks' diameters kept at the mean D = 1), and with
//! `--protocol anneal` runs the annealing cycles at that pressure: over-compress to twice the
//! model's Δφ, relax, Langevin hold at a temperature and linear cooling to zero, back to P_init.
//! The end state goes to `final.dump` (`id type x y radius`) and the arena radius, law, wall,
//! protocol and seed to `final.tag`, which `isojam import --lammps-dump final.dump --tag
//! final.tag` reads back.
//!
//! Differences from isojam's generator, by construction of LAMMPS's script language:
//! * granular pair styles report no energy, so the temperature of a cycle is set from the mean
//!   disk–disk contact force f̄ (`compute pair/local force`, averaged): `T = fraction ×
//!   ENERGY_SPREAD × E(f̄)`, `E = (2/5) f̄^{5/3} R̄^{−1/3}` (Hertz, `R̄ = D/4`) or `f̄²/2`
//!   (harmonic, not calibrated), where isojam averages the energy over the contacts, wall
//!   contacts included;
//! * LAMMPS 29 Sep 2021 has no `ternary()` or `min()` in variable formulas: a choice between
//!   two values is written `b*x + (1−b)*y` with `b` a 0/1 comparison;
//! * the secant starts from a slope `c0` of this engine's packings (`P ≈ 0.17 Δφ^{3/2}`) until
//!   two jammed states give one, and an unjammed state steps φ by `pressure_search.step`;
//! * `fix enforce2d` is redefined after each `fix langevin` (LAMMPS applies fixes in the order
//!   defined: a Langevin force after enforce2d moved the disks out of the plane, where the pair
//!   style sees 3D distances; found by the live test: max|F| 2.5e-5 on the imported state);
//! * the Langevin noise is LAMMPS's (`fix langevin`, drag `−γ v` as isojam's: damp `m/γ` per
//!   type through `scale`).

use super::lammps::{
    data_file, external_fix, fire_minimiser, fire_setup, granular_model, radius_types, unfix_walls,
    wall_fixes,
};
use super::{header, Deck};
use crate::contact::Law;
use crate::geometry::WallCurvature;
use crate::packing::{Packing, PackingSpec, Protocol};
use crate::{IsojamError, Result};

/// Slope of `y = P^{1/a}` against φ on this engine's packings before two jammed states give
/// one: `P ≈ 0.17 Δφ^{3/2}` (Hertz) gives `0.17^{2/3} ≈ 0.3`; harmonic `P ≈ 0.25 Δφ`.
fn initial_slope(law: Law) -> f64 {
    match law {
        Law::Hertz => 0.3,
        Law::Harmonic => 0.25,
    }
}

/// Mean energy per contact over the energy of the mean force, `⟨E⟩ / E(f̄)`, on isojam's annealed
/// 6700-disk packing of seed 1 at the paper's P_init (9.48e-6 against 7.66e-6: forces and
/// R_eff spread, E is convex in f): the deck's temperature estimate is multiplied by it so that
/// its cycles run at isojam's temperature.
const ENERGY_SPREAD: f64 = 1.24;

/// `R_eff` of a disk of radius `r` against the wall, in terms of the deck's `v_ra`.
fn reff_expression(wall: WallCurvature, r: f64) -> String {
    match wall {
        WallCurvature::Lammps => format!("{r:?}*2.0*v_ra/(2.0*v_ra-{r:?})"),
        WallCurvature::Concave => format!("{r:?}*v_ra/(v_ra-{r:?})"),
        WallCurvature::Flat => format!("{r:?}"),
    }
}

/// The wall during the Langevin runs. `fix wall/gran/region hertz/history` on a cylinder
/// (`side in`) acts in `run` (not in `minimize`) and computes `√R_eff δ^{3/2}` with R_eff of a
/// concave wall of curvature radius 2 r_a: the `lammps` wall convention. For a Hertz packing
/// with that wall it replaces the atom-style fixes during the runs (the same force to
/// round-off, compared on a relaxed 6700-disk state; the Langevin runs then follow another
/// trajectory of the same protocol); otherwise the atom-style fixes stay.
#[derive(Default)]
struct MdWall {
    region: String,
    on: String,
    off: String,
}

impl MdWall {
    fn of(start: &Packing, law: Law, wall: WallCurvature) -> Self {
        if (law, wall) != (Law::Hertz, WallCurvature::Lammps) {
            return MdWall::default();
        }
        let model = granular_model(law);
        MdWall {
            region: "# the wall as a granular region during the Langevin runs (v_ra: the current arena)\n\
region arena cylinder z 0.0 0.0 v_ra INF INF side in units box\n"
                .to_string(),
            on: format!(
                "{}fix gwall all wall/gran/region {model} region arena\n",
                unfix_walls(start)
            ),
            off: format!("unfix gwall\n{}", wall_fixes(start)),
        }
    }
}

/// The deck generating a packing of `spec` at pressure `p_target`, from `start` (the state of
/// [`crate::packing::pressure_start`]). Files: `in.generate`, `in.seek` (the secant, included
/// once per approach), `data.start`.
pub fn generation_deck(
    start: &Packing,
    spec: &PackingSpec,
    p_target: f64,
    command: &str,
) -> Result<Deck> {
    spec.validate()?;
    if !(p_target > 0.0 && p_target.is_finite()) {
        return Err(IsojamError::invalid("pressure", p_target, "finite and > 0"));
    }
    let law = spec.law;
    let a = law.force_exponent();
    let search = &spec.pressure_search;
    let sum_r2: f64 = start.disks.radius.iter().map(|r| r * r).sum();
    let mean_force = 0.8 * p_target; // the mean contact force at P (≈ 0.8 P D)
    let final_ftol = spec.ftol.threshold(mean_force);
    let probe_ftol = search.probe_tolerance * mean_force;
    let energy_of_force = match law {
        Law::Hertz => format!("{ENERGY_SPREAD:?}*0.4*v_fbar^(5.0/3.0)/0.25^(1.0/3.0)"),
        Law::Harmonic => "0.5*v_fbar^2".to_string(),
    };
    let mut input = header("#", command);
    input.push_str(&format!(
        "# pressure-targeted {protocol} packing of {n} {law} disks (wall {wall}, seed {seed}) at P_init = {p_target:e}\n\
{setup}\
{external}\
{fire}\
compute vir all pressure NULL pair\n\
compute pl all pair/local force cutoff radius\n\
compute fbar all reduce ave c_pl\n\
thermo_style custom step c_vir c_fbar\n\
thermo 1000\n\
# the secant's model y = P^(1/a) = c (phi - phi0); S2 = sum of r^2, phi = S2/ra^2\n\
variable pt equal {p_target:e}\n\
variable yt equal {yt:e}\n\
variable S2 equal {sum_r2:?}\n\
variable c equal {c0}\n\
variable y_prev equal -1.0\n\
variable phi_prev equal -1.0\n\
variable ftol equal {probe_ftol:e}\n\
include in.seek\n",
        protocol = spec.protocol.name(),
        n = start.disks.len(),
        law = law.name(),
        wall = spec.wall.name(),
        seed = spec.seed,
        setup = fire_setup(law, "data.start"),
        external = external_fix(start, None, |r| reff_expression(spec.wall, r)),
        fire = fire_minimiser(spec.fire.dt),
        yt = p_target.powf(1.0 / a),
        c0 = initial_slope(law),
    ));
    if spec.protocol == Protocol::Anneal {
        input.push_str(&anneal_cycles(start, spec, probe_ftol, &energy_of_force));
    }
    let tag = format!(
        "{} arena_radius=${{ra}} wall={} law={} protocol={} seed={} target_pressure={p_target:?}",
        super::lammps::PACKING_TAG,
        spec.wall.name(),
        law.name(),
        spec.protocol.name(),
        spec.seed
    );
    input.push_str(&format!(
        "# the final relaxation to the packing's tolerance\n\
variable ftol equal {final_ftol:e}\n\
include in.seek\n\
print \"{tag}\" file final.tag screen no\n\
print \"final: phi = ${{phi}}, P = ${{P}}, arena radius ${{ra}}\"\n\
write_dump all custom final.dump id type x y radius modify format float %.17g sort id\n"
    ));
    let seek = seek_script(spec, a, p_target);
    Ok(Deck {
        files: vec![
            ("in.generate".into(), input),
            ("in.seek".into(), seek),
            ("data.start".into(), data_file(start, command)),
        ],
    })
}

/// The annealing cycles of the generation deck (Appendix A's protocol): per cycle,
/// over-compress, relax, hold and cool under a Langevin thermostat at a temperature set from
/// the mean contact force, then seek P_init again (`in.seek`).
fn anneal_cycles(
    start: &Packing,
    spec: &PackingSpec,
    probe_ftol: f64,
    energy_of_force: &str,
) -> String {
    let law = spec.law;
    let search = &spec.pressure_search;
    let radii = radius_types(start);
    let mut input = String::new();
    let an = &spec.anneal;
    let md_wall = MdWall::of(start, law, spec.wall);
    input.push_str(&md_wall.region);
    let gamma = an.dynamics.gamma;
    let scale: Vec<String> = radii
        .iter()
        .enumerate()
        .map(|(t, r)| format!("scale {} {:?}", t + 1, 1.0 / (std::f64::consts::PI * r * r)))
        .collect();
    for cycle in 1..=an.cycles {
        input.push_str(&format!(
            "# annealing cycle {cycle} of {cycles}: over-compress, relax, hold, cool, back to P_init\n\
variable phi0 equal $(v_phi-v_y/v_c)\n\
variable phi_over equal $(v_phi0+{over:?}*(v_phi-v_phi0))\n\
variable phi_next equal $((v_phi_over<{max_phi:?})*v_phi_over+(v_phi_over>={max_phi:?})*{max_phi:?})\n\
variable s equal $(sqrt(v_phi/v_phi_next))\n\
change_box all x scale ${{s}} y scale ${{s}} remap\n\
variable ra equal $(v_ra*v_s)\n\
minimize 0.0 {probe_ftol:e} {max_it} {max_it}\n\
run 0 post no\n\
variable Pc equal $(c_vir*lx*ly/(PI*v_ra*v_ra))\n\
variable fbar equal $(c_fbar)\n\
variable T equal $({frac:?}*{energy_of_force})\n\
print \"anneal cycle {cycle}: P = ${{Pc}}, T = ${{T}}\"\n\
timestep {mddt:?}\n\
velocity all set 0.0 0.0 0.0\n\
{md_wall_on}\
fix nve all nve\n\
unfix e2d\n\
fix lang all langevin ${{T}} ${{T}} {damp:?} {lseed} {scale}\n\
fix e2d all enforce2d\n\
run {hold}\n\
unfix lang\n\
unfix e2d\n\
fix lang all langevin ${{T}} 0.0 {damp:?} {lseed2} {scale}\n\
fix e2d all enforce2d\n\
run {cool}\n\
unfix lang\n\
unfix nve\n\
{md_wall_off}\
velocity all set 0.0 0.0 0.0\n\
set group all z 0.0\n\
timestep {dt:?}\n\
variable y_prev equal -1.0\n\
include in.seek\n",
            cycles = an.cycles,
            over = an.overcompression,
            max_phi = an.max_phi,
            max_it = search.max_iterations,
            frac = an.temperature_fraction,
            mddt = an.dynamics.dt,
            damp = 1.0 / gamma,
            lseed = 1000 + 2 * cycle + (spec.seed % 100_000) as usize * 16,
            lseed2 = 1001 + 2 * cycle + (spec.seed % 100_000) as usize * 16,
            scale = scale.join(" "),
            hold = an.hold_steps,
            cool = an.cool_steps,
            dt = spec.fire.dt,
            md_wall_on = md_wall.on,
            md_wall_off = md_wall.off,
        ));
    }
    input
}

/// `in.seek`: the secant towards P_init in φ (included once per approach; the caller sets
/// `ftol`), with `y = P^(1/a)` linear in φ near the target.
fn seek_script(spec: &PackingSpec, a: f64, p_target: f64) -> String {
    let search = &spec.pressure_search;
    format!(
        "# the secant towards P_init (included once per approach; ftol set by the caller)\n\
variable k loop {steps}\n\
label seek\n\
minimize 0.0 ${{ftol}} {max_it} {max_it}\n\
run 0 post no\n\
variable P equal $(c_vir*lx*ly/(PI*v_ra*v_ra))\n\
variable phi equal $(v_S2/(v_ra*v_ra))\n\
variable y equal $((v_P>0.0)*abs(v_P)^(1.0/{a:?}))\n\
print \"seek: phi = ${{phi}}, P = ${{P}}\"\n\
if \"$(abs(v_P/v_pt-1.0)) < {tol:e}\" then \"jump SELF found\"\n\
# slope from the last two jammed states, when they give a positive one\n\
variable ok equal $((v_P>0.0)*(v_y_prev>0.0)*((v_y-v_y_prev)*(v_phi-v_phi_prev)>0.0))\n\
variable c equal $(v_ok*(v_y-v_y_prev)/(v_phi-v_phi_prev+(v_ok==0))+(v_ok==0)*v_c)\n\
variable phi_try equal $((v_P>0.0)*(v_phi+(v_yt-v_y)/v_c)+(v_P<=0.0)*(v_phi+{step:?}))\n\
variable phi_next equal $((v_phi_try<{max_phi:?})*v_phi_try+(v_phi_try>={max_phi:?})*{max_phi:?})\n\
variable y_prev equal $((v_P>0.0)*v_y-(v_P<=0.0))\n\
variable phi_prev equal ${{phi}}\n\
variable s equal $(sqrt(v_phi/v_phi_next))\n\
change_box all x scale ${{s}} y scale ${{s}} remap\n\
variable ra equal $(v_ra*v_s)\n\
next k\n\
jump SELF seek\n\
print \"ERROR: pressure target {p_target:e} not reached after {steps} secant steps (P = ${{P}})\"\n\
quit 1\n\
label found\n\
variable k delete\n",
        steps = search.max_steps,
        max_it = search.max_iterations,
        tol = search.relative_tolerance,
        step = search.step,
        max_phi = 0.999,
    )
}
