//! Anomaly windows and the validated schedule.

use std::sync::Arc;

use crate::kind::{AnomalyKind, ChannelSource};
use crate::kinds::replay::Replay;

/// One anomaly window `h`: during `[start, start + duration)` the `channels` (`B_h`) deliver what `kind` makes of
/// the truth (Section II.B).
#[derive(Debug, Clone)]
pub struct AnomalyWindow {
    /// `t_h` in seconds.
    pub start: f64,
    /// `t_d,h` in seconds.
    pub duration: f64,
    /// The attacked channels `B_h` (0-based subsystem indices).
    pub channels: Vec<usize>,
    /// What the attacked channels deliver.
    pub kind: Arc<dyn AnomalyKind>,
}

impl AnomalyWindow {
    /// A replay window (the paper's anomaly) with delay τ.
    pub fn replay(start: f64, duration: f64, delay: f64, channels: Vec<usize>) -> Self {
        Self { start, duration, channels, kind: Arc::new(Replay { delay }) }
    }

    /// `t_h + t_d,h`.
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }

    /// True when `t ∈ [t_h, t_h + t_d,h)`.
    pub fn is_active(&self, t: f64) -> bool {
        self.start <= t && t < self.end()
    }

    /// The replay delay τ_h, if the window reads the past.
    pub fn delay(&self) -> Option<f64> {
        match self.kind.source() {
            ChannelSource::Delayed(tau) => Some(tau),
            ChannelSource::Current | ChannelSource::Held => None,
        }
    }
}

/// How an attacked subsystem's controller uses the replayed data (docs/model.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReplayMode {
    /// The default: every reader of an attacked channel receives the replayed states; the controllers' own θ̂, λ̂
    /// stay current.
    #[default]
    Measurements,
    /// Eq. 25 read literally: an attacked subsystem's control is `ū_i(t − τ_h)`, computed with the replayed states
    /// and its estimates θ̂_i, λ̂_i as they were τ_h ago; its update laws are `φ_i(t − τ_h)`, `ϕ_i(t − τ_h)`.
    Controller,
}

impl ReplayMode {
    /// `measurements` or `controller`.
    pub fn keyword(self) -> &'static str {
        match self {
            ReplayMode::Measurements => "measurements",
            ReplayMode::Controller => "controller",
        }
    }

    /// Parses `measurements` or `controller`.
    pub fn from_keyword(keyword: &str) -> Option<Self> {
        match keyword {
            "measurements" => Some(ReplayMode::Measurements),
            "controller" => Some(ReplayMode::Controller),
            _ => None,
        }
    }
}

/// Why a schedule is invalid. Window numbers are 1-based, in the order the windows were given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScheduleError {
    /// A field is NaN or infinite.
    #[error("anomaly window {window}: `{field}` must be a finite number, got {value}")]
    NonFinite {
        /// 1-based window number.
        window: usize,
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// The start is negative.
    #[error("anomaly window {window}: `start` must be ≥ 0, got {start}")]
    NegativeStart {
        /// 1-based window number.
        window: usize,
        /// The start.
        start: f64,
    },
    /// The duration is not positive.
    #[error("anomaly window {window}: `duration` must be > 0, got {duration}")]
    NonPositiveDuration {
        /// 1-based window number.
        window: usize,
        /// The duration.
        duration: f64,
    },
    /// The delay τ is not positive.
    #[error("anomaly window {window}: `delay` must be > 0, got {delay}")]
    NonPositiveDelay {
        /// 1-based window number.
        window: usize,
        /// The delay.
        delay: f64,
    },
    /// A kind parameter is out of range.
    #[error("anomaly window {window} ({field}): {message}")]
    InvalidParameter {
        /// 1-based window number.
        window: usize,
        /// The kind.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// No channel is attacked.
    #[error("anomaly window {window}: `channels` is empty; a window attacks at least one channel")]
    NoChannels {
        /// 1-based window number.
        window: usize,
    },
    /// A channel does not exist.
    #[error(
        "anomaly window {window}: channel {channel} does not exist (the network has {count} subsystems, channels 1–{count})"
    )]
    UnknownChannel {
        /// 1-based window number.
        window: usize,
        /// 1-based channel.
        channel: usize,
        /// Number of channels.
        count: usize,
    },
    /// A channel is listed twice in one window.
    #[error("anomaly window {window}: channel {channel} is listed twice")]
    DuplicateChannel {
        /// 1-based window number.
        window: usize,
        /// 1-based channel.
        channel: usize,
    },
    /// Two windows overlap on one channel.
    #[error(
        "anomaly windows {first} [{first_start} s, {first_end} s) and {second} [{second_start} s, {second_end} s) overlap on channel {channel}; windows on one channel must not overlap"
    )]
    Overlap {
        /// 1-based channel.
        channel: usize,
        /// 1-based number of the earlier window.
        first: usize,
        /// Its start.
        first_start: f64,
        /// Its end.
        first_end: f64,
        /// 1-based number of the later window.
        second: usize,
        /// Its start.
        second_start: f64,
        /// Its end.
        second_end: f64,
    },
}

