//! The number styles. Each is one function; pick the one the output calls for:
//!
//! | style | for | `3.2e-4` | `0.61234` | `12.5` | `1.5e7` |
//! |---|---|---|---|---|---|
//! | [`exact`] | tables and files: reads back as the same `f64` | `0.00032` | `0.61234` | `12.5` | `15000000` |
//! | [`display`] | an expression printed back (Rust's `Display`, never exponent notation) | `0.00032` | `0.61234` | `12.5` | `15000000` |
//! | [`short`] | prose and messages: 4 significant digits, zeros trimmed | `3.2e-4` | `0.6123` | `12.5` | `1.5e7` |
//! | [`decimal`] | times as the paper writes them: [`short`] with at least one decimal | `3.2e-4` | `0.6123` | `12.5` | `1.5e7` |
//! | [`significant`] | aligned columns: 4 significant digits, zeros kept | `3.200e-4` | `0.6123` | `12.50` | `1.500e7` |
//! | [`paper`] | beside the paper's numbers, as it prints them | `3.2 × 10^-4` | `0.6123` | `12.5` | `1.5 × 10^7` |
//! | [`magnitude`] | values that may leave `f64` (the bounds) | `≈ 3.20 × 10^-4` | `0.6123` | `12.50` | `≈ 1.50 × 10^7` |

use crate::relation::{Relation, Stated};

/// The shortest decimal text that reads back as the same `f64` (`0.1`, `1e-7`, `123.45`); integers below 10^15
/// without a trailing `.0`.
pub fn exact(value: f64) -> String {
    let mut text = String::new();
    push_exact(&mut text, value);
    text
}

/// Appends [`exact`]`(value)` to `out` (for writers of long tables: no allocation per number).
pub fn push_exact(out: &mut String, value: f64) {
    use std::fmt::Write;
    if value == value.trunc() && value.abs() < 1e15 {
        write!(out, "{}", value as i64).expect("writing into a String cannot fail");
    } else {
        out.push_str(ryu::Buffer::new().format(value));
    }
}

/// [`exact`] for a finite value, and an empty cell otherwise (a table never holds `inf` or `NaN`).
pub fn exact_or_empty(value: f64) -> String {
    if value.is_finite() { exact(value) } else { String::new() }
}

/// Rust's `Display` of an `f64`: the shortest text that reads back as the same value, never in exponent notation.
pub fn display(value: f64) -> String {
    format!("{value}")
}

/// 4 significant digits, trailing zeros trimmed, scientific outside [1e-3, 1e5): `0.6123`, `3.2e-4`, `1.5e7`, `2`.
pub fn short(value: f64) -> String {
    short_with(value, 4)
}

/// [`short`] with `significant` digits (at least 1).
fn short_with(value: f64, significant: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let significant = significant.max(1);
    let size = value.abs();
    if !(1e-3..1e5).contains(&size) {
        let text = format!("{value:.*e}", significant - 1);
        match text.split_once('e') {
            Some((mantissa, exponent)) if mantissa.contains('.') => {
                format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => text,
        }
    } else {
        let digits = (significant as i32 - 1 - size.log10().floor() as i32).clamp(0, 16) as usize;
        let text = format!("{value:.digits$}");
        if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_string() } else { text }
    }
}

/// Two different values as [`short`] writes them, with as many more significant digits as it takes to tell them
/// apart (both the same number): a threshold's bracket reads `8.4856` and `8.4866`, not `8.486` twice.
pub fn apart(a: f64, b: f64) -> (String, String) {
    (4..=17)
        .map(|digits| (short_with(a, digits), short_with(b, digits)))
        .find(|(x, y)| x != y || a == b)
        .unwrap_or_else(|| (display(a), display(b)))
}

