//! The output samples of a run (docs/model.md §5): on the uniform grid `k · sample_interval`, independent of the
//! step, interpolated on the integrator's continuous extension; a trajectory row per sample in the columns of the
//! [`TrajectoryLayout`], and every sample shown to the external [`SampleObserver`].

use resilient_anomaly::AnomalySchedule;

use crate::closed_loop::{ClosedLoop, ClosedLoopScratch};
use crate::divergence::{Divergence, DivergenceWatch};
use crate::history::History;
use crate::integrator::{Integrator, extension_value};
use crate::layout::TrajectoryLayout;
use crate::metrics::due;
use crate::sample::{Sample, SampleObserver};
use crate::settings::SimulationSettings;
use crate::trajectory::Trajectory;

/// Writes the trajectory's rows as the run goes.
pub(crate) struct Sampling<'s> {
    schedule: &'s AnomalySchedule,
    interval: f64,
    layout: TrajectoryLayout,
    record_weights: bool,
    next: u64,
    trajectory: Trajectory,
    row: Vec<f64>,
    /// The plant state at the sample time.
    x: Vec<f64>,
    /// θ̂_i then λ̂_i of each recorded subsystem, interpolated at the sample time.
    estimates: Vec<f64>,
    /// The plant-state components a sample needs when the observer does not need them all: the blocks of the
    /// recorded subsystems and their neighbours (what [`ClosedLoop::observe`] reads), each once.
    needed: Vec<usize>,
    /// The recorded subsystems and their neighbours, each once: the channels a sample receives.
    channels: Vec<usize>,
    scratch: ClosedLoopScratch,
    /// The sample at which the external observer stopped the run.
    pub(crate) cancelled_at: Option<f64>,
}

impl<'s> Sampling<'s> {
    pub(crate) fn new(
        closed_loop: &ClosedLoop<'_>,
        schedule: &'s AnomalySchedule,
        settings: &SimulationSettings,
        layout: TrajectoryLayout,
    ) -> Self {
        let estimate_count = layout.recorded().iter().map(|&i| closed_loop.weight_range(i).len() + 1).sum();
        let samples = (settings.horizon / settings.sample_interval + 1e-9).floor() as usize + 1;
        let width = layout.width();
        let network = closed_loop.system().network();
        let offsets = network.state_offsets();
        let mut seen = vec![false; network.len()];
        let (mut needed, mut channels) = (Vec::new(), Vec::new());
        for &i in layout.recorded() {
            for j in std::iter::once(i).chain(network.neighbours(i).iter().map(|&j| j as usize)) {
                if !std::mem::replace(&mut seen[j], true) {
                    needed.extend(offsets[j]..offsets[j + 1]);
                    channels.push(j);
                }
            }
        }
        Self {
            schedule,
            interval: settings.sample_interval,
            trajectory: Trajectory::with_capacity(layout.names(), samples),
            layout,
            record_weights: settings.record_weights,
            next: 0,
            row: vec![0.0; width],
            estimates: vec![0.0; estimate_count],
            needed,
            channels,
            x: vec![0.0; closed_loop.plant_dimension()],
            scratch: closed_loop.observation_scratch(),
            cancelled_at: None,
        }
    }

