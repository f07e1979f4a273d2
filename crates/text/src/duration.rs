//! Elapsed times and memory sizes as people read them.

/// An elapsed time: `40 ms`, `45.0 s`, `3 min 20 s`, `2.5 h`.
pub fn elapsed(seconds: f64) -> String {
    if seconds < 1.0 {
        format!("{:.0} ms", 1e3 * seconds)
    } else if seconds < 90.0 {
        format!("{seconds:.1} s")
    } else if seconds < 5400.0 {
        format!("{} min {} s", (seconds / 60.0).floor(), (seconds % 60.0).round())
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}

/// A byte count in decimal units: `1.5 GB`, `640.0 kB`, `12 B`.
pub fn bytes(bytes: f64) -> String {
    const UNITS: [(&str, f64); 5] = [("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3), ("B", 1.0)];
    let (unit, size) = UNITS.iter().find(|(_, size)| bytes >= *size).copied().unwrap_or(("B", 1.0));
    if size == 1.0 { format!("{bytes:.0} {unit}") } else { format!("{:.1} {unit}", bytes / size) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_and_sizes() {
        assert_eq!(elapsed(0.04), "40 ms");
        assert_eq!(elapsed(45.0), "45.0 s");
        assert_eq!(elapsed(200.0), "3 min 20 s");
        assert_eq!(elapsed(9000.0), "2.5 h");
        assert_eq!(bytes(1.5e9), "1.5 GB");
        assert_eq!(bytes(12.0), "12 B");
    }
}
