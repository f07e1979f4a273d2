//! The command line.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::overrides::Overrides;

/// Resilient distributed control for uncertain nonlinear interconnected systems under network anomaly.
///
/// Exit codes: 0 success, 1 the run failed (e.g. diverged with --fail-on-divergence, an output could not be
/// written), 2 bad input.
#[derive(Debug, Parser)]
#[command(name = "resilient", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario (a built-in `paper:…` name or a scenario file) and write its trajectory and summary.
    Simulate(SimulateArgs),
    /// Validate a scenario file (or a built-in scenario) and print what it defines.
    Check(CheckArgs),
}

/// `resilient check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// A scenario file (`FILE.toml`) or a built-in scenario (`paper:bounded-duration`).
    pub scenario: String,
}

/// `resilient simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A built-in scenario (`paper:bounded-duration`, see --list) or a scenario file (`FILE.toml`).
    #[arg(required_unless_present = "list")]
    pub scenario: Option<String>,
    /// Write trajectory.csv and summary.json into this directory (without it, print the table only).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Overwrite the files of an existing non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Also write every weight θ̂_ik (columns theta{i}_{k}), not only ‖θ̂_i‖.
    #[arg(long)]
    pub weights: bool,
    /// Exit with code 1 when the run diverges.
    #[arg(long)]
    pub fail_on_divergence: bool,
    /// List the built-in scenarios.
    #[arg(long)]
    pub list: bool,
    /// Changes to the scenario's settings.
    #[command(flatten)]
    pub overrides: Overrides,
}
