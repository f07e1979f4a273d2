//! "Did you mean": the closest candidate by edit distance.

/// The candidate closest to `word`: the same word in other letter case; else the only candidate that starts with
/// `word` (of 3 letters or more: `paper:bounded` for `paper:bounded-duration`); else the closest by edit distance,
/// if it is close enough to be a plausible typo (at most a third of the candidate's length, at least 1 and at most 3
/// edits, and fewer edits than the longer word has characters); ties go to the earlier candidate.
pub fn closest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let lower = word.to_lowercase();
    if let Some(same) = candidates.iter().find(|c| c.to_lowercase() == lower && **c != word) {
        return Some(same);
    }
    let mut prefixed = candidates.iter().filter(|c| c.starts_with(word) && **c != word);
    if word.chars().count() >= 3
        && let (Some(only), None) = (prefixed.next(), prefixed.next())
    {
        return Some(only);
    }
    candidates
        .iter()
        .filter(|c| **c != word)
        .map(|c| (edit_distance(word, c), *c))
        // Within a third of the length (1 to 3 edits), and not a complete rewrite (`x` is no typo of `t`).
        .filter(|(d, c)| *d <= (c.chars().count() / 3).clamp(1, 3) && *d < c.chars().count().max(word.chars().count()))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Edit distance in characters, counting an insertion, a deletion, a substitution or a swap of two neighbouring
/// characters as one edit (optimal string alignment).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let width = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * width];
    for i in 0..=a.len() {
        d[i * width] = i;
    }
    for j in 0..=b.len() {
        d[j] = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best =
                (d[(i - 1) * width + j] + 1).min(d[i * width + j - 1] + 1).min(d[(i - 1) * width + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[(i - 2) * width + j - 2] + 1);
            }
            d[i * width + j] = best;
        }
    }
    d[a.len() * width + b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_find_their_word() {
        assert_eq!(edit_distance("gian", "gain"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(closest("gian", &["name", "gain", "order"]), Some("gain"));
        assert_eq!(closest("widht", &["count", "width"]), Some("width"));
        assert_eq!(closest("Order", &["name", "order"]), Some("order"));
        assert_eq!(closest("initial_stat", &["initial_state", "initial_weights"]), Some("initial_state"));
        assert_eq!(closest("zzz", &["name", "gain"]), None);
        assert_eq!(closest("x", &["t"]), None, "a one-letter name is not a typo of another one-letter name");
        assert_eq!(closest("aa", &["a", "b"]), Some("a"));
        assert_eq!(
            closest("paper:bounded", &["paper:baseline", "paper:bounded-duration"]),
            Some("paper:bounded-duration")
        );
        assert_eq!(closest("initial", &["initial_state", "initial_weights"]), None, "a prefix of two is no answer");
    }
}
