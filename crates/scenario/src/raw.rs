//! The file as TOML gives it: every table refuses unknown keys, every value keeps its span. Validation into
//! the engine's types happens in [`crate::build`]; nothing past that point sees these types.

use std::collections::BTreeMap;
use std::fmt;

use resilient_anomaly::registry::{self, WINDOW_KEYS};
use serde::Deserialize;
use serde::de::{self, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

use crate::error::Found;

/// A number with its position.
pub type Number = Spanned<f64>;

/// Named constants with their positions.
pub type Parameters = BTreeMap<Spanned<String>, Number>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFile {
    pub description: Option<Spanned<String>>,
    pub replay: Option<Spanned<String>>,
    #[serde(default)]
    pub parameters: Parameters,
    pub defaults: Option<Spanned<RawSubsystem>>,
    #[serde(default)]
    pub subsystem: Vec<Spanned<RawSubsystem>>,
    #[serde(default)]
    pub anomaly: Vec<Spanned<RawAnomaly>>,
    pub simulation: Option<Spanned<RawSimulation>>,
    pub output: Option<Spanned<RawOutput>>,
}

/// A `[[subsystem]]` block, or `[defaults]` (which may not set `name` or `interconnection`).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSubsystem {
    pub name: Option<Spanned<String>>,
    pub order: Option<Spanned<i64>>,
    pub initial_state: Option<Spanned<NumberList>>,
    pub parameters: Option<Parameters>,
    pub gain: Option<Number>,
    pub nominal: Option<Spanned<String>>,
    pub uncertainty: Option<Spanned<String>>,
    pub interconnection: Option<Spanned<RawInterconnection>>,
    pub basis: Option<Spanned<RawBasis>>,
    pub omega: Option<Spanned<String>>,
    pub robust: Option<Spanned<String>>,
    pub initial_weights: Option<Spanned<Numbers>>,
    pub initial_bounding_parameter: Option<Number>,
    pub weight_adaptation_gain: Option<Spanned<Numbers>>,
    pub bounding_adaptation_gain: Option<Number>,
    pub projection: Option<Spanned<RawProjection>>,
}

/// `[subsystem.basis]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBasis {
    pub count: Option<Spanned<i64>>,
    pub width: Option<Number>,
    pub range: Option<Spanned<NumberList>>,
    pub layout: Option<Spanned<String>>,
}

/// `[subsystem.projection]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProjection {
    pub weight_bound: Option<Number>,
    pub bounding_parameter_bound: Option<Number>,
}

/// An `[[anomaly]]` block: one window, a list of starts, or a periodic generator, and its kind's parameters.
///
/// The window's own keys ([`WINDOW_KEYS`](resilient_anomaly::registry::WINDOW_KEYS)) have a field each; every
/// other key must be a parameter of some registered kind, and is kept with its value as the file gives it, to be
/// validated against the window's kind (see [`RawAnomaly::parameters`]). Any other key is refused while the file is
/// read, as an unknown key of a table is.
#[derive(Debug, Default)]
pub struct RawAnomaly {
    pub kind: Option<Spanned<String>>,
    pub start: Option<Number>,
    pub starts: Option<Spanned<NumberList>>,
    pub first_start: Option<Number>,
    pub count: Option<Spanned<i64>>,
    pub resting_time: Option<Number>,
    pub duration: Option<Number>,
    pub channels: Option<Spanned<RawChannels>>,
    /// The kinds' parameter keys the block gives, in the file's order, with their values.
    pub parameters: Vec<(Spanned<String>, Spanned<RawValue>)>,
}

impl RawAnomaly {
    /// The value of parameter `key`, if the block gives it.
    pub fn parameter(&self, key: &str) -> Option<&Spanned<RawValue>> {
        self.parameters.iter().find(|(k, _)| k.get_ref() == key).map(|(_, v)| v)
    }
}

/// What an unknown key of an `[[anomaly]]` block is reported as while the file is read;
/// [`crate::error::Source::toml_error`] recognises it and lists the keys allowed.
pub const UNKNOWN_ANOMALY_KEY: &str = "unknown anomaly key `";

/// The key of an `[[anomaly]]` block, refused unless it is a window's key or a registered kind's parameter (so the
/// error carries the key's position).
struct AnomalyKey<'k> {
    parameter_keys: &'k [&'static str],
}

