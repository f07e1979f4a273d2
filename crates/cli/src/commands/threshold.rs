//! `resilient threshold`: the empirical resilience threshold beside the theorem's bound.

use std::process::ExitCode;

use resilient_experiments::{ScheduleParameter, SearchSettings, Target, ThresholdError, ThresholdProblem};

use crate::cli::ThresholdArgs;
use crate::commands::parallel::pool;
use crate::failure::{Failure, input, run as run_failure};
use crate::scenarios;

/// The parameter of `--vary`.
pub fn parameter(text: &str, flag: &str, allowed: &[ScheduleParameter]) -> Result<ScheduleParameter, Failure> {
    let names: Vec<&str> = allowed.iter().map(|p| p.keyword()).collect();
    ScheduleParameter::from_keyword(text)
        .filter(|p| allowed.contains(p))
        .ok_or_else(|| input(format!("{flag} must be {}, got `{text}`", names.join(", "))))
}

/// The window of `--window K`.
pub fn window(window: Option<usize>) -> Result<Option<Target>, Failure> {
    match window {
        Some(0) => Err(input("--window: windows are numbered from 1, got 0")),
        Some(k) => Ok(Some(Target::Window(k))),
        None => Ok(None),
    }
}

pub fn run(args: ThresholdArgs) -> Result<ExitCode, Failure> {
    let searchable = [ScheduleParameter::Duration, ScheduleParameter::Resting, ScheduleParameter::Delay];
    let parameter = parameter(&args.vary, "--vary", &searchable)?;
    let target = window(args.window)?;
    let mut scenario = scenarios::load(&args.scenario)?;
    args.overrides.apply(&mut scenario)?;
    scenario.settings.validate(&scenario.schedule, scenario.system.network().len()).map_err(input)?;
    let flag = |e: ThresholdError| match e {
        ThresholdError::Setting { field, message } => {
            let flag = match field {
                "tolerance" => "--tol",
                "points" => "--points",
                "minimum" => "--min",
                "maximum" => "--max",
                _ => "the searched range",
            };
            input(format!("{flag}: {message}"))
        }
        ThresholdError::Simulation { .. } => run_failure(e),
        other => input(other),
    };
    let problem = ThresholdProblem::new(&scenario, parameter, target).map_err(flag)?;
    let settings = SearchSettings { tolerance: args.tol, points: args.points, minimum: args.min, maximum: args.max };
    // Check the range before starting the workers, so bad input fails fast.
    problem.range(&settings).map_err(flag)?;
    let pool = pool(args.threads)?;
    // The theorem bounds come from the bounds module once it is wired in; until then there is none to compare.
    let report = pool.install(|| problem.run(&settings, None)).map_err(flag)?;
    if args.json {
        print!("{}", report.to_json());
    } else {
        print!("{}", report.to_text());
    }
    Ok(ExitCode::SUCCESS)
}
