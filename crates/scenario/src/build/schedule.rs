//! The `[[anomaly]]` blocks: each block's windows (one, a list of starts, or a periodic generator), its attacked
//! channels and its kind, and the schedule's own errors at the block they come from.

use std::ops::Range;

use resilient_anomaly::{AnomalyWindow, ScheduleError, registry};
use resilient_text::suggest::closest;
use toml::Spanned;

use super::subsystems::Declarations;
use super::{Builder, MAX_GENERATED_WINDOWS, MAX_WINDOW_CHANNELS, Result, span};
use crate::error::ScenarioFileError;
use crate::raw::{ChannelReference, RawAnomaly, RawChannels};

/// Where a generated window came from.
pub(super) struct Origin {
    block: usize,
    index_in_block: usize,
    pub(super) start: f64,
    pub(super) at: Range<usize>,
}

/// `[[anomaly]] 2`, or `[[anomaly]] 2 window 3` for a generated window.
pub(super) fn describe_origin(origin: &Origin, blocks: &[Spanned<RawAnomaly>]) -> String {
    match blocks[origin.block].get_ref().start {
        Some(_) => format!("[[anomaly]] {}", origin.block + 1),
        None => format!("[[anomaly]] {} window {}", origin.block + 1, origin.index_in_block + 1),
    }
}

