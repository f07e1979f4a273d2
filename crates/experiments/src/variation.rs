//! Changing a scenario's anomaly schedule: durations, resting times, delays, attacked channels, magnitudes, the
//! number of windows and the start time.
//!
//! A [`ScheduleChange`] rebuilds the schedule from modified [`AnomalyWindow`]s through [`AnomalySchedule::new`], so
//! every changed schedule is validated like a hand-written one (no overlap on a channel, positive durations and
//! delays, known channels) and keeps the base schedule's replay mode. Windows are numbered from 1 in start order,
//! the order in which [`AnomalySchedule::windows`] lists them.

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, Replay, ScheduleError, Target, registry};
use resilient_text::list::words;

/// `1 window` or `3 windows, numbered 1–3`.
fn schedule_windows(count: usize) -> String {
    if count == 1 { "1 window".into() } else { format!("{count} windows, numbered 1–{count}") }
}

/// Why a change cannot be applied to a schedule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VariationError {
    /// The base schedule has no window to change.
    #[error("the scenario has no anomaly window, so there is no {0} to change")]
    NoWindows(&'static str),
    /// A window number is out of range.
    #[error("{parameter}: window {window} does not exist (the schedule has {})", schedule_windows(*.count))]
    NoSuchWindow {
        /// The parameter.
        parameter: &'static str,
        /// The 1-based window asked for.
        window: usize,
        /// Windows in the schedule.
        count: usize,
    },
    /// The resting time after the last window does not exist.
    #[error(
        "resting: window {window} is the last window, so no resting time follows it ({})",
        if *.last == 1 { "a resting time follows window 1 only".to_string() } else { format!("resting times follow windows 1–{}", .last) }
    )]
    NoRestingTime {
        /// The 1-based window asked for.
        window: usize,
        /// The last window with a resting time after it.
        last: usize,
    },
    /// A delay was asked of a window that does not replay.
    #[error("delay: window {window} is a `{kind}` window, not a replay: it has no delay τ")]
    NotReplay {
        /// The 1-based window.
        window: usize,
        /// Its kind.
        kind: &'static str,
    },
    /// No window replays.
    #[error("delay: no window of the scenario is a replay, so there is no delay τ to change")]
    NoReplayWindow,
    /// A magnitude was asked of a window whose kind has none.
    #[error(
        "magnitude: window {window} is a `{kind}` window, which has no magnitude ({} do)",
        words(&registry::names_with_magnitude(), "and")
    )]
    NoMagnitude {
        /// The 1-based window.
        window: usize,
        /// Its kind.
        kind: &'static str,
    },
    /// No window has a magnitude.
    #[error(
        "magnitude: no window of the scenario is a {} window, so there is no magnitude to change",
        words(&registry::names_with_magnitude(), "or")
    )]
    NoMagnitudeWindow,
    /// The number of windows is zero.
    #[error("windows: the number of windows must be at least 1, got 0")]
    ZeroWindows,
    /// More windows were asked of a schedule that gives no resting time to lay them out with.
    #[error(
        "windows: cannot lay out {asked} windows after a schedule of one window without a resting time; also vary `resting` with every window as target"
    )]
    CannotExtend {
        /// Windows asked for.
        asked: usize,
    },
    /// The changed schedule is invalid.
    #[error("{0}")]
    Schedule(#[from] ScheduleError),
    /// The changed schedule does not fit the scenario's settings (e.g. a delay below the RK4 step).
    #[error("{0}")]
    Scenario(#[from] resilient_simulation::ScenarioError),
}

impl VariationError {
    /// The schedule parameter whose change failed (its keyword: `duration`, `resting`, …), when one is at fault.
    pub fn parameter(&self) -> Option<&'static str> {
        match self {
            VariationError::NoSuchWindow { parameter, .. } => Some(parameter),
            VariationError::NoRestingTime { .. } => Some("resting"),
            VariationError::NotReplay { .. } | VariationError::NoReplayWindow => Some("delay"),
            VariationError::NoMagnitude { .. } | VariationError::NoMagnitudeWindow => Some("magnitude"),
            VariationError::ZeroWindows | VariationError::CannotExtend { .. } => Some("windows"),
            VariationError::NoWindows(_) | VariationError::Schedule(_) | VariationError::Scenario(_) => None,
        }
    }
}

