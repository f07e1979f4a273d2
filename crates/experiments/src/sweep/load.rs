//! Reading a sweep file into a plan: the file's TOML, its base scenario (a built-in name, or a file relative to the
//! sweep file), its `[settings]` and its design, every error naming the file. The command line, the Python package
//! and the merge of shards all read sweep files through [`load`].

use std::path::{Path, PathBuf};

use resilient_output::ScenarioSource;
use resilient_scenario::error::{PathStep, Source};
use resilient_scenario::{NameError, ScenarioFileError};
use resilient_simulation::{Override, OverrideError, ScenarioError};

use super::{Part, SweepError, SweepFile, SweepPlan, fingerprint};

/// A sweep file read and planned.
#[derive(Debug, Clone)]
pub struct LoadedSweep {
    /// The plan: every run, checked.
    pub plan: SweepPlan,
    /// The file's bytes (their SHA-256 goes into manifests and fingerprints the sweep).
    pub bytes: Vec<u8>,
    /// Where the base scenario came from.
    pub base: ScenarioSource,
    /// The base scenario file's warnings.
    pub warnings: Vec<String>,
}

impl LoadedSweep {
    /// The sweep's fingerprint: shards merge only with shards of the same sweep file run by the same version.
    pub fn fingerprint(&self) -> String {
        Self::fingerprint_of(&self.bytes)
    }

    /// The fingerprint of a sweep file of these bytes ([`fingerprint`] of the bytes and this version).
    pub fn fingerprint_of(bytes: &[u8]) -> String {
        fingerprint(&[bytes, env!("CARGO_PKG_VERSION").as_bytes()])
    }
}

/// Why a sweep file does not give a plan; each names the file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepLoadError {
    /// The file cannot be read, or is not UTF-8.
    #[error("{file}: {message}")]
    Read {
        /// The file.
        file: String,
        /// Why.
        message: String,
    },
    /// The file is not a sweep file (TOML syntax, unknown keys, wrong types): the file, line and column, the
    /// table and key.
    #[error(transparent)]
    Syntax(ScenarioFileError),
    /// The base scenario does not load.
    #[error("{file}: base: {error}")]
    Base {
        /// The file.
        file: String,
        /// Why.
        error: Box<NameError>,
    },
    /// `[settings]` cannot be applied to the base.
    #[error("{at}")]
    Settings {
        /// Why.
        error: OverrideError,
        /// The error at the key of `[settings]` at fault (the file when none is).
        at: Box<ScenarioFileError>,
    },
    /// The design or one of its runs is invalid.
    #[error("{at}")]
    Plan {
        /// Why.
        error: SweepError,
        /// The error at the key it names (the file when none is).
        at: Box<ScenarioFileError>,
    },
}

/// The error of `field` (`grid.delay`, `settings.dt`, `seed`; `within` its value) at its position in the sweep
/// file, spelled as a scenario file's: ``[grid], `delay` ``, `` `seed` ``, `[grid]`.
fn at_field(source: &Source<'_>, field: &str, within: &[Part], message: String) -> ScenarioFileError {
    let keys: Vec<&str> = field.split('.').collect();
    let context = match keys.as_slice() {
        [] | [""] => None,
        [section] if SECTIONS.contains(section) => Some(format!("[{section}]")),
        [key] => Some(format!("`{key}`")),
        [section, rest @ ..] => Some(format!("[{section}], `{}`", rest.join("."))),
    };
    let path: Vec<PathStep<'_>> = keys
        .iter()
        .map(|k| PathStep::Key(k))
        .chain(within.iter().map(|part| match part {
            Part::Key(key) => PathStep::Key(key),
            Part::Index(index) => PathStep::Index(*index),
        }))
        .collect();
    match source.locate(&path) {
        // A section points at its header; a key at its value (or at the deepest part of it the file has).
        Some(found) if found.steps == 1 && keys.len() == 1 && SECTIONS.contains(&keys[0]) => {
            source.error(found.key, context, message)
        }
        Some(found) if found.steps >= keys.len() => source.error(found.value, context, message),
        _ => {
            let mut error = ScenarioFileError::whole_file(source.file, message);
            error.context = context;
            error
        }
    }
}

