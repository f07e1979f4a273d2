//! The received-value layer (docs/model.md §4): what every reader of each channel receives on the current segment.

use crate::kind::{ChannelSource, CorruptionContext, DeliveryContext};
use crate::schedule::AnomalySchedule;
use crate::segments::SegmentPlan;

/// Recorded past values of the channels that replay reads (the simulator's history).
pub trait PastValues {
    /// Writes the recorded values of slots `first_slot .. first_slot + out.len()` at time `t ≤` now into `out`.
    /// Before the initial time the values are the initial ones.
    fn past(&self, first_slot: usize, t: f64, out: &mut [f64]);
}

const NONE: u32 = u32::MAX;

/// Turns the true plant states into the states every controller receives, for the current segment.
///
/// Each channel `j` delivers one value to all its readers (its own controller and every neighbour that reads it,
/// eq. 27): the truth, or, while a window attacks it, what the window's kind makes of the truth.
#[derive(Debug, Clone)]
pub struct ChannelLayer {
    state_offsets: Vec<usize>,
    history_slot: Vec<u32>,
    channel_window: Vec<u32>,
    active_channels: Vec<u32>,
    /// What the receivers of each channel hold for [`ChannelSource::Held`] kinds (plant-state layout; empty until
    /// a held kind first runs).
    held: Vec<f64>,
    segment_start: f64,
}

impl ChannelLayer {
    /// A layer for channels laid out by `state_offsets` (channel `j` carries
    /// `state_offsets[j]..state_offsets[j + 1]` of the plant state). `history_slot[j]` is the first history slot of
    /// channel `j`'s recorded block, or `None` when the channel is not recorded.
    pub fn new(state_offsets: Vec<usize>, history_slot: Vec<Option<usize>>) -> Self {
        let channels = state_offsets.len() - 1;
        assert_eq!(history_slot.len(), channels);
        Self {
            state_offsets,
            history_slot: history_slot.into_iter().map(|s| s.map_or(NONE, |s| s as u32)).collect(),
            channel_window: vec![NONE; channels],
            active_channels: Vec::new(),
            held: Vec::new(),
            segment_start: 0.0,
        }
    }

    /// Sets the attacked channels for segment `segment` of `plan`, whose start the plant reaches in the state
    /// `truth` (held kinds sample it at a window's start and at each delivered packet). Allocation-free once the
    /// buffers have grown to the largest set of attacked channels.
    pub fn begin_segment(&mut self, schedule: &AnomalySchedule, plan: &SegmentPlan, segment: usize, truth: &[f64]) {
        for &channel in &self.active_channels {
            self.channel_window[channel as usize] = NONE;
        }
        self.active_channels.clear();
        let start = plan.start(segment);
        self.segment_start = start;
        for &window in plan.active(segment) {
            for &channel in &schedule.windows()[window as usize].channels {
                self.channel_window[channel] = window;
                self.active_channels.push(channel as u32);
            }
        }
        for k in 0..self.active_channels.len() {
            let channel = self.active_channels[k] as usize;
            let window_index = self.channel_window[channel];
            let window = &schedule.windows()[window_index as usize];
            if window.kind.source() != ChannelSource::Held {
                continue;
            }
            // A window's first segment: it was not active on the one before (a window's channels are fixed and
            // windows on one channel never overlap). Nothing held yet also counts as a first segment.
            let first = segment == 0 || !plan.active(segment - 1).contains(&window_index) || self.held.is_empty();
            let context =
                DeliveryContext { time: start, window_start: window.start, window: window_index as usize, channel };
            if first || window.kind.delivers(&context) {
                if self.held.is_empty() {
                    self.held = vec![0.0; *self.state_offsets.last().expect("offsets")];
                }
                let block = self.state_offsets[channel]..self.state_offsets[channel + 1];
                self.held[block.clone()].copy_from_slice(&truth[block]);
            }
        }
    }

    /// The channels attacked on the current segment.
    pub fn active_channels(&self) -> &[u32] {
        &self.active_channels
    }

    /// The window attacking channel `j` on the current segment.
    pub fn window_of(&self, channel: usize) -> Option<usize> {
        match self.channel_window[channel] {
            NONE => None,
            w => Some(w as usize),
        }
    }

    /// The first history slot of channel `j`, if recorded.
    pub fn history_slot(&self, channel: usize) -> Option<usize> {
        match self.history_slot[channel] {
            NONE => None,
            s => Some(s as usize),
        }
    }

    /// Writes into `received` the plant states the readers of every attacked channel receive at time `t`, given the
    /// true states `truth`. The blocks of the other channels are left as they are: their readers receive the truth,
    /// which the caller reads from `truth` itself (so an evaluation costs the attacked channels, not the network).
    ///
    /// # Panics
    /// If a replayed channel has no history slot (a simulator bug, not a user error).
    #[inline]
    pub fn receive(
        &self,
        schedule: &AnomalySchedule,
        t: f64,
        truth: &[f64],
        past: &impl PastValues,
        received: &mut [f64],
    ) {
        for &channel in &self.active_channels {
            self.receive_attacked(schedule, t, channel as usize, truth, past, received);
        }
    }

