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
    let mut out = Vec::with_capacity(16 * trajectory.columns().len() * (trajectory.len() + 1));
    write_trajectory_csv(trajectory, &mut out).expect("writing into memory cannot fail");
    out
}

/// Streams the trajectory as CSV (the text of [`trajectory_csv`]) into `out`, row by row.
pub fn write_trajectory_csv(trajectory: &Trajectory, out: &mut dyn std::io::Write) -> std::io::Result<()> {
    out.write_all(trajectory.columns().join(",").as_bytes())?;
    out.write_all(b"\n")?;
    let mut buffer = ryu::Buffer::new();
    let mut line = String::with_capacity(24 * trajectory.columns().len());
    for row in trajectory.rows() {
        line.clear();
        for (k, value) in row.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            if *value == value.trunc() && value.abs() < 1e15 {
                line.push_str(itoa(*value as i64).as_str());
            } else {
                line.push_str(buffer.format(*value));
            }
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    Ok(())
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