/// Changes to a base schedule, applied in a fixed order: the number of windows, the start, the durations, the
/// resting times, the delays, the channels (the order of [`ScheduleParameter::ALL`](resilient_anomaly::ScheduleParameter::ALL)).
///
/// * `windows = N` keeps the first `N` windows; more are laid out after the last one, each a copy of the last
///   window starting one (last) resting time after the previous end;
/// * `start` shifts every window so the first starts at `t_1`;
/// * `duration` sets `t_d,h` keeping the starts;
/// * `resting` with [`Target::Window`]`(K)` sets the resting time after window `K`, shifting every later window
///   by the same amount; with [`Target::All`] it lays the windows out one after the other, every resting time
///   equal;
/// * `delay` sets τ_h of replay windows; `channels` sets `B_h` (0-based channel numbers).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScheduleChange {
    /// The number of windows `N`.
    pub windows: Option<usize>,
    /// The start `t_1` of the first window.
    pub start: Option<f64>,
    /// The duration `t_d` and the windows it applies to.
    pub duration: Option<(f64, Target)>,
    /// The resting time `t_r` and the resting times it applies to.
    pub resting: Option<(f64, Target)>,
    /// The delay τ and the windows it applies to.
    pub delay: Option<(f64, Target)>,
    /// The attacked channels (0-based) and the windows they apply to.
    pub channels: Option<(Vec<usize>, Target)>,
    /// The magnitude of non-replay windows and the windows it applies to.
    pub magnitude: Option<(f64, Target)>,
}

fn check_window(parameter: &'static str, target: Target, count: usize) -> Result<(), VariationError> {
    match target {
        Target::Window(k) if k == 0 || k > count => Err(VariationError::NoSuchWindow { parameter, window: k, count }),
        _ => Ok(()),
    }
}

fn selected(target: Target, index: usize) -> bool {
    match target {
        Target::All => true,
        Target::Window(k) => index + 1 == k,
    }
}

impl ScheduleChange {
    /// True when nothing changes.
    pub fn is_empty(&self) -> bool {
        *self == ScheduleChange::default()
    }

    /// The changed schedule, validated, with the base schedule's replay mode.
    pub fn apply(&self, base: &AnomalySchedule, channel_count: usize) -> Result<AnomalySchedule, VariationError> {
        let mut windows: Vec<AnomalyWindow> = base.windows().to_vec();
        if let Some(count) = self.windows {
            if count == 0 {
                return Err(VariationError::ZeroWindows);
            }
            if windows.is_empty() {
                return Err(VariationError::NoWindows("window to repeat"));
            }
            if count < windows.len() {
                windows.truncate(count);
            } else if count > windows.len() {
                let gap = match (windows.len(), self.resting) {
                    (n, _) if n >= 2 => windows[n - 1].start - windows[n - 2].end(),
                    (_, Some((resting, Target::All))) => resting,
                    _ => return Err(VariationError::CannotExtend { asked: count }),
                };
                let template = windows.last().expect("non-empty").clone();
                while windows.len() < count {
                    let previous_end = windows.last().expect("non-empty").end();
                    windows.push(AnomalyWindow { start: previous_end + gap, ..template.clone() });
                }
            }
        }
        if let Some(start) = self.start {
            let first = windows.first().ok_or(VariationError::NoWindows("start"))?.start;
            let shift = start - first;
            for (h, window) in windows.iter_mut().enumerate() {
                // The first window lands exactly on the value asked for.
                window.start = if h == 0 { start } else { window.start + shift };
            }
        }
        if let Some((duration, target)) = self.duration {
            if windows.is_empty() {
                return Err(VariationError::NoWindows("duration"));
            }
            check_window("duration", target, windows.len())?;
            for (h, window) in windows.iter_mut().enumerate() {
                if selected(target, h) {
                    window.duration = duration;
                }
            }
        }
        if let Some((resting, target)) = self.resting {
            if windows.len() < 2 {
                return Err(VariationError::NoWindows("resting time (it needs two windows)"));
            }
            match target {
                Target::All => {
                    for h in 1..windows.len() {
                        windows[h].start = windows[h - 1].end() + resting;
                    }
                }
                Target::Window(k) => {
                    if k == 0 || k > windows.len() {
                        return Err(VariationError::NoSuchWindow {
                            parameter: "resting",
                            window: k,
                            count: windows.len(),
                        });
                    }
                    if k == windows.len() {
                        return Err(VariationError::NoRestingTime { window: k, last: k - 1 });
                    }
                    let old = windows[k].start - windows[k - 1].end();
                    let shift = resting - old;
                    let next_start = windows[k - 1].end() + resting;
                    for (h, window) in windows.iter_mut().enumerate().skip(k) {
                        window.start = if h == k { next_start } else { window.start + shift };
                    }
                }
            }
        }
        if let Some((delay, target)) = self.delay {
            if windows.is_empty() {
                return Err(VariationError::NoWindows("delay"));
            }
            check_window("delay", target, windows.len())?;
            let mut changed = 0;
            for (h, window) in windows.iter_mut().enumerate() {
                if !selected(target, h) {
                    continue;
                }
                if !window.kind.is_replay() {
                    if target == Target::All {
                        continue;
                    }
                    return Err(VariationError::NotReplay { window: h + 1, kind: window.kind.name() });
                }
                window.kind = Arc::new(Replay { delay });
                changed += 1;
            }
            if changed == 0 {
                return Err(VariationError::NoReplayWindow);
            }
        }
        if let Some((channels, target)) = &self.channels {
            if windows.is_empty() {
                return Err(VariationError::NoWindows("channel set"));
            }
            check_window("channels", *target, windows.len())?;
            for (h, window) in windows.iter_mut().enumerate() {
                if selected(*target, h) {
                    window.channels = channels.clone();
                }
            }
        }
        if let Some((magnitude, target)) = self.magnitude {
            if windows.is_empty() {
                return Err(VariationError::NoWindows("magnitude"));
            }
            check_window("magnitude", target, windows.len())?;
            let mut changed = 0;
            for (h, window) in windows.iter_mut().enumerate() {
                if !selected(target, h) {
                    continue;
                }
                match window.kind.with_magnitude(magnitude) {
                    Some(kind) => {
                        window.kind = kind;
                        changed += 1;
                    }
                    None if target == Target::All => {}
                    None => return Err(VariationError::NoMagnitude { window: h + 1, kind: window.kind.name() }),
                }
            }
            if changed == 0 {
                return Err(VariationError::NoMagnitudeWindow);
            }
        }
        Ok(AnomalySchedule::new(windows, base.replay_mode(), channel_count)?)
    }
}

