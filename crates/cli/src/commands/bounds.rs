//! `resilient bounds`: the resilience bounds of Theorems 1–2 for a scenario, every constant, and the checks of
//! their assumptions.

use std::io::Write as _;
use std::process::ExitCode;

use resilient_bounds::{
    AnalysisOptions, BoundsError, BoxChoice, LipschitzOverrides, ParameterBounds, SamplingSettings, StateBox, Variant,
    analyse_reporting,
};
use resilient_simulation::Scenario;

use crate::cli::BoundsArgs;
use crate::commands::progress::AnalysisBar;
use crate::failure::{Failure, input, run as run_failure};
use crate::scenarios;

/// The analysis' errors in the CLI's spelling: the box it names by its report field `box` is the `--box` flag (the
/// other inputs it checks are checked as flags before it starts).
fn analysis_failure(error: BoundsError) -> Failure {
    match error {
        BoundsError::Input { field, message } if field == "box" => input(format!("--box: {message}")),
        other => input(other),
    }
}

pub fn run(args: BoundsArgs) -> Result<ExitCode, Failure> {
    let scenario = args.overrides.apply(&scenarios::load(&args.scenario)?)?;
    let options = options(&args, &scenario)?;
    let bar = AnalysisBar::new();
    let report = analyse_reporting(&scenario, &options, &bar);
    bar.finish();
    let report = report.map_err(analysis_failure)?;
    let text = if args.json {
        let mut text = serde_json::to_string_pretty(&report.to_json()).expect("a JSON value serialises");
        text.push('\n');
        text
    } else {
        report.to_text_with(args.listing.listing())
    };
    emit(&text)
}

/// Writes the report to stdout; a reader that stops early (`| head`) is not an error.
fn emit(text: &str) -> Result<ExitCode, Failure> {
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Ok(ExitCode::SUCCESS),
        Err(error) => Err(run_failure(format!("cannot write the report: {error}"))),
    }
}

fn non_negative(flag: &str, value: f64) -> Result<f64, Failure> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(input(format!("{flag} must be a finite number ≥ 0, got {value}")))
    }
}

fn options(args: &BoundsArgs, scenario: &Scenario) -> Result<AnalysisOptions, Failure> {
    let defaults = AnalysisOptions::default();
    let mut options = AnalysisOptions {
        theta_bar: args.theta_bar.map(|v| non_negative("--theta-bar", v)).transpose()?.unwrap_or(defaults.theta_bar),
        lambda_bar: args
            .lambda_bar
            .map(|v| non_negative("--lambda-bar", v))
            .transpose()?
            .unwrap_or(defaults.lambda_bar),
        lipschitz: LipschitzOverrides {
            alpha: args.lipschitz_alpha.map(|v| non_negative("--lipschitz-alpha", v)).transpose()?,
            beta: args.lipschitz_beta.map(|v| non_negative("--lipschitz-beta", v)).transpose()?,
            pi: args.lipschitz_pi.map(|v| non_negative("--lipschitz-pi", v)).transpose()?,
            omega: args.lipschitz_omega.map(|v| non_negative("--lipschitz-omega", v)).transpose()?,
        },
        ..defaults
    };
    options.parameter_bounds = if args.bounds_from_run {
        ParameterBounds::FROM_BASELINE_RUN
    } else if args.theta_bar.is_none()
        && args.lambda_bar.is_none()
        && scenario.system().controllers().iter().all(|c| c.projection().is_some())
    {
        ParameterBounds::Projection
    } else {
        ParameterBounds::Given
    };
    options.variants = match args.variant.as_str() {
        "all" => Variant::ALL.to_vec(),
        name => match Variant::parse(name) {
            Some(variant) => vec![variant],
            None => {
                return Err(input(format!(
                    "--variant must be paper, topology, attacked or all, got `{name}`{}",
                    resilient_text::suggest::closest(name, &["paper", "topology", "attacked", "all"])
                        .map(|s| format!(" (did you mean `{s}`?)"))
                        .unwrap_or_default()
                )));
            }
        },
    };
    if let Some(vartheta) = &args.vartheta {
        let m = scenario.system().network().len();
        if vartheta.len() != 1 && vartheta.len() != m {
            return Err(input(format!(
                "--vartheta has {} values; give one value or one per subsystem ({m})",
                vartheta.len()
            )));
        }
        if let Some(bad) = vartheta.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(input(format!("--vartheta values must be finite numbers > 0, got {bad}")));
        }
        options.vartheta = vartheta.clone();
    }
    if let Some(samples) = args.samples {
        if !(1..=SamplingSettings::MAX_SAMPLES).contains(&samples) {
            return Err(input(format!(
                "--samples must be between 1 and {}, got {samples}",
                SamplingSettings::MAX_SAMPLES
            )));
        }
        options.sampling = SamplingSettings { samples, ..options.sampling };
    }
    if let Some(spec) = &args.state_box {
        options.state_box = BoxChoice::Given(parse_box(spec, scenario)?);
    }
    Ok(options)
}

/// `--box`, checked against the scenario's subsystems (see [`resilient_cli::values::parse_box`]).
fn parse_box(spec: &str, scenario: &Scenario) -> Result<Vec<StateBox>, Failure> {
    let network = scenario.system().network();
    let orders: Vec<usize> = (0..network.len()).map(|i| network.order(i)).collect();
    resilient_cli::values::parse_box(spec, &orders).map_err(input)
}
