//! Progress bars where people wait: one long run's simulated time (`simulate`), the stages of a bounds analysis on a
//! large network (`bounds`). Drawn on a terminal's standard error once the work has taken about a second, never
//! when standard error is piped or redirected.

use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use resilient_bounds::{AnalysisProgress, AnalysisStage};
use resilient_simulation::{Sample, SampleObserver};

/// Work shorter than this shows no bar.
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// When a display hidden at the start of some work becomes due: once, [`SHOW_AFTER`] into the work.
struct Delay {
    start: Instant,
    shown: AtomicBool,
}

impl Delay {
    fn new() -> Self {
        Self { start: Instant::now(), shown: AtomicBool::new(false) }
    }

    /// Whether the display is already shown.
    fn shown(&self) -> bool {
        self.shown.load(Ordering::Relaxed)
    }

    /// True exactly once, on the first call at or after [`SHOW_AFTER`]: the caller then shows its display.
    fn due(&self) -> bool {
        !self.shown() && self.start.elapsed() >= SHOW_AFTER && !self.shown.swap(true, Ordering::Relaxed)
    }
}

/// A bar that stays hidden for its first [`SHOW_AFTER`], and is absent unless standard error is a terminal.
struct DelayedBar {
    bar: Option<ProgressBar>,
    delay: Delay,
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
        Self { bar, delay: Delay::new() }
    }

    /// Moves the bar to `position`, with the text `message()` once it is visible (set before the bar is first
    /// drawn, so that its first frame shows it).
    fn update(&self, position: u64, message: impl FnOnce() -> String) {
        let Some(bar) = &self.bar else { return };
        let due = self.delay.due();
        if due || self.delay.shown() {
            bar.set_message(message());
        }
        if due {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_position(position);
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
        self.0.update((time * 1e3).round() as u64, || format!("{time:.2}"));
        ControlFlow::Continue(())
    }

    fn needs_state(&self) -> bool {
        false
    }
}

/// The stages of a bounds analysis, a bar each while it runs (two at once where the Lipschitz estimates and the run
/// under the anomaly overlap): `Lipschitz estimates: ███ 1200/20000 subsystems`. Hidden for the analysis's first
/// [`SHOW_AFTER`], and absent unless standard error is a terminal.
pub struct AnalysisBar {
    bars: Option<MultiProgress>,
    stages: Mutex<Vec<(AnalysisStage, ProgressBar)>>,
    delay: Delay,
}

/// An analysis stage's line.
const STAGE_TEMPLATE: &str = "{prefix}: {bar:30} {pos}/{len} {msg}, {elapsed} elapsed, ETA {eta}";

impl AnalysisBar {
    /// Bars when standard error is a terminal, else nothing.
    pub fn new() -> Self {
        let bars =
            std::io::stderr().is_terminal().then(|| MultiProgress::with_draw_target(ProgressDrawTarget::hidden()));
        Self { bars, stages: Mutex::new(Vec::new()), delay: Delay::new() }
    }

    /// Removes the bars (before the report is printed).
    pub fn finish(&self) {
        let stages = self.stages.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        for (_, bar) in stages.iter() {
            bar.finish_and_clear();
        }
        if let Some(bars) = &self.bars {
            // Clearing a terminal's lines can only fail on a closed standard error, where there is nothing to clear.
            let _ = bars.clear();
        }
    }
}

impl AnalysisProgress for AnalysisBar {
    fn begin(&self, stage: AnalysisStage, total: u64) {
        let Some(bars) = &self.bars else { return };
        let bar = ProgressBar::new(total);
        if let Ok(style) = ProgressStyle::with_template(STAGE_TEMPLATE) {
            bar.set_style(style);
        }
        bar.set_prefix(stage.to_string());
        bar.set_message(stage.unit());
        let bar = bars.add(bar);
        let mut stages = self.stages.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        // A stage that runs again (the baseline, when θ̄ comes from it after a given box) takes a new line.
        if let Some(at) = stages.iter().position(|(s, _)| *s == stage) {
            let (_, earlier) = stages.remove(at);
            earlier.finish_and_clear();
        }
        stages.push((stage, bar));
    }

    fn update(&self, stage: AnalysisStage, done: u64) {
        let Some(bars) = &self.bars else { return };
        if self.delay.due() {
            bars.set_draw_target(ProgressDrawTarget::stderr());
        }
        let stages = self.stages.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some((_, bar)) = stages.iter().find(|(s, _)| *s == stage) {
            bar.set_position(done);
            if bar.length().is_some_and(|total| done >= total) {
                bar.finish_and_clear();
            }
        }
    }
}
