//! Finding a scenario by name (a built-in one or a scenario file, see [`resilient_scenario::named`]), with the
//! command line's handling of warnings and errors.

use resilient_output::ScenarioSource;
use resilient_scenario::NamedScenario;
use resilient_simulation::Scenario;
use resilient_text::listing::Listing;

use crate::failure::{Failure, input};

/// The scenario `spec` names, with its warnings printed to stderr.
pub fn named(spec: &str) -> Result<NamedScenario, Failure> {
    let named = resilient_scenario::named(spec).map_err(input)?;
    print_warnings(&named.warnings, named.scenario.system().network().len());
    Ok(named)
}

/// Prints the warnings of a scenario of `subsystems` to stderr; those of a network of more than 12 are shortened as
/// `resilient check` shortens them, and `resilient check --all` lists every one.
pub fn print_warnings(warnings: &[String], subsystems: usize) {
    let note = " (`resilient check --all` lists every one)";
    for line in resilient_scenario::warning_lines(warnings, subsystems, Listing::Shortened, note) {
        eprintln!("{line}");
    }
}

/// Loads a built-in scenario by name, or a scenario file (printing its warnings to stderr).
pub fn load(spec: &str) -> Result<Scenario, Failure> {
    named(spec).map(|named| named.scenario)
}

/// Like [`load`], with where the scenario came from for the run manifest: for a file, the SHA-256 of exactly the
/// bytes that were read and validated.
pub fn load_with_source(spec: &str) -> Result<(Scenario, ScenarioSource), Failure> {
    named(spec).map(|named| (named.scenario, named.source))
}
