//! One module per subcommand.

pub mod bench;
mod bench_sweep;
mod bounds;
mod check;
mod map;
mod merge;
mod paper;
mod parallel;
mod plot;
mod simulate;
mod sweep;
mod theorem;
mod threshold;

use std::process::ExitCode;

use crate::cli::{Cli, Command};
use crate::failure::Failure;

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode, Failure> {
    match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Bounds(args) => bounds::run(args),
        Command::Check(args) => check::run(args),
        Command::Threshold(args) => threshold::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Map(args) => map::run(args),
        Command::BenchSweep(args) => bench_sweep::run(args),
        Command::Paper(args) => paper::run(args),
        Command::Plot(args) => plot::run(args),
    }
}

/// A number for tables: 4 significant digits, scientific outside [1e-3, 1e5).
pub fn short(value: f64) -> String {
    if value == 0.0 {
        "0".to_string()
    } else if value.abs() >= 1e5 || value.abs() < 1e-3 {
        format!("{value:.3e}")
    } else {
        let digits = (3 - value.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{value:.digits$}")
    }
}

/// The command line as typed, for summaries.
pub fn command_line() -> String {
    std::env::args().map(|a| if a.contains(' ') { format!("'{a}'") } else { a }).collect::<Vec<_>>().join(" ")
}
