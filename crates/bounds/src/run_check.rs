//! What a run does, as far as the theorems' assumptions go: the states it visits, its first exit from the box of
//! the Lipschitz constants, and the largest ‖θ̂_i‖ and |λ̂_i|. Read from every subsystem at every output sample
//! through a [`SampleObserver`], so it does not depend on which subsystems the trajectory records.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

use resilient_model::Network;
use resilient_simulation::{Divergence, Sample, SampleObserver, Scenario, SimulationError, simulate_observed};

use crate::lipschitz::StateBox;
use crate::progress::{AnalysisProgress, AnalysisStage};
use crate::report::{BoxExit, RunCheck};

/// Watches a run: per state the smallest and largest sample (starting from `x(0)`), the first sample outside
/// `limits`, and per subsystem the largest ‖θ̂_i‖ and |λ̂_i|; reports the simulated time as `stage`'s progress.
struct RunWatch<'a> {
    network: &'a Network,
    limits: Option<&'a [StateBox]>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    exit: Option<BoxExit>,
    max_weight_norm: Vec<f64>,
    max_bounding_parameter: Vec<f64>,
    stage: AnalysisStage,
    progress: &'a dyn AnalysisProgress,
    /// Set by the work beside the run when it fails, so that the run stops early (its result would be dropped).
    stop: Option<&'a AtomicBool>,
}

impl<'a> RunWatch<'a> {
    fn new(
        network: &'a Network,
        initial_state: &[f64],
        limits: Option<&'a [StateBox]>,
        stage: AnalysisStage,
        progress: &'a dyn AnalysisProgress,
        stop: Option<&'a AtomicBool>,
    ) -> Self {
        Self {
            network,
            limits: limits.filter(|boxes| !boxes.is_empty()),
            lower: initial_state.to_vec(),
            upper: initial_state.to_vec(),
            exit: None,
            max_weight_norm: vec![0.0; network.len()],
            max_bounding_parameter: vec![0.0; network.len()],
            stage,
            progress,
            stop,
        }
    }

    /// Per subsystem, the smallest box holding `x(0)` and every sample.
    fn visited(&self) -> Vec<StateBox> {
        let offsets = self.network.state_offsets();
        (0..self.network.len())
            .map(|i| {
                let block = offsets[i]..offsets[i + 1];
                StateBox::new(self.lower[block.clone()].to_vec(), self.upper[block].to_vec())
                    .expect("samples are finite")
            })
            .collect()
    }
}

impl SampleObserver for RunWatch<'_> {
    fn observe(&mut self, sample: &Sample<'_>) -> ControlFlow<()> {
        if self.stop.is_some_and(|stop| stop.load(Ordering::Relaxed)) {
            return ControlFlow::Break(());
        }
        let x = sample.state();
        for (c, &value) in x.iter().enumerate() {
            self.lower[c] = self.lower[c].min(value);
            self.upper[c] = self.upper[c].max(value);
        }
        if self.exit.is_none()
            && let Some(limits) = self.limits
        {
            let offsets = self.network.state_offsets();
            'subsystems: for (i, limit) in limits.iter().enumerate() {
                for (k, &value) in x[offsets[i]..offsets[i + 1]].iter().enumerate() {
                    if value < limit.lower()[k] || value > limit.upper()[k] {
                        self.exit = Some(BoxExit {
                            time: sample.time(),
                            state: self.network.state_label(i, k),
                            value: Some(value),
                            range: (limit.lower()[k], limit.upper()[k]),
                        });
                        break 'subsystems;
                    }
                }
            }
        }
        for i in 0..self.network.len() {
            self.max_weight_norm[i] = self.max_weight_norm[i].max(sample.weight_norm(i).abs());
            self.max_bounding_parameter[i] = self.max_bounding_parameter[i].max(sample.bounding_parameter(i).abs());
        }
        self.progress.update(self.stage, (sample.time() * 1e3).round() as u64);
        ControlFlow::Continue(())
    }
}

/// Runs `scenario` as analysis stage `stage` and checks what it does against `limits` (the box of the Lipschitz
/// constants; `None` or empty: no box was used), reporting the stage and its simulated time to `progress`. Once
/// `stop` is set, the run ends at its next output sample ([`SimulationError::Cancelled`]).
pub(crate) fn run_and_check(
    scenario: &Scenario,
    limits: Option<&[StateBox]>,
    stage: AnalysisStage,
    progress: &dyn AnalysisProgress,
    stop: Option<&AtomicBool>,
) -> Result<RunCheck, SimulationError> {
    let network = scenario.system().network();
    progress.begin(stage, (scenario.settings().horizon * 1e3).round() as u64);
    let mut watch = RunWatch::new(network, scenario.system().initial_state(), limits, stage, progress, stop);
    let result = simulate_observed(scenario, &mut watch)?;
    let divergence = result.metrics.divergence;
    let left_box =
        watch.exit.take().or_else(|| divergence_exit(network, divergence.as_ref(), watch.limits.unwrap_or(&[])));
    let check = RunCheck {
        divergence,
        visited: watch.visited(),
        left_box,
        max_weight_norm: watch.max_weight_norm,
        max_bounding_parameter: watch.max_bounding_parameter,
    };
    Ok(check)
}

/// A run that diverged left every box, even when no output sample shows it: the exit is at the divergence, through
/// the plant state it names; a divergence of another signal (an estimate, a derivative, the step size) names the
/// largest plant state just before, which is the one that left the box. `None` without a divergence or a box.
pub(crate) fn divergence_exit(
    network: &Network,
    divergence: Option<&Divergence>,
    limits: &[StateBox],
) -> Option<BoxExit> {
    let d = divergence?;
    if limits.is_empty() {
        return None;
    }
    let locate = |label: &str| {
        (0..network.len())
            .flat_map(|i| (0..network.order(i)).map(move |k| (i, k)))
            .find(|&(i, k)| network.state_label(i, k) == label)
    };
    let named = locate(&d.state).map(|at| (at, d.state.clone(), d.value));
    let ((i, k), state, value) = named.or_else(|| {
        let (label, value) = d.largest.as_ref()?;
        locate(label).map(|at| (at, label.clone(), Some(*value)))
    })?;
    let b = &limits[i];
    Some(BoxExit { time: d.time, state, value, range: (b.lower()[k], b.upper()[k]) })
}
