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

    /// The table a byte offset falls in ([`enclosing_table`](Self::enclosing_table)) and how many keys its header
    /// has (`[subsystem.basis]`: 2), so that a key path can be told relative to it.
    fn enclosing_header(&self, offset: usize) -> (Option<String>, usize) {
        let table = self.enclosing_table(offset);
        let depth = table.as_deref().map_or(0, |t| {
            let name = t.trim_start_matches('[').split(']').next().unwrap_or_default();
            name.split('.').count()
        });
        (table, depth)
    }

    /// The context of a value at `offset` whose key path (from the top of the file) is `keys`: the enclosing table
    /// and the key inside it, e.g. ``[[subsystem]] 3, `gain` `` or `` `seed` `` at the top level.
    pub fn key_context(&self, offset: usize, keys: &[String]) -> Option<String> {
        let (table, depth) = self.enclosing_header(offset);
        let inner = keys.get(depth.min(keys.len())..).unwrap_or_default().join(".");
        match (table, inner.is_empty()) {
            (table, true) => table,
            (Some(table), false) => Some(format!("{table}, `{inner}`")),
            (None, false) => Some(format!("`{inner}`")),
        }
    }

    /// A TOML or serde error, with the key's closest valid name when the key is unknown, and the field named with
    /// user-facing type words when a value has the wrong type.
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
        if message == "duplicate key" {
            let key = self.text.get(span.clone()).unwrap_or_default().trim().trim_matches(|c| c == '"' || c == '\'');
            let first = self.first_definition(span.start, key);
            let mut error = self.error(span, context, format!("duplicate key `{key}`"));
            if let Some(line) = first {
                error = error.with_help(format!("`{key}` is already set on line {line}; keep one of them"));
            }
            return error;
        }
        if let Some(mismatch) = TypeMismatch::parse(&message) {
            let keys = error_keys(error);
            let context = self.key_context(span.start, &keys).or(context);
            let mut error = self.error(span.clone(), context, mismatch.to_string());
            let key = self.text.get(..span.start).and_then(|t| t.lines().last()).unwrap_or_default();
            if mismatch.expected == "a list"
                && mismatch.found == Found::Table
                && (key.contains("subsystem") || key.contains("anomaly"))
            {
                error = error
                    .with_help("write `[[subsystem]]` / `[[anomaly]]` with double brackets: each is one of a list");
            }
            return error;
        }
        // Any other error of a value (a type's own check): at the value, with its key.
        let context = self.key_context(span.start, &error_keys(error)).or(context);
        self.error(span, context, message)
    }

    /// The line of the first `key = …` of the table that holds `offset` (a duplicate key's first definition).
    fn first_definition(&self, offset: usize, key: &str) -> Option<u32> {
        let line_start = self.text[..offset.min(self.text.len())].rfind('\n').map_or(0, |i| i + 1);
        let before = &self.text[..line_start];
        let lines: Vec<&str> = before.lines().collect();
        let header = lines.iter().rposition(|l| l.trim_start().starts_with('[')).map_or(0, |i| i + 1);
        let number = |i: usize| u32::try_from(i + 1).unwrap_or(u32::MAX);
        lines
            .iter()
            .enumerate()
            .skip(header)
            .find_map(|(i, line)| {
                let (name, _) = line.split_once('=')?;
                (name.trim().trim_matches(|c| c == '"' || c == '\'') == key).then(|| number(i))
            })
            // A table defined twice: its first header.
            .or_else(|| lines.iter().position(|l| l.trim() == format!("[{key}]")).map(number))
    }

    /// The byte ranges of the key and of the value at `path` (keys of tables, indices of arrays), as deep as the
    /// file goes: a path that leaves the file at some step gives the ranges of the last step found, and the number
    /// of steps found. `None` when the text is not TOML or the first key is not in it.
    pub fn locate(&self, path: &[PathStep<'_>]) -> Option<Located> {
        use toml::de::DeValue;
        let root = toml::de::DeTable::parse(self.text).ok()?;
        let mut table = Some(root.get_ref());
        let mut array: Option<&[toml::Spanned<DeValue<'_>>]> = None;
        let mut found: Option<Located> = None;
        for (depth, step) in path.iter().enumerate() {
            let next = match (step, table, array) {
                (PathStep::Key(key), Some(table), _) => {
                    table.iter().find(|(k, _)| k.get_ref().as_ref() == *key).map(|(k, v)| (k.span(), v))
                }
                (PathStep::Index(index), _, Some(items)) => items.get(*index).map(|v| (v.span(), v)),
                _ => None,
            };
            let Some((key, next)) = next else { break };
            found = Some(Located { key, value: next.span(), steps: depth + 1 });
            (table, array) = match next.get_ref() {
                DeValue::Table(inner) => (Some(inner), None),
                DeValue::Array(items) => (None, Some(&items[..])),
                _ => (None, None),
            };
        }
        found
    }
}

/// One step of a path into a TOML document: a key of a table or an index into an array.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathStep<'a> {
    /// A key.
    Key(&'a str),
    /// A 0-based index.
    Index(usize),
}

/// Where [`Source::locate`] found a path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Located {
    /// The key (for an array element: the element).
    pub key: Range<usize>,
    /// The value.
    pub value: Range<usize>,
    /// How many steps of the path the file has.
    pub steps: usize,
}

