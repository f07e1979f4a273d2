//! The closed loop (eq. 1, 13, 17 with the received-value layer of eq. 25, 27) as a delay system.
//!
//! State layout: `y = (x, θ̂, λ̂)` with `x` the flat plant state (subsystem blocks), then every subsystem's weights
//! θ̂_i, then every λ̂_i. The plant part is a contiguous prefix, so the interconnections read true neighbour states
//! straight from `y` and received ones from one buffer of the same layout.

use resilient_anomaly::{AnomalySchedule, ChannelLayer, PastValues, ReplayMode, SegmentPlan};

use crate::history::History;
use crate::scenario::ClosedLoopSystem;
use crate::system::DelaySystem;

/// The closed loop of one scenario, ready to integrate.
#[derive(Debug)]
pub struct ClosedLoop<'a> {
    system: &'a ClosedLoopSystem,
    schedule: &'a AnomalySchedule,
    plan: SegmentPlan,
    layer: ChannelLayer,
    plant_dimension: usize,
    weight_offsets: Vec<usize>,
    bound_start: usize,
    recorded: Vec<usize>,
    estimate_slot: Vec<Option<usize>>,
    mode: ReplayMode,
    max_weights: usize,
    /// Per subsystem, for the current segment: bit 0 — its own channel is attacked; bit 1 — a neighbour's is.
    /// When neither, the controller's α and β equal the plant's and are evaluated once.
    attacked: Vec<u8>,
    marked: Vec<u32>,
    max_step: f64,
}

/// Scratch memory of one right-hand-side evaluation.
#[derive(Debug, Clone)]
pub struct ClosedLoopScratch {
    /// The plant states the controllers received (same layout as `x`).
    pub received: Vec<f64>,
    /// The control inputs `u_i` of the last evaluation.
    pub controls: Vec<f64>,
    basis_values: Vec<f64>,
    delayed_estimates: Vec<f64>,
    rate: Vec<f64>,
}

impl<'a> ClosedLoop<'a> {
    /// Prepares `system` under `schedule` over `[0, horizon]`.
    pub fn new(system: &'a ClosedLoopSystem, schedule: &'a AnomalySchedule, horizon: f64) -> Self {
        let network = system.network();
        let plant_dimension = network.state_dimension();
        let mut weight_offsets = Vec::with_capacity(network.len() + 1);
        weight_offsets.push(plant_dimension);
        for controller in system.controllers() {
            let last = *weight_offsets.last().expect("non-empty");
            weight_offsets.push(last + controller.weight_count());
        }
        let bound_start = *weight_offsets.last().expect("non-empty");
        let mode = schedule.replay_mode();
        // History: the channels a replay reads, each with its plant block, plus (controller mode) its estimates.
        let mut recorded = Vec::new();
        let mut history_slot = vec![None; network.len()];
        let mut estimate_slot = vec![None; network.len()];
        for channel in schedule.delayed_channels() {
            history_slot[channel] = Some(recorded.len());
            let offsets = network.state_offsets();
            recorded.extend(offsets[channel]..offsets[channel + 1]);
            if mode == ReplayMode::Controller {
                estimate_slot[channel] = Some(recorded.len());
                recorded.extend(weight_offsets[channel]..weight_offsets[channel + 1]);
                recorded.push(bound_start + channel);
            }
        }
        let layer = ChannelLayer::new(network.state_offsets().to_vec(), history_slot);
        let max_weights = system.controllers().iter().map(|c| c.weight_count()).max().unwrap_or(0);
        Self {
            system,
            schedule,
            plan: SegmentPlan::new(schedule, horizon),
            layer,
            plant_dimension,
            weight_offsets,
            bound_start,
            recorded,
            estimate_slot,
            mode,
            max_weights,
            attacked: vec![0; network.len()],
            marked: Vec::new(),
            max_step: f64::INFINITY,
        }
    }

    /// The closed-loop system.
    pub fn system(&self) -> &ClosedLoopSystem {
        self.system
    }

    /// The schedule.
    pub fn schedule(&self) -> &AnomalySchedule {
        self.schedule
    }

    /// The segments between breakpoints.
    pub fn plan(&self) -> &SegmentPlan {
        &self.plan
    }

    /// Sets the received-value layer for segment `k`.
    pub fn begin_segment(&mut self, k: usize) {
        self.layer.begin_segment(self.schedule, &self.plan, k);
        for &i in &self.marked {
            self.attacked[i as usize] = 0;
        }
        self.marked.clear();
        self.max_step = self
            .plan
            .active(k)
            .iter()
            .filter_map(|&w| self.schedule.windows()[w as usize].delay())
            .fold(f64::INFINITY, f64::min);
        let network = self.system.network();
        for &channel in self.layer.active_channels() {
            self.attacked[channel as usize] |= 1;
            self.marked.push(channel);
            for &reader in network.readers(channel as usize) {
                self.attacked[reader as usize] |= 2;
                self.marked.push(reader);
            }
        }
    }

