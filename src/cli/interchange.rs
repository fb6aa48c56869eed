//! `isojam import` and `isojam export`: packings to and from LAMMPS, OVITO and scripts.

use anyhow::Context;
use clap::Args;
use isojam::contact::Law;
use isojam::geometry::WallCurvature;
use isojam::interchange::{export, import, ExportFormat, ImportSource, ImportSpec, PerDisk};
use isojam::packing::Protocol;
use std::path::PathBuf;

/// Build a packing folder (disks.csv + packing.json) from a LAMMPS data file or dump; every
/// measured field of the record is recomputed from the disks.
#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("source").required(true))]
pub struct ImportArgs {
    /// LAMMPS/LIGGGHTS data file (atom_style sphere or granular; an isojam-written one records
    /// its arena radius, law, wall, protocol and seed).
    #[arg(long, group = "source")]
    pub lammps_data: Option<PathBuf>,
    /// LAMMPS dump (`dump custom` with id, x, y and radius, diameter or type; last snapshot).
    #[arg(long, group = "source")]
    pub lammps_dump: Option<PathBuf>,
    /// A file with an isojam-packing tag line (the `final.tag` of `decks --generate`): the
    /// arena radius, law, wall, protocol and seed the flags leave unset.
    #[arg(long)]
    pub tag: Option<PathBuf>,
    /// Arena radius r_a in units of D (required when the file does not record it).
    #[arg(long, allow_hyphen_values = true)]
    pub arena_radius: Option<f64>,
    /// Wall R_eff convention: lammps, concave or flat (default: the file's, else lammps).
    #[arg(long, value_parser = super::args::wall)]
    pub wall: Option<WallCurvature>,
    /// Contact law: hertz or harmonic (default: the file's, else hertz).
    #[arg(long, value_parser = super::args::law)]
    pub law: Option<Law>,
    /// How the disks were made, recorded only: quench or anneal (default: the file's, else
    /// quench).
    #[arg(long, value_parser = super::args::protocol)]
    pub protocol: Option<Protocol>,
    /// Seed recorded (default: the file's, else 0).
    #[arg(long)]
    pub seed: Option<u64>,
    /// The pressure the disks were generated for, recorded as the packing's target (default:
    /// a generation deck's tag, else none): a scene's cache reuses a packing only at its target.
    #[arg(long, allow_hyphen_values = true)]
    pub target_pressure: Option<f64>,
    /// Radius of atom types 1, 2, … for a dump without a radius or diameter column
    /// (comma-separated, units of D).
    #[arg(long, value_delimiter = ',')]
    pub type_radii: Option<Vec<f64>>,
    /// Output packing folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `isojam import`.
pub fn run_import(a: &ImportArgs, json: bool) -> anyhow::Result<()> {
    use super::args::{refuse_output_over_input, Place, PACKING_FILES};
    let mut inputs = Vec::new();
    for (flag, file) in [
        ("lammps-data", &a.lammps_data),
        ("lammps-dump", &a.lammps_dump),
        ("tag", &a.tag),
    ] {
        if let Some(f) = file {
            inputs.push(Place::File(flag, f));
        }
    }
    refuse_output_over_input(&[Place::Folder("out", &a.out, PACKING_FILES)], &inputs)?;
    let source = match (&a.lammps_data, &a.lammps_dump) {
        (Some(p), _) => ImportSource::LammpsData(p.clone()),
        (_, Some(p)) => ImportSource::LammpsDump(p.clone()),
        _ => unreachable!("clap requires one source"),
    };
    let spec = ImportSpec {
        arena_radius: a.arena_radius,
        wall: a.wall,
        law: a.law,
        protocol: a.protocol,
        seed: a.seed,
        type_radii: a.type_radii.clone(),
        target_pressure: a.target_pressure,
    };
    let spec = match &a.tag {
        Some(t) => spec.with_tag_file(t)?,
        None => spec,
    };
    let packing = import(&source, &spec)?;
    let m = &packing.meta;
    let relative = m.state.max_force / m.state.mean_contact_force;
    // the balance a generated packing has (pack --ftol default 1e-9, relative)
    super::args::warn_regime(
        "out",
        relative <= 1e-6,
        &format!(
            "the imported disks are not balanced: max|F| = {:.2e} is {relative:.1e} of the mean contact force (isojam's packings: 1e-9); relax them before measuring responses",
            m.state.max_force
        ),
    );
    isojam::packing::write_packing(&a.out, &packing)
        .with_context(|| format!("writing the packing to {}", a.out.display()))?;
    if json {
        println!("{}", serde_json::to_string(m)?);
    } else {
        println!(
            "N = {}, phi = {:.5}, P = {:.4e}, Z = {:.3}, Z_nr = {:.3}, rattlers = {}, max|F| = {:.2e}\n\
             dphi from P = {}, from Z = {}\nfrom {} -> {}",
            m.spec.n,
            m.state.phi,
            m.state.pressure,
            m.state.z,
            m.state.z_nonrattler,
            m.state.n_rattlers,
            m.state.max_force,
            super::pack::fmt_opt(m.state.dphi_from_pressure),
            super::pack::fmt_opt(m.state.dphi_from_z),
            m.provenance.origin.as_deref().unwrap_or(""),
            a.out.display()
        );
    }
    Ok(())
}

/// Write a packing with its per-disk stress σ^μ, contact count, rattler and ring flags as a
/// LAMMPS dump or extended XYZ (OVITO reads both).
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// lammps-dump or extxyz.
    #[arg(long, value_parser = format)]
    pub format: ExportFormat,
    /// Ring radius r_in: flag the disks the ring forcing of Eq. A1 acts on (column `ring`).
    #[arg(long, allow_hyphen_values = true)]
    pub r_in: Option<f64>,
    /// Output file (default: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn format(s: &str) -> Result<ExportFormat, String> {
    ExportFormat::parse(s).map_err(|e| e.to_string())
}

/// Runs `isojam export`.
pub fn run_export(a: &ExportArgs, json: bool) -> anyhow::Result<()> {
    if let Some(out) = &a.out {
        use super::args::{refuse_output_over_input, Place, PACKING_FILES};
        refuse_output_over_input(
            &[Place::File("out", out)],
            &[Place::Folder("packing", &a.packing, PACKING_FILES)],
        )?;
    }
    let p = isojam::packing::read_packing(&a.packing)?;
    let per = PerDisk::of(&p, a.r_in)?;
    let text = export(&p, &per, a.format);
    match &a.out {
        Some(out) => {
            isojam::io::write_atomic(out, text.as_bytes())?;
            let reimport = format!(
                "isojam import --lammps-dump {} --arena-radius {:?} --law {} --wall {} --out DIR",
                out.display(),
                p.arena.radius,
                p.meta.spec.law.name(),
                p.meta.spec.wall.name()
            );
            if json {
                println!(
                    "{}",
                    serde_json::json!({"out": out.display().to_string(), "n": p.disks.len(), "arena_radius": p.arena.radius, "import": reimport})
                );
            } else {
                println!(
                    "wrote {} disks to {} (arena radius {:?}; back: {reimport})",
                    p.disks.len(),
                    out.display(),
                    p.arena.radius
                );
            }
        }
        None => {
            use std::io::Write;
            std::io::stdout().write_all(text.as_bytes())?;
        }
    }
    Ok(())
}