impl Builder<'_> {
    pub(super) fn windows(
        &self,
        blocks: &[Spanned<RawAnomaly>],
        declared: &Declarations,
    ) -> Result<(Vec<AnomalyWindow>, Vec<Origin>)> {
        let mut windows = Vec::new();
        let mut origins = Vec::new();
        let mut pair_count = 0usize;
        for (block_index, block) in blocks.iter().enumerate() {
            let raw = block.get_ref();
            let table = format!("[[anomaly]] {}", block_index + 1);
            let here = |key: &str| format!("{table}, `{key}`");
            let kind = match &raw.kind {
                Some(kind) => {
                    let kinds = registry::kinds();
                    let names: Vec<&str> = kinds.iter().map(|k| k.name).collect();
                    kinds[self.choice(kind, &here("kind"), &names)?]
                }
                None => registry::default_kind(),
            };
            let duration = raw
                .duration
                .as_ref()
                .ok_or_else(|| self.error(span(block), &table, "missing key `duration` (t_d,h in seconds)"))?;
            let duration = self.positive(duration, &here("duration"))?;
            let channels = raw.channels.as_ref().ok_or_else(|| {
                self.error(
                    span(block),
                    &table,
                    "missing key `channels` (subsystem names or 1-based numbers, or \"all\")",
                )
            })?;
            let channels = self.channels(channels, declared, &here("channels"))?;
            let orders: Vec<usize> = channels.iter().map(|&c| declared[c].order).collect();
            let kind = self.kind_parameters(kind, raw, block, &table, &orders)?;

            let forms = [raw.start.is_some(), raw.starts.is_some(), raw.first_start.is_some()];
            if forms.iter().filter(|f| **f).count() != 1 {
                return Err(self.error(
                    span(block),
                    &table,
                    if forms.iter().any(|f| *f) {
                        "give only one of `start` (one window), `starts` (a list) and `first_start` (periodic)"
                    } else {
                        "missing the window's start: give `start` (one window), `starts` (a list) or `first_start` with `count` and `resting_time` (periodic)"
                    },
                ));
            }
            if raw.first_start.is_none() {
                for (value, key) in
                    [(raw.count.as_ref().map(span), "count"), (raw.resting_time.as_ref().map(span), "resting_time")]
                {
                    if let Some(at) = value {
                        return Err(self.error(
                            at,
                            here(key),
                            format!("`{key}` belongs to a periodic generator: give `first_start` too"),
                        ));
                    }
                }
            }
            let mut starts: Vec<(f64, Range<usize>)> = Vec::new();
            if let Some(start) = &raw.start {
                starts.push((self.non_negative(start, &here("start"))?, span(start)));
            }
            if let Some(list) = &raw.starts {
                if list.get_ref().is_empty() {
                    return Err(self.error(
                        span(list),
                        here("starts"),
                        "is empty: an anomaly block needs at least one window",
                    ));
                }
                for start in list.get_ref().iter() {
                    starts.push((self.non_negative(start, &here("starts"))?, span(start)));
                }
            }
            if let Some(first) = &raw.first_start {
                let first_value = self.non_negative(first, &here("first_start"))?;
                let count = raw.count.as_ref().ok_or_else(|| {
                    self.error(span(block), &table, "missing key `count` (how many periodic windows)")
                })?;
                let n = *count.get_ref();
                if n < 1 || n as u64 > MAX_GENERATED_WINDOWS as u64 {
                    return Err(self.error(
                        span(count),
                        here("count"),
                        format!("must be between 1 and {MAX_GENERATED_WINDOWS}, got {n}"),
                    ));
                }
                let resting = raw.resting_time.as_ref().ok_or_else(|| {
                    self.error(span(block), &table, "missing key `resting_time` (t_r between windows, in seconds)")
                })?;
                let resting = self.non_negative(resting, &here("resting_time"))?;
                // Window k starts at first + k·(t_d + t_r): a product, never repeated addition.
                let period = duration + resting;
                for k in 0..n as usize {
                    starts.push((first_value + k as f64 * period, span(first)));
                }
            }
            let total = windows.len() + starts.len();
            if total > MAX_GENERATED_WINDOWS {
                return Err(self.error(
                    span(block),
                    &table,
                    format!(
                        "the schedule has {total} windows with this block's {}, more than the limit of \
                         {MAX_GENERATED_WINDOWS} windows in all",
                        starts.len()
                    ),
                ));
            }
            let pairs = pair_count + starts.len().saturating_mul(channels.len());
            if pairs > MAX_WINDOW_CHANNELS {
                return Err(self.error(
                    span(block),
                    &table,
                    format!(
                        "the schedule attacks {pairs} (window, channel) pairs with this block's {} windows on {} \
                         channels, more than the limit of {MAX_WINDOW_CHANNELS}",
                        starts.len(),
                        channels.len()
                    ),
                ));
            }
            pair_count = pairs;
            for (k, (start, at)) in starts.into_iter().enumerate() {
                windows.push(AnomalyWindow { start, duration, channels: channels.clone(), kind: kind.clone() });
                origins.push(Origin { block: block_index, index_in_block: k, start, at });
            }
        }
        Ok((windows, origins))
    }

    fn channels(&self, channels: &Spanned<RawChannels>, declared: &Declarations, context: &str) -> Result<Vec<usize>> {
        let list = match channels.get_ref() {
            RawChannels::All => return Ok((0..declared.len()).collect()),
            RawChannels::List(list) => list,
        };
        if list.is_empty() {
            return Err(self.error(span(channels), context, "is empty: a window attacks at least one channel"));
        }
        let mut resolved: Vec<usize> = Vec::with_capacity(list.len());
        for channel in list {
            let index = match channel.get_ref() {
                ChannelReference::Name(name) => declared.position(name).ok_or_else(|| {
                    let mut error = self.error(span(channel), context, format!("no subsystem is named `{name}`"));
                    if let Some(s) = closest(name, &declared.names()) {
                        error = error.with_help(format!("did you mean `{s}`?"));
                    }
                    error
                })?,
                ChannelReference::Number(number) => {
                    if *number < 1 || *number as u64 > declared.len() as u64 {
                        return Err(self.error(
                            span(channel),
                            context,
                            format!(
                                "channel {number} does not exist: channels are the subsystems' numbers 1 … {} (or their names)",
                                declared.len()
                            ),
                        ));
                    }
                    *number as usize - 1
                }
            };
            if resolved.contains(&index) {
                return Err(self.error(
                    span(channel),
                    context,
                    format!("channel {} (`{}`) is listed twice", index + 1, declared[index].name),
                ));
            }
            resolved.push(index);
        }
        Ok(resolved)
    }

    pub(super) fn schedule_error(
        &self,
        error: ScheduleError,
        origins: &[Origin],
        blocks: &[Spanned<RawAnomaly>],
        declared: &Declarations,
    ) -> ScenarioFileError {
        let describe = |o: &Origin| describe_origin(o, blocks);
        match error {
            ScheduleError::Overlap { channel, first, first_start, first_end, second, second_start, second_end } => {
                let (earlier, later) = (&origins[first - 1], &origins[second - 1]);
                self.error(
                    later.at.clone(),
                    describe(later),
                    format!(
                        "[{second_start} s, {second_end} s) overlaps {} [{first_start} s, {first_end} s) on channel {channel} (`{}`); windows on one channel must not overlap",
                        describe(earlier),
                        declared[channel - 1].name
                    ),
                )
            }
            other => {
                let window = match &other {
                    ScheduleError::NonFinite { window, .. }
                    | ScheduleError::NegativeStart { window, .. }
                    | ScheduleError::NonPositiveDuration { window, .. }
                    | ScheduleError::NonPositiveDelay { window, .. }
                    | ScheduleError::InvalidParameter { window, .. }
                    | ScheduleError::NoChannels { window }
                    | ScheduleError::UnknownChannel { window, .. }
                    | ScheduleError::DuplicateChannel { window, .. } => Some(*window),
                    ScheduleError::Overlap { .. } => None,
                };
                match window.and_then(|w| origins.get(w - 1)) {
                    Some(origin) => self.error(origin.at.clone(), describe(origin), other.to_string()),
                    None => ScenarioFileError::whole_file(self.source.file, other.to_string()),
                }
            }
        }
    }
}
