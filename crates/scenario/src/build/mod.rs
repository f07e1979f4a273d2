//! Validation of a scenario file into the engine's [`Scenario`](resilient_simulation::Scenario): every check, with
//! the position of what fails. One module per part of the file: [`subsystems`] (with their [`expressions`] and
//! [`controllers`]), the anomaly [`schedule`] (with each window's [`kind_parameters`]) and the [`settings`].

mod controllers;
mod expressions;
mod kind_parameters;
mod schedule;
mod settings;
mod subsystems;

use std::ops::Range;

use resilient_anomaly::{AnomalySchedule, ReplayMode};
use resilient_simulation::ScenarioParameters;
use resilient_text::number::exact;
use toml::Spanned;

use crate::ScenarioFile;
use crate::error::{ScenarioFileError, Source};
use crate::expression::{CONSTANTS, FUNCTIONS, FUNCTIONS2};
use crate::raw::{Number, Parameters, RawFile};
use crate::suggest::closest;
use expressions::{is_identifier, state_index};
use schedule::describe_origin;
use subsystems::Subsystems;

/// The largest subsystem order a file may declare.
pub const MAX_ORDER: usize = 64;

/// The largest number of subsystems a file may declare.
pub const MAX_SUBSYSTEMS: usize = 100_000;

/// The largest number of windows a generator may produce, and a schedule may hold over all its blocks.
pub const MAX_GENERATED_WINDOWS: usize = 1_000_000;

/// The largest number of (window, attacked channel) pairs a schedule may hold, over all `[[anomaly]]` blocks: the
/// memory and the work of the channel layer grow with it.
pub const MAX_WINDOW_CHANNELS: usize = 10_000_000;

type Result<T> = std::result::Result<T, ScenarioFileError>;

/// Reads `text` (named `file` in messages) into a validated scenario.
pub fn build(file: &str, text: &str) -> Result<ScenarioFile> {
    let source = Source { file, text };
    let raw: RawFile = toml::from_str(text).map_err(|e| source.toml_error(&e))?;
    Builder { source }.build(raw)
}

struct Builder<'a> {
    source: Source<'a>,
}

fn span<T>(value: &Spanned<T>) -> Range<usize> {
    value.span()
}

fn field_context(table: &str, key: &str, from_defaults: bool) -> String {
    if from_defaults { format!("{table}, `{key}` (from [defaults])") } else { format!("{table}, `{key}`") }
}

impl Builder<'_> {
    fn error(&self, at: Range<usize>, context: impl Into<String>, message: impl Into<String>) -> ScenarioFileError {
        self.source.error(at, Some(context.into()), message)
    }

    fn finite(&self, value: &Number, context: &str) -> Result<f64> {
        let v = *value.get_ref();
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(span(value), context, format!("must be a finite number, got {}", exact(v))))
        }
    }

    fn positive(&self, value: &Number, context: &str) -> Result<f64> {
        let v = self.finite(value, context)?;
        if v > 0.0 { Ok(v) } else { Err(self.error(span(value), context, format!("must be > 0, got {}", exact(v)))) }
    }

    fn non_negative(&self, value: &Number, context: &str) -> Result<f64> {
        let v = self.finite(value, context)?;
        if v >= 0.0 { Ok(v) } else { Err(self.error(span(value), context, format!("must be ≥ 0, got {}", exact(v)))) }
    }

    fn keyword<'k>(&self, value: &Spanned<String>, context: &str, allowed: &[&'k str]) -> Result<&'k str> {
        self.choice(value, context, allowed).map(|index| allowed[index])
    }

    /// The position of `value` in `allowed`, or an error with the closest one.
    fn choice(&self, value: &Spanned<String>, context: &str, allowed: &[&str]) -> Result<usize> {
        let word = value.get_ref().as_str();
        if let Some(index) = allowed.iter().position(|k| *k == word) {
            return Ok(index);
        }
        let mut error = self.error(span(value), context, format!("unknown value `{word}`"));
        let list = allowed.iter().map(|a| format!("`{a}`")).collect::<Vec<_>>().join(", ");
        error = error.with_help(match closest(word, allowed) {
            Some(s) => format!("did you mean `{s}`? the values are {list}"),
            None => format!("the values are {list}"),
        });
        Err(error)
    }

    fn parameters(&self, parameters: &Parameters, context: &str, into: &mut Vec<(String, f64)>) -> Result<()> {
        for (name, value) in parameters {
            let key = name.get_ref();
            let here = format!("{context}, `{key}`");
            if !is_identifier(key) {
                return Err(self.error(
                    span(name),
                    &here,
                    format!("`{key}` cannot be used in expressions: a parameter name is letters, digits and `_`, not starting with a digit"),
                ));
            }
            let reserved = if key == "t" || state_index(key).is_some() {
                Some("a variable")
            } else if FUNCTIONS.iter().any(|(f, _)| f == key) || FUNCTIONS2.iter().any(|(f, _)| f == key) {
                Some("a function")
            } else if CONSTANTS.iter().any(|(c, _)| c == key) {
                Some("a constant")
            } else {
                None
            };
            if let Some(what) = reserved {
                return Err(self.error(
                    span(name),
                    &here,
                    format!("`{key}` is {what} in expressions; rename the parameter"),
                ));
            }
            let value = self.finite(value, &here)?;
            match into.iter_mut().find(|(n, _)| n == key) {
                Some(existing) => existing.1 = value,
                None => into.push((key.clone(), value)),
            }
        }
        Ok(())
    }

    fn build(&self, raw: RawFile) -> Result<ScenarioFile> {
        let Subsystems { system, expressions, declared } = self.subsystems(&raw)?;
        let (windows, origins) = self.windows(&raw.anomaly, &declared)?;
        let replay_mode = match &raw.replay {
            None => ReplayMode::Measurements,
            Some(value) => {
                if windows.is_empty() {
                    return Err(self
                        .error(span(value), "`replay`", "a replay mode is given but the file has no [[anomaly]] window")
                        .with_help("add an [[anomaly]] block, or remove `replay`"));
                }
                let keyword = self.keyword(value, "`replay`", &["measurements", "controller"])?;
                ReplayMode::from_keyword(keyword).expect("listed")
            }
        };
        let schedule = AnomalySchedule::new(windows, replay_mode, declared.len())
            .map_err(|e| self.schedule_error(e, &origins, &raw.anomaly, &declared))?;

        let settings = self.simulation(raw.simulation.as_ref(), raw.output.as_ref())?;
        if let Some(origin) = origins.iter().find(|o| o.start >= settings.horizon) {
            return Err(self.error(
                origin.at.clone(),
                describe_origin(origin, &raw.anomaly),
                format!(
                    "the window starts at {} s, at or after the horizon T = {} s: it would never act",
                    origin.start, settings.horizon
                ),
            )
            .with_help("remove the window or lengthen `horizon` in [simulation]; a window that ends after the horizon is cut there"));
        }
        let description = raw.description.map(|d| d.into_inner()).unwrap_or_default();
        let parameters =
            ScenarioParameters { name: self.source.file.to_string(), description, system, schedule, settings };
        let scenario = parameters.check().map_err(|e| self.scenario_error(e, raw.simulation.as_ref()))?;
        Ok(ScenarioFile { scenario, expressions })
    }
}
