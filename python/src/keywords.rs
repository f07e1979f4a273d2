//! The run keywords (`omega=`, `dt=`, …, `max_memory=`): the flags of `resilient simulate` as Python values, turned
//! into the library's [`Overrides`], which applies and checks them as it does for the command line and sweep files.

use resilient_anomaly::ReplayMode;
use resilient_controller::{StandardBound, StandardRobustLaw};
use resilient_simulation::{IntegratorKind, Overrides, Scenario};
use resilient_text::number;

use crate::errors::{self, Failure, input, keyword};
use crate::scenario::{Resolved, ScenarioArgument};

/// The keywords every function that runs a scenario takes.
#[derive(Debug, Clone, Default)]
pub struct RunKeywords {
    /// `omega=`: `one`, `norm` or `norm1`.
    pub omega: Option<String>,
    /// `sigma=`.
    pub sigma: Option<f64>,
    /// `integrator=`: `rk4` or `dp5`.
    pub integrator: Option<String>,
    /// `dt=`.
    pub dt: Option<f64>,
    /// `rtol=`.
    pub rtol: Option<f64>,
    /// `atol=`.
    pub atol: Option<f64>,
    /// `horizon=`.
    pub horizon: Option<f64>,
    /// `sample=`.
    pub sample: Option<f64>,
    /// `replay=`: `measurements` or `controller`.
    pub replay: Option<String>,
    /// `max_memory=`, in bytes.
    pub max_memory: Option<u64>,
    /// `robust=`: `literal`, `sign`, `smooth` or `smooth:ε` (eq. 13, 17).
    pub robust: Option<String>,
}

/// A keyword that takes one of a few words.
fn choice<T>(
    name: &str,
    value: &Option<String>,
    parse: fn(&str) -> Option<T>,
    words: &str,
) -> Result<Option<T>, Failure> {
    match value {
        None => Ok(None),
        Some(text) => {
            parse(text).map(Some).ok_or_else(|| input(format!("{} must be {words}, got `{text}`", keyword(name))))
        }
    }
}

/// The smallest memory limit a run may have, as on the command line (1 kB).
const SMALLEST_MEMORY_LIMIT: u64 = 1000;

impl RunKeywords {
    /// The keywords as the library's overrides.
    pub fn overrides(&self) -> Result<Overrides, Failure> {
        if let Some(limit) = self.max_memory
            && limit < SMALLEST_MEMORY_LIMIT
        {
            return Err(input(format!(
                "{} must be at least {SMALLEST_MEMORY_LIMIT} bytes, got {limit}",
                keyword("max_memory")
            )));
        }
        Ok(Overrides {
            omega: choice("omega", &self.omega, StandardBound::from_keyword, "one, norm or norm1")?,
            sigma: self.sigma,
            integrator: choice("integrator", &self.integrator, IntegratorKind::from_keyword, "rk4 or dp5")?,
            dt: self.dt,
            rtol: self.rtol,
            atol: self.atol,
            horizon: self.horizon,
            sample: self.sample,
            replay: choice("replay", &self.replay, ReplayMode::from_keyword, "measurements or controller")?,
            max_memory: self.max_memory,
            robust: self
                .robust
                .as_deref()
                .map(|given| {
                    StandardRobustLaw::from_keyword(given)
                        .map_err(|message| input(format!("{}{given:?}: {message}", keyword("robust"))))
                })
                .transpose()?,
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
        if self.horizon.is_some()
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
        word("omega", &self.omega);
        word("integrator", &self.integrator);
        word("replay", &self.replay);
        word("robust", &self.robust);
        for (name, value) in [
            ("sigma", self.sigma),
            ("dt", self.dt),
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("horizon", self.horizon),
            ("sample", self.sample),
        ] {
            if let Some(value) = value {
                arguments.push(format!("{name}={}", number::exact(value)));
            }
        }
        if let Some(limit) = self.max_memory {
            arguments.push(format!("max_memory={limit}"));
        }
        arguments
    }
}
