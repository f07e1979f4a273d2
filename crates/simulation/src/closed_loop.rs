//! The closed loop (eq. 1, 13, 17 with the received-value layer of eq. 25, 27) as a delay system.
//!
//! State layout: `y = (x, θ̂, λ̂)` with `x` the flat plant state (subsystem blocks), then every subsystem's weights
//! θ̂_i, then every λ̂_i. The plant part is a contiguous prefix, so the interconnections read true neighbour states
//! straight from `y` and received ones from one buffer of the same layout.

use resilient_anomaly::{AnomalySchedule, ChannelLayer, PastValues, ReplayMode, SegmentPlan};
use resilient_controller::{ControlOutput, ReceivedTerms};
use resilient_model::PlantTerms;

use crate::history::History;
use crate::layout::Column;
use crate::parallel;
use crate::scenario::ClosedLoopSystem;
use crate::system::DelaySystem;
use crate::uniform_order::with_uniform_order;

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
    estimate_slot: Vec<u32>,
    mode: ReplayMode,
    max_weights: usize,
    /// The order every subsystem has, when they all have the same one (0 otherwise): subsystem `i`'s block is then
    /// `i n .. (i + 1) n`, and [`rates`](Self::rates) runs on blocks of a length known at compile time.
    uniform_order: usize,
    /// Per subsystem, for the current segment: bit 0 — its own channel is attacked; bit 1 — a neighbour's is;
    /// bit 2 — its block is in `mirrored`. When neither of the first two, the controller's α and β equal the
    /// plant's and are evaluated once, on the truth.
    attacked: Vec<u8>,
    marked: Vec<u32>,
    /// The unattacked channels a reader of an attacked channel also reads (its other neighbours): the evaluation
    /// copies their truth into `received` beside the attacked blocks, so such a reader sees one consistent vector
    /// while nothing else of the plant state is copied.
    mirrored: Vec<u32>,
    max_step: f64,
    /// The [`broadcast`](resilient_model::SubsystemDynamics::broadcast) term's function when every subsystem names
    /// the same term: each evaluation then takes every subsystem's once, before the subsystems' terms.
    broadcast: Option<fn(&[f64]) -> f64>,
    /// The subsystems whose robust law switches on z_in = 0 (one switching surface each), with the components
    /// x_i,n_i and λ̂_i their switching factor enters.
    switched: Vec<(usize, [usize; 2])>,
}