/// The channels as text, 1-based, separated by `;` (`1;2;3`), as in sweep tables.
pub fn channels_text(channels: &[usize]) -> String {
    channels.iter().map(|c| (c + 1).to_string()).collect::<Vec<_>>().join(";")
}

#[cfg(test)]
mod tests {
    use super::*;
    use resilient_anomaly::ReplayMode;

    fn schedule() -> AnomalySchedule {
        AnomalySchedule::new(
            vec![
                AnomalyWindow::replay(1.0, 0.5, 0.2, vec![0, 1]),
                AnomalyWindow::replay(3.0, 0.5, 0.2, vec![0]),
                AnomalyWindow::replay(5.0, 1.0, 0.2, vec![1]),
            ],
            ReplayMode::Controller,
            3,
        )
        .unwrap()
    }

    fn starts(s: &AnomalySchedule) -> Vec<f64> {
        s.windows().iter().map(|w| w.start).collect()
    }

    #[test]
    fn magnitudes_change_the_windows_that_have_one() {
        use resilient_anomaly::{Bias, ComponentValues, Hold};
        let windows = vec![
            AnomalyWindow::replay(1.0, 0.5, 0.2, vec![0]),
            AnomalyWindow {
                start: 2.0,
                duration: 0.5,
                channels: vec![1],
                kind: Arc::new(Bias { offsets: ComponentValues(vec![0.1, -0.3]) }),
            },
            AnomalyWindow { start: 3.0, duration: 0.5, channels: vec![0], kind: Arc::new(Hold) },
        ];
        let base = AnomalySchedule::new(windows, ReplayMode::Measurements, 2).unwrap();
        assert_eq!(base.windows()[1].kind.magnitude(), Some(("offset", -0.3)), "the largest in magnitude");
        let changed =
            ScheduleChange { magnitude: Some((0.7, Target::All)), ..Default::default() }.apply(&base, 2).unwrap();
        assert_eq!(changed.windows()[1].kind.magnitude(), Some(("offset", 0.7)));
        assert_eq!(changed.windows()[1].kind.parameters(), vec![("offset".to_string(), 0.7)]);
        assert_eq!(changed.windows()[0].delay(), Some(0.2), "the replay is untouched");
        let err = ScheduleChange { magnitude: Some((0.7, Target::Window(3))), ..Default::default() }
            .apply(&base, 2)
            .unwrap_err();
        assert_eq!(err, VariationError::NoMagnitude { window: 3, kind: "hold" });
        let replay_only = schedule();
        let err = ScheduleChange { magnitude: Some((0.7, Target::All)), ..Default::default() }
            .apply(&replay_only, 3)
            .unwrap_err();
        assert_eq!(err, VariationError::NoMagnitudeWindow);
    }

