//! Per-subsystem listings in text reports (`resilient check`, `resilient bounds`): every row for a small network;
//! for a large one the first [`HEAD`] and the last [`TAIL`] rows and one line that says which were left out, so
//! that a ring of 10⁵ pendulums reads as a page, not as 10⁵ lines. [`Listing::All`] prints every row.

use std::ops::Range;

/// A listing of more than this many items is shortened (unless [`Listing::All`]).
pub const FULL: usize = 12;
/// The items a shortened listing shows first.
pub const HEAD: usize = 8;
/// The items a shortened listing shows last.
pub const TAIL: usize = 2;

/// How much of a per-subsystem listing a text report prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Listing {
    /// Every item of a listing of up to [`FULL`] items; of a longer one, the first [`HEAD`] and the last [`TAIL`].
    #[default]
    Shortened,
    /// Every item.
    All,
}

/// One row of a listing: the item at an index, or the items left out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Entry {
    /// The item at this 0-based index.
    Item(usize),
    /// The items at these 0-based indices, left out.
    Omitted(Range<usize>),
}

impl Listing {
    /// The rows of a listing of `count` items, in order.
    pub fn entries(self, count: usize) -> Vec<Entry> {
        if self == Listing::All || count <= FULL {
            return (0..count).map(Entry::Item).collect();
        }
        let mut entries: Vec<Entry> = (0..HEAD).map(Entry::Item).collect();
        entries.push(Entry::Omitted(HEAD..count - TAIL));
        entries.extend((count - TAIL..count).map(Entry::Item));
        entries
    }

    /// Items on one line, separated by commas; a shortened one reads `a, b, …, y, z (1000 channels)` with `many`
    /// the items' noun.
    pub fn line(self, items: &[String], many: &str) -> String {
        match self.joined(items) {
            (line, true) => format!("{line} ({} {many})", items.len()),
            (line, false) => line,
        }
    }

    /// Numbers on one line, each as `format` writes it; a shortened one also gives their range:
    /// `2, 1.5, …, 1.5, 2 (1000 values in [1.5, 2])`.
    pub fn numbers(self, values: &[f64], format: impl Fn(f64) -> String) -> String {
        let items: Vec<String> = values.iter().map(|&v| format(v)).collect();
        match self.joined(&items) {
            (line, true) => {
                let low = values.iter().copied().fold(f64::INFINITY, f64::min);
                let high = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                format!("{line} ({} values in [{}, {}])", items.len(), format(low), format(high))
            }
            (line, false) => line,
        }
    }

    /// The items joined by commas, `…` for those left out, and whether any were.
    fn joined(self, items: &[String]) -> (String, bool) {
        let entries = self.entries(items.len());
        let shortened = entries.iter().any(|entry| matches!(entry, Entry::Omitted(_)));
        let parts: Vec<&str> = entries
            .into_iter()
            .map(|entry| match entry {
                Entry::Item(i) => items[i].as_str(),
                Entry::Omitted(_) => "…",
            })
            .collect();
        (parts.join(", "), shortened)
    }
}

/// The row that stands for left-out items: `… 990 subsystems left out (9–998)` (`indices` 0-based, printed
/// 1-based).
pub fn omitted(indices: &Range<usize>, many: &str) -> String {
    format!("{} ({}–{})", left_out(indices.len(), many), indices.start + 1, indices.end)
}

/// The row that stands for `count` left-out items without their numbers: `… 990 more left out`.
pub fn left_out(count: usize, many: &str) -> String {
    format!("… {count} {many} left out")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_listing_is_whole_and_a_long_one_keeps_its_ends() {
        assert_eq!(Listing::Shortened.entries(FULL), (0..FULL).map(Entry::Item).collect::<Vec<_>>());
        let long = Listing::Shortened.entries(1000);
        assert_eq!(long.len(), HEAD + 1 + TAIL);
        assert_eq!(long[HEAD], Entry::Omitted(HEAD..998));
        assert_eq!(long[HEAD + 1], Entry::Item(998));
        assert_eq!(long.last(), Some(&Entry::Item(999)));
        assert_eq!(Listing::All.entries(1000).len(), 1000);
        assert_eq!(omitted(&(HEAD..998), "subsystems"), "… 990 subsystems left out (9–998)");
        assert_eq!(left_out(990, "more"), "… 990 more left out");
    }

    #[test]
    fn a_long_line_says_how_many_and_their_range() {
        let values: Vec<f64> = (0..20).map(|k| k as f64).collect();
        let text = |v: f64| v.to_string();
        assert_eq!(Listing::Shortened.numbers(&values[..3], text), "0, 1, 2");
        assert_eq!(
            Listing::Shortened.numbers(&values, text),
            "0, 1, 2, 3, 4, 5, 6, 7, …, 18, 19 (20 values in [0, 19])"
        );
        assert_eq!(Listing::All.numbers(&values, text).matches(", ").count(), 19);
        let items: Vec<String> = (0..13).map(|k| format!("({k})")).collect();
        assert_eq!(
            Listing::Shortened.line(&items, "pairs"),
            "(0), (1), (2), (3), (4), (5), (6), (7), …, (11), (12) (13 pairs)"
        );
    }
}
