//! Numbers and tables as text.

use resilient_simulation::Trajectory;

/// The shortest decimal text that reads back as the same `f64` (`0.1`, `1e-7`, `123.45`).
pub fn format_number(value: f64) -> String {
    if value == value.trunc() && value.abs() < 1e15 {
        // Integers without a trailing ".0".
        return format!("{}", value as i64);
    }
    let mut buffer = ryu::Buffer::new();
    buffer.format(value).to_string()
}

/// The trajectory as CSV: a header row of column names, then one row per sample.
pub fn trajectory_csv(trajectory: &Trajectory) -> Vec<u8> {
    let mut out = String::with_capacity(16 * trajectory.columns().len() * (trajectory.len() + 1));
    out.push_str(&trajectory.columns().join(","));
    out.push('\n');
    let mut buffer = ryu::Buffer::new();
    for row in trajectory.rows() {
        for (k, value) in row.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            if *value == value.trunc() && value.abs() < 1e15 {
                out.push_str(itoa(*value as i64).as_str());
            } else {
                out.push_str(buffer.format(*value));
            }
        }
        out.push('\n');
    }
    out.into_bytes()
}

fn itoa(value: i64) -> String {
    value.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for v in [0.1, 1e-7, -3.25, 2.0, 0.0, 1.0e300, 123456.789] {
            assert_eq!(format_number(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(format_number(2.0), "2");
        let mut t = Trajectory::with_capacity(vec!["t".into(), "x1_1".into()], 2);
        t.push_row(&[0.0, 3.0]);
        t.push_row(&[0.01, 2.5]);
        assert_eq!(String::from_utf8(trajectory_csv(&t)).unwrap(), "t,x1_1\n0,3\n0.01,2.5\n");
    }
}
