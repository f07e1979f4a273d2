//! The sweep file (TOML): the base scenario, setting overrides, and a `[grid]` or a `[random]` section.
//!
//! ```toml
//! base = "paper:bounded-duration"   # a scenario, as for `resilient simulate`
//! seed = 7                          # random sampling only (default 0)
//!
//! [settings]                        # optional: the flags of `resilient simulate`
//! horizon = 15
//! dt = 0.001
//!
//! [grid]                            # every combination; the last parameter below varies fastest
//! duration = { from = 0.55, to = 0.65, step = 0.01 }
//! delay = [0.1, 0.18]
//! channels = [[1, 2, 3], [1, 2, 3, 4]]
//! ```
//!
//! See the README for every key.

use serde::Deserialize;

use resilient_simulation::{OverrideWords, Overrides, WordError};

use super::{Axis, AxisValues, Design, Distribution, Part, SweepError, Targets, field, field_at};
use resilient_anomaly::{ScheduleParameter, Target};
use resilient_scenario::ScenarioFileError;
use resilient_scenario::error::Source;
use resilient_text::number::exact;

/// The base scenario's settings changed by `[settings]` ([`OverrideWords`]), with a wrong word named by its key.
fn settings_overrides(words: &OverrideWords) -> Result<Overrides, SweepError> {
    words.parse().map_err(|error| match error {
        WordError::NotAChoice { key, value, choices } => {
            field(format!("settings.{key}"), format!("must be {choices}, got `{value}`"))
        }
        WordError::RobustLaw { message, .. } => field("settings.robust", message),
        WordError::MemoryLimitTooSmall { bytes } => {
            field("settings.max_memory", format!("must be at least 1000 bytes (1 kB), got {bytes}"))
        }
    })
}

impl SweepFile {
    /// `[settings]` as the library's overrides; a keyword that is not one of the choices names its key.
    pub fn overrides(&self) -> Result<Overrides, SweepError> {
        settings_overrides(&self.settings)
    }
}

/// A sweep file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// The base scenario (a built-in name or a scenario file).
    pub base: String,
    /// The seed of a random sweep.
    pub seed: Option<u64>,
    /// Setting overrides: the flags of `resilient simulate` (`[settings]`).
    #[serde(default)]
    pub settings: OverrideWords,
    /// A grid.
    pub grid: Option<GridSection>,
    /// Random sampling.
    pub random: Option<RandomSection>,
}

/// A list of values or an inclusive range.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// The values, in order.
    List(Vec<f64>),
    /// `{ from, to, step }` or `{ from, to, count }`.
    Range(RangeSpec),
}

/// An inclusive range.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeSpec {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Spacing (values `from + k·step` up to `to`).
    pub step: Option<f64>,
    /// Number of evenly spaced values, ends included.
    pub count: Option<usize>,
}

/// Window counts: a list or an inclusive range.
#[derive(Debug, Clone, PartialEq)]
pub enum Counts {
    /// The counts.
    List(Vec<usize>),
    /// `{ from, to }` (every count in between).
    Range {
        /// First count.
        from: usize,
        /// Last count.
        to: usize,
    },
}

/// `"all"` or a 1-based window number.
#[derive(Debug, Clone, PartialEq)]
pub enum TargetSpec {
    /// A window number.
    Window(usize),
    /// `"all"`.
    Word(String),
}

fn number(value: &toml::Value) -> Result<f64, String> {
    match value {
        toml::Value::Float(v) => Ok(*v),
        toml::Value::Integer(v) => Ok(*v as f64),
        other => Err(format!("expected a number, got {}", other.type_str())),
    }
}

fn whole(value: &toml::Value) -> Result<usize, String> {
    match value {
        toml::Value::Integer(v) if *v >= 0 => Ok(*v as usize),
        other => Err(format!("expected a whole number ≥ 0, got {other}")),
    }
}

const VALUES_HELP: &str =
    "expected a list of numbers like [0.5, 0.6] or a range like { from = 0.5, to = 0.7, step = 0.05 } (or `count`)";

