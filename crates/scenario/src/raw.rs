//! The file as TOML gives it: every table with `deny_unknown_fields`, every value with its span. Validation into
//! the engine's types happens in [`crate::build`]; nothing past that point sees these types.

use std::collections::BTreeMap;
use std::fmt;

use serde::Deserialize;
use serde::de::{self, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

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
    pub initial_state: Option<Spanned<Vec<Number>>>,
    pub parameters: Option<Parameters>,
    pub gain: Option<Number>,
    pub nominal: Option<Spanned<String>>,
    pub uncertainty: Option<Spanned<String>>,
    pub interconnection: Option<Spanned<RawInterconnection>>,
    pub basis: Option<Spanned<RawBasis>>,
    pub omega: Option<Spanned<String>>,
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
    pub range: Option<Spanned<Vec<Number>>>,
    pub layout: Option<Spanned<String>>,
}

/// `[subsystem.projection]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProjection {
    pub weight_bound: Option<Number>,
    pub bounding_parameter_bound: Option<Number>,
}

/// An `[[anomaly]]` block: one window, a list of starts, or a periodic generator.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnomaly {
    pub kind: Option<Spanned<String>>,
    pub start: Option<Number>,
    pub starts: Option<Spanned<Vec<Number>>>,
    pub first_start: Option<Number>,
    pub count: Option<Spanned<i64>>,
    pub resting_time: Option<Number>,
    pub duration: Option<Number>,
    pub delay: Option<Number>,
    pub channels: Option<Spanned<RawChannels>>,
    pub probability: Option<Number>,
    pub period: Option<Number>,
    pub seed: Option<Spanned<i64>>,
    pub offset: Option<Spanned<Numbers>>,
    pub rate: Option<Spanned<Numbers>>,
    pub gain: Option<Spanned<Numbers>>,
    pub deviation: Option<Spanned<Numbers>>,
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
                f.write_str("a number or an array of numbers")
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
                f.write_str("\"all\" or an array of subsystem names and 1-based numbers")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawChannels, E> {
                if v == "all" {
                    Ok(RawChannels::All)
                } else {
                    Err(E::custom(format!("channels = \"{v}\": write \"all\" or an array, e.g. [\"{v}\"] or [1, 3]")))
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
