//! What every user of an anomaly kind needs to know about it without matching its name: its parameter keys and
//! their shapes, its magnitude, its colour in figures, a one-line summary, and how to build it from validated
//! parameter values. Each kind's file declares one [`KindDescriptor`]; the [`registry`](crate::registry) lists them.

use std::sync::Arc;

use crate::kind::AnomalyKind;
use crate::kinds::ComponentValues;

/// The largest seed of a random kind (2^53: every seed up to it is exact as an f64, as summaries record it).
pub const MAX_SEED: u64 = 1 << 53;

/// What values a parameter key takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterShape {
    /// A finite number > 0 (a delay, a period in seconds).
    Positive,
    /// A probability: a finite number in [0, 1].
    Probability,
    /// One finite number for every state of the attacked channels, or one per state; `non_negative` refuses values
    /// below 0 (a standard deviation).
    PerState {
        /// True when every value must be ≥ 0.
        non_negative: bool,
    },
    /// A seed of a counter-based generator: a whole number in [0, [`MAX_SEED`]].
    Seed,
}

impl ParameterShape {
    /// The shape in words, for messages and documentation (`a number > 0`, …).
    pub fn describe(self) -> &'static str {
        match self {
            ParameterShape::Positive => "a number > 0",
            ParameterShape::Probability => "a probability in [0, 1]",
            ParameterShape::PerState { non_negative: false } => "one number, or one per state",
            ParameterShape::PerState { non_negative: true } => "one number ≥ 0, or one per state",
            ParameterShape::Seed => "a whole number in [0, 2^53]",
        }
    }
}

/// One parameter key of a kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterDescriptor {
    /// The key in a scenario file's `[[anomaly]]` block (`delay`, `offset`, …).
    pub key: &'static str,
    /// What it means, in a few words (`the replay delay τ_h in seconds`); said when the key is missing.
    pub meaning: &'static str,
    /// The values it takes.
    pub shape: ParameterShape,
    /// The value when the key is not given (for [`ParameterShape::PerState`]: one value for every state; for
    /// [`ParameterShape::Seed`]: the seed, exact as an f64); `None` when the key must be given.
    pub default: Option<f64>,
}

/// The one parameter that says how strong a kind is, which experiments vary (`--vary magnitude`, sweep key
/// `magnitude`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnitudeDescriptor {
    /// Its parameter key (`offset`, `probability`, …); one of the kind's [`KindDescriptor::parameters`].
    pub key: &'static str,
    /// What it is called in messages (`offset`, `loss probability`, …).
    pub noun: &'static str,
    /// The magnitude at which the kind leaves the channel as it is: a threshold search starts there (0 for an
    /// offset, 1 for a gain).
    pub harmless: f64,
    /// What the channel gets at the harmless magnitude, in words (`no corruption`).
    pub harmless_effect: &'static str,
    /// What magnitude 0 does, for a kind whose harmless magnitude is not 0 (a gain of 0: `the channel reads 0`).
    pub zero_effect: Option<&'static str>,
}

/// A colour of figures, as red, green and blue in 0–255.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Colour {
    /// Red.
    pub red: u8,
    /// Green.
    pub green: u8,
    /// Blue.
    pub blue: u8,
}

impl Colour {
    /// The colour `(red, green, blue)`.
    pub const fn rgb(red: u8, green: u8, blue: u8) -> Self {
        Self { red, green, blue }
    }
}

/// Everything about one anomaly kind that its users need: what a scenario file may give it, what experiments
/// vary, how figures draw it, and how to build it.
#[derive(Debug, Clone, Copy)]
pub struct KindDescriptor {
    /// The kind's name (the `kind` of a scenario file's window, `--vary NAME`, legends).
    pub name: &'static str,
    /// One line: what an attacked channel delivers during a window.
    pub summary: &'static str,
    /// Its parameter keys, in the order they are checked and listed.
    pub parameters: &'static [ParameterDescriptor],
    /// Its magnitude, if it has one (replay's delay is varied on its own, and hold has none).
    pub magnitude: Option<MagnitudeDescriptor>,
    /// The colour of its windows in figures.
    pub colour: Colour,
    /// Builds the kind from parameter values validated against [`parameters`](Self::parameters) (every key
    /// present, defaults filled in, every value of its shape).
    pub build: fn(&KindParameters) -> Arc<dyn AnomalyKind>,
}

impl KindDescriptor {
    /// The parameter of key `key`.
    pub fn parameter(&self, key: &str) -> Option<&'static ParameterDescriptor> {
        self.parameters.iter().find(|p| p.key == key)
    }

    /// The parameter keys, in order.
    pub fn keys(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.parameters.iter().map(|p| p.key)
    }
}

/// One validated parameter value.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    /// A [`ParameterShape::Positive`] or [`ParameterShape::Probability`] value.
    Number(f64),
    /// A [`ParameterShape::PerState`] value.
    PerState(ComponentValues),
    /// A [`ParameterShape::Seed`].
    Seed(u64),
}

impl ParameterValue {
    /// The default value of `parameter` in its shape, if it has one.
    pub fn default_of(parameter: &ParameterDescriptor) -> Option<Self> {
        let value = parameter.default?;
        Some(match parameter.shape {
            ParameterShape::Positive | ParameterShape::Probability => ParameterValue::Number(value),
            ParameterShape::PerState { .. } => ParameterValue::PerState(ComponentValues(vec![value])),
            ParameterShape::Seed => ParameterValue::Seed(value as u64),
        })
    }
}

/// The validated parameter values of one window's kind, by key: what [`KindDescriptor::build`] reads.
///
/// The getters panic when the kind asks for a key its descriptor does not declare or in another shape: that is a
/// defect of the kind's descriptor, never of the input (the loader validates every declared key before building).
#[derive(Debug, Clone, PartialEq)]
pub struct KindParameters {
    kind: &'static str,
    values: Vec<(&'static str, ParameterValue)>,
}

impl KindParameters {
    /// The values of kind `kind`, as `(key, value)`.
    pub fn new(kind: &'static str, values: Vec<(&'static str, ParameterValue)>) -> Self {
        Self { kind, values }
    }

    fn get(&self, key: &str) -> &ParameterValue {
        match self.values.iter().find(|(k, _)| *k == key) {
            Some((_, value)) => value,
            None => panic!("kind `{}` reads parameter `{key}`, which was not validated for it", self.kind),
        }
    }

    fn wrong_shape(&self, key: &str, wanted: &str) -> ! {
        panic!("kind `{}` reads parameter `{key}` as {wanted}, which is not its shape", self.kind)
    }

    /// A [`ParameterShape::Positive`] or [`ParameterShape::Probability`] value.
    pub fn number(&self, key: &str) -> f64 {
        match self.get(key) {
            ParameterValue::Number(v) => *v,
            _ => self.wrong_shape(key, "a number"),
        }
    }

    /// A [`ParameterShape::PerState`] value.
    pub fn per_state(&self, key: &str) -> ComponentValues {
        match self.get(key) {
            ParameterValue::PerState(v) => v.clone(),
            _ => self.wrong_shape(key, "per-state values"),
        }
    }

    /// A [`ParameterShape::Seed`].
    pub fn seed(&self, key: &str) -> u64 {
        match self.get(key) {
            ParameterValue::Seed(v) => *v,
            _ => self.wrong_shape(key, "a seed"),
        }
    }
}
