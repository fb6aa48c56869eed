//! `isojam` command-line interface.

mod cli;

use clap::{Parser, Subcommand};

/// isojam: reproduce and audit "Stress Isotropization in Weakly Jammed Granular Packings".
#[derive(Debug, Parser)]
#[command(name = "isojam", version, about)]
struct Cli {
    /// Print the command's summary as one JSON object on stdout.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The paper-claim audit: verdicts, report.md, report.html, claims.csv (the main job).
    Audit(cli::audit::AuditArgs),
    /// Redraw an audit's report from its output folder, judging its recorded measurements again.
    Report(cli::audit::ReportArgs),
    /// Generate a jammed packing (writes disks.csv and packing.json).
    Pack(cli::pack::PackArgs),
    /// Write the contact table of a packing.
    Contacts(cli::contacts::ContactsArgs),
    /// Measure a packing's stability: its response to a small random test force.
    Probe(cli::probe::ProbeArgs),
    /// This engine's elastic constants κ0, μ0, κ1, μ1 and the α of Eq. 4 they predict.
    Moduli(cli::moduli::ModuliArgs),
    /// Ring forcing (Eq. A1) and the boundary stress response (Eqs. A2, A3).
    Respond(cli::respond::RespondArgs),
    /// Run a scene (embedded name or TOML file): sweeps, fits, relaxations.csv, summary.json.
    Run(cli::run::RunArgs),
    /// A scene's relaxations by isojam and by LAMMPS from the same start states, each pair classified.
    Crosscheck(cli::crosscheck::CrosscheckArgs),
    /// Error of α against CPU seconds over N, tolerance, packings and method; Pareto front.
    SpeedAccuracy(cli::speed::SpeedArgs),
    /// FIRE's time step against cost and outcome on one packing.
    FireStep(cli::fire_step::FireStepArgs),
    /// FIRE's largest step against the overdamped flow's end states (the inherent state).
    FireReference(cli::fire_reference::FireReferenceArgs),
    /// Seconds of one annealed packing over N and Δφ (one core).
    PackCost(cli::cost::PackCostArgs),
    /// Annealing schedules against what they change downstream.
    AnnealSchedule(cli::cost::ScheduleArgs),
    /// List the embedded scenes.
    Scenes,
    /// The same relaxation with isojam and LAMMPS, timed in one run.
    Bench(cli::bench::BenchArgs),
    /// Write a LAMMPS deck of a packing.
    Decks(cli::decks::DecksArgs),
    /// A packing folder from a LAMMPS data file or dump.
    Import(cli::interchange::ImportArgs),
    /// A packing and its per-disk observables as a LAMMPS dump or extended XYZ (OVITO).
    Export(cli::interchange::ExportArgs),
    /// Reference data: regenerate reference/ with LAMMPS.
    Reference(cli::decks::ReferenceArgs),
    /// Theory: continuum α (Eq. 4, Appendix B) and the Hébraud–Lequeux model (Eq. 6).
    Theory(cli::theory::TheoryArgs),
}

fn main() {
    // `println!` panics when stdout is closed (`isojam … --json | head -c 1`): that is the
    // reader leaving, not a failure of the command, so exit quietly with success
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if text.contains("Broken pipe") {
            std::process::exit(0);
        }
        default_hook(info);
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::{ContextKind, ErrorKind};
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion)
                || !std::env::args().any(|a| a == "--json")
            {
                e.exit();
            }
            // --json: the same message, and one JSON object a script can read
            let _ = e.print();
            let mut v = serde_json::json!({ "error": e.to_string().trim() });
            if let Some(arg) = e.get(ContextKind::InvalidArg) {
                v["parameter"] = arg.to_string().into();
            }
            println!("{v}");
            std::process::exit(2);
        }
    };
    // `ISOJAM_PARSE_ONLY=1`: stop after clap has accepted the command line (tests/docs.rs
    // checks every command line of the docs with this parser); nothing runs, nothing is written
    if std::env::var_os("ISOJAM_PARSE_ONLY").is_some() {
        println!("parsed: {:?}", cli.command);
        return;
    }
    let result = match &cli.command {
        Command::Audit(args) => cli::audit::run(args, cli.json),
        Command::Report(args) => cli::audit::report(args, cli.json),
        Command::Pack(args) => cli::pack::run(args, cli.json),
        Command::Contacts(args) => cli::contacts::run(args, cli.json),
        Command::Probe(args) => cli::probe::run(args, cli.json),
        Command::Moduli(args) => cli::moduli::run(args, cli.json),
        Command::Respond(args) => cli::respond::run(args, cli.json),
        Command::Run(args) => cli::run::run(args, cli.json),
        Command::Crosscheck(args) => cli::crosscheck::run(args, cli.json),
        Command::SpeedAccuracy(args) => cli::speed::run(args, cli.json),
        Command::FireStep(args) => cli::fire_step::run(args, cli.json),
        Command::FireReference(args) => cli::fire_reference::run(args, cli.json),
        Command::PackCost(args) => cli::cost::run_cost(args, cli.json),
        Command::AnnealSchedule(args) => cli::cost::run_schedule(args, cli.json),
        Command::Scenes => cli::run::list(cli.json),
        Command::Bench(args) => cli::bench::run(args, cli.json),
        Command::Decks(args) => cli::decks::run(args, cli.json),
        Command::Import(args) => cli::interchange::run_import(args, cli.json),
        Command::Export(args) => cli::interchange::run_export(args, cli.json),
        Command::Reference(args) => cli::decks::reference(args, cli.json),
        Command::Theory(args) => cli::theory::run(args, cli.json),
    };
    if let Err(err) = result {
        // a closed stdout (`isojam … | head -c 1`) is not an error of the command
        if err
            .chain()
            .filter_map(|e| e.downcast_ref::<std::io::Error>())
            .any(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
        {
            std::process::exit(0);
        }
        let message = describe(&err);
        eprintln!("error: {message}");
        if cli.json {
            let parameter = err
                .chain()
                .find_map(|e| match (e.downcast_ref(), e.downcast_ref()) {
                    (Some(isojam::IsojamError::InvalidParameter { name, .. }), _)
                    | (
                        Some(isojam::IsojamError::Scene {
                            key: Some(name), ..
                        }),
                        _,
                    )
                    | (_, Some(isojam::theory::TheoryError::InvalidParameter { name, .. })) => {
                        Some(*name)
                    }
                    _ => None,
                });
            let mut v = serde_json::json!({ "error": message });
            if let Some(p) = parameter {
                v["parameter"] = p.into();
            }
            use std::io::Write;
            let _ = writeln!(std::io::stdout(), "{v}");
        }
        std::process::exit(2);
    }
}

/// The error and its causes joined by ": ", a cause left out when the message before it already
/// ends with it (an I/O error names its path and its OS reason; the OS reason is also its cause).
fn describe(err: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in err.chain() {
        let part = cause.to_string();
        if text.ends_with(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}