impl<'de> Deserialize<'de> for Values {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(deserializer)? {
            toml::Value::Array(items) => {
                items.iter().map(number).collect::<Result<_, _>>().map(Values::List).map_err(D::Error::custom)
            }
            toml::Value::Table(table) => {
                if let Some(key) = table.keys().find(|k| !matches!(k.as_str(), "from" | "to" | "step" | "count")) {
                    return Err(D::Error::custom(format!("unknown key `{key}`; {VALUES_HELP}")));
                }
                let get = |key: &str| table.get(key).map(number).transpose().map_err(|e| format!("`{key}`: {e}"));
                let from =
                    get("from").map_err(D::Error::custom)?.ok_or_else(|| D::Error::custom("a range needs `from`"))?;
                let to = get("to").map_err(D::Error::custom)?.ok_or_else(|| D::Error::custom("a range needs `to`"))?;
                let step = get("step").map_err(D::Error::custom)?;
                let count =
                    table.get("count").map(whole).transpose().map_err(|e| D::Error::custom(format!("`count`: {e}")))?;
                Ok(Values::Range(RangeSpec { from, to, step, count }))
            }
            other => Err(D::Error::custom(format!("{VALUES_HELP}; got {}", other.type_str()))),
        }
    }
}

impl<'de> Deserialize<'de> for Counts {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let help = "expected a list of window counts like [1, 2, 4] or a range like { from = 1, to = 6 }";
        match toml::Value::deserialize(deserializer)? {
            toml::Value::Array(items) => {
                items.iter().map(whole).collect::<Result<_, _>>().map(Counts::List).map_err(D::Error::custom)
            }
            toml::Value::Table(table) => {
                if let Some(key) = table.keys().find(|k| !matches!(k.as_str(), "from" | "to")) {
                    return Err(D::Error::custom(format!("unknown key `{key}`; {help}")));
                }
                let get = |key: &str| match table.get(key) {
                    Some(v) => whole(v).map_err(|e| D::Error::custom(format!("`{key}`: {e}"))),
                    None => Err(D::Error::custom(format!("a range needs `{key}`"))),
                };
                Ok(Counts::Range { from: get("from")?, to: get("to")? })
            }
            other => Err(D::Error::custom(format!("{help}; got {}", other.type_str()))),
        }
    }
}

impl<'de> Deserialize<'de> for TargetSpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match toml::Value::deserialize(deserializer)? {
            toml::Value::String(word) => Ok(TargetSpec::Word(word)),
            toml::Value::Integer(k) if k >= 0 => Ok(TargetSpec::Window(k as usize)),
            other => Err(D::Error::custom(format!("expected \"all\" or a window number (1, 2, …), got {other}"))),
        }
    }
}

/// The `[grid]` section.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSection {
    /// Window counts.
    pub windows: Option<Counts>,
    /// Start of the first window.
    pub start: Option<Values>,
    /// Durations.
    pub duration: Option<Values>,
    /// Resting times.
    pub resting: Option<Values>,
    /// Delays.
    pub delay: Option<Values>,
    /// Channel sets (1-based).
    pub channels: Option<Vec<Vec<usize>>>,
    /// Magnitudes of the non-replay windows (bias offset, ramp rate, scale gain, noise deviation, loss probability).
    pub magnitude: Option<Values>,
    /// Windows the durations apply to.
    pub duration_window: Option<TargetSpec>,
    /// Resting times the value applies to.
    pub resting_window: Option<TargetSpec>,
    /// Windows the delays apply to.
    pub delay_window: Option<TargetSpec>,
    /// Windows the channel sets apply to.
    pub channels_window: Option<TargetSpec>,
    /// Windows the magnitudes apply to.
    pub magnitude_window: Option<TargetSpec>,
}

/// How a random sweep draws seconds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SecondsDistribution {
    /// `{ uniform = [low, high] }`.
    #[serde(deserialize_with = "low_and_high")]
    Uniform([f64; 2]),
    /// `{ log_uniform = [low, high] }`.
    #[serde(deserialize_with = "low_and_high")]
    LogUniform([f64; 2]),
    /// `{ choice = [a, b, …] }`.
    Choice(Vec<f64>),
}

/// How a random sweep draws window counts.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum CountDistribution {
    /// `{ integers = [low, high] }`, ends included.
    #[serde(deserialize_with = "low_and_high")]
    Integers([usize; 2]),
    /// `{ choice = [a, b, …] }`.
    Choice(Vec<usize>),
}

/// How a random sweep draws channel sets.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ChannelDistribution {
    /// `{ choice = [[1, 2], [1, 2, 3]] }`.
    Choice(Vec<Vec<usize>>),
    /// `{ subsets = [low, high] }`: a random set of a size uniform on `low..=high`.
    #[serde(deserialize_with = "low_and_high")]
    Subsets([usize; 2]),
}

