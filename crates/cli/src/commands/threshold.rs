//! `resilient threshold`: the empirical resilience threshold beside the theorem's bound.

use std::process::ExitCode;

use resilient_experiments::threshold_request::{self, RequestError, Varied, VariedError};
use resilient_experiments::{ScheduleParameter, SearchMethod, SearchSettings, Target, ThresholdError};

use crate::cli::{BracketFlags, ThresholdArgs};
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
    threshold_request::target(window).map_err(request_failure)
}

/// The search method of `--bracket` (`direct` or `dp5`) and `--bracket-rtol`.
pub fn method(flags: &BracketFlags) -> Result<SearchMethod, Failure> {
    SearchMethod::from_keyword(&flags.bracket, flags.bracket_rtol).map_err(setting_failure)
}

/// A search named wrongly, in the command line's words.
fn request_failure(error: RequestError) -> Failure {
    input(error.describe(&|field| format!("--{field}")))
}

/// A search's bad setting named by its flag (`--tol must be …`); any other error as it is.
pub fn setting_failure(error: ThresholdError) -> Failure {
    match error {
        ThresholdError::Setting { field, message } => input(SearchSettings::flagged(field, &message)),
        other => input(other),
    }
}

pub fn run(args: ThresholdArgs) -> Result<ExitCode, Failure> {
    let varied = Varied::parse(&args.vary).map_err(request_failure)?;
    let target = window(args.window)?;
    let scenario = args.overrides.apply(&scenarios::load(&args.scenario)?)?;
    let flag = |e: ThresholdError| match e {
        ThresholdError::Simulation { .. } => run_failure(e),
        other => setting_failure(other),
    };
    let problem = varied.problem(&scenario, target).map_err(|e| match e {
        VariedError::Request(e) => request_failure(e),
        VariedError::Threshold(e) => flag(e),
    })?;
    let settings = SearchSettings {
        tolerance: args.search.tol,
        points: args.search.points,
        minimum: args.min,
        maximum: args.max,
        method: method(&args.bracket)?,
    };
    // Check the range before starting the workers, so bad input fails fast.
    problem.range(&settings).map_err(flag)?;
    let pool = pool(args.threads.threads)?;
    let report = pool.install(|| threshold_request::search_beside_theorem(&problem, &settings)).map_err(flag)?;
    if args.json {
        print!("{}", report.to_json());
    } else {
        print!("{}", report.to_text());
    }
    Ok(ExitCode::SUCCESS)
}
