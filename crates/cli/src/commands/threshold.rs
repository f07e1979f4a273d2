//! `resilient threshold`: the empirical resilience threshold beside the theorem's bound.

use std::process::ExitCode;

use resilient_anomaly::registry;
use resilient_bounds::Theorem;
use resilient_experiments::{ScheduleParameter, SearchSettings, Target, ThresholdError, ThresholdProblem};

use crate::cli::ThresholdArgs;
use crate::commands::parallel::pool;
use crate::commands::theorem_bounds;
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
    // `--vary KIND` is the magnitude of the windows of that kind, for every registered kind with a magnitude.
    let kinds = registry::names_with_magnitude();
    let kind = kinds.iter().copied().find(|k| *k == args.vary);
    let searchable = [
        ScheduleParameter::Duration,
        ScheduleParameter::Resting,
        ScheduleParameter::Delay,
        ScheduleParameter::Magnitude,
    ];
    let parameter = match kind {
        Some(_) => ScheduleParameter::Magnitude,
        None => parameter(&args.vary, "--vary", &searchable).map_err(|_| {
            let mut words: Vec<&str> = searchable.iter().map(|p| p.keyword()).collect();
            words.extend(&kinds);
            let suggestion = resilient_text::suggest::closest(&args.vary, &words)
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            input(format!(
                "--vary must be {} or a kind's magnitude ({}), got `{}`{suggestion}",
                words[..searchable.len()].join(", "),
                kinds.join(", "),
                args.vary
            ))
        })?,
    };
    let target = window(args.window)?;
    let scenario = args.overrides.apply(&scenarios::load(&args.scenario)?)?;
    if let Some(kind) = kind {
        let windows = scenario.schedule().windows();
        let matching = match target {
            Some(Target::Window(k)) => windows.get(k - 1).is_some_and(|w| w.kind.name() == kind),
            _ => windows.iter().any(|w| w.kind.name() == kind),
        };
        if !matching {
            return Err(input(format!("--vary {kind}: the scenario has no `{kind}` window to vary")));
        }
        if windows.iter().any(|w| w.kind.magnitude().is_some() && w.kind.name() != kind) && target.is_none() {
            return Err(input(format!(
                "--vary {kind}: the scenario also has windows of other kinds with a magnitude; name the window with \
                 --window K (or use --vary magnitude for all of them)"
            )));
        }
    }
    let flag = |e: ThresholdError| match e {
        ThresholdError::Setting { field, message } => input(format!("{}: {message}", SearchSettings::flag(field))),
        ThresholdError::Simulation { .. } => run_failure(e),
        other => input(other),
    };
    let problem = ThresholdProblem::new(&scenario, parameter, target).map_err(flag)?;
    let settings =
        SearchSettings { tolerance: args.search.tol, points: args.search.points, minimum: args.min, maximum: args.max };
    // Check the range before starting the workers, so bad input fails fast.
    problem.range(&settings).map_err(flag)?;
    let pool = pool(args.threads.threads)?;
    // Theorems 1–2 bound durations and resting times only: for the other parameters the bounds are not computed.
    let bound = Theorem::bounding(problem.parameter()).and_then(|_| {
        theorem_bounds(&scenario).and_then(|bounds| bounds.bound_for(problem.parameter(), problem.target()))
    });
    let mut report = pool.install(|| problem.run(&settings, bound.clone().ok())).map_err(flag)?;
    report.bound_note = bound.err();
    if args.json {
        print!("{}", report.to_json());
    } else {
        print!("{}", report.to_text());
    }
    Ok(ExitCode::SUCCESS)
}
