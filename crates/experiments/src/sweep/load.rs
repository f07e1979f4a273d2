//! Reading a sweep file into a plan: the file's TOML, its base scenario (a built-in name, or a file relative to the
//! sweep file), its `[settings]` and its design, every error naming the file. The command line, the Python package
//! and the merge of shards all read sweep files through [`load`].

use std::path::{Path, PathBuf};

use resilient_output::ScenarioSource;
use resilient_scenario::NameError;
use resilient_simulation::{Override, OverrideError};

use super::{SweepError, SweepFile, SweepPlan, fingerprint};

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
    /// The file is not a sweep file (TOML syntax, unknown keys, wrong types).
    #[error("{file}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// What the TOML reader says.
        message: String,
    },
    /// The base scenario does not load.
    #[error("{file}: base: {error}")]
    Base {
        /// The file.
        file: String,
        /// Why.
        error: Box<NameError>,
    },
    /// `[settings]` cannot be applied to the base.
    #[error("{file}: [settings]: {}", error.describe(&|field: Override| format!("`{}`", field.key())))]
    Settings {
        /// The file.
        file: String,
        /// Why.
        error: OverrideError,
    },
    /// The design or one of its runs is invalid.
    #[error("{file}: {error}")]
    Plan {
        /// The file.
        file: String,
        /// Why.
        error: SweepError,
    },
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
    let plan_error = |error: SweepError| SweepLoadError::Plan { file: file.to_string(), error };
    let sweep = SweepFile::parse(text).map_err(|message| SweepLoadError::Syntax { file: file.to_string(), message })?;
    let named = resilient_scenario::named(&base_name(directory, &sweep.base))
        .map_err(|error| SweepLoadError::Base { file: file.to_string(), error: Box::new(error) })?;
    let overrides = sweep.overrides().map_err(plan_error)?;
    let scenario =
        overrides.apply(&named.scenario).map_err(|error| SweepLoadError::Settings { file: file.to_string(), error })?;
    let (design, targets) = sweep.design().map_err(plan_error)?;
    let plan = SweepPlan::new(scenario, design, targets).map_err(plan_error)?;
    Ok(LoadedSweep { plan, bytes: text.as_bytes().to_vec(), base: named.source, warnings: named.warnings })
}