/// Scratch memory of one right-hand-side evaluation.
#[derive(Debug, Clone)]
pub struct ClosedLoopScratch {
    /// The plant states the controllers received (same layout as `x`), written in the blocks an evaluation needs:
    /// the attacked channels and the other neighbours of their readers (by the right-hand side), the subsystems
    /// observed and their neighbours (by [`ClosedLoop::observe`]); an unattacked channel delivers the truth.
    pub received: Vec<f64>,
    /// The control inputs `u_i` of the last evaluation.
    pub controls: Vec<f64>,
    work: Vec<f64>,
    /// Per subsystem (empty unless [`ClosedLoop`] broadcasts): its broadcast term at the true state.
    broadcasts: Vec<f64>,
    /// Per subsystem (empty when no law switches): the switching factor an integrator holds, NaN where the law's
    /// own s applies ([`DelaySystem::hold_switching`]).
    held: Vec<f64>,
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
        let mut estimate_slot = vec![u32::MAX; network.len()];
        for channel in schedule.delayed_channels() {
            history_slot[channel] = Some(recorded.len());
            let offsets = network.state_offsets();
            recorded.extend(offsets[channel]..offsets[channel + 1]);
            if mode == ReplayMode::Controller {
                estimate_slot[channel] = recorded.len() as u32;
                recorded.extend(weight_offsets[channel]..weight_offsets[channel + 1]);
                recorded.push(bound_start + channel);
            }
        }
        let layer = ChannelLayer::new(network.state_offsets().to_vec(), history_slot);
        let max_weights = system.controllers().iter().map(|c| c.weight_count()).max().unwrap_or(0);
        let first_order = network.order(0);
        let uniform_order = if (0..network.len()).all(|i| network.order(i) == first_order) { first_order } else { 0 };
        let switched = (0..network.len())
            .filter(|&i| system.controllers()[i].robust_law().switches())
            .map(|i| (i, [network.state_offsets()[i + 1] - 1, bound_start + i]))
            .collect();
        let first = network.subsystem(0).broadcast();
        let same_term = |i: usize| network.subsystem(i).broadcast().map(|b| b.term) == first.map(|b| b.term);
        let broadcast = first.filter(|_| (1..network.len()).all(same_term)).map(|b| b.value);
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
            uniform_order,
            attacked: vec![0; network.len()],
            marked: Vec::new(),
            mirrored: Vec::new(),
            max_step: f64::INFINITY,
            broadcast,
            switched,
        }
    }

    /// Scratch memory for [`observe`](Self::observe), which takes no broadcast terms (a vector of the network's
    /// size less).
    pub(crate) fn observation_scratch(&self) -> ClosedLoopScratch {
        self.new_scratch(false)
    }

    /// Scratch memory, with room for the broadcast terms when `broadcasts`.
    fn new_scratch(&self, broadcasts: bool) -> ClosedLoopScratch {
        let m = self.system.controllers().len();
        ClosedLoopScratch {
            received: vec![0.0; self.plant_dimension],
            controls: vec![0.0; m],
            work: vec![0.0; self.work_len()],
            broadcasts: if broadcasts { vec![0.0; m] } else { Vec::new() },
            held: if self.switched.is_empty() { Vec::new() } else { vec![f64::NAN; m] },
        }
    }

    /// The order every subsystem has, when they all have the same one; 0 otherwise.
    pub(crate) fn uniform_order(&self) -> usize {
        self.uniform_order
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

    /// Sets the received-value layer for segment `k`, which starts at the closed-loop state `y`.
    pub fn begin_segment(&mut self, k: usize, y: &[f64]) {
        self.layer.begin_segment(self.schedule, &self.plan, k, &y[..self.plant_dimension]);
        for &i in &self.marked {
            self.attacked[i as usize] = 0;
        }
        self.marked.clear();
        self.mirrored.clear();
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
        for &channel in self.layer.active_channels() {
            for &reader in network.readers(channel as usize) {
                for &neighbour in network.neighbours(reader as usize) {
                    if self.attacked[neighbour as usize] & 5 == 0 {
                        self.attacked[neighbour as usize] |= 4;
                        self.marked.push(neighbour);
                        self.mirrored.push(neighbour);
                    }
                }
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
        let column = if index < self.plant_dimension {
            let (subsystem, component) = self.system.network().locate(index);
            Column::State { subsystem, component }
        } else if index < self.bound_start {
            let subsystem = self.weight_offsets.partition_point(|&o| o <= index) - 1;
            Column::Weight { subsystem, index: index - self.weight_offsets[subsystem] }
        } else {
            Column::BoundingParameter { subsystem: index - self.bound_start }
        };
        column.name()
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
        self.new_scratch(self.broadcast.is_some())
    }

    fn rhs(&self, t: f64, y: &[f64], past: &History, scratch: &mut ClosedLoopScratch, dydt: &mut [f64]) {
        let x = &y[..self.plant_dimension];
        self.layer.receive(self.schedule, t, x, past, &mut scratch.received);
        let offsets = self.system.network().state_offsets();
        for &channel in &self.mirrored {
            let block = offsets[channel as usize]..offsets[channel as usize + 1];
            scratch.received[block.clone()].copy_from_slice(&x[block]);
        }
        if let Some(term) = self.broadcast {
            parallel::for_each_index(&mut scratch.broadcasts, |i, value| *value = term(&x[offsets[i]..offsets[i + 1]]));
        }
        let (plant, estimate_rate) = dydt.split_at_mut(self.plant_dimension);
        let (weights, bounds) = estimate_rate.split_at_mut(self.bound_start - self.plant_dimension);
        let out = Rates { plant, weights, bounds, controls: &mut scratch.controls };
        let count = self.system.controllers().len();
        let (received, broadcasts, held) = (&scratch.received, &scratch.broadcasts, &scratch.held);
        let inputs = Inputs { t, y, received, broadcasts, past, held };
        if count >= PARALLEL_MIN_SUBSYSTEMS && rayon::current_num_threads() > 1 {
            self.rates_parallel(0..count, &inputs, out);
        } else {
            self.rates_of_order(0..count, &inputs, &mut scratch.work, out);
        }
    }

    fn switching_surfaces(&self) -> usize {
        self.switched.len()
    }

    fn switched_components(&self, surface: usize) -> &[usize] {
        &self.switched[surface].1
    }

    /// z_i,n_i as subsystem i's controller computes it from what it receives at `t` (eq. 3, 25, 27).
    fn switching_argument(
        &self,
        surface: usize,
        t: f64,
        y: &[f64],
        past: &History,
        scratch: &mut ClosedLoopScratch,
    ) -> f64 {
        let i = self.switched[surface].0;
        let x = &y[..self.plant_dimension];
        self.layer.receive_channel(self.schedule, t, i, x, past, &mut scratch.received);
        let offsets = self.system.network().state_offsets();
        self.system.controllers()[i].design().last_error(&scratch.received[offsets[i]..offsets[i + 1]])
    }

    fn switching_delay(&self, surface: usize, t: f64) -> Option<f64> {
        self.layer.replay_time(self.schedule, self.switched[surface].0, t).map(|past| t - past)
    }

    fn hold_switching(&self, scratch: &mut ClosedLoopScratch, surface: usize, switching: Option<f64>) {
        scratch.held[self.switched[surface].0] = switching.unwrap_or(f64::NAN);
    }
}

/// Networks with at least this many subsystems evaluate their right-hand side in parallel (rayon), in chunks of
/// [`PARALLEL_GRAIN`] subsystems; smaller ones run sequentially (the parallel overhead would dominate). Both paths
/// do the same arithmetic per subsystem, so results are bit-identical.
pub const PARALLEL_MIN_SUBSYSTEMS: usize = 512;

/// Subsystems per parallel task.
pub const PARALLEL_GRAIN: usize = 256;

/// The read-only inputs of one right-hand-side evaluation.
struct Inputs<'a> {
    t: f64,
    y: &'a [f64],
    received: &'a [f64],
    /// Per subsystem, its broadcast term at the true state; empty when not taken.
    broadcasts: &'a [f64],
    past: &'a History,
    /// Per subsystem, the held switching factor (NaN: the law's); empty when none is held.
    held: &'a [f64],
}

/// The outputs of a contiguous range of subsystems, each slice starting at the range's first subsystem.
struct Rates<'a> {
    plant: &'a mut [f64],
    weights: &'a mut [f64],
    bounds: &'a mut [f64],
    controls: &'a mut [f64],
}