impl<'de> de::DeserializeSeed<'de> for AnomalyKey<'_> {
    type Value = Spanned<String>;
    fn deserialize<D: de::Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        let key = Spanned::<String>::deserialize(deserializer)?;
        let word = key.get_ref().as_str();
        if WINDOW_KEYS.contains(&word) || self.parameter_keys.contains(&word) {
            Ok(key)
        } else {
            Err(de::Error::custom(format!("{UNKNOWN_ANOMALY_KEY}{word}`")))
        }
    }
}

impl<'de> Deserialize<'de> for RawAnomaly {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct AnomalyVisitor;
        impl<'de> Visitor<'de> for AnomalyVisitor {
            type Value = RawAnomaly;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an [[anomaly]] table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawAnomaly, A::Error> {
                let parameter_keys = registry::parameter_keys();
                let mut raw = RawAnomaly::default();
                while let Some(key) = map.next_key_seed(AnomalyKey { parameter_keys: &parameter_keys })? {
                    match key.get_ref().as_str() {
                        "kind" => raw.kind = Some(map.next_value()?),
                        "start" => raw.start = Some(map.next_value()?),
                        "starts" => raw.starts = Some(map.next_value()?),
                        "first_start" => raw.first_start = Some(map.next_value()?),
                        "count" => raw.count = Some(map.next_value()?),
                        "resting_time" => raw.resting_time = Some(map.next_value()?),
                        "duration" => raw.duration = Some(map.next_value()?),
                        "channels" => raw.channels = Some(map.next_value()?),
                        _ => {
                            let value = map.next_value()?;
                            raw.parameters.push((key, value));
                        }
                    }
                }
                Ok(raw)
            }
        }
        deserializer.deserialize_map(AnomalyVisitor)
    }
}

/// A kind parameter's value as the file gives it, checked against the parameter's shape only once the window's kind
/// is known.
#[derive(Debug, Clone)]
pub enum RawValue {
    /// An integer.
    Integer(i64),
    /// A floating-point number.
    Float(f64),
    /// An array, with each element's position.
    Array(Vec<Spanned<RawValue>>),
    /// Any other value, as a type error names it (`the string "a"`, `true`, `a table`).
    Other(Found),
}