/// `[low, high]`: exactly two values (an array's own deserialisation would take the first two of a longer list and
/// drop the rest without a word).
fn low_and_high<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(deserializer: D) -> Result<[T; 2], D::Error> {
    let values = Vec::<T>::deserialize(deserializer)?;
    let count = values.len();
    <[T; 2]>::try_from(values).map_err(|_| serde::de::Error::invalid_length(count, &"two values, [low, high]"))
}

/// The `[random]` section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSection {
    /// Number of runs.
    pub runs: usize,
    /// Window counts.
    pub windows: Option<CountDistribution>,
    /// Start of the first window.
    pub start: Option<SecondsDistribution>,
    /// Durations.
    pub duration: Option<SecondsDistribution>,
    /// Resting times.
    pub resting: Option<SecondsDistribution>,
    /// Delays.
    pub delay: Option<SecondsDistribution>,
    /// Channel sets.
    pub channels: Option<ChannelDistribution>,
    /// Magnitudes of the non-replay windows.
    pub magnitude: Option<SecondsDistribution>,
    /// Windows the durations apply to.
    pub duration_window: Option<TargetSpec>,
    /// Resting times the value applies to.
    pub resting_window: Option<TargetSpec>,
    /// Windows the delays apply to.
    pub delay_window: Option<TargetSpec>,
    /// Windows the channel sets apply to.
    pub channels_window: Option<TargetSpec>,
    /// Windows the magnitudes apply to.
    pub magnitude_window: Option<TargetSpec>,
}

/// `v` rounded to 12 significant digits: a grid point `from + k·step` is the decimal the user meant (0.25, not
/// the 0.25000000000000006 that `0.2 + 1·0.05` gives in binary), and runs, tables and messages all use that value.
/// The rounding moves a value by at most 5e-13 of itself, far below any tolerance of a run.
fn decimal(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    format!("{v:.11e}").parse().unwrap_or(v)
}

/// The largest number of values a range may expand to.
const MAX_VALUES: usize = 1_000_000;

impl Values {
    /// The values, a range expanded as `from + k·step` (never by repeated addition).
    pub fn expand(&self, name: &str) -> Result<Vec<f64>, SweepError> {
        match self {
            Values::List(values) => Ok(values.clone()),
            Values::Range(RangeSpec { from, to, step, count }) => {
                let (a, b) = (exact(*from), exact(*to));
                if !from.is_finite() || !to.is_finite() {
                    let at = if from.is_finite() { "to" } else { "from" };
                    return Err(field_at(
                        name,
                        vec![Part::Key(at)],
                        format!("`from` and `to` must be finite, got {a} and {b}"),
                    ));
                }
                if from > to {
                    return Err(field(name, format!("the range from {a} to {b} is empty (`from` > `to`)")));
                }
                match (step, count) {
                    (Some(step), None) => {
                        if !step.is_finite() || *step <= 0.0 {
                            return Err(field_at(
                                name,
                                vec![Part::Key("step")],
                                format!("`step` must be a finite number > 0, got {}", exact(*step)),
                            ));
                        }
                        let intervals = ((to - from) / step * (1.0 + 1e-12) + 1e-9).floor();
                        if intervals + 1.0 > MAX_VALUES as f64 {
                            return Err(field(name, format!("the range has more than {MAX_VALUES} values")));
                        }
                        Ok((0..=intervals as usize).map(|k| decimal((from + k as f64 * step).min(*to))).collect())
                    }
                    (None, Some(count)) => {
                        if *count == 0 || *count > MAX_VALUES {
                            return Err(field_at(
                                name,
                                vec![Part::Key("count")],
                                format!("`count` must be between 1 and {MAX_VALUES}, got {count}"),
                            ));
                        }
                        if *count == 1 {
                            return if from == to {
                                Ok(vec![*from])
                            } else {
                                Err(field_at(name, vec![Part::Key("count")], "`count = 1` needs `from` = `to`"))
                            };
                        }
                        let span = to - from;
                        Ok((0..*count)
                            .map(|k| {
                                if k + 1 == *count { *to } else { decimal(from + span * k as f64 / (count - 1) as f64) }
                            })
                            .collect())
                    }
                    _ => Err(field(name, "a range needs exactly one of `step` and `count`")),
                }
            }
        }
    }
}

