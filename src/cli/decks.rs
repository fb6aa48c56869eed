//! `isojam decks` and `isojam reference regenerate`.

use clap::{Args, Subcommand, ValueEnum};
use isojam::decks::lammps::static_contacts;
use isojam::decks::lammps::RingDeck;
use isojam::decks::liggghts::{damped_relax, DampedDeck};
use isojam::decks::response::ring_deck;
use isojam::experiments::response::ResponseSpec;
use isojam::forcing::EdgeRule;
use isojam::minimise::{DampedParams, FireParams};
use std::path::PathBuf;

/// Engines decks are written for.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Engine {
    Lammps,
    Liggghts,
}

/// Write a self-contained deck (data file + input script) that reruns a packing on another
/// engine: without --r-in its static contact scene (run 0, per-contact forces, per-atom forces
/// and stresses); with --r-in the ring experiment (Eq. A1) relaxed in the arena — LAMMPS by
/// FIRE on forces, LIGGGHTS (no FIRE) by damped dynamics.
#[derive(Debug, Args)]
pub struct DecksArgs {
    /// Packing folder (disks.csv + packing.json).
    #[arg(long)]
    pub packing: PathBuf,
    /// Engine.
    #[arg(long, value_enum, default_value = "lammps")]
    pub engine: Engine,
    /// Output folder, e.g. lammps_inputs/NAME/.
    #[arg(long)]
    pub out: PathBuf,
    /// Ring radius r_in: write the forced relaxation deck.
    #[arg(long, allow_hyphen_values = true)]
    pub r_in: Option<f64>,
    /// Isotropic forcing amplitude f0 (units of k).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub f0: f64,
    /// Dipolar forcing amplitude f2 (units of k).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub f2: f64,
    /// Ring-edge rule: dynamic, frozen or dynamic-then-frozen[:N].
    #[arg(long, default_value = "dynamic-then-frozen", value_parser = super::args::edge)]
    pub forcing: EdgeRule,
    /// Force tolerance relative to the packing's mean contact force (written as an absolute
    /// max|F| threshold).
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    pub ftol: f64,
    /// Absolute force tolerance instead of --ftol.
    #[arg(long, allow_hyphen_values = true)]
    pub ftol_abs: Option<f64>,
    /// LIGGGHTS ring deck: damped-dynamics steps (dt 0.1, γ 0.2; LIGGGHTS has no force-based
    /// stop).
    #[arg(long, default_value_t = 200_000)]
    pub steps: usize,
}

/// Runs `isojam decks`.
pub fn run(a: &DecksArgs, json: bool) -> anyhow::Result<()> {
    let p = isojam::io::read_packing(&a.packing)?;
    let (name, exe) = match a.engine {
        Engine::Lammps => ("lammps", "lmp"),
        Engine::Liggghts => ("liggghts", "liggghts"),
    };
    let mut command = format!(
        "isojam decks --packing {} --engine {name} --out {}",
        a.packing.display(),
        a.out.display()
    );
    let deck = match a.r_in {
        None => match a.engine {
            Engine::Lammps => static_contacts(&p, &command),
            Engine::Liggghts => isojam::decks::liggghts::static_forces(&p, &command)?,
        },
        Some(r_in) => {
            let mut spec = ResponseSpec::new(r_in, a.f0, a.f2);
            spec.edge = a.forcing;
            spec.fire = FireParams::with_dt(FireParams::default_dt(p.meta.law));
            spec.validate(p.arena.r_out())?;
            let threshold = match a.ftol_abs {
                Some(f) if f.is_finite() && f > 0.0 => f,
                Some(f) => anyhow::bail!("invalid --ftol-abs = {f}: allowed finite and > 0"),
                None if a.ftol.is_finite() && a.ftol > 0.0 => a.ftol * p.mean_contact_force(),
                None => anyhow::bail!("invalid --ftol = {}: allowed finite and > 0", a.ftol),
            };
            command.push_str(&format!(
                " --r-in {r_in} --f0 {} --f2 {} --forcing {} (max|F| < {threshold:e})",
                a.f0, a.f2, a.forcing
            ));
            match a.engine {
                Engine::Lammps => ring_deck(&p, &spec, threshold, "relax", &command),
                Engine::Liggghts => {
                    if a.steps == 0 {
                        anyhow::bail!("invalid --steps = 0: allowed >= 1");
                    }
                    let relax = DampedDeck {
                        params: DampedParams::default(),
                        steps: a.steps,
                        ring: Some(RingDeck {
                            r_in,
                            f0: a.f0,
                            f2: a.f2,
                            edge: a.forcing,
                        }),
                    };
                    damped_relax(&p, &relax, "relax", &command)?
                }
            }
        }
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
