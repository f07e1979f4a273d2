//! Finding a scenario by name: a built-in one, or a scenario file.

use std::path::Path;

use resilient_cases::{BUILTIN_SCENARIOS, builtin};
use resilient_output::ScenarioSource;
use resilient_scenario::{ScenarioFile, load_file, load_str};
use resilient_simulation::Scenario;

use crate::failure::{Failure, input};

/// True when `spec` names a scenario file: it ends in `.toml` or is an existing file.
pub fn is_file(spec: &str) -> bool {
    spec.ends_with(".toml") || Path::new(spec).is_file()
}

/// Loads and validates a scenario file.
pub fn load_scenario_file(spec: &str) -> Result<ScenarioFile, Failure> {
    load_file(spec).map_err(input)
}

/// Loads a built-in scenario by name, or a scenario file (printing its warnings to stderr).
pub fn load(spec: &str) -> Result<Scenario, Failure> {
    load_with_source(spec).map(|(scenario, _)| scenario)
}

/// Like [`load`], with where the scenario came from for the run manifest: for a file, the SHA-256 of exactly the
/// bytes that were read and validated.
pub fn load_with_source(spec: &str) -> Result<(Scenario, ScenarioSource), Failure> {
    if is_file(spec) {
        let text = std::fs::read(spec).ok().and_then(|bytes| String::from_utf8(bytes).ok());
        let (file, source) = match text {
            Some(text) => {
                let file = load_str(&text, spec).map_err(input)?;
                (file, ScenarioSource::file(spec, Path::new(spec), text.as_bytes()))
            }
            // Unreadable or not UTF-8: the file loader says which, with the file's name.
            None => {
                return Err(load_scenario_file(spec)
                    .err()
                    .unwrap_or_else(|| input(format!("{spec}: changed while read"))));
            }
        };
        for warning in file.warnings() {
            eprintln!("warning: {warning}");
        }
        return Ok((file.scenario, source));
    }
    load_builtin(spec).map(|scenario| (scenario, ScenarioSource::builtin(spec)))
}

fn load_builtin(spec: &str) -> Result<Scenario, Failure> {
    match builtin(spec) {
        Some(Ok(scenario)) => return Ok(scenario),
        Some(Err(message)) => return Err(input(format!("scenario `{spec}`: {message}"))),
        None => {}
    }
    let names: Vec<&str> = BUILTIN_SCENARIOS.iter().map(|(name, _)| *name).collect();
    let suggestion =
        resilient_text::suggest::closest(spec, &names).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
    Err(input(format!(
        "unknown scenario `{spec}`{suggestion}; the built-in scenarios are: {}, the generated networks \
         network:ring:N, network:grid:RxC, network:random:N:DEGREE; a scenario file is named FILE.toml",
        names.join(", ")
    )))
}