impl<'de> Deserialize<'de> for RawValue {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ValueVisitor;
        impl<'de> Visitor<'de> for ValueVisitor {
            type Value = RawValue;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a value")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawValue, E> {
                Ok(RawValue::Integer(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawValue, E> {
                Ok(i64::try_from(v).map_or(RawValue::Float(v as f64), RawValue::Integer))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawValue, E> {
                Ok(RawValue::Float(v))
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<RawValue, E> {
                Ok(RawValue::Other(Found::Boolean(v)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawValue, E> {
                Ok(RawValue::Other(Found::String(v.to_string())))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RawValue, A::Error> {
                let mut values = Vec::new();
                while let Some(value) = seq.next_element::<Spanned<RawValue>>()? {
                    values.push(value);
                }
                Ok(RawValue::Array(values))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawValue, A::Error> {
                while map.next_entry::<de::IgnoredAny, de::IgnoredAny>()?.is_some() {}
                Ok(RawValue::Other(Found::Table))
            }
        }
        deserializer.deserialize_any(ValueVisitor)
    }
}

/// `[simulation]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSimulation {
    pub integrator: Option<Spanned<String>>,
    pub dt: Option<Number>,
    pub rtol: Option<Number>,
    pub atol: Option<Number>,
    pub horizon: Option<Number>,
    pub sample: Option<Number>,
    pub metric_interval: Option<Number>,
    pub divergence_threshold: Option<Number>,
    pub convergence_tolerance: Option<Number>,
    pub convergence_window: Option<Number>,
}

/// `[output]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    pub weights: Option<Spanned<bool>>,
}

/// A list of numbers, each with its position (a type error reads "expected a list of numbers").
#[derive(Debug, Clone, Default)]
pub struct NumberList(pub Vec<Number>);

impl std::ops::Deref for NumberList {
    type Target = Vec<Number>;
    fn deref(&self) -> &Vec<Number> {
        &self.0
    }
}

impl<'de> Deserialize<'de> for NumberList {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ListVisitor;
        impl<'de> Visitor<'de> for ListVisitor {
            type Value = NumberList;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a list of numbers")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<NumberList, A::Error> {
                let mut values = Vec::new();
                while let Some(value) = seq.next_element::<Number>()? {
                    values.push(value);
                }
                Ok(NumberList(values))
            }
        }
        deserializer.deserialize_seq(ListVisitor)
    }
}

/// One number for every entry, or one per entry.
#[derive(Debug, Clone)]
pub enum Numbers {
    /// One value.
    Scalar(f64),
    /// One value per entry, with positions.
    Vector(Vec<Number>),
}

impl<'de> Deserialize<'de> for Numbers {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct NumbersVisitor;
        impl<'de> Visitor<'de> for NumbersVisitor {
            type Value = Numbers;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or a list of numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Numbers, E> {
                Ok(Numbers::Scalar(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Numbers, E> {
                Ok(Numbers::Scalar(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Numbers, E> {
                Ok(Numbers::Scalar(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Numbers, A::Error> {
                let mut values = Vec::new();
                while let Some(value) = seq.next_element::<Number>()? {
                    values.push(value);
                }
                Ok(Numbers::Vector(values))
            }
        }
        deserializer.deserialize_any(NumbersVisitor)
    }
}

/// β_i as one expression in the neighbours' states, or one term χ_ij per neighbour (in the file's order).
#[derive(Debug, Clone)]
pub enum RawInterconnection {
    /// One expression.
    One(String),
    /// `neighbour = "χ_ij"` pairs in the order written.
    PerNeighbour(Vec<(Spanned<String>, Spanned<String>)>),
}

impl<'de> Deserialize<'de> for RawInterconnection {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct InterconnectionVisitor;
        impl<'de> Visitor<'de> for InterconnectionVisitor {
            type Value = RawInterconnection;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an expression (a string) or a table `{ neighbour = \"expression\", … }`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawInterconnection, E> {
                Ok(RawInterconnection::One(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawInterconnection, A::Error> {
                let mut terms = Vec::new();
                while let Some(key) = map.next_key::<Spanned<String>>()? {
                    let value = map.next_value::<Spanned<String>>()?;
                    terms.push((key, value));
                }
                Ok(RawInterconnection::PerNeighbour(terms))
            }
        }
        deserializer.deserialize_any(InterconnectionVisitor)
    }
}

/// The attacked channels: `"all"` or a list of subsystem names and 1-based numbers.
#[derive(Debug, Clone)]
pub enum RawChannels {
    /// Every channel.
    All,
    /// Names and numbers, with positions.
    List(Vec<Spanned<ChannelReference>>),
}

/// One channel: a subsystem's name or its 1-based number.
#[derive(Debug, Clone, PartialEq)]
pub enum ChannelReference {
    /// By name.
    Name(String),
    /// By 1-based number.
    Number(i64),
}

impl<'de> Deserialize<'de> for ChannelReference {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ChannelVisitor;
        impl<'de> Visitor<'de> for ChannelVisitor {
            type Value = ChannelReference;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a subsystem name or a 1-based subsystem number")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<ChannelReference, E> {
                Ok(ChannelReference::Name(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ChannelReference, E> {
                Ok(ChannelReference::Number(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<ChannelReference, E> {
                Ok(ChannelReference::Number(i64::try_from(v).unwrap_or(i64::MAX)))
            }
        }
        deserializer.deserialize_any(ChannelVisitor)
    }
}

impl<'de> Deserialize<'de> for RawChannels {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ChannelsVisitor;
        impl<'de> Visitor<'de> for ChannelsVisitor {
            type Value = RawChannels;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"all\" or a list of subsystem names and 1-based numbers")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawChannels, E> {
                if v == "all" {
                    Ok(RawChannels::All)
                } else {
                    Err(E::custom(format!("channels = \"{v}\": write \"all\" or a list, e.g. [\"{v}\"] or [1, 3]")))
                }
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RawChannels, A::Error> {
                let mut channels = Vec::new();
                while let Some(channel) = seq.next_element::<Spanned<ChannelReference>>()? {
                    channels.push(channel);
                }
                Ok(RawChannels::List(channels))
            }
        }
        deserializer.deserialize_any(ChannelsVisitor)
    }
}