    /// The initial closed-loop state `(x(0), θ̂(0), λ̂(0))`.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut y = Vec::with_capacity(self.bound_start + self.system.controllers().len());
        y.extend_from_slice(self.system.initial_state());
        for controller in self.system.controllers() {
            y.extend_from_slice(controller.initial_weights());
        }
        y.extend(self.system.controllers().iter().map(|c| c.initial_bounding_parameter()));
        y
    }

    /// Dimension of the plant part `Σ n_i`.
    pub fn plant_dimension(&self) -> usize {
        self.plant_dimension
    }

    /// The indices of θ̂_i in `y`.
    pub fn weight_range(&self, i: usize) -> std::ops::Range<usize> {
        self.weight_offsets[i]..self.weight_offsets[i + 1]
    }

    /// The index of λ̂_i in `y`.
    pub fn bound_index(&self, i: usize) -> usize {
        self.bound_start + i
    }

    /// The name of component `index` of `y` (`x2_1`, `theta3_4`, `lambda1`), 1-based.
    pub fn component_label(&self, index: usize) -> String {
        let network = self.system.network();
        if index < self.plant_dimension {
            let (i, k) = network.locate(index);
            network.state_label(i, k)
        } else if index < self.bound_start {
            let i = self.weight_offsets.partition_point(|&o| o <= index) - 1;
            format!("theta{}_{}", i + 1, index - self.weight_offsets[i] + 1)
        } else {
            format!("lambda{}", index - self.bound_start + 1)
        }
    }
}

impl DelaySystem for ClosedLoop<'_> {
    type Scratch = ClosedLoopScratch;

    fn dimension(&self) -> usize {
        self.bound_start + self.system.controllers().len()
    }

    fn recorded_components(&self) -> &[usize] {
        &self.recorded
    }

    fn max_step(&self) -> f64 {
        self.max_step
    }

    fn scratch(&self) -> ClosedLoopScratch {
        ClosedLoopScratch {
            received: vec![0.0; self.plant_dimension],
            controls: vec![0.0; self.system.controllers().len()],
            basis_values: vec![0.0; self.max_weights],
            delayed_estimates: vec![0.0; self.max_weights + 1],
            rate: vec![0.0; self.dimension()],
        }
    }

    fn rhs(&self, t: f64, y: &[f64], past: &History, scratch: &mut ClosedLoopScratch, dydt: &mut [f64]) {
        let network = self.system.network();
        let controllers = self.system.controllers();
        let x = &y[..self.plant_dimension];
        self.layer.receive(self.schedule, t, x, past, &mut scratch.received);
        let offsets = network.state_offsets();
        let (plant_rate, estimate_rate) = dydt.split_at_mut(self.plant_dimension);
        let (weight_rate, bound_rate) = estimate_rate.split_at_mut(self.bound_start - self.plant_dimension);
        for (i, controller) in controllers.iter().enumerate() {
            let dynamics = network.subsystem(i);
            let block = offsets[i]..offsets[i + 1];
            let received = &scratch.received[block.clone()];
            let weights_range = self.weight_range(i);
            let weights = &y[weights_range.clone()];
            let bound = y[self.bound_start + i];
            let p = weights.len();
            let state = &x[block.clone()];
            let attacked = self.attacked[i];
            // The controller works only with what it received (eq. 25, 27); the plant with the truth (eq. 1).
            let nominal_true = dynamics.nominal_dynamics(state);
            let nominal_received = if attacked & 1 != 0 { dynamics.nominal_dynamics(received) } else { nominal_true };
            let interconnection_true = dynamics.interconnection(&network.neighbour_states(x, i));
            let interconnection_received = if attacked & 2 != 0 {
                dynamics.interconnection(&network.neighbour_states(&scratch.received, i))
            } else {
                interconnection_true
            };
            let delayed = match (self.mode, self.estimate_slot[i]) {
                (ReplayMode::Controller, Some(slot)) => self.layer.replay_time(self.schedule, i, t).map(|s| (slot, s)),
                _ => None,
            };
            let output = if let Some((slot, s)) = delayed {
                // Eq. 25 read literally: ū_i(t − τ) uses θ̂_i(t − τ), λ̂_i(t − τ).
                let estimates = &mut scratch.delayed_estimates[..p + 1];
                past.past(slot, s, estimates);
                let (delayed_weights, delayed_bound) = estimates.split_at(p);
                controller.control(
                    received,
                    nominal_received,
                    interconnection_received,
                    delayed_weights,
                    delayed_bound[0],
                    &mut scratch.basis_values[..p],
                )
            } else {
                controller.control(
                    received,
                    nominal_received,
                    interconnection_received,
                    weights,
                    bound,
                    &mut scratch.basis_values[..p],
                )
            };
            scratch.controls[i] = output.control;
            let rate = &mut plant_rate[block];
            let n = state.len();
            rate[..n - 1].copy_from_slice(&state[1..]);
            rate[n - 1] = nominal_true + output.control + dynamics.model_uncertainty(state, t) + interconnection_true;
            let weight_block = &mut weight_rate[weights_range.start - self.plant_dimension..][..p];
            bound_rate[i] = controller.update_laws(&output, &scratch.basis_values[..p], weights, bound, weight_block);
        }
    }
}

impl ClosedLoop<'_> {
    /// Evaluates the received states and controls at `(t, y)` into `scratch.received` and `scratch.controls`
    /// (for output samples; same computation as the right-hand side).
    pub fn observe(&self, t: f64, y: &[f64], past: &History, scratch: &mut ClosedLoopScratch) {
        let mut rate = std::mem::take(&mut scratch.rate);
        self.rhs(t, y, past, scratch, &mut rate);
        scratch.rate = rate;
    }
}
