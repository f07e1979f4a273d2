//! Per-subsystem listings in text reports (`resilient check`, `resilient bounds`, the table after `resilient
//! simulate`): every row for a network of up to [`LONGEST_WHOLE`] subsystems; for a larger one, each listing of more
//! than that many rows shows the first [`HEAD`] and the last [`TAIL`] and one line that says which were left out, so
//! that a ring of 10⁵ pendulums reads as a page, not as 10⁵ lines. [`Listing::All`] prints every row.

use std::fmt::Write as _;
use std::ops::Range;

/// A listing of more than this many items is shortened (unless [`Listing::All`]), and a network of more than this
/// many subsystems has its listings shortened ([`Listing::for_network`]).
pub const LONGEST_WHOLE: usize = 12;
/// The items a shortened listing shows first.
pub const HEAD: usize = 8;
/// The items a shortened listing shows last.
pub const TAIL: usize = 2;

/// How much of a per-subsystem listing a text report prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Listing {
    /// Every item of a listing of up to [`LONGEST_WHOLE`] items; of a longer one, the first [`HEAD`] and the last
    /// [`TAIL`].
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
    /// [`Listing::All`] when `all` (a command's `--all`), else [`Listing::Shortened`].
    pub fn all_when(all: bool) -> Listing {
        if all { Listing::All } else { Listing::Shortened }
    }

    /// The listing for a network of `subsystems`: everything for a network of up to [`LONGEST_WHOLE`] subsystems,
    /// whatever a listing's length (several warnings or findings per subsystem, say); for a larger one, `self`.
    pub fn for_network(self, subsystems: usize) -> Listing {
        if subsystems <= LONGEST_WHOLE { Listing::All } else { self }
    }

    /// Whether a listing of `count` items leaves some out.
    pub fn shortens(self, count: usize) -> bool {
        self == Listing::Shortened && count > LONGEST_WHOLE
    }

    /// The rows of a listing of `count` items, in order.
    pub fn entries(self, count: usize) -> Vec<Entry> {
        if !self.shortens(count) {
            return (0..count).map(Entry::Item).collect();
        }
        let mut entries: Vec<Entry> = (0..HEAD).map(Entry::Item).collect();
        entries.push(Entry::Omitted(HEAD..count - TAIL));
        entries.extend((count - TAIL..count).map(Entry::Item));
        entries
    }

    /// Writes the rows of a listing of `count` subsystems into `out`: `row(out, i)` for each subsystem listed (it
    /// writes its own lines), and for those left out the line `{indent}… 990 subsystems left out (9–998)`.
    pub fn write_rows(self, out: &mut String, count: usize, indent: &str, mut row: impl FnMut(&mut String, usize)) {
        for entry in self.entries(count) {
            match entry {
                Entry::Item(i) => row(out, i),
                Entry::Omitted(range) => {
                    writeln!(out, "{indent}{}", omitted(&range, "subsystems")).expect("writing to a String");
                }
            }
        }
    }

    /// Items on one line, joined by `separator`; a shortened one reads `1, 2, 3, 4, 5, 6, 7, 8, …, 99, 100 (100
    /// channels)`, with `…` in the place of those left out and `many` the items' noun.
    pub fn line(self, items: &[String], separator: &str, many: &str) -> String {
        match self.joined(items, separator) {
            (line, true) => format!("{line} ({} {many})", items.len()),
            (line, false) => line,
        }
    }

    /// Numbers on one line, each as `format` writes it, joined by `, `; a shortened one also gives their range:
    /// `2, 1.5, 1.5, 2, 2, 1.5, 1.5, 2, …, 1.5, 2 (1000 values in [1.5, 2])` (the range of the finite ones, when
    /// there are any).
    pub fn numbers(self, values: &[f64], format: impl Fn(f64) -> String) -> String {
        let items: Vec<String> = values.iter().map(|&v| format(v)).collect();
        match self.joined(&items, ", ") {
            (line, true) => {
                let finite = values.iter().copied().filter(|v| v.is_finite());
                let (low, high) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
                if low <= high {
                    format!("{line} ({} values in [{}, {}])", items.len(), format(low), format(high))
                } else {
                    format!("{line} ({} values)", items.len())
                }
            }
            (line, false) => line,
        }
    }

    /// The items joined by `separator`, with `…` in the place of those left out (no count: the caller says it).
    pub fn items(self, items: &[String], separator: &str) -> String {
        self.joined(items, separator).0
    }

    /// The items joined by `separator`, `…` for those left out, and whether any were.
    fn joined(self, items: &[String], separator: &str) -> (String, bool) {
        let parts: Vec<&str> = self
            .entries(items.len())
            .into_iter()
            .map(|entry| match entry {
                Entry::Item(i) => items[i].as_str(),
                Entry::Omitted(_) => "…",
            })
            .collect();
        (parts.join(separator), self.shortens(items.len()))
    }
}

