//! Exit codes: 0 success, 1 the run itself failed, 2 bad input (128 + N after signal N: see `signals`).

use std::fmt;
use std::process::ExitCode;

/// Why a command failed, and which exit code that is.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: a scenario, a flag value, a file (exit code 2).
    Input(String),
    /// The run failed (e.g. diverged with `--fail-on-divergence`, or an output could not be written): exit code 1.
    Run(String),
}

impl Failure {
    /// The process exit code.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::Input(_) => ExitCode::from(2),
            Failure::Run(_) => ExitCode::from(1),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Input(message) | Failure::Run(message) => f.write_str(message),
        }
    }
}

/// Shorthand for bad input.
pub fn input(message: impl fmt::Display) -> Failure {
    Failure::Input(message.to_string())
}

/// Shorthand for a failed run.
pub fn run(message: impl fmt::Display) -> Failure {
    Failure::Run(message.to_string())
}

/// An output error: refusing to overwrite is bad input, an I/O failure is a failed run.
pub fn output(error: resilient_output::OutputError) -> Failure {
    match error {
        resilient_output::OutputError::Io { .. } => Failure::Run(error.to_string()),
        _ => Failure::Input(error.to_string()),
    }
}