fn target(name: &str, spec: &Option<TargetSpec>, parameter: ScheduleParameter) -> Result<Target, SweepError> {
    match spec {
        None => Ok(parameter.default_target()),
        Some(TargetSpec::Word(word)) if word == "all" => Ok(Target::All),
        Some(TargetSpec::Window(k)) if *k >= 1 => Ok(Target::Window(*k)),
        Some(TargetSpec::Window(k)) => Err(field(name, format!("windows are numbered from 1, got {k}"))),
        Some(TargetSpec::Word(word)) => Err(field(name, format!("must be \"all\" or a window number, got \"{word}\""))),
    }
}

fn zero_based(name: &str, under: &[Part], sets: &[Vec<usize>]) -> Result<Vec<Vec<usize>>, SweepError> {
    sets.iter()
        .enumerate()
        .map(|(i, set)| {
            set.iter()
                .enumerate()
                .map(|(k, &c)| {
                    c.checked_sub(1).ok_or_else(|| {
                        let within = under.iter().cloned().chain([Part::Index(i), Part::Index(k)]).collect();
                        field_at(name, within, "channels are numbered from 1, got 0")
                    })
                })
                .collect()
        })
        .collect()
}

impl SweepFile {
    /// Parses a sweep file; an error names the line and column, the table and key, as a scenario file's does
    /// (the file is called "sweep file" in it; [`parse_named`](Self::parse_named) gives it its name).
    pub fn parse(text: &str) -> Result<Self, ScenarioFileError> {
        Self::parse_named(text, "sweep file")
    }

    /// [`parse`](Self::parse) of the file named `file` in messages.
    pub fn parse_named(text: &str, file: &str) -> Result<Self, ScenarioFileError> {
        toml::from_str(text).map_err(|e| Source { file, text }.toml_error(&e))
    }

