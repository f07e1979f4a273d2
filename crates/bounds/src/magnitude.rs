//! Positive numbers that may leave f64's range, and bounds that may not be positive at all.
//!
//! The resting-time bound of Theorem 2 (eq. 91) holds `(κ e^{ρ1 t_d})²`, which for the paper's case is near
//! 10^400: far beyond f64 (≈ 1.8 × 10^308). Such values are carried as their base-10 logarithm.

use std::fmt;

use resilient_text::{Stated, number};

use crate::theorem_bound::{Theorem, TheoremBound};

/// A positive number, held as its base-10 logarithm and, when f64 can hold it, as its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Magnitude {
    log10: f64,
    value: Option<f64>,
}

impl Magnitude {
    /// A positive finite value.
    ///
    /// # Panics
    /// If `value` is not finite and positive (a programming error: callers check first).
    pub fn from_value(value: f64) -> Self {
        assert!(value.is_finite() && value > 0.0, "a magnitude is finite and positive, got {value}");
        Self { log10: value.log10(), value: Some(value) }
    }

    /// The number `10^log10`; its value is kept when it is a normal f64.
    ///
    /// # Panics
    /// If `log10` is not finite.
    pub fn from_log10(log10: f64) -> Self {
        assert!(log10.is_finite(), "the logarithm of a magnitude is finite, got {log10}");
        let value = 10f64.powf(log10);
        let value = (value.is_finite() && value.is_normal()).then_some(value);
        Self { log10, value }
    }

    /// log10 of the number.
    pub fn log10(&self) -> f64 {
        self.log10
    }

    /// The number, when f64 can hold it (a normal, finite value).
    pub fn value(&self) -> Option<f64> {
        self.value
    }
}

impl Magnitude {
    /// The number as text with its relation: plain digits between 10^−3 and 10^5 (4 significant digits,
    /// `12.50`), otherwise approximately (`≈ 2.88 × 10^411`); see [`resilient_text::number::magnitude`].
    pub fn stated(&self) -> Stated {
        number::magnitude(self.log10, self.value)
    }
}

impl fmt::Display for Magnitude {
    /// `12.50`, `≈ 2.88 × 10^411`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.stated())
    }
}

/// A bound as the theorems give it: a positive number, or a reason why there is none.
#[derive(Debug, Clone, PartialEq)]
pub enum Bound {
    /// A positive bound.
    Positive(Magnitude),
    /// The formula evaluates to zero or less; `reason` says what that means for the theorem.
    NotPositive {
        /// What a non-positive value means here.
        reason: String,
    },
    /// The formula cannot be evaluated (a zero denominator, the logarithm of a non-positive number, a theorem
    /// that does not apply).
    Undefined {
        /// Why.
        reason: String,
    },
}

impl Bound {
    /// The magnitude of a positive bound.
    pub fn magnitude(&self) -> Option<&Magnitude> {
        match self {
            Bound::Positive(m) => Some(m),
            _ => None,
        }
    }

    /// log10 of a positive bound.
    pub fn log10(&self) -> Option<f64> {
        self.magnitude().map(Magnitude::log10)
    }

    /// The value of a positive bound that f64 can hold.
    pub fn value(&self) -> Option<f64> {
        self.magnitude().and_then(Magnitude::value)
    }

    /// The reason when the bound is not a positive number.
    pub fn reason(&self) -> Option<&str> {
        match self {
            Bound::Positive(_) => None,
            Bound::NotPositive { reason } | Bound::Undefined { reason } => Some(reason),
        }
    }
}

impl Bound {
    /// The bound as an equation for its `symbol`, in seconds: `t_d* = 0.01234 s`, `t_d* ≈ 1.55 × 10^-6 s`, or
    /// `t_d*: undefined (…)` when it is not a positive number.
    pub fn equation(&self, symbol: &str) -> String {
        match self {
            Bound::Positive(m) => m.stated().equation(symbol, " s"),
            other => format!("{symbol}: {other}"),
        }
    }

