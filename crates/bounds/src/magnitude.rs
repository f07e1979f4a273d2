//! Positive numbers that may leave f64's range, and bounds that may not be positive at all.
//!
//! The resting-time bound of Theorem 2 (eq. 91) holds `(κ e^{ρ1 t_d})²`, which for the paper's case is near
//! 10^400: far beyond f64 (≈ 1.8 × 10^308). Such values are carried as their base-10 logarithm.

use std::fmt;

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

impl fmt::Display for Magnitude {
    /// Plain digits between 10^−3 and 10^5 (4 significant digits), otherwise `≈ 2.88 × 10^411`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.value {
            Some(value) if (-3.0..5.0).contains(&self.log10) => {
                let digits = (3 - self.log10.floor() as i32).clamp(0, 6) as usize;
                write!(f, "{value:.digits$}")
            }
            _ => {
                let mut exponent = self.log10.floor();
                let mut mantissa = 10f64.powf(self.log10 - exponent);
                // 9.9996 rounds to 10.00: carry into the exponent.
                if (mantissa * 100.0).round() >= 1000.0 {
                    mantissa /= 10.0;
                    exponent += 1.0;
                }
                write!(f, "≈ {mantissa:.2} × 10^{exponent:.0}")
            }
        }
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