/// The row that stands for left-out items: `… 990 subsystems left out (9–998)` (`indices` 0-based, printed
/// 1-based).
pub fn omitted(indices: &Range<usize>, many: &str) -> String {
    format!("{} ({}–{})", left_out(indices.len(), many), indices.start + 1, indices.end)
}

/// The row that stands for `count` left-out items without their numbers (items that name their own subsystem, or
/// are not one per subsystem): `… 990 subsystems left out`.
pub fn left_out(count: usize, many: &str) -> String {
    format!("… {count} {many} left out")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_listing_is_whole_and_a_long_one_keeps_its_ends() {
        let whole = |count: usize| (0..count).map(Entry::Item).collect::<Vec<_>>();
        assert_eq!(Listing::Shortened.entries(LONGEST_WHOLE), whole(LONGEST_WHOLE));
        assert_eq!(Listing::Shortened.entries(1), whole(1));
        assert!(Listing::Shortened.entries(0).is_empty());
        let thirteen = Listing::Shortened.entries(13);
        assert_eq!(thirteen.len(), HEAD + 1 + TAIL);
        assert_eq!(thirteen[..HEAD], whole(HEAD)[..]);
        assert_eq!(thirteen[HEAD..], [Entry::Omitted(8..11), Entry::Item(11), Entry::Item(12)]);
        let long = Listing::Shortened.entries(1000);
        assert_eq!(long[HEAD..], [Entry::Omitted(HEAD..998), Entry::Item(998), Entry::Item(999)]);
        assert_eq!(Listing::All.entries(1000), whole(1000));
        assert!(Listing::Shortened.shortens(13) && !Listing::Shortened.shortens(12) && !Listing::All.shortens(13));
        assert_eq!(omitted(&(HEAD..998), "subsystems"), "… 990 subsystems left out (9–998)");
        assert_eq!(omitted(&(8..11), "subsystems"), "… 3 subsystems left out (9–11)");
        assert_eq!(left_out(990, "subsystems"), "… 990 subsystems left out");
        assert_eq!((Listing::all_when(true), Listing::all_when(false)), (Listing::All, Listing::Shortened));
    }

    #[test]
    fn a_small_network_lists_everything_however_long_a_listing() {
        assert_eq!(Listing::Shortened.for_network(LONGEST_WHOLE).entries(40).len(), 40);
        assert_eq!(Listing::Shortened.for_network(LONGEST_WHOLE + 1).entries(40).len(), HEAD + 1 + TAIL);
        assert_eq!(Listing::All.for_network(1000), Listing::All);
    }

    #[test]
    fn rows_are_written_with_one_line_for_those_left_out() {
        let mut out = String::new();
        Listing::Shortened.write_rows(&mut out, 13, "  ", |out, i| out.push_str(&format!("row {}\n", i + 1)));
        let expected: Vec<String> = (1..=8)
            .map(|i| format!("row {i}"))
            .chain(["  … 3 subsystems left out (9–11)".to_string(), "row 12".into(), "row 13".into()])
            .collect();
        assert_eq!(out.lines().collect::<Vec<_>>(), expected);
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
        assert_eq!(
            Listing::Shortened.numbers(&[f64::NAN; 13], text),
            "NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, …, NaN, NaN (13 values)"
        );
        let items: Vec<String> = (0..13).map(|k| format!("({k})")).collect();
        assert_eq!(
            Listing::Shortened.line(&items, ", ", "pairs"),
            "(0), (1), (2), (3), (4), (5), (6), (7), …, (11), (12) (13 pairs)"
        );
        assert_eq!(Listing::Shortened.line(&items[..3], " ", "pairs"), "(0) (1) (2)");
    }
}
