//! `isojam decks` and `isojam reference regenerate`.

use super::args::ForcingArgs;
use clap::{Args, Subcommand, ValueEnum};
use isojam::decks::lammps::static_contacts;
use isojam::decks::lammps::RingDeck;
use isojam::decks::liggghts::{damped_relax, DampedDeck};
use isojam::decks::response::ring_deck;
use isojam::minimise::DampedParams;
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
    #[arg(
        long,
        required_unless_present = "generate",
        conflicts_with = "generate"
    )]
    pub packing: Option<PathBuf>,
    /// Write a LAMMPS deck that generates a packing by `pack`'s protocol (from isojam's random
    /// start of --seed, grown to --pressure, annealed with --protocol anneal), for sizes beyond
    /// one process; `isojam import --lammps-dump final.dump --tag final.tag` reads its end state.
    #[arg(long)]
    pub generate: bool,
    /// --generate: number of disks.
    #[arg(long, default_value_t = 6700)]
    pub n: usize,
    /// --generate: target pressure P_init (units of k); default the paper's 0.27 Δφ^{3/2} at
    /// Δφ = 0.03.
    #[arg(long, allow_hyphen_values = true)]
    pub pressure: Option<f64>,
    /// --generate: quench or anneal.
    #[arg(long, default_value = "anneal", value_parser = super::args::protocol)]
    pub protocol: isojam::packing::Protocol,
    /// --generate: seed of the random start.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Engine.
    #[arg(long, value_enum, default_value = "lammps")]
    pub engine: Engine,
    /// Output folder, e.g. lammps_inputs/NAME/.
    #[arg(long)]
    pub out: PathBuf,
    /// Ring radius r_in: write the forced relaxation deck.
    #[arg(long, allow_hyphen_values = true)]
    pub r_in: Option<f64>,
    /// Forcing and tolerance (with --r-in; the tolerance is written as an absolute max|F|
    /// threshold of the packing's mean contact force).
    #[command(flatten)]
    pub ring: ForcingArgs,
    /// LIGGGHTS ring deck: damped-dynamics steps (dt 0.1, γ 0.2; LIGGGHTS has no force-based
    /// stop).
    #[arg(long, default_value_t = 200_000)]
    pub steps: usize,
}