/// A validated set of anomaly windows, sorted by start, and the replay mode.
#[derive(Debug, Clone, Default)]
pub struct AnomalySchedule {
    windows: Vec<AnomalyWindow>,
    replay_mode: ReplayMode,
}

impl AnomalySchedule {
    /// No anomaly.
    pub fn none() -> Self {
        Self::default()
    }

    /// Validates `windows` for a network of `channel_count` subsystems and sorts them by start (stable).
    pub fn new(
        mut windows: Vec<AnomalyWindow>,
        replay_mode: ReplayMode,
        channel_count: usize,
    ) -> Result<Self, ScheduleError> {
        for (index, window) in windows.iter().enumerate() {
            let number = index + 1;
            for (field, value) in [("start", window.start), ("duration", window.duration)] {
                if !value.is_finite() {
                    return Err(ScheduleError::NonFinite { window: number, field, value });
                }
            }
            if window.start < 0.0 {
                return Err(ScheduleError::NegativeStart { window: number, start: window.start });
            }
            if window.duration <= 0.0 {
                return Err(ScheduleError::NonPositiveDuration { window: number, duration: window.duration });
            }
            if let Some(delay) = window.delay() {
                if !delay.is_finite() {
                    return Err(ScheduleError::NonFinite { window: number, field: "delay", value: delay });
                }
                if delay <= 0.0 {
                    return Err(ScheduleError::NonPositiveDelay { window: number, delay });
                }
            }
            for (field, value) in window.kind.parameters() {
                if !value.is_finite() {
                    return Err(ScheduleError::InvalidParameter {
                        window: number,
                        field: window.kind.name(),
                        message: format!("parameter `{field}` must be a finite number, got {value}"),
                    });
                }
            }
            if window.channels.is_empty() {
                return Err(ScheduleError::NoChannels { window: number });
            }
            for (position, &channel) in window.channels.iter().enumerate() {
                if channel >= channel_count {
                    return Err(ScheduleError::UnknownChannel {
                        window: number,
                        channel: channel + 1,
                        count: channel_count,
                    });
                }
                if window.channels[..position].contains(&channel) {
                    return Err(ScheduleError::DuplicateChannel { window: number, channel: channel + 1 });
                }
            }
        }
        // Overlap on a channel: sort by start, then compare each window with the last one seen on each channel.
        let mut order: Vec<usize> = (0..windows.len()).collect();
        order.sort_by(|&a, &b| windows[a].start.total_cmp(&windows[b].start));
        let mut last_on_channel: Vec<Option<usize>> = vec![None; channel_count];
        for &index in &order {
            let window = &windows[index];
            for &channel in &window.channels {
                if let Some(previous) = last_on_channel[channel] {
                    let earlier = &windows[previous];
                    if window.start < earlier.end() {
                        return Err(ScheduleError::Overlap {
                            channel: channel + 1,
                            first: previous + 1,
                            first_start: earlier.start,
                            first_end: earlier.end(),
                            second: index + 1,
                            second_start: window.start,
                            second_end: window.end(),
                        });
                    }
                }
                last_on_channel[channel] = Some(index);
            }
        }
        let mut sorted: Vec<Option<AnomalyWindow>> = windows.drain(..).map(Some).collect();
        let windows = order.iter().map(|&i| sorted[i].take().expect("each index once")).collect();
        Ok(Self { windows, replay_mode })
    }

    /// The windows, sorted by start.
    pub fn windows(&self) -> &[AnomalyWindow] {
        &self.windows
    }

    /// True when there is no window.
    pub fn is_empty(&self) -> bool {
        self.windows.is_empty()
    }

    /// The replay mode.
    pub fn replay_mode(&self) -> ReplayMode {
        self.replay_mode
    }

    /// Sets the replay mode.
    pub fn set_replay_mode(&mut self, mode: ReplayMode) {
        self.replay_mode = mode;
    }

    /// The anomaly flag `J(t)` of Section V: true when any window is active at `t`.
    pub fn flag(&self, t: f64) -> bool {
        self.windows.iter().any(|w| w.is_active(t))
    }

    /// The resting times `t_r,h = t_h+1 − (t_h + t_d,h)` between consecutive windows (in start order). Negative
    /// when windows on different channels overlap in time.
    pub fn resting_times(&self) -> Vec<f64> {
        self.windows.windows(2).map(|pair| pair[1].start - pair[0].end()).collect()
    }

