//! `resilient check`: validate a scenario file (or a built-in scenario) and print what it defines.

use std::process::ExitCode;

use crate::cli::CheckArgs;
use crate::failure::{Failure, input};

pub fn run(args: CheckArgs) -> Result<ExitCode, Failure> {
    let named = resilient_scenario::named(&args.scenario).map_err(input)?;
    print!("{}", named.check_report_with(&args.scenario, args.listing.listing()));
    Ok(ExitCode::SUCCESS)
}