/// Runs `isojam decks`.
pub fn run(a: &DecksArgs, json: bool) -> anyhow::Result<()> {
    let Some(packing) = &a.packing else {
        return generate(a, json);
    };
    use super::args::{refuse_output_over_input, Place, PACKING_FILES};
    // a deck and the engine's dumps and logs go to --out: never into the packing's own folder
    refuse_output_over_input(
        &[Place::Folder("out", &a.out, &[])],
        &[Place::Folder("packing", packing, PACKING_FILES)],
    )?;
    let p = isojam::packing::read_packing(packing)?;
    let (name, exe) = match a.engine {
        Engine::Lammps => ("lammps", "lmp"),
        Engine::Liggghts => ("liggghts", "liggghts"),
    };
    let mut command = format!(
        "isojam decks --packing {} --engine {name} --out {}",
        shown(packing),
        shown(&a.out)
    );
    if a.r_in.is_none() && (a.ring.f0 != 0.0 || a.ring.f2 != 0.0) {
        return Err(isojam::IsojamError::invalid(
            "r-in",
            "missing",
            "a ring radius whenever --f0 or --f2 is set (without one the deck is the static deck, with no forcing)",
        )
        .into());
    }
    let deck = match a.r_in {
        None => match a.engine {
            Engine::Lammps => static_contacts(&p, &command),
            Engine::Liggghts => isojam::decks::liggghts::static_forces(&p, &command)?,
        },
        Some(r_in) => {
            a.ring.check_against(&p)?;
            let spec = a.ring.spec(r_in, p.meta.spec.law);
            spec.validate(p.arena.r_out())?;
            spec.ftol.validate()?;
            let threshold = spec.ftol.threshold(p.mean_contact_force());
            command.push_str(&format!(
                " --r-in {r_in} --f0 {} --f2 {} --forcing {} (max|F| < {threshold:e})",
                spec.f0, spec.f2, spec.edge
            ));
            match a.engine {
                Engine::Lammps => ring_deck(&p, &spec, threshold, "relax", &command)?,
                Engine::Liggghts => {
                    if a.steps == 0 {
                        anyhow::bail!("invalid --steps = 0: allowed >= 1");
                    }
                    let relax = DampedDeck {
                        params: DampedParams::default(),
                        steps: a.steps,
                        ring: Some(RingDeck::new(r_in, spec.f0, spec.f2, spec.edge)?),
                    };
                    damped_relax(&p, &relax, "relax", &command)?
                }
            }
        }
    };
    deck.write(&a.out)?;
    // the step that closes the loop: the final state measured as isojam measures its own
    let measure = a.r_in.map(|r_in| {
        format!(
            "isojam respond --packing {} --r-in {r_in} --f0 {} --f2 {} --forcing {} --from-lammps-dump {}",
            packing.display(),
            a.ring.f0,
            a.ring.f2,
            a.ring.forcing,
            a.out.join(isojam::decks::lammps::final_dump("relax")).display()
        ) + &match a.ring.ftol_abs {
            Some(f) => format!(" --ftol-abs {f:e}"),
            None if a.ring.ftol != 1e-9 => format!(" --ftol {:e}", a.ring.ftol),
            None => String::new(),
        }
    });
    if json {
        let files: Vec<&str> = deck.files.iter().map(|f| f.0.as_str()).collect();
        println!(
            "{}",
            serde_json::json!({"engine": name, "out": a.out.display().to_string(), "files": files, "measure": measure})
        );
    } else {
        println!(
            "wrote {} (run: cd {} && {exe} -in {}{})",
            a.out.display(),
            a.out.display(),
            deck.input(),
            measure.map_or(String::new(), |m| format!("; then {m}"))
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
    /// Rewrite the committed decks of lammps_inputs/ (static_700/, response_700/) from
    /// reference/packing_700 as the generator writes them today, without running LAMMPS.
    Decks {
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
        ReferenceCommand::Decks { root } => {
            let written = isojam::decks::reference::write_committed_decks(
                root,
                isojam::decks::reference::DECKS_COMMAND,
            )?;
            if json {
                println!("{}", serde_json::json!({ "written": written }));
            } else {
                for (folder, files) in written {
                    println!("wrote {}/{folder} ({files} files)", root.display());
                }
            }
        }
    }
    Ok(())
}

/// `decks --generate`: the LAMMPS generation deck.
fn generate(a: &DecksArgs, json: bool) -> anyhow::Result<()> {
    if !matches!(a.engine, Engine::Lammps) {
        return Err(isojam::IsojamError::invalid(
            "engine",
            "liggghts",
            "lammps with --generate (LIGGGHTS has no FIRE minimiser to reach force balance)",
        )
        .into());
    }
    let law = isojam::contact::Law::Hertz;
    let p_target = match a.pressure {
        Some(p) => p,
        None => isojam::packing::dphi::pressure_for(law, 0.03)?,
    };
    let mut spec =
        isojam::packing::PackingSpec::new(a.n, law, isojam::packing::Target::Pressure(p_target));
    spec.protocol = a.protocol;
    spec.seed = a.seed;
    let command = format!(
        "isojam decks --generate --engine lammps --n {} --pressure {p_target:e} --protocol {} --seed {} --out {}",
        a.n,
        a.protocol.name(),
        a.seed,
        shown(&a.out)
    );
    let start = isojam::packing::pressure_start(&spec)?;
    let deck = isojam::decks::generate::generation_deck(&start, &spec, p_target, &command)?;
    deck.write(&a.out)?;
    let back = format!(
        "isojam import --lammps-dump {}/final.dump --tag {}/final.tag --out DIR",
        a.out.display(),
        a.out.display()
    );
    if json {
        println!(
            "{}",
            serde_json::json!({"engine": "lammps", "out": a.out.display().to_string(), "files": ["in.generate", "in.seek", "data.start"], "import": back})
        );
    } else {
        println!(
            "wrote {} (run: cd {} && lmp -in in.generate, or mpirun -np K lmp -in in.generate; then {back})",
            a.out.display(),
            a.out.display()
        );
    }
    Ok(())
}

/// A path as a generated file's header names it: relative to the working folder when under
/// it, else only its last component after `…/` — a header names no absolute path of the
/// machine that wrote it.
fn shown(path: &std::path::Path) -> String {
    if !path.is_absolute() {
        return path.display().to_string();
    }
    if let Some(rel) = std::env::current_dir()
        .ok()
        .and_then(|cwd| path.strip_prefix(cwd).ok().map(|r| r.to_path_buf()))
    {
        if rel.as_os_str().is_empty() {
            return ".".into();
        }
        return rel.display().to_string();
    }
    match path.file_name() {
        Some(f) => format!("…/{}", f.to_string_lossy()),
        None => "…".into(),
    }
}
