//! A resilience bound of the theorems, as an input to the threshold report and the map overlay.
//!
//! The bounds themselves (Theorem 1, eq. 20–24: the admissible anomaly duration `t_d*`; Theorem 2, eq. 91–92: the
//! required resting time `t_r*`) are computed elsewhere; they can be astronomically small or large (`t_r* ≈
//! 10^411 s` overflows `f64`), so a bound is carried either as seconds or as its base-10 logarithm.

use resilient_text::number;
use serde::Serialize;

/// The value of a bound in seconds, plain or as `log10` of seconds when it does not fit an `f64`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundValue {
    /// The bound in seconds.
    Seconds(f64),
    /// `log10` of the bound in seconds.
    Log10Seconds(f64),
}

impl BoundValue {
    /// `log10` of the bound in seconds (−∞ for a zero bound).
    pub fn log10(self) -> f64 {
        match self {
            BoundValue::Seconds(s) => s.log10(),
            BoundValue::Log10Seconds(l) => l,
        }
    }

    /// The bound in seconds when it is a finite `f64`.
    pub fn seconds(self) -> Option<f64> {
        let s = match self {
            BoundValue::Seconds(s) => s,
            BoundValue::Log10Seconds(l) => 10f64.powf(l),
        };
        (s.is_finite() && s > 0.0).then_some(s)
    }
}

impl std::fmt::Display for BoundValue {
    /// `3.2e-4 s`, `0.6123 s`, or `≈ 10^411 s` when the value is far outside what a plain number shows well.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let log = self.log10();
        if !log.is_finite() {
            return f.write_str("0 s");
        }
        match self.seconds() {
            Some(s) if (-30.0..30.0).contains(&log) => write!(f, "{} s", number::short(s)),
            _ => write!(f, "≈ 10^{} s", log.round() as i64),
        }
    }
}

/// A bound of one of the theorems.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TheoremBound {
    /// Where it comes from (`Theorem 1`, `Theorem 2`).
    pub label: String,
    /// Its symbol (`t_d*`, `t_r*`).
    pub symbol: String,
    /// Its value.
    pub value: BoundValue,
}

impl TheoremBound {
    /// A bound of `value` seconds.
    pub fn seconds(label: impl Into<String>, symbol: impl Into<String>, value: f64) -> Self {
        Self { label: label.into(), symbol: symbol.into(), value: BoundValue::Seconds(value) }
    }

    /// A bound of `10^log10` seconds.
    pub fn log10_seconds(label: impl Into<String>, symbol: impl Into<String>, log10: f64) -> Self {
        Self { label: label.into(), symbol: symbol.into(), value: BoundValue::Log10Seconds(log10) }
    }
}

impl std::fmt::Display for TheoremBound {
    /// `t_d* = 3.2e-4 s (Theorem 1)`, or `t_r* ≈ 10^310 s (Theorem 2)` when the value is only a power of ten.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let value = self.value.to_string();
        let relation = if value.starts_with('≈') { "" } else { "= " };
        write!(f, "{} {relation}{value} ({})", self.symbol, self.label)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_display_plainly_or_as_powers_of_ten() {
        assert_eq!(BoundValue::Seconds(3.2e-4).to_string(), "3.2e-4 s");
        assert_eq!(BoundValue::Seconds(0.61234).to_string(), "0.6123 s");
        assert_eq!(BoundValue::Log10Seconds(411.2).to_string(), "≈ 10^411 s");
        assert_eq!(BoundValue::Log10Seconds(411.2).seconds(), None);
        assert_eq!(BoundValue::Log10Seconds(-2.0).seconds(), Some(0.01));
        assert_eq!(BoundValue::Seconds(1e-300).to_string(), "≈ 10^-300 s");
        assert_eq!(BoundValue::Seconds(100.0).log10(), 2.0);
        let bound = TheoremBound::seconds("Theorem 1", "t_d*", 3.2e-4);
        assert_eq!(bound.to_string(), "t_d* = 3.2e-4 s (Theorem 1)");
        assert_eq!(number::short(1913.4), "1913");
        assert_eq!(number::short(2.0), "2");
        assert_eq!(number::short(1.5e7), "1.5e7");
        assert_eq!(number::ratio(3.0), "1000");
        assert_eq!(number::ratio(410.6), "≈ 10^411");
    }

    #[test]
    fn a_power_of_ten_bound_reads_without_a_doubled_relation() {
        let bound = TheoremBound::log10_seconds("Theorem 2", "t_r*", 310.4);
        assert_eq!(bound.to_string(), "t_r* ≈ 10^310 s (Theorem 2)");
    }

    #[test]
    fn non_finite_ratios_are_words() {
        assert_eq!(number::ratio(f64::INFINITY), "unbounded");
        assert_eq!(number::ratio(f64::NEG_INFINITY), "0");
        assert_eq!(number::ratio(f64::NAN), "undefined");
    }
}
