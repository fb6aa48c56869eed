//! `isojam pack`: generate a jammed packing.

use super::progress::Spinner;
use anyhow::Context;
use clap::Args;
use isojam::contact::Law;
use isojam::geometry::WallCurvature;
use isojam::minimise::{FireParams, Tolerance};
use isojam::packing::{generate, PackingSpec, Protocol, Target};
use std::path::PathBuf;
use std::time::Instant;

/// Generate a mechanically stable jammed packing and write DIR/disks.csv and DIR/packing.json.
/// By default the paper's protocol (Appendix A): grown to the target pressure (--pressure, or
/// the paper's P_init = 0.27 Δφ^{3/2} for --dphi) and annealed there (--protocol anneal; quench
/// is 3-6x faster and skips the annealing), no jamming-point search; --own-jamming-point places
/// it at Δφ above its own jamming point instead (bisection, slower).
#[derive(Debug, Args)]
pub struct PackArgs {
    /// Number of disks (>= 2), 50:50 bidisperse, diameter ratio 1.4, mean diameter 1.
    #[arg(long, default_value_t = 700)]
    pub n: usize,
    /// Δφ, 0 < dphi < 0.5 (default 0.03 when no --pressure): the paper's (Appendix A), i.e. a
    /// target pressure 0.27 Δφ^{3/2} (Hertz only), or φ − φ_J with --own-jamming-point.
    #[arg(long, conflicts_with = "pressure", allow_hyphen_values = true)]
    pub dphi: Option<f64>,
    /// Search the packing's own jamming point φ_J (bisection): --dphi is then φ − φ_J, and a
    /// --pressure packing records φ − φ_J beside Δφ from P and Z.
    #[arg(long)]
    pub own_jamming_point: bool,
    /// Target pressure in units of k (> 0), instead of --dphi.
    #[arg(long, allow_hyphen_values = true)]
    pub pressure: Option<f64>,
    /// Contact law: hertz or harmonic.
    #[arg(long, default_value = "hertz", value_parser = super::args::law)]
    pub law: Law,
    /// Wall R_eff convention: lammps (default), concave or flat.
    #[arg(long, default_value = "lammps", value_parser = super::args::wall)]
    pub wall: WallCurvature,
    /// Generation protocol: anneal (the paper's, Appendix A: thermal annealing at P_init) or
    /// quench (FIRE from the random start only; 3.4-5.5x faster, measured at N = 700 and 6700).
    #[arg(long, default_value = "anneal", value_parser = super::args::protocol)]
    pub protocol: Protocol,
    /// Seed of the initial state (ChaCha8).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Force tolerance on max|F_i|, relative to the mean contact force.
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    pub ftol: f64,
    /// Absolute force tolerance instead of --ftol.
    #[arg(long, allow_hyphen_values = true)]
    pub ftol_abs: Option<f64>,
    /// FIRE initial time step (dt_max = 10 dt); default per law: 0.1 Hertz, 0.04 harmonic.
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Force tolerance of the jamming-search probes, relative to the mean contact force.
    #[arg(long, default_value_t = 1e-4, allow_hyphen_values = true)]
    pub probe_ftol: f64,
    /// Output folder.
    #[arg(long, default_value = "out/pack")]
    pub out: PathBuf,
}

/// Runs `isojam pack`.
pub fn run(a: &PackArgs, json: bool) -> anyhow::Result<()> {
    let dphi = a.dphi.unwrap_or(0.03);
    super::args::warn_dphi_regime("dphi", dphi);
    let target = match (a.pressure, a.own_jamming_point) {
        (Some(p), _) => Target::Pressure(p),
        (None, true) => Target::Dphi(dphi),
        (None, false) => Target::Pressure(isojam::packing::dphi::pressure_for(a.law, dphi)?),
    };
    let mut spec = PackingSpec::new(a.n, a.law, target);
    spec.own_jamming_point = a.own_jamming_point;
    spec.wall = a.wall;
    spec.protocol = a.protocol;
    spec.seed = a.seed;
    spec.search.probe_tolerance = a.probe_ftol;
    if let Some(dt) = a.dt {
        spec.fire = FireParams::with_dt(dt);
    }
    spec.ftol = match a.ftol_abs {
        Some(f) => Tolerance::Absolute(f),
        None => Tolerance::Relative(a.ftol),
    };
    let start = Instant::now();
    let mut spinner = Spinner::new(&format!("pack N={}", a.n));
    let result = generate(&spec, &mut spinner);
    spinner.finish();
    let mut packing = result?;
    packing.meta.cost.seconds = start.elapsed().as_secs_f64();
    isojam::packing::write_packing(&a.out, &packing)
        .with_context(|| format!("writing the packing to {}", a.out.display()))?;
    let m = &packing.meta;
    if json {
        println!("{}", serde_json::to_string(m)?);
    } else {
        println!(
            "N = {} ({}, {}), phi = {:.5}, phi_J = {}, phi - phi_J = {}\n\
             P = {:.4e}, Z = {:.3}, Z_nr = {:.3}, rattlers = {}, max|F| = {:.2e}\n\
             dphi from P = {}, from Z = {}\n\
             {} iterations in {:.2} s -> {}",
            m.spec.n,
            m.spec.law.name(),
            m.spec.protocol.name(),
            m.state.phi,
            fmt_opt(m.state.jamming.phi_j),
            fmt_opt(m.state.jamming.dphi),
            m.state.pressure,
            m.state.z,
            m.state.z_nonrattler,
            m.state.n_rattlers,
            m.state.max_force,
            fmt_opt(m.state.dphi_from_pressure),
            fmt_opt(m.state.dphi_from_z),
            m.cost.iterations,
            m.cost.seconds,
            a.out.display()
        );
    }
    Ok(())
}

pub fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |x| format!("{x:.4e}"))
}
