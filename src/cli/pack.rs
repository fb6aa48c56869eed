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

/// Generate a mechanically stable jammed packing at Δφ above its own jamming point (or at a
/// target pressure) and write DIR/disks.csv and DIR/packing.json.
#[derive(Debug, Args)]
pub struct PackArgs {
    /// Number of disks (>= 2), 50:50 bidisperse, diameter ratio 1.4, mean diameter 1.
    #[arg(long, default_value_t = 700)]
    pub n: usize,
    /// Distance above the jamming point, 0 < dphi < 0.5 (default 0.03 when no --pressure).
    #[arg(long, conflicts_with = "pressure", allow_hyphen_values = true)]
    pub dphi: Option<f64>,
    /// Target pressure in units of k (> 0), instead of --dphi.
    #[arg(long, allow_hyphen_values = true)]
    pub pressure: Option<f64>,
    /// Contact law: hertz or harmonic.
    #[arg(long, default_value = "hertz", value_parser = super::args::law)]
    pub law: Law,
    /// Wall R_eff convention: lammps (default), concave or flat.
    #[arg(long, default_value = "lammps", value_parser = super::args::wall)]
    pub wall: WallCurvature,
    /// Generation protocol: quench or anneal.
    #[arg(long, default_value = "quench", value_parser = super::args::protocol)]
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
    let target = match (a.dphi, a.pressure) {
        (_, Some(p)) => Target::Pressure(p),
        (Some(d), None) => Target::Dphi(d),
        (None, None) => Target::Dphi(0.03),
    };
    let mut spec = PackingSpec::new(a.n, a.law, target);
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
    packing.meta.seconds = start.elapsed().as_secs_f64();
    isojam::io::write_packing(&a.out, &packing)
        .with_context(|| format!("writing the packing to {}", a.out.display()))?;
    let m = &packing.meta;
    if json {
        println!("{}", serde_json::to_string(m)?);
    } else {
        println!(
            "N = {} ({}, {}), phi = {:.5}, phi_J = {:.5}, dphi = {:.4e}\n\
             P = {:.4e}, Z = {:.3}, Z_nr = {:.3}, rattlers = {}, max|F| = {:.2e}\n\
             dphi from P = {}, from Z = {}\n\
             {} iterations in {:.2} s -> {}",
            m.n,
            m.law.name(),
            m.protocol.name(),
            m.phi,
            m.phi_j,
            m.dphi,
            m.pressure,
            m.z,
            m.z_nonrattler,
            m.n_rattlers,
            m.max_force,
            fmt_opt(m.dphi_from_pressure),
            fmt_opt(m.dphi_from_z),
            m.iterations,
            m.seconds,
            a.out.display()
        );
    }
    Ok(())
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |x| format!("{x:.4e}"))
}
