//! Mutations of text inputs for the fuzz tests: byte flips, deletions and insertions, duplicated, deleted and
//! swapped lines, numbers replaced by extremes, keys renamed or misspelt. Shared by the scenario-file and the
//! sweep-file fuzz tests (included with `#[path]`).

#![allow(dead_code)]

use proptest::prelude::*;

/// What numbers are replaced by.
pub const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "-0.0",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-308",
    "5e-324",
    "inf",
    "-inf",
    "nan",
    "+nan",
    "1e400",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "4294967297",
    "1000000",
    "-1",
    "0.5",
    "1e-12",
    "\"x\"",
    "[]",
    "{}",
    "true",
];

/// What keys are renamed to.
pub const KEYS: &[&str] = &[
    "name",
    "order",
    "initial_state",
    "gain",
    "nominal",
    "uncertainty",
    "interconnection",
    "omega",
    "basis",
    "count",
    "width",
    "range",
    "layout",
    "start",
    "starts",
    "first_start",
    "resting_time",
    "duration",
    "delay",
    "channels",
    "kind",
    "probability",
    "period",
    "seed",
    "offset",
    "rate",
    "deviation",
    "integrator",
    "dt",
    "horizon",
    "sample",
    "replay",
    "projection",
    "initial_weights",
    "weights",
];

/// One edit of a text.
#[derive(Debug, Clone)]
pub enum Mutation {
    FlipByte(usize, u8),
    DeleteBytes(usize, usize),
    InsertByte(usize, u8),
    DuplicateLine(usize),
    DeleteLine(usize),
    SwapLines(usize, usize),
    ReplaceNumber(usize, usize),
    RenameKey(usize, usize),
    TypoKey(usize),
}

/// Any mutation.
pub fn mutation() -> impl Strategy<Value = Mutation> {
    let interesting = prop_oneof![
        Just(b'['),
        Just(b']'),
        Just(b'"'),
        Just(b'='),
        Just(b'('),
        Just(b')'),
        Just(b'-'),
        Just(b'.'),
        Just(b','),
        Just(b'\n'),
        Just(b'#'),
        Just(b'{'),
        Just(b'}'),
        Just(b'/'),
        Just(b'^'),
        Just(b'e'),
        Just(b'0'),
        Just(b'9'),
        any::<u8>(),
    ];
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::FlipByte(at, bit)),
        (any::<usize>(), 1usize..40).prop_map(|(at, n)| Mutation::DeleteBytes(at, n)),
        (any::<usize>(), interesting).prop_map(|(at, b)| Mutation::InsertByte(at, b)),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        any::<usize>().prop_map(Mutation::DeleteLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (any::<usize>(), 0..EXTREMES.len()).prop_map(|(k, e)| Mutation::ReplaceNumber(k, e)),
        (any::<usize>(), 0..KEYS.len()).prop_map(|(k, key)| Mutation::RenameKey(k, key)),
        any::<usize>().prop_map(Mutation::TypoKey),
    ]
}

/// Byte ranges of the numbers in `text` (digits with an optional sign, point and exponent).
pub fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut found = Vec::new();
    let mut k = 0;
    while k < text.len() {
        let starts =
            text[k].is_ascii_digit() && (k == 0 || !(text[k - 1].is_ascii_alphanumeric() || text[k - 1] == b'_'));
        if !starts {
            k += 1;
            continue;
        }
        let begin = if k > 0 && text[k - 1] == b'-' { k - 1 } else { k };
        let mut end = k;
        while end < text.len() && (text[end].is_ascii_digit() || text[end] == b'.') {
            end += 1;
        }
        if end < text.len() && (text[end] == b'e' || text[end] == b'E') {
            end += 1;
            if end < text.len() && (text[end] == b'-' || text[end] == b'+') {
                end += 1;
            }
            while end < text.len() && text[end].is_ascii_digit() {
                end += 1;
            }
        }
        found.push((begin, end));
        k = end;
    }
    found
}

/// Byte ranges of the keys at the start of lines (`key =`).
pub fn keys(text: &[u8]) -> Vec<(usize, usize)> {
    let mut found = Vec::new();
    let mut line_start = 0;
    for (k, &b) in text.iter().enumerate().chain(std::iter::once((text.len(), &b'\n'))) {
        if b == b'\n' {
            let line = &text[line_start..k];
            let begin = line.iter().position(|c| !c.is_ascii_whitespace()).unwrap_or(line.len());
            let mut end = begin;
            while end < line.len() && (line[end].is_ascii_alphanumeric() || line[end] == b'_') {
                end += 1;
            }
            if end > begin && line[end..].iter().find(|c| !c.is_ascii_whitespace()) == Some(&b'=') {
                found.push((line_start + begin, line_start + end));
            }
            line_start = k + 1;
        }
    }
    found
}

fn lines(text: &[u8]) -> Vec<Vec<u8>> {
    text.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect()
}

/// Applies one mutation.
pub fn apply(text: Vec<u8>, mutation: &Mutation) -> Vec<u8> {
    let mut text = text;
    let n = text.len();
    match *mutation {
        Mutation::FlipByte(at, bit) if n > 0 => text[at % n] ^= 1 << bit,
        Mutation::DeleteBytes(at, count) if n > 0 => {
            let at = at % n;
            text.drain(at..(at + count).min(n));
        }
        Mutation::InsertByte(at, byte) => text.insert(at % (n + 1), byte),
        Mutation::DuplicateLine(k) => {
            let mut all = lines(&text);
            let k = k % all.len();
            all.insert(k, all[k].clone());
            text = all.join(&b'\n');
        }
        Mutation::DeleteLine(k) => {
            let mut all = lines(&text);
            all.remove(k % all.len());
            text = all.join(&b'\n');
        }
        Mutation::SwapLines(a, b) => {
            let mut all = lines(&text);
            let len = all.len();
            all.swap(a % len, b % len);
            text = all.join(&b'\n');
        }
        Mutation::ReplaceNumber(k, extreme) => {
            let found = numbers(&text);
            if !found.is_empty() {
                let (begin, end) = found[k % found.len()];
                text.splice(begin..end, EXTREMES[extreme].bytes());
            }
        }
        Mutation::RenameKey(k, key) => {
            let found = keys(&text);
            if !found.is_empty() {
                let (begin, end) = found[k % found.len()];
                text.splice(begin..end, KEYS[key].bytes());
            }
        }
        Mutation::TypoKey(k) => {
            let found = keys(&text);
            if !found.is_empty() {
                let (begin, end) = found[k % found.len()];
                match k % 3 {
                    0 => text.insert(end, b's'),
                    1 => text[begin] = text[begin].to_ascii_uppercase(),
                    _ => {
                        text.remove(end - 1);
                    }
                }
            }
        }
        _ => {}
    }
    text
}