/// The key path toml records for a value's error (`subsystem.gain`), from the top of the file. toml keeps it to
/// itself, but prints it as ``in `subsystem.gain` `` when the error has no input to quote.
fn error_keys(error: &toml::de::Error) -> Vec<String> {
    let mut bare = error.clone();
    bare.set_input(None);
    let text = bare.to_string();
    text.lines()
        .rev()
        .find_map(|line| line.strip_prefix("in `").and_then(|rest| rest.strip_suffix('`')))
        .map(|keys| keys.split('.').map(str::to_string).collect())
        .unwrap_or_default()
}

/// A value as messages name it: `the string "2"`, `1.5`, `true`, `a list`, `a table`.
#[derive(Debug, Clone, PartialEq)]
pub enum Found {
    /// A string.
    String(String),
    /// An integer.
    Integer(i128),
    /// A floating-point number.
    Float(f64),
    /// `true` or `false`.
    Boolean(bool),
    /// An array, with its length when known.
    List(Option<usize>),
    /// A table.
    Table,
    /// Anything else, as described (a date, …).
    Other(String),
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Found::String(s) => write!(f, "the string {s:?}"),
            Found::Integer(v) => write!(f, "{v}"),
            Found::Float(v) => write!(f, "{}", resilient_text::number::exact(*v)),
            Found::Boolean(v) => write!(f, "{v}"),
            Found::List(None) => write!(f, "a list"),
            Found::List(Some(n)) => write!(f, "a list of {n}"),
            Found::Table => write!(f, "a table"),
            Found::Other(what) => write!(f, "{what}"),
        }
    }
}

impl Found {
    /// What serde's `Unexpected` printed (`string "2"`, `floating point `1.5``, `sequence`, `map`).
    fn parse(text: &str) -> Found {
        let quoted = |rest: &str| rest.trim().trim_matches('`').to_string();
        if let Some(rest) = text.strip_prefix("string ") {
            let inner = rest.strip_prefix('"').and_then(|r| r.strip_suffix('"')).unwrap_or(rest);
            return Found::String(inner.replace("\\\"", "\"").replace("\\\\", "\\"));
        }
        if let Some(rest) = text.strip_prefix("integer ")
            && let Ok(v) = quoted(rest).parse()
        {
            return Found::Integer(v);
        }
        if let Some(rest) = text.strip_prefix("floating point ")
            && let Ok(v) = quoted(rest).parse()
        {
            return Found::Float(v);
        }
        if let Some(rest) = text.strip_prefix("boolean ")
            && let Ok(v) = quoted(rest).parse()
        {
            return Found::Boolean(v);
        }
        match text {
            "sequence" => Found::List(None),
            "map" => Found::Table,
            other => Found::Other(other.to_string()),
        }
    }
}

/// A value of the wrong type (or out of a type's range): what the field takes, in user-facing words, and what the
/// file gives.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeMismatch {
    /// What the field takes: `a number`, `an integer`, `a list`, ….
    pub expected: String,
    /// What the file gives.
    pub found: Found,
}

