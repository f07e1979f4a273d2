//! A progress bar for one long run: simulated time and ETA on a terminal's standard error, shown once the run has
//! taken about a second, never when standard error is piped or redirected.

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use resilient_simulation::{Sample, SampleObserver};

/// Runs shorter than this show no bar.
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Watches a run's samples and moves a bar over its horizon (in milliseconds of simulated time).
pub struct RunProgress {
    bar: Option<ProgressBar>,
    start: Instant,
    shown: bool,
}

impl RunProgress {
    /// A bar over `[0, horizon]` when standard error is a terminal, else nothing.
    pub fn new(horizon: f64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(Some((horizon * 1e3).round() as u64), ProgressDrawTarget::hidden());
            let template = "{bar:30} t = {msg} s simulated, {elapsed} elapsed, ETA {eta}";
            if let Ok(style) = ProgressStyle::with_template(template) {
                bar.set_style(style);
            }
            bar
        });
        Self { bar, start: Instant::now(), shown: false }
    }

    /// Removes the bar (before the run's table is printed).
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl SampleObserver for RunProgress {
    fn observe(&mut self, sample: &Sample<'_>) -> ControlFlow<()> {
        if let Some(bar) = &self.bar {
            if !self.shown && self.start.elapsed() >= SHOW_AFTER {
                bar.set_draw_target(ProgressDrawTarget::stderr());
                self.shown = true;
            }
            bar.set_position((sample.time() * 1e3).round() as u64);
            if self.shown {
                bar.set_message(format!("{:.2}", sample.time()));
            }
        }
        ControlFlow::Continue(())
    }

    fn needs_state(&self) -> bool {
        false
    }
}
