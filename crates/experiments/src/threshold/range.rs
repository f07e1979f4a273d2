//! The searched range: the hard limits of the parameter (beyond them the schedule is invalid or the run cannot be
//! made), the default range, and the minimum and maximum asked for.

use resilient_simulation::IntegratorChoice;

use super::{SearchMethod, SearchRange, SearchSettings, ThresholdError, ThresholdProblem};
use resilient_anomaly::{ScheduleParameter, Target};
use resilient_text::number;

/// The hard limits of a parameter and the default range, each with what sets it.
pub(super) struct Limits {
    pub(super) hard_low: (f64, String),
    pub(super) low_is_open: bool,
    pub(super) hard_high: (f64, String),
    pub(super) default_low: (f64, String),
    pub(super) default_high: (f64, String),
}

impl ThresholdProblem<'_> {
    /// The hard limits of the parameter (beyond them the schedule is invalid or the run cannot be made), and the
    /// default range: for durations, from the tolerance up to where a window grows into the next window on one of
    /// its channels or reaches the convergence window `[T − 1, T]`; for resting times, from 0 (or where a shifted
    /// window would overlap an earlier one on a channel) up to where the last window reaches the convergence
    /// window; for delays, from the step `dt` (RK4 reads completed steps only) up to 10 × the scenario's τ.
    fn limits(&self, tolerance: f64) -> Result<Limits, ThresholdError> {
        let settings = &self.base.settings();
        let windows = self.base.schedule().windows();
        let settled = settings.horizon - settings.convergence_window;
        let window_text = format!("[{}, {}] s", number::short(settled), number::short(settings.horizon));
        let shares_channel = |a: usize, b: usize| windows[a].channels.iter().find(|c| windows[b].channels.contains(c));
        match self.parameter {
            ScheduleParameter::Duration => {
                let mut hard = (f64::INFINITY, String::new());
                let mut soft = (f64::INFINITY, String::new());
                for a in (0..windows.len()).filter(|&a| self.selected(a)) {
                    for b in a + 1..windows.len() {
                        if let Some(channel) = shares_channel(a, b) {
                            let limit = windows[b].start - windows[a].start;
                            if limit < hard.0 {
                                hard = (
                                    limit,
                                    format!(
                                        "where window {} would grow into window {} on channel {}",
                                        a + 1,
                                        b + 1,
                                        channel + 1
                                    ),
                                );
                            }
                        }
                    }
                    // A window that starts inside the convergence window (or after the horizon) reaches it at any
                    // duration: it sets no limit here.
                    let limit = settled - windows[a].start;
                    if limit > 0.0 && limit < soft.0 {
                        soft =
                            (limit, format!("where window {} would reach the convergence window {window_text}", a + 1));
                    }
                }
                let mut default_high = if soft.0 < hard.0 { soft.clone() } else { hard.clone() };
                if !default_high.0.is_finite() {
                    default_high = (settings.horizon, "the horizon".into());
                }
                Ok(Limits {
                    hard_low: (0.0, "durations are > 0".into()),
                    low_is_open: true,
                    hard_high: hard,
                    default_low: (tolerance, "the tolerance: a window of almost no duration".into()),
                    default_high,
                })
            }
            ScheduleParameter::Resting => match self.target {
                Target::All => {
                    let n = windows.len() as f64;
                    let busy: f64 = windows.iter().map(|w| w.duration).sum();
                    let high = (settled - windows[0].start - busy) / (n - 1.0);
                    Ok(Limits {
                        hard_low: (0.0, "resting times are ≥ 0".into()),
                        low_is_open: false,
                        hard_high: (f64::INFINITY, String::new()),
                        default_low: (0.0, "a resting time of 0".into()),
                        default_high: (
                            high,
                            format!("where the last window would reach the convergence window {window_text}"),
                        ),
                    })
                }
                Target::Window(k) => {
                    let current = windows[k].start - windows[k - 1].end();
                    let mut hard_low = (0.0, "resting times are ≥ 0".to_string());
                    for a in 0..k {
                        for b in k..windows.len() {
                            if let Some(channel) = shares_channel(a, b) {
                                let limit = current + windows[a].end() - windows[b].start;
                                if limit > hard_low.0 {
                                    hard_low = (
                                        limit,
                                        format!(
                                            "where window {} would overlap window {} on channel {}",
                                            b + 1,
                                            a + 1,
                                            channel + 1
                                        ),
                                    );
                                }
                            }
                        }
                    }
                    let later_end = windows[k..].iter().map(|w| w.end()).fold(f64::NEG_INFINITY, f64::max);
                    let high = current + settled - later_end;
                    Ok(Limits {
                        default_low: hard_low.clone(),
                        hard_low,
                        low_is_open: false,
                        hard_high: (f64::INFINITY, String::new()),
                        default_high: (
                            high,
                            format!("where the last window would reach the convergence window {window_text}"),
                        ),
                    })
                }
            },
            ScheduleParameter::Magnitude => self.magnitude_limits(),
            _ => {
                let (low, reason) = match settings.integrator {
                    IntegratorChoice::Rk4 { dt } => (dt, format!("the step dt = {dt} s: RK4 needs τ ≥ dt")),
                    IntegratorChoice::Dp5 { .. } => (tolerance, "the tolerance".to_string()),
                };
                let current = self.current_value()?;
                Ok(Limits {
                    hard_low: (low, reason.clone()),
                    low_is_open: false,
                    hard_high: (f64::INFINITY, String::new()),
                    default_low: (low, reason),
                    default_high: (
                        10.0 * current,
                        format!("the default: 10 × the scenario's τ of {} s", number::short(current)),
                    ),
                })
            }
        }
    }

    /// The range searched with `settings`: the defaults of the limits, or the minimum and maximum given, which must
    /// stay inside the hard limits.
    pub fn range(&self, settings: &SearchSettings) -> Result<SearchRange, ThresholdError> {
        check_settings(settings)?;
        let limits = self.limits(settings.tolerance)?;
        let symbol = self.parameter.symbol();
        let unit = self.parameter.unit();
        let (low, low_reason) = match settings.minimum {
            Some(minimum) => {
                let below = if limits.low_is_open { minimum <= limits.hard_low.0 } else { minimum < limits.hard_low.0 };
                if below {
                    return Err(ThresholdError::Setting {
                        field: "minimum",
                        message: format!(
                            "gives {symbol} = {minimum}{unit}, below the smallest possible value {}{unit} ({})",
                            number::short(limits.hard_low.0),
                            limits.hard_low.1
                        ),
                    });
                }
                (minimum, "the minimum given".to_string())
            }
            None => limits.default_low.clone(),
        };
        let (high, high_reason) = match settings.maximum {
            Some(maximum) => {
                if maximum > limits.hard_high.0 {
                    return Err(ThresholdError::Setting {
                        field: "maximum",
                        message: format!(
                            "gives {symbol} = {maximum}{unit}, beyond {}{unit}, {}",
                            number::short(limits.hard_high.0),
                            limits.hard_high.1
                        ),
                    });
                }
                (maximum, "the maximum given".to_string())
            }
            None => limits.default_high.clone(),
        };
        if high <= low {
            return Err(ThresholdError::Setting {
                field: "range",
                message: format!(
                    "is empty: {symbol} from {}{unit} ({low_reason}) to {}{unit} ({high_reason})",
                    number::short(low),
                    number::short(high)
                ),
            });
        }
        // A limit computed as a difference of starts may land a few ulps past validity: step back onto it.
        let mut high = high;
        for _ in 0..8 {
            if self.scenario_at(high).is_ok() {
                break;
            }
            high = high.next_down();
        }
        let mut low = low;
        for _ in 0..8 {
            if self.scenario_at(low).is_ok() {
                break;
            }
            low = low.next_up();
        }
        self.scenario_at(low)?;
        self.scenario_at(high)?;
        Ok(SearchRange { low, high, low_reason, high_reason })
    }
}

pub(super) fn check_settings(settings: &SearchSettings) -> Result<(), ThresholdError> {
    if !settings.tolerance.is_finite() || settings.tolerance <= 0.0 {
        return Err(ThresholdError::Setting {
            field: "tolerance",
            message: format!("must be a finite number > 0, got {}", settings.tolerance),
        });
    }
    if !(2..=10_000).contains(&settings.points) {
        return Err(ThresholdError::Setting {
            field: "points",
            message: format!("must be between 2 and 10000, got {}", settings.points),
        });
    }
    for (field, value) in [("minimum", settings.minimum), ("maximum", settings.maximum)] {
        if let Some(v) = value
            && !v.is_finite()
        {
            return Err(ThresholdError::Setting { field, message: format!("must be a finite number, got {v}") });
        }
    }
    if let SearchMethod::Dp5Bracket { rtol, .. } = settings.method
        && !(1e-14..1.0).contains(&rtol)
    {
        return Err(ThresholdError::Setting {
            field: "bracket_rtol",
            message: format!("must be a number from 1e-14 to below 1, got {rtol}"),
        });
    }
    Ok(())
}