    /// The largest replay delay τ_max (0 without replay).
    pub fn max_delay(&self) -> f64 {
        self.windows.iter().filter_map(|w| w.delay()).fold(0.0, f64::max)
    }

    /// The smallest replay delay (None without replay).
    pub fn min_delay(&self) -> Option<f64> {
        self.windows.iter().filter_map(|w| w.delay()).reduce(f64::min)
    }

    /// Channels attacked by windows that read the past (they need a history), sorted.
    pub fn delayed_channels(&self) -> Vec<usize> {
        let mut channels: Vec<usize> =
            self.windows.iter().filter(|w| w.delay().is_some()).flat_map(|w| w.channels.iter().copied()).collect();
        channels.sort_unstable();
        channels.dedup();
        channels
    }

    /// Every attacked channel, sorted.
    pub fn attacked_channels(&self) -> Vec<usize> {
        let mut channels: Vec<usize> = self.windows.iter().flat_map(|w| w.channels.iter().copied()).collect();
        channels.sort_unstable();
        channels.dedup();
        channels
    }

    /// Checks every window's kind against the orders of the channels it attacks (`orders[j]` = order of channel
    /// `j`), e.g. one offset per state.
    pub fn check_orders(&self, orders: &[usize]) -> Result<(), ScheduleError> {
        for (index, window) in self.windows.iter().enumerate() {
            for &channel in &window.channels {
                window.kind.check_order(orders[channel]).map_err(|message| ScheduleError::InvalidParameter {
                    window: index + 1,
                    field: window.kind.name(),
                    message,
                })?;
            }
        }
        Ok(())
    }

    /// True when every window is a replay (Theorems 1–2 apply only then).
    pub fn is_replay_only(&self) -> bool {
        self.windows.iter().all(|w| w.kind.is_replay())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn replay(start: f64, duration: f64, channels: Vec<usize>) -> AnomalyWindow {
        AnomalyWindow::replay(start, duration, 0.18, channels)
    }

    #[test]
    fn sorts_and_reports_resting_times() {
        let schedule = AnomalySchedule::new(
            vec![replay(9.0, 1.85, vec![0]), replay(2.3, 1.2, vec![0])],
            ReplayMode::Measurements,
            4,
        )
        .unwrap();
        assert_eq!(schedule.windows()[0].start, 2.3);
        let rest = schedule.resting_times();
        assert_eq!(rest.len(), 1);
        assert!((rest[0] - 5.5).abs() < 1e-12);
        assert!(schedule.flag(2.3));
        assert!(schedule.flag(3.49));
        assert!(!schedule.flag(3.5), "windows are half-open");
        assert!(!schedule.flag(1.0));
        assert_eq!(schedule.max_delay(), 0.18);
    }

    #[test]
    fn rejects_overlap_on_a_channel_only() {
        let err = AnomalySchedule::new(
            vec![replay(1.0, 1.0, vec![0, 1]), replay(1.5, 1.0, vec![1])],
            ReplayMode::Measurements,
            2,
        )
        .unwrap_err();
        assert!(matches!(err, ScheduleError::Overlap { channel: 2, first: 1, second: 2, .. }), "{err}");
        // Different channels may overlap in time; touching windows on one channel are fine.
        assert!(
            AnomalySchedule::new(
                vec![replay(1.0, 1.0, vec![0]), replay(1.5, 1.0, vec![1])],
                ReplayMode::Measurements,
                2
            )
            .is_ok()
        );
        assert!(
            AnomalySchedule::new(
                vec![replay(1.0, 1.0, vec![0]), replay(2.0, 1.0, vec![0])],
                ReplayMode::Measurements,
                2
            )
            .is_ok()
        );
    }

    #[test]
    fn rejects_bad_windows() {
        let cases: Vec<(AnomalyWindow, &str)> = vec![
            (replay(-1.0, 1.0, vec![0]), "start"),
            (replay(1.0, 0.0, vec![0]), "duration"),
            (replay(f64::NAN, 1.0, vec![0]), "finite"),
            (AnomalyWindow::replay(1.0, 1.0, 0.0, vec![0]), "delay"),
            (AnomalyWindow::replay(1.0, 1.0, f64::INFINITY, vec![0]), "finite"),
            (replay(1.0, 1.0, vec![]), "empty"),
            (replay(1.0, 1.0, vec![5]), "does not exist"),
            (replay(1.0, 1.0, vec![0, 0]), "twice"),
        ];
        for (window, fragment) in cases {
            let err = AnomalySchedule::new(vec![window], ReplayMode::Measurements, 2).unwrap_err().to_string();
            assert!(err.contains(fragment), "{err} should mention {fragment}");
        }
    }
}