    /// The bound alone, as a table cell shows it: `0.01234 s`, `≈ 1.55 × 10^-6 s`, `≤ 0 (…)`, `undefined (…)`.
    pub fn cell(&self) -> String {
        match self {
            Bound::Positive(m) => m.stated().alone(" s"),
            other => other.to_string(),
        }
    }

    /// The positive bound of `theorem`, or why there is none (`Theorem 1 gives no positive t_d*: ≤ 0 (…)`).
    pub fn of_theorem(&self, theorem: Theorem) -> Result<TheoremBound, String> {
        match self {
            Bound::Positive(m) => Ok(TheoremBound { theorem, seconds: *m }),
            other => Err(format!("{} gives no positive {}: {other}", theorem.label(), theorem.symbol())),
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bound::Positive(m) => write!(f, "{m}"),
            Bound::NotPositive { reason } => write!(f, "≤ 0 ({reason})"),
            Bound::Undefined { reason } => write!(f, "undefined ({reason})"),
        }
    }
}

/// ln(e^a − e^b) for a > b, without forming e^a (which may overflow).
pub(crate) fn ln_difference(a: f64, b: f64) -> f64 {
    debug_assert!(a > b);
    a + (-(b - a).exp()).ln_1p()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displays_plain_and_scientific() {
        assert_eq!(Magnitude::from_value(0.04321).to_string(), "0.04321");
        assert_eq!(Magnitude::from_value(12.5).to_string(), "12.50");
        assert_eq!(Magnitude::from_value(1.5e-6).to_string(), "≈ 1.50 × 10^-6");
        // 10^411.4594 = 2.880 × 10^411.
        let huge = Magnitude::from_log10(411.0 + 2.88f64.log10());
        assert_eq!(huge.to_string(), "≈ 2.88 × 10^411");
        assert_eq!(huge.value(), None);
        assert!((Magnitude::from_log10(2.0).value().unwrap() - 100.0).abs() < 1e-12);
        // A mantissa that rounds up to 10 carries into the exponent.
        assert_eq!(Magnitude::from_log10(411.99999).to_string(), "≈ 1.00 × 10^412");
        // An exponent too large to have a fraction: written in scientific notation, not in hundreds of digits.
        assert_eq!(Magnitude::from_log10(6.5665e305).to_string(), "≈ 10^(6.57e305)");
        assert_eq!(Magnitude::from_log10(-2e20).to_string(), "≈ 10^(-2.00e20)");
    }

    /// A bound in a sentence and alone in a table cell, for each kind of bound (a cell never starts with `: `).
    #[test]
    fn bounds_print_with_and_without_their_symbol() {
        let small = Bound::Positive(Magnitude::from_value(0.5));
        let huge = Bound::Positive(Magnitude::from_log10(164.5));
        let negative = Bound::NotPositive { reason: "w1 ≤ w2".into() };
        assert_eq!(small.equation("t_d*"), "t_d* = 0.5000 s");
        assert_eq!(small.cell(), "0.5000 s");
        assert!(huge.equation("t_r*").starts_with("t_r* ≈ "), "{}", huge.equation("t_r*"));
        assert!(huge.cell().starts_with("≈ ") && huge.cell().ends_with(" s"));
        assert_eq!(negative.equation("t_d*"), "t_d*: ≤ 0 (w1 ≤ w2)");
        assert_eq!(negative.cell(), "≤ 0 (w1 ≤ w2)");
    }

    #[test]
    fn ln_difference_matches_direct_and_survives_overflow() {
        let (a, b) = (3.0f64, 1.5f64);
        assert!((ln_difference(a, b) - (a.exp() - b.exp()).ln()).abs() < 1e-15);
        // e^1000 overflows; ln(e^1000 − e^999) = 1000 + ln(1 − 1/e).
        let expected = 1000.0 + (1.0 - (-1.0f64).exp()).ln();
        assert!((ln_difference(1000.0, 999.0) - expected).abs() < 1e-12);
    }
}
