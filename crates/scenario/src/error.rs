//! Errors of scenario files: file, line and column, the field, what is wrong, and a source excerpt.

use std::fmt;
use std::ops::Range;

use resilient_anomaly::registry::{self, WINDOW_KEYS};

use crate::raw::UNKNOWN_ANOMALY_KEY;
use crate::suggest::closest;

/// A 1-based line and column (in characters) of a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: u32,
    /// Column in characters, from 1.
    pub column: u32,
}

/// Why a scenario file was rejected: one message naming the file, the position, the field and the problem.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioFileError {
    /// The file as it was named.
    pub file: String,
    /// Where in the file (none for errors about the whole file, e.g. it cannot be read).
    pub location: Option<Location>,
    /// The table and field, e.g. ``[[subsystem]] 2 (`pendulum2`), `nominal` ``.
    pub context: Option<String>,
    /// What is wrong.
    pub message: String,
    /// A hint: the closest valid name, the keys allowed here, ….
    pub help: Option<String>,
    excerpt: Option<Box<Excerpt>>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Excerpt {
    line: u32,
    text: String,
    column: u32,
    width: usize,
}

impl std::error::Error for ScenarioFileError {}

impl fmt::Display for ScenarioFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(location) = self.location {
            write!(f, ":{}:{}", location.line, location.column)?;
        }
        write!(f, ": ")?;
        if let Some(context) = &self.context {
            write!(f, "{context}: ")?;
        }
        write!(f, "{}", self.message)?;
        if let Some(excerpt) = &self.excerpt {
            let number = excerpt.line.to_string();
            let pad = " ".repeat(number.len());
            write!(
                f,
                "\n{pad} |\n{number} | {}\n{pad} | {}{}",
                excerpt.text,
                " ".repeat(excerpt.column as usize - 1),
                "^".repeat(excerpt.width.max(1))
            )?;
        }
        if let Some(help) = &self.help {
            write!(f, "\n  = help: {help}")?;
        }
        Ok(())
    }
}

impl ScenarioFileError {
    /// An error about the whole file (no position).
    pub fn whole_file(file: &str, message: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            location: None,
            context: None,
            message: message.into(),
            help: None,
            excerpt: None,
        }
    }

    /// Adds a hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

/// The text of a scenario file, for locating errors.
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    /// The file name.
    pub file: &'a str,
    /// Its contents.
    pub text: &'a str,
}

impl Source<'_> {
    /// The line and column of byte `offset`.
    pub fn location(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = self.text[line_start..offset].chars().count() + 1;
        Location { line: u32::try_from(line).unwrap_or(u32::MAX), column: u32::try_from(column).unwrap_or(u32::MAX) }
    }

    /// An error at byte range `span`, in `context`.
    pub fn error(&self, span: Range<usize>, context: Option<String>, message: impl Into<String>) -> ScenarioFileError {
        let location = self.location(span.start);
        let line_start = self.text[..span.start.min(self.text.len())].rfind('\n').map_or(0, |i| i + 1);
        let line_end = self.text[line_start..].find('\n').map_or(self.text.len(), |i| line_start + i);
        let text = self.text[line_start..line_end].trim_end_matches('\r').to_string();
        let end = span.end.clamp(span.start, line_end);
        let width = self.text.get(span.start.min(line_end)..end).map_or(1, |s| s.chars().count());
        ScenarioFileError {
            file: self.file.to_string(),
            location: Some(location),
            context,
            message: message.into(),
            help: None,
            excerpt: Some(Box::new(Excerpt { line: location.line, text, column: location.column, width })),
        }
    }

    /// The byte range in the file of bytes `inner` of the string value whose TOML token spans `token`, when the
    /// token is a string without escapes (its raw text is the value); otherwise `None`.
    pub fn string_range(&self, token: Range<usize>, value: &str, inner: Range<usize>) -> Option<Range<usize>> {
        let raw = self.text.get(token.clone())?;
        for quote in ["\"\"\"", "'''", "\"", "'"] {
            if raw.len() >= 2 * quote.len() && raw.starts_with(quote) && raw.ends_with(quote) {
                let mut body = &raw[quote.len()..raw.len() - quote.len()];
                let mut start = token.start + quote.len();
                if quote.len() == 3 {
                    for newline in ["\r\n", "\n"] {
                        if let Some(rest) = body.strip_prefix(newline) {
                            body = rest;
                            start += newline.len();
                            break;
                        }
                    }
                }
                return (body == value).then(|| start + inner.start..start + inner.end);
            }
        }
        None
    }

    /// The table a byte offset falls in, from the headers above it: `[[subsystem]] 2`, `[simulation]`, …; none on
    /// a header line itself (its key belongs to the top level).
    pub fn enclosing_table(&self, offset: usize) -> Option<String> {
        let offset = offset.min(self.text.len());
        let line_start = self.text[..offset].rfind('\n').map_or(0, |i| i + 1);
        let line_end = self.text[offset..].find('\n').map_or(self.text.len(), |i| offset + i);
        if self.text[line_start..line_end].trim_start().starts_with('[') {
            return None;
        }
        let before = &self.text[..line_start];
        let mut current: Option<String> = None;
        let mut counts: Vec<(String, usize)> = Vec::new();
        for line in before.lines() {
            let line = line.trim();
            if let Some(name) = line.strip_prefix("[[").and_then(|l| l.split("]]").next()) {
                let name = name.trim().to_string();
                let count = match counts.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, c)) => {
                        *c += 1;
                        *c
                    }
                    None => {
                        counts.push((name.clone(), 1));
                        1
                    }
                };
                current = Some(format!("[[{name}]] {count}"));
            } else if let Some(name) = line.strip_prefix('[').and_then(|l| l.split(']').next()) {
                current = Some(format!("[{}]", name.trim()));
            }
        }
        current
    }

    /// A TOML or serde error, with the key's closest valid name when the key is unknown.
    pub fn toml_error(&self, error: &toml::de::Error) -> ScenarioFileError {
        let message = error.message().trim().to_string();
        let span = error.span().unwrap_or(0..0);
        let context = self.enclosing_table(span.start);
        if let Some(rest) = message.strip_prefix(UNKNOWN_ANOMALY_KEY) {
            let word = rest.split('`').next().unwrap_or_default();
            return self.error(span, context, format!("unknown key `{word}`")).with_help(anomaly_keys_help(word));
        }
        for (prefix, what) in [("unknown field `", "key"), ("unknown variant `", "value")] {
            if let Some(rest) = message.strip_prefix(prefix) {
                let word = rest.split('`').next().unwrap_or_default().to_string();
                let expected: Vec<&str> = rest
                    .split_once("expected")
                    .map(|(_, list)| list.split('`').skip(1).step_by(2).collect())
                    .unwrap_or_default();
                let mut help = String::new();
                if let Some(suggestion) = closest(&word, &expected) {
                    help.push_str(&format!("did you mean `{suggestion}`? "));
                }
                if expected.is_empty() {
                    help.push_str("no key is allowed here");
                } else {
                    help.push_str(&format!("the {what}s allowed here are {}", expected.join(", ")));
                }
                return self.error(span, context, format!("unknown {what} `{word}`")).with_help(help);
            }
        }
        if let Some(rest) = message.strip_prefix("missing field `") {
            let word = rest.split('`').next().unwrap_or_default();
            return self.error(span, context, format!("missing key `{word}`"));
        }
        let mut error = self.error(span.clone(), context, message.clone());
        if message.contains("expected a sequence") {
            let key = self.text.get(..span.start).and_then(|t| t.lines().last()).unwrap_or_default();
            if message.contains("map") && (key.contains("subsystem") || key.contains("anomaly")) {
                error = error
                    .with_help("write `[[subsystem]]` / `[[anomaly]]` with double brackets: each is one of a list");
            }
        }
        error
    }
}

