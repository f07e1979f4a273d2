//! The run keywords (`omega=`, `dt=`, …, `max_memory=`): the flags of `resilient simulate` as Python values, turned
//! into the library's [`Overrides`], which applies and checks them as it does for the command line and sweep files.

use pyo3::prelude::*;
use resilient_simulation::{OverrideWords, Overrides, Scenario, WordError};
use resilient_text::number;

use crate::arguments::optional;
use crate::errors::{self, Failure, input, keyword};
use crate::scenario::{Resolved, ScenarioArgument};

/// The run keywords as a call gave them, each read by [`RunArguments::read`].
pub struct RunArguments<'py> {
    /// `omega=`.
    pub omega: Option<Bound<'py, PyAny>>,
    /// `replay=`.
    pub replay: Option<Bound<'py, PyAny>>,
    /// `integrator=`.
    pub integrator: Option<Bound<'py, PyAny>>,
    /// `dt=`.
    pub dt: Option<Bound<'py, PyAny>>,
    /// `rtol=`.
    pub rtol: Option<Bound<'py, PyAny>>,
    /// `atol=`.
    pub atol: Option<Bound<'py, PyAny>>,
    /// `horizon=`.
    pub horizon: Option<Bound<'py, PyAny>>,
    /// `sample=`.
    pub sample: Option<Bound<'py, PyAny>>,
    /// `sigma=`.
    pub sigma: Option<Bound<'py, PyAny>>,
    /// `max_memory=`.
    pub max_memory: Option<Bound<'py, PyAny>>,
    /// `robust=`.
    pub robust: Option<Bound<'py, PyAny>>,
}

impl RunArguments<'_> {
    /// The keywords read: a value of the wrong type (`dt=True`) or a negative `max_memory=` named by its keyword.
    pub fn read(&self) -> Result<RunKeywords, Failure> {
        Ok(RunKeywords(OverrideWords {
            omega: optional("omega", &self.omega)?,
            sigma: optional("sigma", &self.sigma)?,
            integrator: optional("integrator", &self.integrator)?,
            dt: optional("dt", &self.dt)?,
            rtol: optional("rtol", &self.rtol)?,
            atol: optional("atol", &self.atol)?,
            horizon: optional("horizon", &self.horizon)?,
            sample: optional("sample", &self.sample)?,
            replay: optional("replay", &self.replay)?,
            max_memory: optional("max_memory", &self.max_memory)?,
            robust: optional("robust", &self.robust)?,
        }))
    }
}

/// The keywords every function that runs a scenario takes: the library's [`OverrideWords`].
#[derive(Debug, Clone, Default)]
pub struct RunKeywords(pub OverrideWords);

impl RunKeywords {
    /// The keywords as the library's overrides, a wrong word named by its keyword.
    pub fn overrides(&self) -> Result<Overrides, Failure> {
        self.0.parse().map_err(|error| {
            input(match error {
                WordError::NotAChoice { key, value, choices } => {
                    format!("{} must be {choices}, got `{value}`", keyword(key))
                }
                WordError::RobustLaw { value, message } => format!("{}{value:?}: {message}", keyword("robust")),
                WordError::MemoryLimitTooSmall { bytes } => format!(
                    "{} must be at least {} bytes, got {bytes}",
                    keyword("max_memory"),
                    Overrides::SMALLEST_MEMORY_LIMIT
                ),
            })
        })
    }

    /// `scenario` with the keywords applied and checked.
    pub fn apply(&self, scenario: &Scenario) -> Result<Scenario, Failure> {
        self.overrides()?.apply(scenario).map_err(errors::overrides)
    }

    /// The scenario an argument names (read now: call it without the GIL), with the keywords applied, and the
    /// warnings the caller should see: a file's, when it was read for this call, and a horizon that cuts the
    /// schedule.
    pub fn prepare(&self, argument: &ScenarioArgument) -> Result<(Resolved, Scenario, Vec<String>), Failure> {
        let resolved = argument.resolve()?;
        let mut warnings = match argument {
            ScenarioArgument::Resolved(_) => Vec::new(),
            _ => resolved.named.warnings.clone(),
        };
        let changed = self.apply(resolved.engine())?;
        if self.0.horizon.is_some()
            && let Some(cut) = changed.horizon_cut()
        {
            warnings.push(format!("{}{} s: {cut}", keyword("horizon"), changed.settings().horizon));
        }
        Ok((resolved, changed, warnings))
    }

    /// The keywords given, as they are written in a call: `horizon=3, omega="one"`.
    pub fn call_arguments(&self) -> Vec<String> {
        let mut arguments = Vec::new();
        let mut word = |name: &str, value: &Option<String>| {
            if let Some(value) = value {
                arguments.push(format!("{name}={value:?}"));
            }
        };
        word("omega", &self.0.omega);
        word("integrator", &self.0.integrator);
        word("replay", &self.0.replay);
        word("robust", &self.0.robust);
        for (name, value) in [
            ("sigma", self.0.sigma),
            ("dt", self.0.dt),
            ("rtol", self.0.rtol),
            ("atol", self.0.atol),
            ("horizon", self.0.horizon),
            ("sample", self.0.sample),
        ] {
            if let Some(value) = value {
                arguments.push(format!("{name}={}", number::exact(value)));
            }
        }
        if let Some(limit) = self.0.max_memory {
            arguments.push(format!("max_memory={limit}"));
        }
        arguments
    }
}