/// The tables of a sweep file.
const SECTIONS: [&str; 3] = ["grid", "random", "settings"];

/// A plan's error at the key it names.
fn plan_error(source: &Source<'_>, sweep: &SweepFile, error: SweepError) -> SweepLoadError {
    let at = match &error {
        SweepError::Field { field, message, within } => at_field(source, field, within, message.clone()),
        SweepError::InvalidRuns { parameter: Some(parameter), .. } => {
            // The window target (`duration_window`) when the file gives one, else the parameter's values.
            let section = if sweep.grid.is_some() { "grid" } else { "random" };
            let target = format!("{section}.{parameter}_window");
            let field = if source
                .locate(&[PathStep::Key(section), PathStep::Key(&target[section.len() + 1..])])
                .is_some_and(|found| found.steps == 2)
            {
                target
            } else {
                format!("{section}.{parameter}")
            };
            at_field(source, &field, &[], error.to_string()).with_help(format!(
                "`{parameter}_window` picks the windows `{parameter}` changes: a window number of the base schedule \
                 (from 1) or \"all\""
            ))
        }
        other => ScenarioFileError::whole_file(source.file, other.to_string()),
    };
    SweepLoadError::Plan { error, at: Box::new(at) }
}

/// The base scenario of a sweep file in `directory`: a built-in name, or a file relative to the sweep file.
fn base_name(directory: Option<&Path>, base: &str) -> String {
    if resilient_cases::builtin(base).is_some() {
        return base.to_string();
    }
    let relative = directory.map(|dir| dir.join(base)).unwrap_or_else(|| PathBuf::from(base));
    if Path::new(base).is_relative() && relative.exists() { relative.display().to_string() } else { base.to_string() }
}

/// Reads and plans the sweep file at `path`.
pub fn load(path: &Path) -> Result<LoadedSweep, SweepLoadError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| SweepLoadError::Read { file: file.clone(), message: e.to_string() })?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|_| SweepLoadError::Read { file: file.clone(), message: "not UTF-8 text".into() })?;
    let mut loaded = from_text(text, &file, path.parent())?;
    loaded.bytes = bytes;
    Ok(loaded)
}

/// Plans the sweep file `text`, named `file` in messages; a relative base scenario file is looked for in
/// `directory`.
pub fn from_text(text: &str, file: &str, directory: Option<&Path>) -> Result<LoadedSweep, SweepLoadError> {
    let source = Source { file, text };
    let sweep = SweepFile::parse_named(text, file).map_err(SweepLoadError::Syntax)?;
    let plan_error = |error: SweepError| plan_error(&source, &sweep, error);
    let named = resilient_scenario::named(&base_name(directory, &sweep.base))
        .map_err(|error| SweepLoadError::Base { file: file.to_string(), error: Box::new(error) })?;
    let overrides = sweep.overrides().map_err(plan_error)?;
    let scenario = overrides.apply(&named.scenario).map_err(|error| {
        let key = |field: Override| format!("`{}`", field.key());
        let at = match (&error, error.field()) {
            // A setting the changed scenario refuses: at its key, described as the scenario file's would be.
            (OverrideError::Scenario(ScenarioError::Setting(setting)), _) => {
                let spell = |s: resilient_simulation::Setting| format!("`{}`", s.key());
                at_field(&source, &format!("settings.{}", setting.setting().key()), &[], setting.describe(&spell))
            }
            // The message names the key itself.
            (_, Some(field)) => {
                let mut at = at_field(&source, &format!("settings.{}", field.key()), &[], error.describe(&key));
                at.context = Some("[settings]".into());
                at
            }
            (_, None) => at_field(&source, "settings", &[], error.describe(&key)),
        };
        SweepLoadError::Settings { error, at: Box::new(at) }
    })?;
    let (design, targets) = sweep.design().map_err(plan_error)?;
    let plan = SweepPlan::new(scenario, design, targets).map_err(plan_error)?;
    Ok(LoadedSweep { plan, bytes: text.as_bytes().to_vec(), base: named.source, warnings: named.warnings })
}
