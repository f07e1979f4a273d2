//! The trajectory as a CSV table.

use resilient_simulation::Trajectory;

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
    let mut line = String::with_capacity(24 * trajectory.columns().len());
    for row in trajectory.rows() {
        line.clear();
        for (k, value) in row.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            resilient_text::number::push_exact(&mut line, *value);
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectories_as_csv() {
        let mut t = Trajectory::with_capacity(vec!["t".into(), "x1_1".into()], 2);
        t.push_row(&[0.0, 3.0]);
        t.push_row(&[0.01, 2.5]);
        assert_eq!(String::from_utf8(trajectory_csv(&t)).unwrap(), "t,x1_1\n0,3\n0.01,2.5\n");
    }
}