    #[test]
    fn durations_keep_the_starts() {
        let all = ScheduleChange { duration: Some((0.8, Target::All)), ..Default::default() }.apply(&schedule(), 3);
        let all = all.unwrap();
        assert_eq!(starts(&all), [1.0, 3.0, 5.0]);
        assert!(all.windows().iter().all(|w| w.duration == 0.8));
        assert_eq!(all.replay_mode(), ReplayMode::Controller, "the replay mode is kept");
        let one = ScheduleChange { duration: Some((1.5, Target::Window(2))), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap();
        let durations: Vec<f64> = one.windows().iter().map(|w| w.duration).collect();
        assert_eq!(durations, [0.5, 1.5, 1.0]);
        // Window 1 growing into window 2 on channel 1 is refused by the schedule's own validation.
        let err = ScheduleChange { duration: Some((2.5, Target::All)), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap_err();
        assert!(matches!(err, VariationError::Schedule(ScheduleError::Overlap { channel: 1, .. })), "{err}");
        let err = ScheduleChange { duration: Some((1.0, Target::Window(4))), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap_err();
        assert_eq!(err.to_string(), "duration: window 4 does not exist (the schedule has 3 windows, numbered 1–3)");
    }

    #[test]
    fn resting_time_after_one_window_shifts_the_later_ones() {
        // Resting after window 1 was 3.0 − 1.5 = 1.5; set it to 0.25: windows 2 and 3 move 1.25 s earlier.
        let changed = ScheduleChange { resting: Some((0.25, Target::Window(1))), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap();
        assert_eq!(starts(&changed), [1.0, 1.75, 3.75]);
        let rest = changed.resting_times();
        assert!((rest[0] - 0.25).abs() < 1e-15 && (rest[1] - 1.5).abs() < 1e-15, "{rest:?}");
        let err = ScheduleChange { resting: Some((1.0, Target::Window(3))), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap_err();
        assert!(err.to_string().contains("window 3 is the last window"), "{err}");
    }

    #[test]
    fn resting_time_for_all_lays_the_windows_out() {
        let changed = ScheduleChange {
            duration: Some((1.0, Target::All)),
            resting: Some((2.0, Target::All)),
            ..Default::default()
        }
        .apply(&schedule(), 3)
        .unwrap();
        assert_eq!(starts(&changed), [1.0, 4.0, 7.0]);
    }

    #[test]
    fn window_count_start_delay_and_channels() {
        let more = ScheduleChange { windows: Some(5), ..Default::default() }.apply(&schedule(), 3).unwrap();
        // The last resting time is 5 − 3.5 = 1.5; copies of window 3 (1 s long) follow at that spacing.
        assert_eq!(starts(&more), [1.0, 3.0, 5.0, 7.5, 10.0]);
        assert_eq!(more.windows()[4].channels, vec![1]);
        let fewer = ScheduleChange { windows: Some(1), ..Default::default() }.apply(&schedule(), 3).unwrap();
        assert_eq!(starts(&fewer), [1.0]);
        let shifted = ScheduleChange { start: Some(0.5), ..Default::default() }.apply(&schedule(), 3).unwrap();
        assert_eq!(starts(&shifted), [0.5, 2.5, 4.5]);
        let delayed = ScheduleChange { delay: Some((0.05, Target::Window(3))), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap();
        let delays: Vec<f64> = delayed.windows().iter().map(|w| w.delay().unwrap()).collect();
        assert_eq!(delays, [0.2, 0.2, 0.05]);
        let channels = ScheduleChange { channels: Some((vec![2], Target::All)), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap();
        assert!(channels.windows().iter().all(|w| w.channels == vec![2]));
        assert_eq!(channels_text(&[0, 1, 3]), "1;2;4");
        let err = ScheduleChange { channels: Some((vec![5], Target::All)), ..Default::default() }
            .apply(&schedule(), 3)
            .unwrap_err();
        assert!(err.to_string().contains("channel 6 does not exist"), "{err}");
        let single =
            AnomalySchedule::new(vec![AnomalyWindow::replay(1.0, 0.5, 0.2, vec![0])], ReplayMode::Measurements, 1)
                .unwrap();
        let err = ScheduleChange { windows: Some(3), ..Default::default() }.apply(&single, 1).unwrap_err();
        assert!(matches!(err, VariationError::CannotExtend { asked: 3 }));
        let laid = ScheduleChange { windows: Some(3), resting: Some((1.0, Target::All)), ..Default::default() }
            .apply(&single, 1)
            .unwrap();
        assert_eq!(starts(&laid), [1.0, 2.5, 4.0]);
    }
}