/// [`short`] with at least one decimal, as the paper writes its times: `9.0`, `1.85`, `0.63`, `1.5e7` (a number in
/// exponent form stays as [`short`] writes it).
pub fn decimal(value: f64) -> String {
    let text = short(value);
    if text.contains(['.', 'e']) || !value.is_finite() { text } else { format!("{text}.0") }
}

/// 4 significant digits with their trailing zeros, scientific outside [1e-3, 1e5): `0.6123`, `12.50`, `3.200e-4`.
pub fn significant(value: f64) -> String {
    if value == 0.0 {
        "0".to_string()
    } else if value.abs() >= 1e5 || value.abs() < 1e-3 {
        format!("{value:.3e}")
    } else {
        let digits = (3 - value.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{value:.digits$}")
    }
}

/// As the paper prints numbers: [`short`], with `e` written `× 10^` (`2.07 × 10^2` is written `207`; `7.31 × 10^164`).
pub fn paper(value: f64) -> String {
    let text = short(value);
    match text.split_once('e') {
        Some((mantissa, exponent)) => format!("{mantissa} × 10^{exponent}"),
        None => text,
    }
}

/// Numbers in the paper's style, separated by commas: `0.2438, 0.2694, 0.2598`.
pub fn paper_list(values: &[f64]) -> String {
    values.iter().map(|v| paper(*v)).collect::<Vec<_>>().join(", ")
}

/// A positive number given by its `log10` (and its value when `f64` holds it): plain with 4 significant digits
/// between 10^−3 and 10^5 (`0.04321`, `12.50`), otherwise a mantissa of 3 digits and a power of ten, approximately
/// (`≈ 2.88 × 10^411`).
pub fn magnitude(log10: f64, value: Option<f64>) -> Stated {
    match value {
        Some(value) if (-3.0..5.0).contains(&log10) => {
            let digits = (3 - log10.floor() as i32).clamp(0, 6) as usize;
            Stated { relation: Relation::Equal, digits: format!("{value:.digits$}") }
        }
        // An exponent past 2^53 has no fraction left, so no mantissa: the exponent itself in scientific notation
        // (`≈ 10^(6.57e305)`), not its hundreds of digits.
        _ if log10.abs() >= 1e15 => Stated { relation: Relation::Approximately, digits: format!("10^({log10:.2e})") },
        _ => {
            let mut exponent = log10.floor();
            let mut mantissa = 10f64.powf(log10 - exponent);
            // 9.9996 rounds to 10.00: carry into the exponent.
            if (mantissa * 100.0).round() >= 1000.0 {
                mantissa /= 10.0;
                exponent += 1.0;
            }
            Stated { relation: Relation::Approximately, digits: format!("{mantissa:.2} × 10^{exponent:.0}") }
        }
    }
}

/// A value in seconds given by its `log10`: [`short`] between 10^−30 and 10^30 (`3.2e-4`), otherwise the power of
/// ten alone, approximately (`≈ 10^411`); `0` for a zero value (`log10` = −∞).
pub fn seconds_from_log10(log10: f64) -> Stated {
    if !log10.is_finite() {
        return Stated { relation: Relation::Equal, digits: "0".into() };
    }
    let value = 10f64.powf(log10);
    if (value.is_finite() && value > 0.0) && (-30.0..30.0).contains(&log10) {
        Stated { relation: Relation::Equal, digits: short(value) }
    } else {
        Stated { relation: Relation::Approximately, digits: format!("10^{}", log10.round() as i64) }
    }
}

/// A ratio given by its `log10`: [`short`] when moderate (`1913`, `0.25`), `≈ 10^411` otherwise; never `inf` or
/// `NaN` (`unbounded`, `0`, `undefined`).
pub fn ratio(log10: f64) -> String {
    if log10.is_nan() {
        "undefined".into()
    } else if log10 == f64::INFINITY {
        "unbounded".into()
    } else if log10 == f64::NEG_INFINITY {
        "0".into()
    } else if log10.abs() < 6.0 {
        short(10f64.powf(log10))
    } else {
        format!("≈ 10^{}", log10.round())
    }
}

/// A fraction as a percentage with one decimal at most: `19.5%`, `20%`.
pub fn percent(fraction: f64) -> String {
    format!("{}%", short((1000.0 * fraction).round() / 10.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bracket whose ends agree to four digits gets as many more as it takes; equal values stay at four.
    #[test]
    fn two_values_are_written_apart() {
        assert_eq!(apart(8.485631201171874, 8.486118), ("8.4856".to_string(), "8.4861".to_string()));
        assert_eq!(apart(0.2067, 0.2073), ("0.2067".to_string(), "0.2073".to_string()));
        assert_eq!(apart(1.000001e7, 1.000002e7), ("1.000001e7".to_string(), "1.000002e7".to_string()));
        assert_eq!(apart(2.5, 2.5), ("2.5".to_string(), "2.5".to_string()));
        let (x, y) = apart(1.0, 1.0 + f64::EPSILON);
        assert_ne!(x, y, "the last bit apart");
    }

    #[test]
    fn each_style_as_its_table_says() {
        for (value, exact_text, short_text, significant_text, paper_text) in [
            (3.2e-4, "0.00032", "3.2e-4", "3.200e-4", "3.2 × 10^-4"),
            (0.61234, "0.61234", "0.6123", "0.6123", "0.6123"),
            (12.5, "12.5", "12.5", "12.50", "12.5"),
            (1.5e7, "15000000", "1.5e7", "1.500e7", "1.5 × 10^7"),
            (2.0, "2", "2", "2.000", "2"),
        ] {
            assert_eq!(exact(value), exact_text);
            assert_eq!(short(value), short_text);
            assert_eq!(significant(value), significant_text);
            assert_eq!(paper(value), paper_text);
        }
        assert_eq!(magnitude(3.2e-4f64.log10(), Some(3.2e-4)).to_string(), "≈ 3.20 × 10^-4");
        assert_eq!(magnitude(12.5f64.log10(), Some(12.5)).to_string(), "12.50");
        assert_eq!(display(1.5e7), "15000000");
        assert_eq!(
            (decimal(9.0), decimal(1.85), decimal(0.63), decimal(1.5e7)),
            ("9.0".into(), "1.85".into(), "0.63".into(), "1.5e7".into())
        );
        assert_eq!(exact_or_empty(f64::NAN), "");
    }

    #[test]
    fn exact_reads_back() {
        for v in [0.1, 1e-7, -3.25, 2.0, 0.0, 1.0e300, 123456.789, 5e-324] {
            assert_eq!(exact(v).parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn magnitudes_carry_and_leave_f64() {
        let huge = magnitude(411.0 + 2.88f64.log10(), None);
        assert_eq!(huge.to_string(), "≈ 2.88 × 10^411");
        assert_eq!(magnitude(411.99999, None).to_string(), "≈ 1.00 × 10^412");
        assert_eq!(seconds_from_log10(411.2).alone(" s"), "≈ 10^411 s");
        assert_eq!(seconds_from_log10(3.2e-4f64.log10()).equation("t_d*", " s"), "t_d* = 3.2e-4 s");
        assert_eq!(seconds_from_log10(-300.0).alone(" s"), "≈ 10^-300 s");
        assert_eq!(seconds_from_log10(f64::NEG_INFINITY).alone(" s"), "0 s");
    }

    #[test]
    fn ratios_and_percentages_are_words_where_numbers_fail() {
        assert_eq!(ratio(3.0), "1000");
        assert_eq!(ratio(410.6), "≈ 10^411");
        assert_eq!(ratio(f64::INFINITY), "unbounded");
        assert_eq!(ratio(f64::NEG_INFINITY), "0");
        assert_eq!(ratio(f64::NAN), "undefined");
        assert_eq!(percent(0.19512), "19.5%");
        assert_eq!(percent(0.2), "20%");
    }
}
