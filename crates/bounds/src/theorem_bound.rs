//! A bound of one of the theorems, as the experiments compare with it: the largest admissible anomaly duration
//! t_d* of Theorem 1 (eq. 20) or the smallest required resting time t_r* of Theorem 2 (eq. 91), always positive.

use std::fmt;

use resilient_anomaly::ScheduleParameter;

use serde::ser::{Serialize, SerializeMap, SerializeStruct, Serializer};

use crate::magnitude::Magnitude;

/// Which theorem a bound comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Theorem {
    /// Theorem 1 (eq. 20–24): the duration bound t_d*.
    Duration,
    /// Theorem 2 (eq. 91–92): the resting-time bound t_r* after a window.
    Resting,
}

impl Theorem {
    /// `Theorem 1` or `Theorem 2`.
    pub fn label(self) -> &'static str {
        match self {
            Theorem::Duration => "Theorem 1",
            Theorem::Resting => "Theorem 2",
        }
    }

    /// The theorem that bounds `parameter` (Theorem 1 the durations, Theorem 2 the resting times), or why none
    /// does.
    pub fn bounding(parameter: ScheduleParameter) -> Result<Self, String> {
        match parameter {
            ScheduleParameter::Duration => Ok(Theorem::Duration),
            ScheduleParameter::Resting => Ok(Theorem::Resting),
            ScheduleParameter::Delay => Err("Theorems 1–2 do not depend on the delay τ".to_string()),
            ScheduleParameter::Magnitude => {
                Err("Theorems 1–2 apply to replay anomalies only, not to the magnitude of other kinds".to_string())
            }
            other => Err(format!("Theorems 1–2 give no bound on the {}", other.keyword())),
        }
    }

    /// The bound's symbol: `t_d*` or `t_r*`.
    pub fn symbol(self) -> &'static str {
        match self {
            Theorem::Duration => "t_d*",
            Theorem::Resting => "t_r*",
        }
    }
}

/// A positive bound of a theorem, in seconds (held as a [`Magnitude`]: t_r* is often far beyond `f64`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TheoremBound {
    /// Where it comes from.
    pub theorem: Theorem,
    /// Its value in seconds.
    pub seconds: Magnitude,
}

impl TheoremBound {
    /// A bound of `seconds` (finite and positive).
    pub fn seconds(theorem: Theorem, seconds: f64) -> Self {
        Self { theorem, seconds: Magnitude::from_value(seconds) }
    }

    /// A bound of `10^log10` seconds.
    pub fn log10_seconds(theorem: Theorem, log10: f64) -> Self {
        Self { theorem, seconds: Magnitude::from_log10(log10) }
    }

    /// `log10` of the bound in seconds.
    pub fn log10(&self) -> f64 {
        self.seconds.log10()
    }

    /// The bound as an equation: `t_d* = 0.01234 s`, `t_r* ≈ 2.38 × 10^310 s`.
    pub fn equation(&self) -> String {
        self.seconds.stated().equation(self.theorem.symbol(), " s")
    }
}

impl fmt::Display for TheoremBound {
    /// `t_d* = 0.01234 s (Theorem 1)`, `t_r* ≈ 2.38 × 10^310 s (Theorem 2)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.equation(), self.theorem.label())
    }
}

/// The value in seconds when `f64` holds it, its `log10` otherwise: `{"seconds": 1.5e-6}`, `{"log10_seconds": 411.2}`.
struct SecondsJson(Magnitude);

impl Serialize for SecondsJson {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(1))?;
        match self.0.value() {
            Some(seconds) => map.serialize_entry("seconds", &seconds)?,
            None => map.serialize_entry("log10_seconds", &self.0.log10())?,
        }
        map.end()
    }
}

impl Serialize for TheoremBound {
    /// `{"label": "Theorem 1", "symbol": "t_d*", "value": {"seconds": …}}` (`log10_seconds` beyond `f64`).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut state = serializer.serialize_struct("TheoremBound", 3)?;
        state.serialize_field("label", self.theorem.label())?;
        state.serialize_field("symbol", self.theorem.symbol())?;
        state.serialize_field("value", &SecondsJson(self.seconds))?;
        state.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_read_with_their_relation_and_theorem() {
        let small = TheoremBound { theorem: Theorem::Duration, seconds: Magnitude::from_value(0.01234) };
        assert_eq!(small.to_string(), "t_d* = 0.01234 s (Theorem 1)");
        let tiny = TheoremBound { theorem: Theorem::Duration, seconds: Magnitude::from_value(1.552e-6) };
        assert_eq!(tiny.to_string(), "t_d* ≈ 1.55 × 10^-6 s (Theorem 1)");
        let huge = TheoremBound { theorem: Theorem::Resting, seconds: Magnitude::from_log10(310.4) };
        assert_eq!(huge.to_string(), "t_r* ≈ 2.51 × 10^310 s (Theorem 2)");
        assert_eq!(
            serde_json::to_value(tiny).unwrap(),
            serde_json::json!({"label": "Theorem 1", "symbol": "t_d*", "value": {"seconds": 1.552e-6}})
        );
        assert_eq!(
            serde_json::to_value(huge).unwrap(),
            serde_json::json!({"label": "Theorem 2", "symbol": "t_r*", "value": {"log10_seconds": 310.4}})
        );
    }
}
