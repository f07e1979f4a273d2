//! `resilient check`: validate a scenario file (or a built-in scenario) and print what it defines.

use std::process::ExitCode;

use crate::cli::CheckArgs;
use crate::failure::Failure;
use crate::scenarios;

pub fn run(args: CheckArgs) -> Result<ExitCode, Failure> {
    let (report, warnings) = if scenarios::is_file(&args.scenario) {
        let file = scenarios::load_scenario_file(&args.scenario)?;
        (file.report(), file.warnings().len())
    } else {
        let scenario = scenarios::load(&args.scenario)?;
        (resilient_scenario::report(&scenario, None), resilient_scenario::warnings(&scenario).len())
    };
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