thread_local! {
    /// Per-thread scratch of the parallel path (basis values and delayed estimates); grows once per thread.
    static WORK: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl ClosedLoop<'_> {
    /// Splits `range` in halves until chunks are small, evaluating the halves with `rayon::join`.
    fn rates_parallel(&self, range: std::ops::Range<usize>, inputs: &Inputs<'_>, out: Rates<'_>) {
        if range.len() <= PARALLEL_GRAIN {
            let needed = self.work_len();
            WORK.with(|work| {
                let mut work = work.borrow_mut();
                if work.len() < needed {
                    work.resize(needed, 0.0);
                }
                self.rates_of_order(range, inputs, &mut work, out);
            });
            return;
        }
        let middle = range.start + range.len() / 2;
        let offsets = self.system.network().state_offsets();
        let (plant_left, plant_right) = out.plant.split_at_mut(offsets[middle] - offsets[range.start]);
        let (weights_left, weights_right) =
            out.weights.split_at_mut(self.weight_offsets[middle] - self.weight_offsets[range.start]);
        let (bounds_left, bounds_right) = out.bounds.split_at_mut(middle - range.start);
        let (controls_left, controls_right) = out.controls.split_at_mut(middle - range.start);
        rayon::join(
            || {
                let out =
                    Rates { plant: plant_left, weights: weights_left, bounds: bounds_left, controls: controls_left };
                self.rates_parallel(range.start..middle, inputs, out)
            },
            || {
                let out = Rates {
                    plant: plant_right,
                    weights: weights_right,
                    bounds: bounds_right,
                    controls: controls_right,
                };
                self.rates_parallel(middle..range.end, inputs, out)
            },
        );
    }

    /// [`rates`](Self::rates) for the network's order: monomorphised on orders 1–4 when every subsystem has the
    /// same one, so the controller's loops over a state run a constant number of times.
    fn rates_of_order(&self, range: std::ops::Range<usize>, inputs: &Inputs<'_>, work: &mut [f64], out: Rates<'_>) {
        with_uniform_order!(self.uniform_order, N => self.rates::<N>(range, inputs, work, out))
    }

    /// Subsystem `i`'s block of the plant state: `i N .. (i + 1) N` when every subsystem has order `N > 0` (the
    /// caller's promise, [`uniform_order`](Self::uniform_order)), else from the network's offsets.
    #[inline(always)]
    fn block<const N: usize>(&self, i: usize) -> std::ops::Range<usize> {
        if N > 0 {
            i * N..i * N + N
        } else {
            let offsets = self.system.network().state_offsets();
            offsets[i]..offsets[i + 1]
        }
    }

    /// The length of the per-evaluation work buffer: π_i of [`RATE_BLOCK`] subsystems, then one subsystem's delayed
    /// estimates.
    fn work_len(&self) -> usize {
        (RATE_BLOCK + 1) * self.max_weights + 1
    }

    /// The rates of subsystems `range` (eq. 1, 13, 17): plant on the truth, controller on the received values.
    /// `work` holds at least [`work_len`](Self::work_len) values. `N > 0` only when every subsystem has order `N`.
    ///
    /// The subsystems go in blocks of [`RATE_BLOCK`]: first what each controller takes from its received state
    /// (α_i, β_i, π_i, Ω_i), then, for each, the weighted sum θ̂ᵀπ, the control and the rates. Each subsystem's
    /// arithmetic is the same as one at a time; the two passes let the processor overlap the dependent chains of
    /// the basis recurrence and of the weighted sum of different subsystems.
    fn rates<const N: usize>(
        &self,
        range: std::ops::Range<usize>,
        inputs: &Inputs<'_>,
        work: &mut [f64],
        out: Rates<'_>,
    ) {
        let controllers = self.system.controllers();
        let y = inputs.y;
        let x = &y[..self.plant_dimension];
        let plant_base = self.block::<N>(range.start).start;
        let weight_base = self.weight_offsets[range.start];
        let stride = self.max_weights;
        let (basis_block, delayed_estimates) = work.split_at_mut(RATE_BLOCK * stride);
        let mut first = range.start;
        // Each block writes the entries it reads before reading them: initialised once, not once per block.
        let mut received = [Received::default(); RATE_BLOCK];
        while first < range.end {
            let last = range.end.min(first + RATE_BLOCK);
            for i in first..last {
                let p = self.weight_range(i).len();
                let basis_values = &mut basis_block[(i - first) * stride..][..p];
                received[i - first] = self.received::<true, N>(i, inputs, basis_values);
            }
            for i in first..last {
                let weights_range = self.weight_range(i);
                let weights = &y[weights_range.clone()];
                let bound = y[self.bound_start + i];
                let p = weights.len();
                let basis_values = &basis_block[(i - first) * stride..][..p];
                let received = &received[i - first];
                let output =
                    self.subsystem_output(i, inputs, received, weights, bound, basis_values, delayed_estimates);
                let local = i - range.start;
                out.controls[local] = output.control;
                let block = self.block::<N>(i);
                let state = &x[block.clone()];
                let rate = &mut out.plant[block.start - plant_base..block.end - plant_base];
                let (last, shifted) = rate.split_last_mut().expect("a subsystem has order at least 1");
                // x_ij' = x_i,j+1 (eq. 1), element by element: a block is a few values, not worth a `memcpy` call.
                for (rate, value) in shifted.iter_mut().zip(&state[1..]) {
                    *rate = *value;
                }
                *last = received.nominal_true + output.control + received.uncertainty + received.interconnection_true;
                let weight_block = &mut out.weights[weights_range.start - weight_base..][..p];
                out.bounds[local] = controllers[i].update_laws(&output, basis_values, weights, bound, weight_block);
            }
            first = last;
        }
    }

    /// What subsystem `i`'s control takes from what it received (eq. 25, 27): α_i, β_i and the terms of
    /// [`ReceivedTerms`], with π_i(received) into `basis_values` (length `p_i`); and the plant's own α_i(x_i),
    /// β_i(x̄_i), η_i(x_i, t) on the truth. When nothing it reads is attacked, the controller's α_i, β_i are the
    /// plant's and all three come from one [`plant_terms`](resilient_model::SubsystemDynamics::plant_terms) call.
    /// `TRUTH = false` (output samples, which read only the control) skips the plant's own α_i, β_i where they
    /// differ from the received ones, returning the received ones in their place, and skips η_i (0).
    #[inline]
    fn received<const TRUTH: bool, const N: usize>(
        &self,
        i: usize,
        inputs: &Inputs<'_>,
        basis_values: &mut [f64],
    ) -> Received {
        let network = self.system.network();
        let dynamics = network.subsystem(i);
        let received_all = inputs.received;
        let x = &inputs.y[..self.plant_dimension];
        let block = self.block::<N>(i);
        let state = &x[block.clone()];
        let attacked = self.attacked[i];
        let received = if attacked & 1 != 0 { &received_all[block] } else { state };
        let true_neighbours = network.neighbour_states(x, i).with_broadcasts(inputs.broadcasts, i);
        if TRUTH && attacked & 3 == 0 {
            // Nothing it reads is attacked: the plant's terms and the controller's α_i, β_i are one evaluation.
            let PlantTerms { nominal, interconnection, uncertainty } =
                dynamics.plant_terms(state, &true_neighbours, inputs.t);
            let terms = self.system.controllers()[i].received_terms(state, basis_values);
            return Received {
                terms,
                nominal,
                interconnection,
                nominal_true: nominal,
                interconnection_true: interconnection,
                uncertainty,
            };
        }
        let (nominal_true, nominal) = if attacked & 1 == 0 {
            let nominal = dynamics.nominal_dynamics(state);
            (nominal, nominal)
        } else {
            let received = dynamics.nominal_dynamics(received);
            (if TRUTH { dynamics.nominal_dynamics(state) } else { received }, received)
        };
        let (interconnection_true, interconnection) = if attacked & 2 == 0 {
            let interconnection = dynamics.interconnection(&true_neighbours);
            (interconnection, interconnection)
        } else {
            let received = dynamics.interconnection(&network.neighbour_states(received_all, i));
            (if TRUTH { dynamics.interconnection(&true_neighbours) } else { received }, received)
        };
        let terms = self.system.controllers()[i].received_terms(received, basis_values);
        let uncertainty = if TRUTH { dynamics.model_uncertainty(state, inputs.t) } else { 0.0 };
        Received { terms, nominal, interconnection, nominal_true, interconnection_true, uncertainty }
    }

    /// Subsystem `i`'s control (eq. 13, 17) from what it received (`received`, `basis_values` = π_i), with its
    /// current estimates `weights`, `bound` (or, in `controller` replay mode while replayed, those of τ ago from
    /// the history, read into `delayed_estimates`, of at least `p_i + 1` values).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn subsystem_output(
        &self,
        i: usize,
        inputs: &Inputs<'_>,
        received: &Received,
        weights: &[f64],
        bound: f64,
        basis_values: &[f64],
        delayed_estimates: &mut [f64],
    ) -> ControlOutput {
        let controller = &self.system.controllers()[i];
        let p = weights.len();
        let slot = self.estimate_slot[i];
        let delayed = match self.mode {
            ReplayMode::Controller if slot != u32::MAX => {
                self.layer.replay_time(self.schedule, i, inputs.t).map(|s| (slot as usize, s))
            }
            _ => None,
        };
        let (nominal, interconnection) = (received.nominal, received.interconnection);
        let (output, bound_used) = if let Some((slot, s)) = delayed {
            // Eq. 25 read literally: ū_i(t − τ) uses θ̂_i(t − τ), λ̂_i(t − τ).
            let estimates = &mut delayed_estimates[..p + 1];
            inputs.past.past(slot, s, estimates);
            let (delayed_weights, delayed_bound) = estimates.split_at(p);
            let output = controller.control_from_terms(
                &received.terms,
                nominal,
                interconnection,
                delayed_weights,
                delayed_bound[0],
                basis_values,
            );
            (output, delayed_bound[0])
        } else {
            let terms = &received.terms;
            (controller.control_from_terms(terms, nominal, interconnection, weights, bound, basis_values), bound)
        };
        match inputs.held.get(i) {
            Some(&held) if !held.is_nan() => output.with_switching(held, bound_used),
            _ => output,
        }
    }
}

