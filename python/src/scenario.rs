//! `resilient.Scenario`: a scenario resolved once — a built-in one, a scenario file, or the text of one — with
//! where it came from (for a run's manifest) and what `resilient check` prints of it.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;

use resilient_scenario::NamedScenario;
use resilient_simulation::Scenario as EngineScenario;
use resilient_text::listing::Listing;

use crate::arguments::{ArgumentError, FromArgument, Got, optional};
use crate::errors::{Failure, guarded, input};

/// A scenario as named, with how it was named.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The scenario, its source and warnings.
    pub named: Arc<NamedScenario>,
    /// How it was named (a built-in name, a path, a text's name), as `resilient check` repeats it.
    pub spelled: String,
    /// How a call that repeats a run names it: `"paper:baseline"`, `resilient.Scenario.from_toml(…, name="x")`.
    pub call: String,
}

impl Resolved {
    fn new(named: NamedScenario, spelled: &str, call: String) -> Self {
        Self { named: Arc::new(named), spelled: spelled.to_string(), call }
    }

    /// A built-in name or the path of a file ([`resilient_scenario::named`]).
    pub fn from_name(name: &str) -> Result<Self, Failure> {
        resilient_scenario::named(name).map(|named| Self::new(named, name, format!("{name:?}"))).map_err(input)
    }

    /// A built-in scenario only.
    pub fn builtin(name: &str) -> Result<Self, Failure> {
        resilient_scenario::named_builtin(name).map(|named| Self::new(named, name, format!("{name:?}"))).map_err(input)
    }

    /// A scenario file only.
    pub fn file(path: &str) -> Result<Self, Failure> {
        resilient_scenario::named_file(path).map(|named| Self::new(named, path, format!("{path:?}"))).map_err(input)
    }

    /// The text of a scenario file.
    pub fn text(text: &str, name: &str) -> Result<Self, Failure> {
        resilient_scenario::named_text(text, name)
            .map(|named| Self::new(named, name, format!("resilient.Scenario.from_toml(…, name={name:?})")))
            .map_err(input)
    }

    /// The engine's scenario.
    pub fn engine(&self) -> &EngineScenario {
        &self.named.scenario
    }
}

/// A validated scenario: a built-in one (`Scenario.builtin("paper:bounded-duration")`), a scenario file
/// (`Scenario.from_file(path)`) or the text of one (`Scenario.from_toml(text)`).
#[pyclass(frozen, module = "resilient._native", name = "Scenario")]
pub struct Scenario {
    resolved: Resolved,
}

#[pymethods]
impl Scenario {
    /// The built-in scenario `name` (`paper:bounded-duration`, `network:ring:100`; see `resilient simulate --list`).
    #[staticmethod]
    fn builtin(py: Python<'_>, name: Bound<'_, PyAny>) -> PyResult<Self> {
        let name = String::read("name", &name)?;
        guarded(|| py.detach(|| Resolved::builtin(&name)).map(|resolved| Self { resolved }))
    }

    /// The scenario file at `path`, read and validated (errors name the file, line and column).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: Bound<'_, PyAny>) -> PyResult<Self> {
        let path = PathBuf::read("path", &path)?.display().to_string();
        guarded(|| py.detach(|| Resolved::file(&path)).map(|resolved| Self { resolved }))
    }

    /// The text of a scenario file; `name` names it in messages (`<string>:3:7: …`) and becomes its name.
    #[staticmethod]
    #[pyo3(signature = (text, name = None))]
    fn from_toml(py: Python<'_>, text: Bound<'_, PyAny>, name: Option<Bound<'_, PyAny>>) -> PyResult<Self> {
        let text = String::read("text", &text)?;
        let name = optional::<String>("name", &name)?.unwrap_or_else(|| "<string>".to_string());
        guarded(|| py.detach(|| Resolved::text(&text, &name)).map(|resolved| Self { resolved }))
    }

    /// What `resilient check` prints for the scenario: what it defines, then whether it is valid. In a network of
    /// more than 12 subsystems, a listing of more than 12 rows shows the first 8 and the last 2 unless `all`
    /// (`resilient check --all`).
    #[pyo3(signature = (*, all = None))]
    fn check(&self, all: Option<Bound<'_, PyAny>>) -> PyResult<String> {
        let all = optional("all", &all)?.unwrap_or(false);
        guarded(|| Ok(self.resolved.named.check_report_with(&self.resolved.spelled, Listing::all_when(all))))
    }

    /// The scenario's name (a file's is its path as given).
    #[getter]
    fn name(&self) -> String {
        self.resolved.engine().name().to_string()
    }

    /// Its description.
    #[getter]
    fn description(&self) -> String {
        self.resolved.engine().description().to_string()
    }

    /// The warnings of a file (valid, but outside what Theorems 1–2 cover, or cut short by the horizon).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.resolved.named.warnings.clone()
    }

    /// The number of subsystems M.
    #[getter]
    fn subsystems(&self) -> usize {
        self.resolved.engine().system().network().len()
    }

    fn __repr__(&self) -> String {
        format!("<resilient.Scenario {:?}: {}>", self.resolved.spelled, self.resolved.engine().description())
    }
}

/// What a function's `scenario` argument may be: a `Scenario`, a built-in name or a file path (`str`), or a path.
pub enum ScenarioArgument {
    /// A `Scenario`.
    Resolved(Py<Scenario>),
    /// A built-in name or the path of a file.
    Name(String),
    /// A path.
    Path(PathBuf),
}

impl ScenarioArgument {
    /// Reads a function's `scenario` argument; anything else is an [`ArgumentError::Scenario`].
    pub fn read(value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        if let Ok(scenario) = value.cast::<Scenario>() {
            return Ok(ScenarioArgument::Resolved(scenario.clone().unbind()));
        }
        if let Ok(name) = String::read("scenario", value) {
            return Ok(ScenarioArgument::Name(name));
        }
        PathBuf::read("scenario", value)
            .map(ScenarioArgument::Path)
            .map_err(|_| ArgumentError::Scenario { got: Got::of(value) })
    }

    /// The scenario it names (reads files: call it without the GIL).
    pub fn resolve(&self) -> Result<Resolved, Failure> {
        match self {
            ScenarioArgument::Resolved(scenario) => Ok(scenario.get().resolved.clone()),
            ScenarioArgument::Name(name) => Resolved::from_name(name),
            ScenarioArgument::Path(path) => Resolved::file(&path.display().to_string()),
        }
    }
}