/// The keys an `[[anomaly]]` block may have, for an unknown one: the window's own keys, then each registered kind's
/// parameters with the kind they belong to, and the closest key to `word`.
fn anomaly_keys_help(word: &str) -> String {
    let mut candidates: Vec<&str> = WINDOW_KEYS.to_vec();
    candidates.extend(registry::parameter_keys());
    let kinds: Vec<String> = registry::kinds()
        .iter()
        .filter(|kind| !kind.parameters.is_empty())
        .map(|kind| format!("{} ({})", kind.keys().collect::<Vec<_>>().join(", "), kind.name))
        .collect();
    let suggestion = closest(word, &candidates).map(|s| format!("did you mean `{s}`? ")).unwrap_or_default();
    format!(
        "{suggestion}the keys allowed here are {} and the kinds' parameters: {}",
        WINDOW_KEYS.join(", "),
        kinds.join("; ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_are_one_based_characters() {
        let source = Source { file: "f.toml", text: "a = 1\nπ = \"x + y\"\n" };
        assert_eq!(source.location(0), Location { line: 1, column: 1 });
        assert_eq!(source.location(6), Location { line: 2, column: 1 });
        // After `π` (two bytes) and ` = ` the string starts at column 5.
        assert_eq!(source.location(11), Location { line: 2, column: 5 });
        let error = source.error(12..13, Some("ctx".into()), "bad");
        assert_eq!(error.to_string(), "f.toml:2:6: ctx: bad\n  |\n2 | π = \"x + y\"\n  |      ^");
    }

    #[test]
    fn string_positions_map_into_the_file() {
        let text = "a = \"sin(y)\"\nb = '''\nsin(y)'''\nc = \"sin(\\u0079)\"\n";
        let source = Source { file: "f.toml", text };
        // `y` is byte 4 of the value; the value starts after the quote at byte 5.
        assert_eq!(source.string_range(4..12, "sin(y)", 4..5), Some(9..10));
        let start = text.find("'''").unwrap();
        let end = text.find("'''\nc").unwrap() + 3;
        assert_eq!(
            source.string_range(start..end, "sin(y)", 4..5).map(|r| source.location(r.start)).unwrap(),
            Location { line: 3, column: 5 }
        );
        // An escape makes the raw text differ from the value: no exact position.
        let start = text.find("\"sin(\\").unwrap();
        assert_eq!(source.string_range(start..text.len() - 1, "sin(y)", 4..5), None);
    }

    #[test]
    fn tables_are_counted() {
        let text = "[parameters]\ng = 1\n[[subsystem]]\nname = \"a\"\n[[subsystem]]\nname = \"b\"\n[simulation]\n";
        let source = Source { file: "f", text };
        assert_eq!(source.enclosing_table(14).as_deref(), Some("[parameters]"));
        assert_eq!(source.enclosing_table(text.find("\"b\"").unwrap()).as_deref(), Some("[[subsystem]] 2"));
        assert_eq!(source.enclosing_table(text.len()).as_deref(), Some("[simulation]"));
        assert_eq!(source.enclosing_table(0), None, "a header line belongs to the top level");
        assert_eq!(source.enclosing_table(text.find("simulation").unwrap()), None);
    }
}
