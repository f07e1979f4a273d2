//! The run changes as words and numbers — a sweep file's `[settings]`, Python's keyword arguments — before they
//! become the typed [`Overrides`]: one list of keys, one parse, each interface spelling its own errors.

use serde::Deserialize;

use resilient_anomaly::ReplayMode;
use resilient_controller::{StandardBound, StandardRobustLaw};

use crate::overrides::{IntegratorKind, Overrides};

/// The flags of `resilient simulate` as words and numbers. `None` leaves a field as the scenario has it.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OverrideWords {
    /// `omega`: bounding function Ω, `one`, `norm` or `norm1` (docs/model.md §3).
    pub omega: Option<String>,
    /// `sigma`: width σ of the Gaussian bases.
    pub sigma: Option<f64>,
    /// `integrator`: `rk4` or `dp5`.
    pub integrator: Option<String>,
    /// `dt`: the RK4 step.
    pub dt: Option<f64>,
    /// `rtol`: the DP5 relative tolerance.
    pub rtol: Option<f64>,
    /// `atol`: the DP5 absolute tolerance.
    pub atol: Option<f64>,
    /// `horizon`: the horizon T.
    pub horizon: Option<f64>,
    /// `sample`: the trajectory sample interval.
    pub sample: Option<f64>,
    /// `replay`: `measurements` or `controller` (docs/model.md §4).
    pub replay: Option<String>,
    /// `max_memory`: the memory limit of one run, in bytes.
    pub max_memory: Option<u64>,
    /// `robust`: `literal`, `sign`, `smooth` or `smooth:ε` (eq. 13, 17).
    pub robust: Option<String>,
}

/// A word of [`OverrideWords`] that names no choice.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum WordError {
    /// A key that takes one of a few words got another.
    NotAChoice {
        /// The key (`omega`).
        key: &'static str,
        /// What was given.
        value: String,
        /// The choices, in words (`one, norm or norm1`).
        choices: &'static str,
    },
    /// `max_memory` is below [`Overrides::SMALLEST_MEMORY_LIMIT`].
    MemoryLimitTooSmall {
        /// What was given, in bytes.
        bytes: u64,
    },
    /// `robust` is not a robust law.
    RobustLaw {
        /// What was given.
        value: String,
        /// Why ([`StandardRobustLaw::from_keyword`]).
        message: String,
    },
}

/// A key that takes one of a few words.
fn choice<T>(
    key: &'static str,
    value: &Option<String>,
    parse: fn(&str) -> Option<T>,
    choices: &'static str,
) -> Result<Option<T>, WordError> {
    match value {
        None => Ok(None),
        Some(text) => parse(text).map(Some).ok_or_else(|| WordError::NotAChoice { key, value: text.clone(), choices }),
    }
}

impl OverrideWords {
    /// The words as typed overrides; values are checked when the overrides are applied ([`Overrides::apply`]).
    pub fn parse(&self) -> Result<Overrides, WordError> {
        if let Some(bytes) = self.max_memory
            && bytes < Overrides::SMALLEST_MEMORY_LIMIT
        {
            return Err(WordError::MemoryLimitTooSmall { bytes });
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
                        .map_err(|message| WordError::RobustLaw { value: given.to_string(), message })
                })
                .transpose()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_become_typed_overrides_and_a_wrong_word_names_its_key() {
        let words = OverrideWords {
            omega: Some("norm1".into()),
            integrator: Some("dp5".into()),
            replay: Some("controller".into()),
            robust: Some("smooth:0.1".into()),
            rtol: Some(1e-7),
            ..OverrideWords::default()
        };
        let overrides = words.parse().unwrap();
        assert_eq!(overrides.omega, Some(StandardBound::ManhattanNorm));
        assert_eq!(overrides.integrator, Some(IntegratorKind::Dp5));
        assert_eq!(overrides.replay, Some(ReplayMode::Controller));
        assert_eq!(overrides.robust, Some(StandardRobustLaw::Smooth { epsilon: 0.1 }));
        assert_eq!(overrides.rtol, Some(1e-7));
        let wrong = OverrideWords { omega: Some("two".into()), ..OverrideWords::default() };
        assert_eq!(
            wrong.parse(),
            Err(WordError::NotAChoice { key: "omega", value: "two".into(), choices: "one, norm or norm1" })
        );
        let wrong = OverrideWords { robust: Some("smooth:-1".into()), ..OverrideWords::default() };
        assert!(matches!(wrong.parse(), Err(WordError::RobustLaw { value, .. }) if value == "smooth:-1"));
        let small = OverrideWords { max_memory: Some(999), ..OverrideWords::default() };
        assert_eq!(small.parse(), Err(WordError::MemoryLimitTooSmall { bytes: 999 }));
        let smallest = OverrideWords { max_memory: Some(1000), ..OverrideWords::default() };
        assert_eq!(smallest.parse().unwrap().max_memory, Some(1000));
    }
}