/// Subsystems per block of [`ClosedLoop::rates`]'s two passes.
const RATE_BLOCK: usize = 8;

/// What subsystem `i`'s control takes from the received state, and the plant's own terms at the truth, from the
/// first pass of [`ClosedLoop::rates`].
#[derive(Debug, Clone, Copy, Default)]
struct Received {
    terms: ReceivedTerms,
    /// α_i and β_i at the received states.
    nominal: f64,
    interconnection: f64,
    /// α_i and β_i at the true states (the plant's).
    nominal_true: f64,
    interconnection_true: f64,
    /// η_i at the true state (0 for output samples, which do not read it).
    uncertainty: f64,
}

impl ClosedLoop<'_> {
    /// For output samples: the received states at `t` on `channels` (into their blocks of `scratch.received`) and
    /// the controls of `subsystems` (into `scratch.controls[i]`), from the plant state `x` (read in the blocks of
    /// `channels` only) and the estimates of those subsystems laid out one after the other in `estimates` (θ̂_i,
    /// then λ̂_i). `channels` must hold `subsystems` and their neighbours. Same computation as the right-hand side.
    pub fn observe(
        &self,
        t: f64,
        x: &[f64],
        subsystems: &[usize],
        channels: &[usize],
        estimates: &[f64],
        past: &History,
        scratch: &mut ClosedLoopScratch,
    ) {
        for &channel in channels {
            self.layer.receive_channel(self.schedule, t, channel, x, past, &mut scratch.received);
        }
        let inputs = Inputs { t, y: x, received: &scratch.received, broadcasts: &[], past, held: &[] };
        let mut at = 0;
        for &i in subsystems {
            let p = self.weight_range(i).len();
            let (weights, bound) = (&estimates[at..at + p], estimates[at + p]);
            at += p + 1;
            let (basis_values, delayed_estimates) = scratch.work.split_at_mut(self.max_weights);
            let basis_values = &mut basis_values[..p];
            let received = self.received::<false, 0>(i, &inputs, basis_values);
            let output = self.subsystem_output(i, &inputs, &received, weights, bound, basis_values, delayed_estimates);
            scratch.controls[i] = output.control;
        }
    }
}