    /// The design and the targets the file describes (values checked by [`SweepPlan::new`](super::SweepPlan::new)).
    pub fn design(&self) -> Result<(Design, Targets), SweepError> {
        match (&self.grid, &self.random) {
            (Some(_), Some(_)) => Err(field("grid", "a sweep has either a [grid] or a [random] section, not both")),
            (None, None) => Err(field("grid", "the sweep needs a [grid] or a [random] section")),
            (Some(grid), None) => {
                if self.seed.is_some() {
                    return Err(field("seed", "applies to [random] sweeps only; a grid has no random draw"));
                }
                let targets = Targets {
                    duration: target("grid.duration_window", &grid.duration_window, ScheduleParameter::Duration)?,
                    resting: target("grid.resting_window", &grid.resting_window, ScheduleParameter::Resting)?,
                    delay: target("grid.delay_window", &grid.delay_window, ScheduleParameter::Delay)?,
                    channels: target("grid.channels_window", &grid.channels_window, ScheduleParameter::Channels)?,
                    magnitude: target("grid.magnitude_window", &grid.magnitude_window, ScheduleParameter::Magnitude)?,
                };
                let mut axes = Vec::new();
                if let Some(counts) = &grid.windows {
                    let values = match counts {
                        Counts::List(v) => v.clone(),
                        Counts::Range { from, to } => {
                            if from > to {
                                return Err(field("grid.windows", format!("the range from {from} to {to} is empty")));
                            }
                            (*from..=*to).collect()
                        }
                    };
                    axes.push(Axis { parameter: ScheduleParameter::Windows, values: AxisValues::Counts(values) });
                }
                for (parameter, values) in [
                    (ScheduleParameter::Start, &grid.start),
                    (ScheduleParameter::Duration, &grid.duration),
                    (ScheduleParameter::Resting, &grid.resting),
                    (ScheduleParameter::Delay, &grid.delay),
                    (ScheduleParameter::Magnitude, &grid.magnitude),
                ] {
                    if let Some(values) = values {
                        let name = format!("grid.{}", parameter.keyword());
                        axes.push(Axis { parameter, values: AxisValues::Seconds(values.expand(&name)?) });
                    }
                }
                if let Some(sets) = &grid.channels {
                    let sets = zero_based("grid.channels", &[], sets)?;
                    axes.push(Axis { parameter: ScheduleParameter::Channels, values: AxisValues::Channels(sets) });
                }
                Ok((Design::Grid(axes), targets))
            }
            (None, Some(random)) => {
                let targets = Targets {
                    duration: target("random.duration_window", &random.duration_window, ScheduleParameter::Duration)?,
                    resting: target("random.resting_window", &random.resting_window, ScheduleParameter::Resting)?,
                    delay: target("random.delay_window", &random.delay_window, ScheduleParameter::Delay)?,
                    channels: target("random.channels_window", &random.channels_window, ScheduleParameter::Channels)?,
                    magnitude: target(
                        "random.magnitude_window",
                        &random.magnitude_window,
                        ScheduleParameter::Magnitude,
                    )?,
                };
                let mut distributions = Vec::new();
                if let Some(windows) = &random.windows {
                    distributions.push((
                        ScheduleParameter::Windows,
                        match windows {
                            CountDistribution::Integers([low, high]) => Distribution::Integers(*low, *high),
                            CountDistribution::Choice(values) => Distribution::CountChoice(values.clone()),
                        },
                    ));
                }
                for (parameter, spec) in [
                    (ScheduleParameter::Start, &random.start),
                    (ScheduleParameter::Duration, &random.duration),
                    (ScheduleParameter::Resting, &random.resting),
                    (ScheduleParameter::Delay, &random.delay),
                    (ScheduleParameter::Magnitude, &random.magnitude),
                ] {
                    if let Some(spec) = spec {
                        distributions.push((
                            parameter,
                            match spec {
                                SecondsDistribution::Uniform([a, b]) => Distribution::Uniform(*a, *b),
                                SecondsDistribution::LogUniform([a, b]) => Distribution::LogUniform(*a, *b),
                                SecondsDistribution::Choice(values) => Distribution::Choice(values.clone()),
                            },
                        ));
                    }
                }
                if let Some(channels) = &random.channels {
                    distributions.push((
                        ScheduleParameter::Channels,
                        match channels {
                            ChannelDistribution::Choice(sets) => Distribution::ChannelChoice(zero_based(
                                "random.channels",
                                &[Part::Key("choice")],
                                sets,
                            )?),
                            ChannelDistribution::Subsets([low, high]) => Distribution::Subsets(*low, *high),
                        },
                    ));
                }
                Ok((Design::Random { runs: random.runs, seed: self.seed.unwrap_or(0), distributions }, targets))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_expand_by_multiplication_with_inclusive_ends() {
        let r = Values::Range(RangeSpec { from: 0.5, to: 0.7, step: Some(0.05), count: None });
        assert_eq!(r.expand("d").unwrap(), vec![0.5, 0.55, 0.6, 0.65, 0.7]);
        // 0.1 · 3 = 0.30000000000000004 must still include the end, clipped to it.
        let r = Values::Range(RangeSpec { from: 0.0, to: 0.3, step: Some(0.1), count: None });
        assert_eq!(r.expand("d").unwrap(), vec![0.0, 0.1, 0.2, 0.3]);
        let r = Values::Range(RangeSpec { from: 1.0, to: 2.0, step: None, count: Some(3) });
        assert_eq!(r.expand("d").unwrap(), vec![1.0, 1.5, 2.0]);
        // The decimals meant, not their binary neighbours: 3 · 0.05 = 0.15000000000000002, 0.2 + 0.05 =
        // 0.25000000000000006, 0.1 + 6 · 0.1 = 0.7000000000000001.
        let r = Values::Range(RangeSpec { from: 0.0, to: 0.2, step: Some(0.05), count: None });
        assert_eq!(r.expand("d").unwrap(), vec![0.0, 0.05, 0.1, 0.15, 0.2]);
        let r = Values::Range(RangeSpec { from: 0.2, to: 0.3, step: Some(0.05), count: None });
        assert_eq!(r.expand("d").unwrap(), vec![0.2, 0.25, 0.3]);
        let r = Values::Range(RangeSpec { from: 0.1, to: 0.7, step: None, count: Some(7) });
        assert_eq!(r.expand("d").unwrap(), vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]);
        let r = Values::Range(RangeSpec { from: 2.0, to: 1.0, step: Some(0.1), count: None });
        assert!(r.expand("grid.duration").unwrap_err().to_string().starts_with("grid.duration: the range from 2 to 1"));
        let r = Values::Range(RangeSpec { from: 0.0, to: 1.0, step: Some(0.0), count: None });
        assert!(r.expand("d").unwrap_err().to_string().contains("`step` must be"));
        let r = Values::Range(RangeSpec { from: 0.0, to: 1.0, step: Some(0.1), count: Some(3) });
        assert!(r.expand("d").unwrap_err().to_string().contains("exactly one of"));
    }

    #[test]
    fn files_parse_into_designs() {
        let file = SweepFile::parse(
            r#"
            base = "paper:bounded-duration"
            [settings]
            horizon = 3
            [grid]
            duration = [0.5, 0.6]
            channels = [[1, 2], [3]]
            duration_window = 2
            "#,
        )
        .unwrap();
        assert_eq!(file.settings.horizon, Some(3.0));
        let (design, targets) = file.design().unwrap();
        assert_eq!(targets.duration, Target::Window(2));
        assert_eq!(targets.resting, Target::Window(1));
        let Design::Grid(axes) = design else { panic!() };
        assert_eq!(axes[0].values, AxisValues::Seconds(vec![0.5, 0.6]));
        assert_eq!(axes[1].values, AxisValues::Channels(vec![vec![0, 1], vec![2]]));
        let file = SweepFile::parse(
            r#"
            base = "x"
            seed = 3
            [random]
            runs = 10
            delay = { log_uniform = [0.01, 1] }
            channels = { subsets = [1, 2] }
            "#,
        )
        .unwrap();
        let (design, _) = file.design().unwrap();
        assert_eq!(
            design,
            Design::Random {
                runs: 10,
                seed: 3,
                distributions: vec![
                    (ScheduleParameter::Delay, Distribution::LogUniform(0.01, 1.0)),
                    (ScheduleParameter::Channels, Distribution::Subsets(1, 2)),
                ]
            }
        );
        for (text, fragment) in [
            ("duration = \"abc\"", "[grid], `duration`: expected a list of numbers like [0.5, 0.6] or a range"),
            ("duration = { from = 1, to = 2, stp = 0.1 }", "[grid], `duration`: unknown key `stp`"),
            ("duration = [0.5, \"x\"]", "[grid], `duration`: expected a number, got string"),
            ("windows = { from = 1 }", "[grid], `windows`: a range needs `to`"),
            ("duration_window = 1.5", "[grid], `duration_window`: expected \"all\" or a window number"),
        ] {
            let err = SweepFile::parse_named(&format!("base = \"x\"\n[grid]\n{text}\n"), "s.toml").unwrap_err();
            assert_eq!(err.location.map(|l| l.line), Some(3), "{err}");
            assert!(err.to_string().starts_with("s.toml:3:") && err.to_string().contains(fragment), "{err}");
        }
        let err = SweepFile::parse_named("base = \"x\"\n[grid]\ndurations = [1]\n", "s.toml").unwrap_err().to_string();
        assert!(err.starts_with("s.toml:3:1: [grid]: unknown key `durations`"), "{err}");
        assert!(err.contains("= help: did you mean `duration`?"), "{err}");
        let err = SweepFile::parse_named("base = \"x\"\nseed = -1\n", "s.toml").unwrap_err().to_string();
        assert!(err.starts_with("s.toml:2:8: `seed`: expected a non-negative integer, got -1"), "{err}");
        let both = SweepFile::parse("base = \"x\"\n[grid]\nduration = [1]\n[random]\nruns = 1\n").unwrap();
        assert!(both.design().unwrap_err().to_string().contains("not both"));
        let bad = SweepFile::parse("base = \"x\"\n[grid]\nduration_window = \"first\"\nduration = [1]\n").unwrap();
        assert!(bad.design().unwrap_err().to_string().contains("grid.duration_window: must be \"all\""));
        // Each error says which part of a value is at fault.
        let r = Values::Range(RangeSpec { from: 0.0, to: 1.0, step: Some(0.0), count: None });
        let SweepError::Field { within, .. } = r.expand("grid.duration").unwrap_err() else { panic!() };
        assert_eq!(within, vec![Part::Key("step")]);
        let zero = SweepFile::parse("base = \"x\"\n[grid]\nchannels = [[1, 2], [3, 0]]\n").unwrap();
        let SweepError::Field { field, within, .. } = zero.design().unwrap_err() else { panic!() };
        assert_eq!((field.as_str(), within), ("grid.channels", vec![Part::Index(1), Part::Index(1)]));
    }
}
