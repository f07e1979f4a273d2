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
    /// Benchmarks that print tables: `scale` (networks of growing size), `precision` (work–precision).
    Bench(crate::commands::bench::BenchArgs),
    /// The resilience bounds of Theorems 1–2 for a scenario, with every constant and the checks of their assumptions.
    Bounds(BoundsArgs),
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
    /// A built-in scenario (`paper:bounded-duration`, `network:ring:1000`, see --list) or a scenario file
    /// (`FILE.toml`).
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
    /// Subsystems whose signals go into the trajectory: `all`, or 1-based numbers `1,2,5` (default: all, or the
    /// first four for generated networks).
    #[arg(long, value_name = "all|LIST")]
    pub record: Option<String>,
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

/// `resilient bounds`.
#[derive(Debug, Args)]
pub struct BoundsArgs {
    /// A scenario (a built-in `paper:…` name, see `resilient simulate --list`).
    pub scenario: String,
    /// θ̄, the bound on ‖θ*_i‖ and ‖θ̂_i‖ (default 1).
    #[arg(long, value_name = "THETA_BAR", allow_negative_numbers = true)]
    pub theta_bar: Option<f64>,
    /// λ̄, the bound on |λ*_i| and |λ̂_i| (default 1).
    #[arg(long, value_name = "LAMBDA_BAR", allow_negative_numbers = true)]
    pub lambda_bar: Option<f64>,
    /// ϑ_i of Theorem 2: one value for every subsystem, or one per subsystem separated by commas (default 1).
    #[arg(long, value_name = "V[,V...]", value_delimiter = ',', allow_negative_numbers = true)]
    pub vartheta: Option<Vec<f64>>,
    /// L_α, instead of estimating it over the box.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_alpha: Option<f64>,
    /// L_β (ℓ1 over all neighbour states together), instead of estimating it.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_beta: Option<f64>,
    /// L_π (‖·‖₂ on both sides), instead of estimating it.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_pi: Option<f64>,
    /// L_Ω, instead of estimating it.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_omega: Option<f64>,
    /// The box of the Lipschitz estimates: `H` (every coordinate in [−H, H]), `LO:HI,LO:HI` (one range per state
    /// coordinate x_ik, the same for every subsystem) or `LO:HI,LO:HI;LO:HI,LO:HI;…` (one group per subsystem).
    /// Default: the baseline run's box, each side grown by 10% of its width plus 0.1.
    #[arg(long = "box", value_name = "SPEC", allow_hyphen_values = true)]
    pub state_box: Option<String>,
    /// Low-discrepancy samples per constant and subsystem (default 4096), before local refinement.
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Print the report as JSON (fields named as the paper names them).
    #[arg(long)]
    pub json: bool,
    /// Changes to the scenario's settings (they change the runs behind the box and the checks).
    #[command(flatten)]
    pub overrides: Overrides,
}