    /// Writes into `received` the block of channel `j` its readers receive at time `t`: the truth when it is not
    /// attacked on the current segment, else what the attacking window makes of it (reading only `truth`'s block
    /// of channel `j`, `past` and what the layer holds).
    ///
    /// # Panics
    /// If a replayed channel has no history slot (a simulator bug, not a user error).
    #[inline]
    pub fn receive_channel(
        &self,
        schedule: &AnomalySchedule,
        t: f64,
        channel: usize,
        truth: &[f64],
        past: &impl PastValues,
        received: &mut [f64],
    ) {
        if self.channel_window[channel] == NONE {
            let block = self.state_offsets[channel]..self.state_offsets[channel + 1];
            received[block.clone()].copy_from_slice(&truth[block]);
        } else {
            self.receive_attacked(schedule, t, channel, truth, past, received);
        }
    }

    #[inline]
    fn receive_attacked(
        &self,
        schedule: &AnomalySchedule,
        t: f64,
        channel: usize,
        truth: &[f64],
        past: &impl PastValues,
        received: &mut [f64],
    ) {
        let window_index = self.channel_window[channel] as usize;
        let window = &schedule.windows()[window_index];
        let block = self.state_offsets[channel]..self.state_offsets[channel + 1];
        match window.kind.source() {
            ChannelSource::Delayed(tau) => {
                let slot = self.history_slot[channel];
                assert!(slot != NONE, "replayed channel {channel} has no history");
                past.past(slot as usize, t - tau, &mut received[block.clone()]);
            }
            ChannelSource::Held => received[block.clone()].copy_from_slice(&self.held[block.clone()]),
            ChannelSource::Current => received[block.clone()].copy_from_slice(&truth[block.clone()]),
        }
        for (component, value) in received[block].iter_mut().enumerate() {
            let context = CorruptionContext {
                time: t,
                window_start: window.start,
                window: window_index,
                channel,
                component,
                segment_start: self.segment_start,
            };
            *value = window.kind.corrupt(&context, *value);
        }
    }

    /// The replay time `t − τ` when channel `j` is replayed on the current segment.
    #[inline]
    pub fn replay_time(&self, schedule: &AnomalySchedule, channel: usize, t: f64) -> Option<f64> {
        match self.channel_window[channel] {
            NONE => None,
            w => schedule.windows()[w as usize].delay().map(|tau| t - tau),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{AnomalyWindow, ReplayMode};

    /// A "history" whose slot `s` at time `t` reads `100 s + t`.
    struct Linear;
    impl PastValues for Linear {
        fn past(&self, first_slot: usize, t: f64, out: &mut [f64]) {
            for (k, v) in out.iter_mut().enumerate() {
                *v = 100.0 * (first_slot + k) as f64 + t.max(0.0);
            }
        }
    }

    #[test]
    fn replayed_channels_read_the_past() {
        let schedule =
            AnomalySchedule::new(vec![AnomalyWindow::replay(1.0, 1.0, 0.25, vec![1])], ReplayMode::Measurements, 2)
                .unwrap();
        let plan = SegmentPlan::new(&schedule, 3.0);
        let mut layer = ChannelLayer::new(vec![0, 2, 4], vec![None, Some(0)]);
        let truth = [1.0, 2.0, 3.0, 4.0];
        // Only attacked blocks are written: the rest keeps what it held (here the truth, as a caller mirrors it).
        let mut received = truth;
        layer.begin_segment(&schedule, &plan, plan.segment_at(0.5), &truth);
        layer.receive(&schedule, 0.5, &truth, &Linear, &mut received);
        assert_eq!(received, truth);
        layer.begin_segment(&schedule, &plan, plan.segment_at(1.5), &truth);
        layer.receive(&schedule, 1.5, &truth, &Linear, &mut received);
        assert_eq!(received, [1.0, 2.0, 1.25, 101.25]);
        assert_eq!(layer.replay_time(&schedule, 1, 1.5), Some(1.25));
        assert_eq!(layer.replay_time(&schedule, 0, 1.5), None);
        // Channel by channel: the unattacked one is the truth, whatever the buffer held.
        let mut one_by_one = [-9.0; 4];
        for channel in 0..2 {
            layer.receive_channel(&schedule, 1.5, channel, &truth, &Linear, &mut one_by_one);
        }
        assert_eq!(one_by_one, [1.0, 2.0, 1.25, 101.25]);
        layer.begin_segment(&schedule, &plan, plan.segment_at(2.5), &truth);
        assert!(layer.active_channels().is_empty());
        for channel in 0..2 {
            layer.receive_channel(&schedule, 2.5, channel, &truth, &Linear, &mut received);
        }
        assert_eq!(received, truth);
    }
}
