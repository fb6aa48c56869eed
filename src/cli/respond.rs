//! `isojam respond`: one relaxation of the ring experiment (Eq. A1) and its stresses.

use super::args::ForcingArgs;
use clap::Args;
use isojam::experiments::response::{respond, Method};
use std::path::PathBuf;

/// Apply the ring forcing f = (f0 + 2 f2 cos 2θ) r̂ to disks with centres in
/// [r_in − 1/2, r_in + 1/2], relax (FIRE by default), and measure P_l, S_l (Eq. A2) and P_b, S_b
/// (Eq. A3) in the eigenbasis of σ^l (Eq. 1).
#[derive(Debug, Args)]
pub struct RespondArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// Ring radius r_in (1 < r_in < r_out − 1).
    #[arg(long, allow_hyphen_values = true)]
    pub r_in: f64,
    /// A second measurement radius r_res inside the arena (Fig. S8), reported as p_b_res,
    /// s_b_res beside p_b, s_b at r_out.
    #[arg(long, allow_hyphen_values = true)]
    pub r_res: Option<f64>,
    #[command(flatten)]
    pub ring: ForcingArgs,
    /// Relaxation method: fire, damped or overdamped (the overdamped flow dx/dt = F integrated
    /// with error control, the inherent state; needs --forcing frozen).
    #[arg(long, default_value = "fire", value_parser = super::args::method)]
    pub method: Method,
    /// Orientation of the dipole's axis θ0 in degrees: the force is f0 + 2 f2 cos 2(θ − θ0).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub theta0: f64,
    /// Output folder for the relaxed packing and the applied forces (forces.csv); not the
    /// input packing's folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Measure instead of relaxing: the final dump of a LAMMPS (or LIGGGHTS) ring relaxation
    /// of --packing (the `final_relax.dump` of an `isojam decks --r-in` deck, columns `id type
    /// x y radius v_member`), measured with the same observables and JSON keys as isojam's own
    /// relaxation; --r-in, --f0, --f2 and --forcing must be the deck's.
    #[arg(long, conflicts_with = "out")]
    pub from_lammps_dump: Option<PathBuf>,
}

/// Runs `isojam respond`.
pub fn run(a: &RespondArgs, json: bool) -> anyhow::Result<()> {
    if let Some(out) = &a.out {
        // the relaxed state would overwrite the packing it is measured against
        use super::args::{refuse_output_over_input, Place, PACKING_FILES};
        refuse_output_over_input(
            &[Place::Folder(
                "out",
                out,
                &["disks.csv", "packing.json", "forces.csv"],
            )],
            &[Place::Folder("packing", &a.packing, PACKING_FILES)],
        )?;
    }
    let packing = isojam::packing::read_packing(&a.packing)?;
    a.ring.check_against(&packing)?;
    let mut spec = a.ring.spec(a.r_in, packing.meta.spec.law);
    spec.r_res = a.r_res;
    spec.theta0 = a.theta0.to_radians();
    spec.method = a.method;
    if let Some(dump) = &a.from_lammps_dump {
        return measure_dump(&packing, &spec, dump, json);
    }
    let start = std::time::Instant::now();
    let (r, state) = respond(&packing, &spec)?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(dir) = &a.out {
        let mut relaxed = packing.clone();
        relaxed.disks = state.system.disks.clone();
        // the record describes the relaxed disks (unforced pressure, contacts, forces)
        relaxed.refresh_record();
        relaxed.meta.cost.seconds = seconds;
        isojam::packing::write_packing(dir, &relaxed)?;
        let mut csv = String::from("id,fx,fy\n");
        for (i, f) in &state.applied {
            csv.push_str(&format!("{i},{:?},{:?}\n", f.x, f.y));
        }
        isojam::io::write_atomic(&dir.join("forces.csv"), csv.as_bytes())?;
    }
    if r.relaxation.termination != isojam::minimise::Termination::Converged {
        eprintln!(
            "warning: relaxation {} after {} iterations at max|F| = {:.3e} (threshold {:.3e}); \
             the state reported is the last one reached; {} disks chattered across the ring edge",
            r.relaxation.termination,
            r.relaxation.iterations,
            r.relaxation.max_force,
            r.relaxation.threshold,
            r.chattering.len()
        );
    }
    if json {
        let mut v = serde_json::to_value(&r)?;
        v["seconds"] = seconds.into();
        println!("{v}");
    } else {
        println!(
            "{}, Z_cons = {:.3}, rotation = {:.2e} rad, {} iterations ({}), {:.2} s",
            r.stress,
            r.displacement.z_cons,
            r.displacement.rotation,
            r.relaxation.iterations,
            r.relaxation.termination,
            seconds
        );
    }
    Ok(())
}

/// `respond --from-lammps-dump`: the final state of another engine's relaxation measured.
fn measure_dump(
    packing: &isojam::packing::Packing,
    spec: &isojam::experiments::response::ResponseSpec,
    dump: &std::path::Path,
    json: bool,
) -> anyhow::Result<()> {
    use isojam::decks::response::{measure_final_state, read_final_state};
    let start = std::time::Instant::now();
    let state = read_final_state(packing, dump)?;
    let m = measure_final_state(packing, spec, &state)?;
    let seconds = start.elapsed().as_secs_f64();
    let threshold = spec.ftol.threshold(packing.mean_contact_force());
    if m.max_force.is_nan() || m.max_force >= threshold {
        eprintln!(
            "warning: --from-lammps-dump: the dumped state has max|F| = {:.3e} as isojam evaluates it, above the threshold {threshold:.3e} of --ftol/--ftol-abs: the other engine stopped short of force balance (or the deck's forcing differs from --f0/--f2/--forcing)",
            m.max_force
        );
    }
    if json {
        let mut v = serde_json::to_value(&m)?;
        v["engine"] = "lammps-dump".into();
        v["dump"] = dump.display().to_string().into();
        v["f0"] = spec.f0.into();
        v["f2"] = spec.f2.into();
        v["theta0"] = spec.theta0.into();
        v["edge"] = serde_json::to_value(spec.edge)?;
        v["threshold"] = threshold.into();
        v["seconds"] = seconds.into();
        println!("{v}");
    } else {
        let r = &m.stress;
        println!(
            "P_l = {:.4e}, S_l = {:.4e}, P_b = {:.4e}, S_b = {:.4e}, offdiag = {:.3}\n\
             N_l = {}, D N_l/A_l = {:.4}, Z_cons = {:.3}, rotation = {:.2e} rad, \
             max|F| = {:.2e} (threshold {threshold:.2e}), measured from {}",
            r.p_l,
            r.s_l,
            r.p_b,
            r.s_b,
            r.offdiag_ratio,
            r.n_l,
            r.dn_over_a,
            m.displacement.z_cons,
            m.displacement.rotation,
            m.max_force,
            dump.display()
        );
    }
    Ok(())
}
