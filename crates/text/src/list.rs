//! Counts and numbered items in words, in the singular when there is one: `1 shard`, `2 shards`, `window 1`,
//! `windows 1–3`, small counts as words (`six`, `both windows`), numbers as a reader writes them: `1–3`, `1, 3`,
//! and words in a sentence: `a, b and c`.

/// `n` and the noun, singular for 1: `count(1, "run", "runs")` is `1 run`.
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// A count in words, as prose writes small numbers: `one` … `twelve`, digits from 13 on (`six`, `20`).
pub fn cardinal(n: usize) -> String {
    const WORDS: [&str; 13] =
        ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve"];
    WORDS.get(n).map_or_else(|| n.to_string(), |w| w.to_string())
}

/// All `n` of a plural noun in words: `both windows` for two, `all six windows`, `the window` for one.
pub fn all_of(n: usize, one: &str, many: &str) -> String {
    match n {
        1 => format!("the {one}"),
        2 => format!("both {many}"),
        _ => format!("all {} {many}", cardinal(n)),
    }
}

/// Numbered items `1..=last`: `window 1` for one, `windows 1–3` for more (`last` ≥ 1).
pub fn numbered(last: usize, one: &str, many: &str) -> String {
    if last == 1 { format!("{one} 1") } else { format!("{many} 1–{last}") }
}

/// Numbers as a reader writes them: `1–3` for three or more consecutive ones, `1, 3, 4` otherwise, `none` for none.
pub fn list(numbers: &[usize]) -> String {
    let consecutive = numbers.windows(2).all(|p| p[1] == p[0] + 1);
    match numbers {
        [] => "none".into(),
        [one] => one.to_string(),
        [first, .., last] if consecutive && numbers.len() > 2 => format!("{first}–{last}"),
        _ => numbers.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", "),
    }
}

/// Numbered items in words: `window 3`, `windows 2, 5`, `windows 2–6` (`numbers` 1-based, increasing).
pub fn items(numbers: &[usize], one: &str, many: &str) -> String {
    format!("{} {}", if numbers.len() == 1 { one } else { many }, list(numbers))
}

/// Words as a sentence lists them: `a`, `a or b`, `a, b or c` with `conjunction` `or`; empty for none.
pub fn words(words: &[&str], conjunction: &str) -> String {
    match words {
        [] => String::new(),
        [one] => one.to_string(),
        [first @ .., last] => format!("{} {conjunction} {last}", first.join(", ")),
    }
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
        assert_eq!(list(&[1, 2, 3]), "1–3");
        assert_eq!(list(&[1, 3]), "1, 3");
        assert_eq!(list(&[2, 3]), "2, 3");
        assert_eq!(list(&[]), "none");
        assert_eq!(items(&[3], "window", "windows"), "window 3");
        assert_eq!(items(&[2, 3, 4, 5, 6], "window", "windows"), "windows 2–6");
        assert_eq!(items(&[2, 5], "window", "windows"), "windows 2, 5");
        assert_eq!(cardinal(6), "six");
        assert_eq!(cardinal(13), "13");
        assert_eq!(all_of(6, "window", "windows"), "all six windows");
        assert_eq!(all_of(2, "window", "windows"), "both windows");
        assert_eq!(all_of(1, "window", "windows"), "the window");
        assert_eq!(words(&[], "or"), "");
        assert_eq!(words(&["gain"], "or"), "gain");
        assert_eq!(words(&["rate", "gain"], "and"), "rate and gain");
        assert_eq!(words(&["offset", "rate", "gain"], "or"), "offset, rate or gain");
    }
}
