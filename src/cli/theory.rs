//! `isojam theory …` subcommands.

use clap::Args;

/// Theory subcommands (continuum α, Hébraud–Lequeux).
#[derive(Debug, Args)]
pub struct TheoryArgs {}

/// Runs a theory subcommand.
pub fn run(_args: &TheoryArgs, _json: bool) -> anyhow::Result<()> {
    anyhow::bail!("theory subcommands are not implemented yet")
}
