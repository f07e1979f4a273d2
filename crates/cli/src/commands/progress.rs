//! Progress bars where people wait: one long run's simulated time (`simulate`), the stages of a bounds analysis on a
//! large network (`bounds`). Drawn on a terminal's standard error once the work has taken about a second, never
//! when standard error is piped or redirected.

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use resilient_bounds::{AnalysisProgress, AnalysisStage};
use resilient_simulation::{Sample, SampleObserver};

/// Work shorter than this shows no bar.
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// A bar that stays hidden for its first [`SHOW_AFTER`], and is absent unless standard error is a terminal.
struct DelayedBar {
    bar: Option<ProgressBar>,
    start: Instant,
    shown: AtomicBool,
}

impl DelayedBar {
    fn new(total: u64, template: &str) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
            if let Ok(style) = ProgressStyle::with_template(template) {
                bar.set_style(style);
            }
            bar
        });
        Self { bar, start: Instant::now(), shown: AtomicBool::new(false) }
    }

    /// Moves the bar to `position`; the bar, while it is visible.
    fn update(&self, position: u64) -> Option<&ProgressBar> {
        let bar = self.bar.as_ref()?;
        let shown = self.shown.load(Ordering::Relaxed);
        if !shown && self.start.elapsed() >= SHOW_AFTER && !self.shown.swap(true, Ordering::Relaxed) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_position(position);
        shown.then_some(bar)
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Watches a run's samples and moves a bar over its horizon (in milliseconds of simulated time).
pub struct RunProgress(DelayedBar);

impl RunProgress {
    /// A bar over `[0, horizon]` when standard error is a terminal, else nothing.
    pub fn new(horizon: f64) -> Self {
        let template = "{bar:30} t = {msg} s simulated, {elapsed} elapsed, ETA {eta}";
        Self(DelayedBar::new((horizon * 1e3).round() as u64, template))
    }

    /// Removes the bar (before the run's table is printed).
    pub fn finish(&self) {
        self.0.finish();
    }
}

impl SampleObserver for RunProgress {
    fn observe(&mut self, sample: &Sample<'_>) -> ControlFlow<()> {
        let time = sample.time();
        if let Some(bar) = self.0.update((time * 1e3).round() as u64) {
            bar.set_message(format!("{time:.2}"));
        }
        ControlFlow::Continue(())
    }

    fn needs_state(&self) -> bool {
        false
    }
}

/// The stages of a bounds analysis, one after the other on one bar: `Lipschitz estimates: ███ 1200/20000 subsystems`.
pub struct AnalysisBar(DelayedBar);

impl AnalysisBar {
    /// A bar when standard error is a terminal, else nothing.
    pub fn new() -> Self {
        Self(DelayedBar::new(0, "{prefix}: {bar:30} {pos}/{len} {msg}, {elapsed} elapsed, ETA {eta}"))
    }

    /// Removes the bar (before the report is printed).
    pub fn finish(&self) {
        self.0.finish();
    }
}

impl AnalysisProgress for AnalysisBar {
    fn begin(&self, stage: AnalysisStage, total: u64) {
        if let Some(bar) = &self.0.bar {
            bar.set_prefix(stage.to_string());
            bar.set_length(total);
            bar.set_position(0);
            bar.set_message(stage.unit());
            bar.reset_eta();
        }
    }

    fn update(&self, done: u64) {
        self.0.update(done);
    }
}
