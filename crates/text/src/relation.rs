//! `=` or `≈`: how a value relates to the symbol it is given for.

use std::fmt;

/// Whether a value is stated exactly or only approximately (a power of ten, a rounded mantissa).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Relation {
    /// `=`: the digits shown are the value to their precision.
    Equal,
    /// `≈`: the value is shown as a rounded mantissa and a power of ten, or as a power of ten alone.
    Approximately,
}

impl Relation {
    /// `=` or `≈`.
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::Equal => "=",
            Relation::Approximately => "≈",
        }
    }
}

impl fmt::Display for Relation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// A value as text with its relation: `12.50` (=) or `2.88 × 10^411` (≈).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stated {
    /// `=` or `≈`.
    pub relation: Relation,
    /// The digits, without the relation.
    pub digits: String,
}

impl Stated {
    /// `symbol = digits` or `symbol ≈ digits`, followed by `unit` (e.g. `" s"`).
    pub fn equation(&self, symbol: &str, unit: &str) -> String {
        format!("{symbol} {} {}{unit}", self.relation, self.digits)
    }

    /// The value alone, as a table cell shows it: `12.50` or `≈ 2.88 × 10^411`, followed by `unit`.
    pub fn alone(&self, unit: &str) -> String {
        match self.relation {
            Relation::Equal => format!("{}{unit}", self.digits),
            Relation::Approximately => format!("≈ {}{unit}", self.digits),
        }
    }
}

impl fmt::Display for Stated {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.alone(""))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equations_never_double_the_relation() {
        let exact = Stated { relation: Relation::Equal, digits: "0.0123".into() };
        let rough = Stated { relation: Relation::Approximately, digits: "1.55 × 10^-6".into() };
        assert_eq!(exact.equation("t_d*", " s"), "t_d* = 0.0123 s");
        assert_eq!(rough.equation("t_d*", " s"), "t_d* ≈ 1.55 × 10^-6 s");
        assert_eq!(rough.alone(" s"), "≈ 1.55 × 10^-6 s");
        assert_eq!(exact.to_string(), "0.0123");
    }
}