impl fmt::Display for TypeMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "expected {}, got {}", self.expected, self.found)
    }
}

impl TypeMismatch {
    /// A mismatch of a value checked after the file is read.
    pub fn new(expected: impl Into<String>, found: Found) -> Self {
        Self { expected: expected.into(), found }
    }

    /// serde's `invalid type: …, expected …`, `invalid value: …, expected …` or `invalid length N, expected …`,
    /// with Rust's type names (`f64`, `i64`, `u64`, `a sequence`) put in user-facing words.
    pub fn parse(message: &str) -> Option<Self> {
        let (found, expected) = if let Some(rest) =
            message.strip_prefix("invalid type: ").or_else(|| message.strip_prefix("invalid value: "))
        {
            let (found, expected) = rest.split_once(", expected ")?;
            (Found::parse(found), expected)
        } else {
            let rest = message.strip_prefix("invalid length ")?;
            let (length, expected) = rest.split_once(", expected ")?;
            (Found::List(length.parse().ok()), expected)
        };
        Some(Self { expected: user_type_words(expected), found })
    }
}

/// Rust's and serde's names of what a value should be, as a user reads them.
pub fn user_type_words(expected: &str) -> String {
    match expected {
        "f64" | "f32" => "a number".into(),
        "i64" | "i32" | "i16" | "i8" | "isize" | "i128" => "an integer".into(),
        "u64" | "u32" | "u16" | "u8" | "usize" | "u128" => "a non-negative integer".into(),
        "a sequence" => "a list".into(),
        "a boolean" => "true or false".into(),
        "a map" => "a table".into(),
        other => {
            if let Some(n) = other.strip_prefix("an array of length ") {
                format!("a list of {n} values")
            } else if other.starts_with("struct ") {
                "a table".into()
            } else {
                other.to_string()
            }
        }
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

    #[test]
    fn type_errors_name_the_field_in_user_words() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Table {
            gain: Option<f64>,
            order: Option<i64>,
            seed: Option<u64>,
            state: Option<Vec<f64>>,
            pair: Option<[f64; 2]>,
        }
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct File {
            t: Option<Table>,
            seed: Option<u64>,
        }
        for (text, expected) in [
            ("[t]\ngain = \"2\"\n", "f:2:8: [t], `gain`: expected a number, got the string \"2\""),
            ("[t]\norder = 1.5\n", "f:2:9: [t], `order`: expected an integer, got 1.5"),
            ("seed = -1\n", "f:1:8: `seed`: expected a non-negative integer, got -1"),
            ("[t]\nstate = \"2\"\n", "f:2:9: [t], `state`: expected a list, got the string \"2\""),
            ("[t]\nstate = [1, true]\n", "f:2:13: [t], `state`: expected a number, got true"),
            ("[t]\npair = [1]\n", "f:2:8: [t], `pair`: expected a list of 2 values, got a list of 1"),
            ("t = { gain = [1] }\n", "f:1:14: `t.gain`: expected a number, got a list"),
        ] {
            let source = Source { file: "f", text };
            let error = toml::from_str::<File>(text).unwrap_err();
            let message = source.toml_error(&error).to_string();
            assert!(message.starts_with(expected), "{text}: {message}");
        }
    }

    #[test]
    fn paths_are_located_as_deep_as_the_file_goes() {
        let text = "base = \"x\"\n[grid]\ndelay = [0.1, -0.2]\nduration = { from = 1, to = 2 }\n";
        let source = Source { file: "f", text };
        let at = |path: &[PathStep]| source.locate(path).map(|l| (source.location(l.value.start), l.steps));
        let location = |line, column| Location { line, column };
        assert_eq!(at(&[PathStep::Key("base")]), Some((location(1, 8), 1)));
        assert_eq!(
            at(&[PathStep::Key("grid"), PathStep::Key("delay"), PathStep::Index(1)]),
            Some((location(3, 15), 3))
        );
        // A key the range does not have: the range itself.
        assert_eq!(
            at(&[PathStep::Key("grid"), PathStep::Key("duration"), PathStep::Key("step")]),
            Some((location(4, 12), 2))
        );
        assert_eq!(at(&[PathStep::Key("random")]), None);
    }
}
