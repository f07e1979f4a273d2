//! Counts and ranges in words, in the singular when there is one: `1 shard`, `2 shards`, `window 1`, `windows 1–3`.

/// `n` and the noun, singular for 1: `count(1, "run", "runs")` is `1 run`.
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Numbered items `1..=last`: `window 1` for one, `windows 1–3` for more (`last` ≥ 1).
pub fn numbered(last: usize, one: &str, many: &str) -> String {
    if last == 1 { format!("{one} 1") } else { format!("{many} 1–{last}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_is_singular() {
        assert_eq!(count(1, "shard", "shards"), "1 shard");
        assert_eq!(count(0, "shard", "shards"), "0 shards");
        assert_eq!(count(3, "run", "runs"), "3 runs");
        assert_eq!(numbered(1, "window", "windows"), "window 1");
        assert_eq!(numbered(4, "window", "windows"), "windows 1–4");
    }
}
