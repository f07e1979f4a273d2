//! The journal's lines: `PAYLOAD CHECK\n`, the payload compact JSON (the header, or a record with every `f64` as
//! the 16 hex digits of its bits), the check the first 16 hex digits of the payload's SHA-256.

use std::io::{BufRead, Read};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::SweepIdentity;
use crate::sweep::{RunPoint, RunRecord};
use resilient_output::sha256_hex;

/// Hex digits of the check at the end of each line.
pub(super) const CHECK_DIGITS: usize = 16;

/// An `f64` written as the 16 hex digits of its bits.
#[derive(Debug, Clone, Copy)]
struct Bits(f64);

impl Serialize for Bits {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&format!("{:016x}", self.0.to_bits()))
    }
}

impl<'de> Deserialize<'de> for Bits {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = <std::borrow::Cow<'de, str>>::deserialize(deserializer)?;
        if text.len() != 16 {
            return Err(serde::de::Error::custom(format!("`{text}` is not 16 hex digits")));
        }
        u64::from_str_radix(&text, 16)
            .map(|bits| Bits(f64::from_bits(bits)))
            .map_err(|_| serde::de::Error::custom(format!("`{text}` is not 16 hex digits")))
    }
}

fn bits(value: Option<f64>) -> Option<Bits> {
    value.map(Bits)
}

fn value(bits: Option<Bits>) -> Option<f64> {
    bits.map(|b| b.0)
}

/// The header line's payload.
#[derive(Serialize, Deserialize)]
pub(super) struct Header {
    pub(super) format: String,
    #[serde(flatten)]
    pub(super) identity: SweepIdentity,
}

/// A record line's payload: a [`RunRecord`] with every `f64` as its bits.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Entry {
    run: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    windows: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    start: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    duration: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    resting: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    delay: Option<Bits>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    channels: Option<Vec<usize>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    magnitude: Option<Bits>,
    converged: bool,
    diverged_at: Option<Bits>,
    diverged_state: Option<String>,
    end_time: Bits,
    max_abs_state: Bits,
    tail_error: Option<Bits>,
    mse: Vec<Bits>,
    steps: u64,
}

impl Entry {
    pub(super) fn of(record: &RunRecord) -> Self {
        let p = &record.point;
        Self {
            run: record.run,
            windows: p.windows,
            start: bits(p.start),
            duration: bits(p.duration),
            resting: bits(p.resting),
            delay: bits(p.delay),
            channels: p.channels.clone(),
            magnitude: bits(p.magnitude),
            converged: record.converged,
            diverged_at: bits(record.diverged_at),
            diverged_state: record.diverged_state.clone(),
            end_time: Bits(record.end_time),
            max_abs_state: Bits(record.max_abs_state),
            tail_error: bits(record.tail_error),
            mse: record.mse.iter().map(|&v| Bits(v)).collect(),
            steps: record.steps,
        }
    }

    pub(super) fn record(self) -> RunRecord {
        RunRecord {
            run: self.run,
            point: RunPoint {
                windows: self.windows,
                start: value(self.start),
                duration: value(self.duration),
                resting: value(self.resting),
                delay: value(self.delay),
                channels: self.channels,
                magnitude: value(self.magnitude),
            },
            converged: self.converged,
            diverged_at: value(self.diverged_at),
            diverged_state: self.diverged_state,
            end_time: self.end_time.0,
            max_abs_state: self.max_abs_state.0,
            tail_error: value(self.tail_error),
            mse: self.mse.into_iter().map(|b| b.0).collect(),
            steps: self.steps,
        }
    }
}

/// `payload` as a journal line: the payload, a space, its check, a newline.
pub(super) fn line(payload: &[u8]) -> Vec<u8> {
    let mut line = Vec::with_capacity(payload.len() + CHECK_DIGITS + 2);
    line.extend_from_slice(payload);
    line.push(b' ');
    line.extend_from_slice(&sha256_hex(payload).as_bytes()[..CHECK_DIGITS]);
    line.push(b'\n');
    line
}

/// The payload of a complete line whose check holds.
pub(super) fn payload(line: &[u8]) -> Option<&[u8]> {
    let body = line.strip_suffix(b"\n")?;
    let split = body.len().checked_sub(CHECK_DIGITS + 1)?;
    let (payload, check) = (&body[..split], &body[split..]);
    (check[0] == b' ' && check[1..] == sha256_hex(payload).as_bytes()[..CHECK_DIGITS]).then_some(payload)
}

/// The journal line of `record`.
pub(super) fn record_line(record: &RunRecord) -> Vec<u8> {
    line(&serde_json::to_vec(&Entry::of(record)).expect("a record serializes"))
}

/// The journal line of the header of `identity`'s sweep.
pub(super) fn header_line(identity: &SweepIdentity) -> Vec<u8> {
    let header = Header { format: super::JOURNAL_FORMAT.into(), identity: identity.clone() };
    line(&serde_json::to_vec(&header).expect("a header serializes"))
}

/// Reads the next line of at most `limit` bytes into `buffer` (a longer one is read to its end but not kept: it
/// cannot pass its check). Returns the line's length in bytes, 0 at the end of the file.
pub(super) fn next_line(reader: &mut impl BufRead, limit: u64, buffer: &mut Vec<u8>) -> std::io::Result<u64> {
    buffer.clear();
    let mut length = reader.by_ref().take(limit).read_until(b'\n', buffer)? as u64;
    if length == limit && buffer.last() != Some(&b'\n') {
        let mut rest = Vec::new();
        loop {
            rest.clear();
            let n = reader.by_ref().take(1 << 20).read_until(b'\n', &mut rest)?;
            length += n as u64;
            if n == 0 || rest.last() == Some(&b'\n') {
                break;
            }
        }
        buffer.clear();
    }
    Ok(length)
}
