//! Parsers of flag values (`--record`, `--box`, `--max-memory`). Each returns a message naming the flag and the
//! bad part on bad input, never panics, and allocates in proportion to its input or to the network it is checked
//! against.

use resilient_bounds::StateBox;

/// `--record`: `all` → every subsystem (`None`); `1,3,4` → those (0-based, in the order given), each between 1 and
/// `count`.
pub fn parse_record(text: &str, count: usize) -> Result<Option<Vec<usize>>, String> {
    if text.trim() == "all" {
        return Ok(None);
    }
    let mut list = Vec::new();
    for part in text.split(',') {
        let number: usize = part
            .trim()
            .parse()
            .map_err(|_| format!("--record: `{part}` is not a subsystem number (give all or e.g. 1,2,5)"))?;
        if number == 0 || number > count {
            return Err(format!("--record: subsystem {number} does not exist (1–{count})"));
        }
        if list.contains(&(number - 1)) {
            return Err(format!("--record: subsystem {number} is listed twice"));
        }
        list.push(number - 1);
    }
    Ok(Some(list))
}

/// `--box`: `H` (every coordinate in [−H, H]), `LO:HI,LO:HI` (one range per state coordinate x_ik, the same for
/// every subsystem) or `LO:HI,…;LO:HI,…` (one group per subsystem), for subsystems of these `orders`.
pub fn parse_box(spec: &str, orders: &[usize]) -> Result<Vec<StateBox>, String> {
    let m = orders.len();
    let bad = |message: String| format!("--box `{spec}`: {message}");
    // The box's own message, without the analysis' name for the field (the flag names it here).
    let reason = |error: resilient_bounds::BoundsError| match error {
        resilient_bounds::BoundsError::Input { message, .. } => message,
        other => other.to_string(),
    };
    let spec = spec.trim();
    if !spec.contains(':') {
        let half_width: f64 = spec
            .parse()
            .map_err(|_| bad("expected a half-width H, LO:HI ranges, or groups separated by `;`".into()))?;
        return orders
            .iter()
            .map(|&order| StateBox::symmetric(order, half_width).map_err(|e| bad(reason(e))))
            .collect();
    }
    let ranges = |group: &str| -> Result<Vec<(f64, f64)>, String> {
        group
            .split(',')
            .map(|range| {
                let (low, high) =
                    range.split_once(':').ok_or_else(|| bad(format!("`{range}` is not a range LO:HI")))?;
                let number = |text: &str| {
                    text.trim().parse::<f64>().map_err(|_| bad(format!("`{text}` in `{range}` is not a number")))
                };
                Ok((number(low)?, number(high)?))
            })
            .collect()
    };
    let make = |i: usize, ranges: &[(f64, f64)]| {
        StateBox::new(ranges.iter().map(|r| r.0).collect(), ranges.iter().map(|r| r.1).collect())
            .map_err(|e| bad(format!("subsystem {}: {}", i + 1, reason(e))))
    };
    if spec.contains(';') {
        let groups: Vec<&str> = spec.split(';').collect();
        if groups.len() != m {
            return Err(bad(format!("{} groups for {m} subsystems", groups.len())));
        }
        groups
            .iter()
            .enumerate()
            .map(|(i, group)| {
                let ranges = ranges(group)?;
                if ranges.len() != orders[i] {
                    return Err(bad(format!(
                        "subsystem {} has order {} but its group has {} ranges",
                        i + 1,
                        orders[i],
                        ranges.len()
                    )));
                }
                make(i, &ranges)
            })
            .collect()
    } else {
        let ranges = ranges(spec)?;
        let n_m = orders.iter().copied().max().unwrap_or(0);
        if ranges.len() != n_m {
            return Err(bad(format!("{} ranges; give one per state coordinate ({n_m})", ranges.len())));
        }
        orders.iter().enumerate().map(|(i, &order)| make(i, &ranges[..order])).collect()
    }
}

/// `--max-memory`: a byte count, `4G`, `512M`, `64k` (decimal: k = 10³, M = 10⁶, G = 10⁹, T = 10¹²; `GiB`, `MiB`,
/// `KiB` are binary), at least 1 kB.
pub fn parse_bytes(flag: &str, text: &str) -> Result<u64, String> {
    let bad = || format!("{flag}: `{text}` is not a size; give bytes or e.g. 512M, 4G, 8GiB");
    let trimmed = text.trim();
    let split = trimmed.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(trimmed.len());
    let (number, unit) = trimmed.split_at(split);
    let value: f64 = number.parse().map_err(|_| bad())?;
    let scale = match unit.trim().trim_end_matches(['B', 'b']) {
        "" => 1.0,
        "k" | "K" => 1e3,
        "M" | "m" => 1e6,
        "G" | "g" => 1e9,
        "T" | "t" => 1e12,
        "Ki" => 1024.0,
        "Mi" => 1024.0 * 1024.0,
        "Gi" => 1024.0 * 1024.0 * 1024.0,
        "Ti" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => return Err(bad()),
    };
    let bytes = value * scale;
    if !bytes.is_finite() || bytes > u64::MAX as f64 {
        return Err(bad());
    }
    if bytes < resilient_simulation::Overrides::SMALLEST_MEMORY_LIMIT as f64 {
        return Err(format!("{flag}: {text} is below the smallest limit of 1 kB"));
    }
    Ok(bytes as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_lists() {
        assert_eq!(parse_record("all", 4), Ok(None));
        assert_eq!(parse_record("1, 3", 4), Ok(Some(vec![0, 2])));
        assert!(parse_record("0", 4).unwrap_err().contains("subsystem 0 does not exist"));
        assert!(parse_record("5", 4).unwrap_err().contains("(1–4)"));
        assert!(parse_record("1,1", 4).unwrap_err().contains("listed twice"));
        assert!(parse_record("", 4).unwrap_err().contains("is not a subsystem number"));
        assert!(parse_record("1,,2", 4).unwrap_err().contains("``"));
    }

    #[test]
    fn boxes() {
        let boxes = parse_box("2", &[2, 1]).unwrap();
        assert_eq!(boxes[0].lower(), &[-2.0, -2.0]);
        assert_eq!(boxes[1].upper(), &[2.0]);
        let boxes = parse_box("-1:1,-3:3", &[2, 1]).unwrap();
        assert_eq!(boxes[1].lower(), &[-1.0]);
        assert!(parse_box("-1:1;-2:2", &[1, 2]).unwrap_err().contains("has order 2 but its group has 1 ranges"));
        assert!(parse_box("1:x", &[1]).unwrap_err().contains("`x` in `1:x` is not a number"));
        assert!(parse_box("nan", &[1]).is_err());
        assert!(parse_box("2:1", &[1]).is_err());
    }

    #[test]
    fn sizes() {
        assert_eq!(parse_bytes("--max-memory", "4G"), Ok(4_000_000_000));
        assert_eq!(parse_bytes("--max-memory", "8GiB"), Ok(8 << 30));
        assert_eq!(parse_bytes("--max-memory", "1500"), Ok(1500));
        assert_eq!(parse_bytes("--max-memory", "0.5MB"), Ok(500_000));
        assert!(parse_bytes("--max-memory", "12").unwrap_err().contains("below the smallest limit"));
        assert!(parse_bytes("--max-memory", "4X").unwrap_err().contains("is not a size"));
        assert!(parse_bytes("--max-memory", "1e400").is_err());
        assert!(parse_bytes("--max-memory", "").is_err());
        assert!(parse_bytes("--max-memory", "99999999999999999999T").is_err());
    }
}
