//! `resilient check`: validate a scenario file (or a built-in scenario) and print what it defines.

use std::process::ExitCode;

use crate::cli::CheckArgs;
use crate::failure::{Failure, input};

pub fn run(args: CheckArgs) -> Result<ExitCode, Failure> {
    let named = resilient_scenario::named(&args.scenario).map_err(input)?;
    let report = match &named.file {
        Some(file) => file.report(),
        None => resilient_scenario::report(&named.scenario, None),
    };
    let warnings = resilient_scenario::warnings(&named.scenario).len();
    print!("{report}");
    println!();
    println!(
        "{} is valid{}",
        args.scenario,
        match warnings {
            0 => String::new(),
            1 => " (1 warning)".to_string(),
            n => format!(" ({n} warnings)"),
        }
    );
    Ok(ExitCode::SUCCESS)
}
