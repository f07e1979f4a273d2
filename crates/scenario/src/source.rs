//! What a scenario name on a command line (or in a sweep file, or from Python) names: a built-in scenario
//! (`paper:bounded-duration`, `network:ring:100`) or a scenario file (`FILE.toml`). One resolution for every
//! interface.

use std::path::Path;

use resilient_cases::{BUILTIN_SCENARIOS, builtin};
use resilient_output::{ScenarioSource, sha256_hex};
use resilient_simulation::Scenario;
use resilient_text::listing::Listing;

use crate::{ScenarioFile, ScenarioFileError, load_file, load_str, report};

/// A scenario as named: the checked scenario, where it came from (for a run's manifest: a file's SHA-256 is of
/// exactly the bytes that were read and validated), and the warnings of a file.
#[derive(Debug, Clone)]
pub struct NamedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// Its origin.
    pub source: ScenarioSource,
    /// A file's warnings (valid, but outside what Theorems 1–2 cover, or cut short by the horizon).
    pub warnings: Vec<String>,
    /// A file's expressions, for `check`.
    pub file: Option<ScenarioFile>,
}

/// Why a name does not give a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NameError {
    /// The file does not load (its error names the file, line and column).
    #[error(transparent)]
    File(#[from] ScenarioFileError),
    /// A built-in family (`network:…`) refuses its parameters.
    #[error("scenario `{name}`: {message}")]
    Builtin {
        /// The name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// No built-in scenario has this name.
    #[error(
        "unknown scenario `{name}`{}; the built-in scenarios are: {}, the generated networks network:ring:N, \
         network:grid:RxC, network:random:N:DEGREE; a scenario file is named FILE.toml",
        suggestion.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default(),
        BUILTIN_SCENARIOS.iter().map(|(name, _)| *name).collect::<Vec<_>>().join(", ")
    )]
    Unknown {
        /// The name.
        name: String,
        /// The closest built-in name.
        suggestion: Option<String>,
    },
}

/// True when `name` names a scenario file: it ends in `.toml` or is an existing file.
pub fn is_file(name: &str) -> bool {
    name.ends_with(".toml") || Path::new(name).is_file()
}

/// The scenario `name` names: a built-in one, or a file read and validated ([`is_file`] tells which).
pub fn named(name: &str) -> Result<NamedScenario, NameError> {
    if is_file(name) { named_file(name) } else { named_builtin(name) }
}

/// The scenario file at `path`, read and validated.
pub fn named_file(path: &str) -> Result<NamedScenario, NameError> {
    match std::fs::read(path).ok().and_then(|bytes| String::from_utf8(bytes).ok()) {
        Some(text) => {
            let file = load_str(&text, path)?;
            Ok(NamedScenario {
                scenario: file.scenario.clone(),
                source: ScenarioSource::file(path, Path::new(path), text.as_bytes()),
                warnings: file.warnings(),
                file: Some(file),
            })
        }
        // Unreadable or not UTF-8: the file loader says which, with the file's name.
        None => Err(load_file(path)
            .err()
            .unwrap_or_else(|| ScenarioFileError::whole_file(path, "the file changed while it was read"))
            .into()),
    }
}

/// The text of a scenario file, validated; `name` names it in messages (`NAME:3:7: …`) and becomes the scenario's
/// name. Its source records the SHA-256 of the text, without a file.
pub fn named_text(text: &str, name: &str) -> Result<NamedScenario, NameError> {
    let file = load_str(text, name)?;
    Ok(NamedScenario {
        scenario: file.scenario.clone(),
        source: ScenarioSource { name: name.to_string(), file: None, sha256: Some(sha256_hex(text.as_bytes())) },
        warnings: file.warnings(),
        file: Some(file),
    })
}

/// The built-in scenario `name` (`paper:bounded-duration`, `network:ring:100`).
pub fn named_builtin(name: &str) -> Result<NamedScenario, NameError> {
    match builtin(name) {
        Some(Ok(scenario)) => {
            Ok(NamedScenario { scenario, source: ScenarioSource::builtin(name), warnings: Vec::new(), file: None })
        }
        Some(Err(message)) => Err(NameError::Builtin { name: name.to_string(), message }),
        None => {
            let names: Vec<&str> = BUILTIN_SCENARIOS.iter().map(|(name, _)| *name).collect();
            let suggestion = resilient_text::suggest::closest(name, &names).map(str::to_string);
            Err(NameError::Unknown { name: name.to_string(), suggestion })
        }
    }
}

impl NamedScenario {
    /// What `resilient check NAME` prints: the report of what the scenario defines (with a file's expressions),
    /// then `NAME is valid`, with the number of warnings.
    /// The listings of a large network are shortened ([`Listing::Shortened`]).
    pub fn check_report(&self, name: &str) -> String {
        self.check_report_with(name, Listing::default())
    }

    /// [`check_report`](Self::check_report) with the per-subsystem listings as `listing` says.
    pub fn check_report_with(&self, name: &str, listing: Listing) -> String {
        let report = match &self.file {
            Some(file) => file.report_with(listing),
            None => report(&self.scenario, None, listing),
        };
        let warnings = match crate::warnings(&self.scenario).len() {
            0 => String::new(),
            1 => " (1 warning)".to_string(),
            n => format!(" ({n} warnings)"),
        };
        format!("{report}\n{name} is valid{warnings}\n")
    }
}
