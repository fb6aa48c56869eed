//! `isojam decks` and `isojam reference regenerate`.

use clap::{Args, Subcommand, ValueEnum};
use isojam::decks::lammps::static_contacts;
use std::path::PathBuf;

/// Engines decks are written for.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Engine {
    Lammps,
    Liggghts,
}

/// Write a self-contained deck (data file + input script) that reruns a packing's static
/// contact scene (run 0, per-contact forces, per-atom forces and stresses) on another engine.
#[derive(Debug, Args)]
pub struct DecksArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// Engine: lammps (contacts, forces, stresses) or liggghts (Hertz forces; the forcing
    /// decks are not written yet).
    #[arg(long, value_enum, default_value = "lammps")]
    pub engine: Engine,
    /// Output folder, e.g. lammps_inputs/NAME/.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `isojam decks`.
pub fn run(a: &DecksArgs, json: bool) -> anyhow::Result<()> {
    let p = isojam::io::read_packing(&a.packing)?;
    let (name, exe) = match a.engine {
        Engine::Lammps => ("lammps", "lmp"),
        Engine::Liggghts => ("liggghts", "liggghts"),
    };
    let command = format!(
        "isojam decks --packing {} --engine {name} --out {}",
        a.packing.display(),
        a.out.display()
    );
    let deck = match a.engine {
        Engine::Lammps => static_contacts(&p, &command),
        Engine::Liggghts => isojam::decks::liggghts::static_forces(&p, &command)?,
    };
    deck.write(&a.out)?;
    if json {
        let files: Vec<&str> = deck.files.iter().map(|f| f.0.as_str()).collect();
        println!(
            "{}",
            serde_json::json!({"engine": name, "out": a.out.display().to_string(), "files": files})
        );
    } else {
        println!(
            "wrote {} (run: cd {} && {exe} -in {})",
            a.out.display(),
            a.out.display(),
            deck.input()
        );
    }
    Ok(())
}

/// Reference data.
#[derive(Debug, Args)]
pub struct ReferenceArgs {
    #[command(subcommand)]
    pub command: ReferenceCommand,
}

/// Reference subcommands.
#[derive(Debug, Subcommand)]
pub enum ReferenceCommand {
    /// Rerun the reference decks with LAMMPS (`lmp` on PATH) and rewrite reference/*.csv and
    /// reference/PROVENANCE.json.
    Regenerate {
        /// Repository root.
        #[arg(long, default_value = ".")]
        root: PathBuf,
    },
}

/// Runs `isojam reference …`.
pub fn reference(a: &ReferenceArgs, json: bool) -> anyhow::Result<()> {
    match &a.command {
        ReferenceCommand::Regenerate { root } => {
            let prov = isojam::decks::reference::regenerate(root, "isojam reference regenerate")?;
            if json {
                println!("{prov}");
            } else {
                println!("reference regenerated with {}", prov["engine"]);
            }
        }
    }
    Ok(())
}