    /// Writes the samples due before `until` (at `until` too when `include_end`); returns false when the run must
    /// stop: a sample is non-finite (a divergence, reported to `divergence`) or the observer stopped it.
    pub(crate) fn sample<I: Integrator>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        history: &History,
        until: f64,
        include_end: bool,
        divergence: &mut DivergenceWatch,
        external: &mut dyn SampleObserver,
    ) -> bool {
        let network = closed_loop.system().network();
        let plant = closed_loop.plant_dimension();
        let recorded = self.layout.recorded();
        let everything = external.needs_state();
        while let Some(s) = due(self.next, self.interval, until, include_end) {
            let at = SampleTime::of(integrator, s);
            let x = &mut self.x;
            if everything {
                (0..plant).for_each(|c| x[c] = at.value(integrator, c));
            } else {
                self.needed.iter().for_each(|&c| x[c] = at.value(integrator, c));
            }
            let mut slot = 0;
            for &i in recorded {
                let weights = closed_loop.weight_range(i);
                let p = weights.len();
                for (estimate, c) in self.estimates[slot..slot + p].iter_mut().zip(weights) {
                    *estimate = at.value(integrator, c);
                }
                self.estimates[slot + p] = at.value(integrator, closed_loop.bound_index(i));
                slot += p + 1;
            }
            closed_loop.observe(s, &self.x, recorded, &self.channels, &self.estimates, history, &mut self.scratch);
            let row = &mut self.row;
            let offsets = network.state_offsets();
            row[0] = s;
            let mut at = self.layout.states_start();
            for source in [&self.x[..], &self.scratch.received[..]] {
                for &i in recorded {
                    let block = &source[offsets[i]..offsets[i + 1]];
                    row[at..at + block.len()].copy_from_slice(block);
                    at += block.len();
                }
            }
            let at = self.layout.controls_start();
            let count = recorded.len();
            let mut estimate_at = 0;
            for (k, &i) in recorded.iter().enumerate() {
                let p = closed_loop.weight_range(i).len();
                let weights = &self.estimates[estimate_at..estimate_at + p];
                row[at + k] = self.scratch.controls[i];
                row[at + count + k] = self.estimates[estimate_at + p];
                row[at + 2 * count + k] = weights.iter().map(|w| w * w).sum::<f64>().sqrt();
                estimate_at += p + 1;
            }
            let flag = self.layout.flag();
            row[flag] = if self.schedule.flag(s) { 1.0 } else { 0.0 };
            if self.record_weights {
                let mut at = flag + 1;
                let mut estimate_at = 0;
                for &i in recorded {
                    let p = closed_loop.weight_range(i).len();
                    row[at..at + p].copy_from_slice(&self.estimates[estimate_at..estimate_at + p]);
                    at += p;
                    estimate_at += p + 1;
                }
            }
            if let Some(bad) = row.iter().position(|v| !v.is_finite()) {
                let state = self.trajectory.columns()[bad].clone();
                if divergence.divergence.as_ref().is_none_or(|d| s <= d.time) {
                    divergence.divergence = Some(Divergence { time: s, state, value: None, largest: None });
                }
                // The state at `s` is finite (only a derived signal is not): evaluate the end metrics there.
                divergence.evaluation_time = Some(s);
                return false;
            }
            self.trajectory.push_row(&self.row);
            let component = |c: usize| integrator.interpolate_component(s, c);
            if external.observe(&Sample::new(s, &self.x[..plant], closed_loop, &component)).is_break() {
                self.cancelled_at = Some(s);
                return false;
            }
            self.next += 1;
        }
        true
    }

    /// The trajectory, without the rows at or after a divergence (a sample-time divergence may precede the step's
    /// metric points).
    pub(crate) fn finish(mut self, divergence: &DivergenceWatch) -> Trajectory {
        if let Some(d) = &divergence.divergence {
            let keep = self.trajectory.rows().take_while(|row| row[0] < d.time).count();
            self.trajectory.truncate(keep);
        }
        self.trajectory
    }
}

/// Where a sample time lies in the integrator's last step: strictly inside (the local coordinate and the polynomial's
/// coefficient count, computed once for every component of the sample) or at an end of it.
#[derive(Clone, Copy)]
enum SampleTime {
    Inside { theta: f64, coefficients: usize },
    Edge(f64),
}

impl SampleTime {
    fn of<I: Integrator>(integrator: &I, s: f64) -> Self {
        let (start, end) = (integrator.previous_time(), integrator.time());
        if end - start > 0.0 && s > start && s < end {
            Self::Inside { theta: (s - start) / (end - start), coefficients: integrator.history_coefficients() }
        } else {
            Self::Edge(s)
        }
    }

    /// Component `c` at the sample time: [`Integrator::interpolate_component`]'s value.
    #[inline(always)]
    fn value<I: Integrator>(self, integrator: &I, c: usize) -> f64 {
        match self {
            Self::Inside { theta, coefficients } => {
                extension_value(&integrator.extension_coefficients(c), coefficients, theta)
            }
            Self::Edge(s) => integrator.interpolate_component(s, c),
        }
    }
}
