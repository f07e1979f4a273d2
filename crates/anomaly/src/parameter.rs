//! The parameters of an anomaly schedule that experiments vary and theorems bound: the number of windows, the start,
//! the durations t_d,h, the resting times t_r,h, the delays τ_h, the attacked channels B_h and the magnitudes of the
//! non-replay kinds (Section II.B), and which windows a change of one of them targets.

use resilient_text::list::words;
use serde::Serialize;

use crate::registry;

/// Which windows a change applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Target {
    /// Every window (for resting times: every resting time between consecutive windows).
    All,
    /// Window `K` only (1-based, in start order); for resting times: the resting time after window `K`.
    Window(usize),
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Target::All => f.write_str("all"),
            Target::Window(k) => write!(f, "{k}"),
        }
    }
}

/// The parameters of an anomaly schedule an experiment can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ScheduleParameter {
    /// The number of windows (the first `N` in start order; more are laid out after the last one).
    Windows,
    /// The start `t_1` of the first window (every window shifts with it).
    Start,
    /// The durations `t_d,h` (starts kept).
    Duration,
    /// The resting times `t_r,h = t_h+1 − (t_h + t_d,h)` (later windows shift).
    Resting,
    /// The replay delays τ_h.
    Delay,
    /// The attacked channel sets `B_h`.
    Channels,
    /// The magnitude of the windows whose kind has one: the kind's strength parameter (a bias offset, a loss
    /// probability, …; see [`MagnitudeDescriptor`](crate::MagnitudeDescriptor) and
    /// [`AnomalyKind::magnitude`](crate::AnomalyKind::magnitude)).
    Magnitude,
}

impl ScheduleParameter {
    /// Every parameter, in the order a [`ScheduleChange`] applies them (and sweep tables list them).
    pub const ALL: [ScheduleParameter; 7] = [
        ScheduleParameter::Windows,
        ScheduleParameter::Start,
        ScheduleParameter::Duration,
        ScheduleParameter::Resting,
        ScheduleParameter::Delay,
        ScheduleParameter::Channels,
        ScheduleParameter::Magnitude,
    ];

    /// The name used in sweep files, on the command line and as a table column.
    pub fn keyword(self) -> &'static str {
        match self {
            ScheduleParameter::Windows => "windows",
            ScheduleParameter::Start => "start",
            ScheduleParameter::Duration => "duration",
            ScheduleParameter::Resting => "resting",
            ScheduleParameter::Delay => "delay",
            ScheduleParameter::Channels => "channels",
            ScheduleParameter::Magnitude => "magnitude",
        }
    }

    /// The unit appended to values in messages (` s` for times, nothing for counts and magnitudes).
    pub fn unit(self) -> &'static str {
        match self {
            ScheduleParameter::Start
            | ScheduleParameter::Duration
            | ScheduleParameter::Resting
            | ScheduleParameter::Delay => " s",
            _ => "",
        }
    }

    /// Parses a keyword.
    pub fn from_keyword(keyword: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.keyword() == keyword)
    }

    /// The paper's symbol (`t_d`, `t_r`, `τ`, …).
    pub fn symbol(self) -> &'static str {
        match self {
            ScheduleParameter::Windows => "N",
            ScheduleParameter::Start => "t_1",
            ScheduleParameter::Duration => "t_d",
            ScheduleParameter::Resting => "t_r",
            ScheduleParameter::Delay => "τ",
            ScheduleParameter::Channels => "B",
            ScheduleParameter::Magnitude => "m",
        }
    }

    /// A label for a plot axis or a report.
    pub fn label(self) -> String {
        match self {
            ScheduleParameter::Windows => "number of anomaly windows N".into(),
            ScheduleParameter::Start => "start of the first window t_1 (s)".into(),
            ScheduleParameter::Duration => "anomaly duration t_d (s)".into(),
            ScheduleParameter::Resting => "resting time t_r (s)".into(),
            ScheduleParameter::Delay => "replay delay τ (s)".into(),
            ScheduleParameter::Channels => "attacked channels B".into(),
            ScheduleParameter::Magnitude => {
                let nouns: Vec<&str> = registry::kinds().iter().filter_map(|k| k.magnitude).map(|m| m.noun).collect();
                format!("anomaly magnitude m ({})", words(&nouns, "or"))
            }
        }
    }

    /// Which windows the parameter changes when nothing is said: every window, except for the resting time, the
    /// one after the first window.
    pub fn default_target(self) -> Target {
        match self {
            ScheduleParameter::Resting => Target::Window(1),
            _ => Target::All,
        }
    }

    /// True when the parameter can be given a window target (`duration`, `resting`, `delay`, `channels`).
    pub fn takes_target(self) -> bool {
        matches!(
            self,
            ScheduleParameter::Duration
                | ScheduleParameter::Resting
                | ScheduleParameter::Delay
                | ScheduleParameter::Channels
                | ScheduleParameter::Magnitude
        )
    }

    /// What a change of this parameter with `target` does, in words.
    pub fn describe(self, target: Target) -> String {
        match (self, target) {
            (ScheduleParameter::Windows, _) => "the number of anomaly windows".into(),
            (ScheduleParameter::Start, _) => "the start of the first window (all windows shift with it)".into(),
            (ScheduleParameter::Duration, Target::All) => "the duration of every window (starts kept)".into(),
            (ScheduleParameter::Duration, Target::Window(k)) => format!("the duration of window {k} (starts kept)"),
            (ScheduleParameter::Resting, Target::All) => {
                "every resting time (the windows laid out one after the other)".into()
            }
            (ScheduleParameter::Resting, Target::Window(k)) => {
                format!("the resting time after window {k} (the later windows shift with it)")
            }
            (ScheduleParameter::Delay, Target::All) => "the delay τ of every replay window".into(),
            (ScheduleParameter::Delay, Target::Window(k)) => format!("the delay τ of window {k}"),
            (ScheduleParameter::Channels, Target::All) => "the attacked channels of every window".into(),
            (ScheduleParameter::Channels, Target::Window(k)) => format!("the attacked channels of window {k}"),
            (ScheduleParameter::Magnitude, Target::All) => {
                format!("the magnitude of every window that has one ({})", registry::names_with_magnitude().join(", "))
            }
            (ScheduleParameter::Magnitude, Target::Window(k)) => format!("the magnitude of window {k}"),
        }
    }
}
