//! Run metrics (docs/model.md §6): MSE of the first states, convergence, divergence.

use crate::closed_loop::ClosedLoop;
use crate::divergence::{Divergence, DivergenceWatch};
use crate::history::MAX_COEFFICIENTS;
use crate::integrator::{Integrator, extension_value};
use crate::parallel;
use crate::settings::SimulationSettings;
use crate::uniform_order::with_uniform_order;

/// The metrics of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// MSE_i: the mean of x_i1(t_k)² over the grid `t_k = k·δ` (docs/model.md §6), up to the divergence time if any;
    /// empty when the run was asked not to compute it
    /// ([`SimulationSettings::mean_square_error`](crate::SimulationSettings::mean_square_error)).
    pub mse: Vec<f64>,
    /// Σ_k |z_ik| at the end of the run (the horizon, or the last finite state before divergence).
    pub final_error: Vec<f64>,
    /// `max_{t ∈ [T − window, T]} Σ_k |z_ik|` per subsystem; `None` when the run diverged before the window.
    pub tail_error: Option<Vec<f64>>,
    /// Not diverged and every tail error below the tolerance.
    pub converged: bool,
    /// The divergence, if any.
    pub divergence: Option<Divergence>,
    /// The largest |x_ik| of x(0) and the step ends.
    pub max_abs_state: f64,
    /// Number of points of the metric grid used.
    pub metric_points: usize,
}

/// The metric grid `t_k = k·δ` (docs/model.md §6), filled as the run goes: Σ x_i1(t_k)² for the MSE, and over the
/// convergence window `[T − window, T]` the largest Σ_k |z_ik| per subsystem.
#[derive(Debug)]
pub(crate) struct MetricGrid {
    interval: f64,
    window_start: f64,
    tolerance: f64,
    next: u64,
    points: usize,
    squared_sum: Vec<f64>,
    tail_error: Vec<f64>,
    reached_tail: bool,
    /// Whether MSE_i is computed; without it the grid starts at the convergence window.
    mean_square_error: bool,
    /// The plant state at a grid point (only the blocks in use are written).
    x: Vec<f64>,
}

impl MetricGrid {
    pub(crate) fn new(closed_loop: &ClosedLoop<'_>, settings: &SimulationSettings) -> Self {
        let m = closed_loop.system().network().len();
        let (interval, window_start) = (settings.metric_interval, settings.horizon - settings.convergence_window);
        Self {
            interval,
            window_start,
            tolerance: settings.convergence_tolerance,
            next: if settings.mean_square_error { 0 } else { first_in_window(interval, window_start) },
            points: 0,
            squared_sum: vec![0.0; m],
            tail_error: vec![0.0; m],
            reached_tail: false,
            mean_square_error: settings.mean_square_error,
            x: vec![0.0; closed_loop.plant_dimension()],
        }
    }

    /// Adds the grid points before `until` (and at it when `include_end`).
    ///
    /// The points strictly inside the last step go by [`Self::add_inside`]: each subsystem's polynomials (of x_i1;
    /// in the convergence window of every component) taken once, all the points evaluated in one loop. The others
    /// (the step's ends, an extension too large to be sure of finite values) one by one.
    pub(crate) fn sample<I: Integrator + Sync>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        until: f64,
        include_end: bool,
        divergence: &mut DivergenceWatch,
    ) {
        let network = closed_loop.system().network();
        let offsets = network.state_offsets();
        let (start, end) = (integrator.previous_time(), integrator.time());
        let window = self.window_start - 1e-9 * self.interval;
        // Whether every x_i1 polynomial of the step is finite everywhere on it: decided at its first inside point;
        // in the convergence window, every component's (the tail error reads them all).
        let mut bounded = None;
        let mut bounded_all = None;
        while let Some(s) = due(self.next, self.interval, until, include_end) {
            if s > start
                && s < end
                && *bounded.get_or_insert_with(|| bounded_extension(integrator, offsets, network.len()))
                && (s < window
                    || *bounded_all
                        .get_or_insert_with(|| bounded_components(integrator, 0..closed_loop.plant_dimension())))
            {
                self.add_inside(closed_loop, integrator, until, include_end, window, s >= window);
                continue;
            }
            let x = &mut self.x;
            integrator.interpolate_each(s, offsets[..network.len()].iter().copied(), |c, value| x[c] = value);
            if let Some(i) = (0..network.len()).find(|&i| !self.x[offsets[i]].is_finite()) {
                // Defensive: the divergence checks make this unreachable.
                let state = network.state_label(i, 0);
                divergence.found(Divergence { time: s, state, value: None, largest: None }, s);
                return;
            }
            self.next += 1;
            self.points += 1;
            for i in 0..network.len() {
                let first = self.x[offsets[i]];
                self.squared_sum[i] += first * first;
            }
            if s >= window {
                self.reached_tail = true;
                let x = &mut self.x;
                integrator.interpolate_each(s, 0..closed_loop.plant_dimension(), |c, value| x[c] = value);
                for (i, controller) in closed_loop.system().controllers().iter().enumerate() {
                    let error = controller.design().error_norm1(&self.x[offsets[i]..offsets[i + 1]]);
                    self.tail_error[i] = self.tail_error[i].max(error);
                }
            }
        }
    }

    /// Adds the next grid points strictly inside the last step (up to [`INSIDE_CHUNK`] of them, at least the next
    /// one), all before `window` or, with `tail`, all in it: the same values, sums and tail maxima, in the same order
    /// per subsystem, as point by point. Before `window` only x_i1 is evaluated; in it every component of the
    /// subsystem, for its tail error.
    fn add_inside<I: Integrator + Sync>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        until: f64,
        include_end: bool,
        window: f64,
        tail: bool,
    ) {
        let network = closed_loop.system().network();
        let (start, end) = (integrator.previous_time(), integrator.time());
        let step = end - start;
        let mut thetas = [0.0; INSIDE_CHUNK];
        let mut count = 0;
        while count < INSIDE_CHUNK {
            match due(self.next + count as u64, self.interval, until, include_end) {
                Some(s) if s > start && s < end && (s >= window) == tail => {
                    thetas[count] = (s - start) / step;
                    count += 1;
                }
                _ => break,
            }
        }
        let points = InsidePoints { thetas: &thetas[..count], tail, coefficients: integrator.history_coefficients() };
        let out = InsideSums { sums: &mut self.squared_sum, tails: &mut self.tail_error, x: &mut self.x };
        let subsystems = 0..network.len();
        if network.len() >= METRIC_PARALLEL_MIN && rayon::current_num_threads() > 1 {
            add_inside_parallel(closed_loop, integrator, &points, subsystems, out);
        } else {
            add_inside_range(closed_loop, integrator, &points, subsystems, out);
        }
        if tail {
            self.reached_tail = true;
        }
        self.next += count as u64;
        self.points += count;
    }

    /// The metrics of the run, the final errors evaluated at the divergence's last finite state or the end.
    pub(crate) fn finish<I: Integrator>(
        self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        divergence: DivergenceWatch,
    ) -> Metrics {
        let offsets = closed_loop.system().network().state_offsets();
        let evaluation_time = divergence.evaluation_time.unwrap_or(integrator.time());
        let final_error = closed_loop
            .system()
            .controllers()
            .iter()
            .enumerate()
            .map(|(i, controller)| {
                let block = offsets[i]..offsets[i + 1];
                let x: Vec<f64> = block.map(|c| integrator.interpolate_component(evaluation_time, c)).collect();
                controller.design().error_norm1(&x)
            })
            .collect();
        let count = self.points.max(1) as f64;
        let mse =
            if self.mean_square_error { self.squared_sum.iter().map(|s| s / count).collect() } else { Vec::new() };
        let diverged = divergence.divergence.is_some();
        let converged = !diverged && self.reached_tail && self.tail_error.iter().all(|e| *e < self.tolerance);
        Metrics {
            mse,
            final_error,
            tail_error: (self.reached_tail && !diverged).then_some(self.tail_error),
            converged,
            divergence: divergence.divergence,
            max_abs_state: divergence.max_abs_state,
            metric_points: self.points,
        }
    }
}

/// Most grid points [`MetricGrid::add_inside`] takes at once (on the stack).
const INSIDE_CHUNK: usize = 64;

/// Networks from this size on evaluate their grid points inside a step in parallel, in ranges of
/// [`METRIC_PARALLEL_GRAIN`] subsystems (a point costs a subsystem a few multiplications: larger ranges than the
/// right-hand side's). Each subsystem's sums are its own, so the result is the same on any number of threads.
const METRIC_PARALLEL_MIN: usize = 4096;
const METRIC_PARALLEL_GRAIN: usize = 2048;

/// Subsystem orders up to this keep their extension polynomials on the stack for the tail error's points.
const ORDER_ON_STACK: usize = 8;

/// The grid points inside a step: their local coordinates θ, whether they lie in the convergence window, and the
/// number of extension coefficients.
struct InsidePoints<'a> {
    thetas: &'a [f64],
    tail: bool,
    coefficients: usize,
}

/// The sums of a contiguous range of subsystems, each slice starting at the range's first subsystem (`x` at its
/// first state component).
struct InsideSums<'a> {
    sums: &'a mut [f64],
    tails: &'a mut [f64],
    x: &'a mut [f64],
}

/// [`add_inside_range`] split in halves down to [`METRIC_PARALLEL_GRAIN`] subsystems, the halves joined by rayon.
fn add_inside_parallel<I: Integrator + Sync>(
    closed_loop: &ClosedLoop<'_>,
    integrator: &I,
    points: &InsidePoints<'_>,
    range: std::ops::Range<usize>,
    out: InsideSums<'_>,
) {
    if range.len() <= METRIC_PARALLEL_GRAIN {
        add_inside_range(closed_loop, integrator, points, range, out);
        return;
    }
    let middle = range.start + range.len() / 2;
    let offsets = closed_loop.system().network().state_offsets();
    let (sums_left, sums_right) = out.sums.split_at_mut(middle - range.start);
    let (tails_left, tails_right) = out.tails.split_at_mut(middle - range.start);
    let (x_left, x_right) = out.x.split_at_mut(offsets[middle] - offsets[range.start]);
    rayon::join(
        || {
            let out = InsideSums { sums: sums_left, tails: tails_left, x: x_left };
            add_inside_parallel(closed_loop, integrator, points, range.start..middle, out)
        },
        || {
            let out = InsideSums { sums: sums_right, tails: tails_right, x: x_right };
            add_inside_parallel(closed_loop, integrator, points, middle..range.end, out)
        },
    );
}

/// The grid points inside the step for subsystems `range`: Σ x_i1² over every point and, in the convergence window,
/// the tail error's maximum. Monomorphised on orders 1–4 when every subsystem has the same one, so that a point's
/// block of the state and its Σ_k |z_ik| are loops of a constant count (the window's points evaluate them for every
/// subsystem).
fn add_inside_range<I: Integrator>(
    closed_loop: &ClosedLoop<'_>,
    integrator: &I,
    points: &InsidePoints<'_>,
    range: std::ops::Range<usize>,
    out: InsideSums<'_>,
) {
    with_uniform_order!(closed_loop.uniform_order(), N => add_inside_of_order::<I, N>(closed_loop, integrator, points, range, out))
}

/// [`add_inside_range`] for subsystems of order `N` (`N = 0`: any orders, from the network's offsets).
fn add_inside_of_order<I: Integrator, const N: usize>(
    closed_loop: &ClosedLoop<'_>,
    integrator: &I,
    points: &InsidePoints<'_>,
    range: std::ops::Range<usize>,
    out: InsideSums<'_>,
) {
    let offsets = closed_loop.system().network().state_offsets();
    let controllers = closed_loop.system().controllers();
    let (thetas, count) = (points.thetas, points.coefficients);
    let base = offsets[range.start];
    for (k, i) in range.enumerate() {
        let first = offsets[i];
        let mut total = out.sums[k];
        if !points.tail {
            let c = integrator.extension_coefficients(first);
            for &theta in thetas {
                let value = extension_value(&c, count, theta);
                total += value * value;
            }
        } else {
            let block = if N > 0 { first..first + N } else { first..offsets[i + 1] };
            let x = &mut out.x[block.start - base..block.end - base];
            let design = controllers[i].design();
            let mut tail = out.tails[k];
            // Each component's polynomial taken once for all the points (recomputed per point past
            // `ORDER_ON_STACK` components).
            let mut polynomials = [[0.0; MAX_COEFFICIENTS]; ORDER_ON_STACK];
            let on_stack = block.len() <= ORDER_ON_STACK;
            if on_stack {
                for (polynomial, component) in polynomials.iter_mut().zip(block.clone()) {
                    *polynomial = integrator.extension_coefficients(component);
                }
            }
            for &theta in thetas {
                for (j, (value, component)) in x.iter_mut().zip(block.clone()).enumerate() {
                    *value = if on_stack {
                        extension_value(&polynomials[j], count, theta)
                    } else {
                        extension_value(&integrator.extension_coefficients(component), count, theta)
                    };
                }
                total += x[0] * x[0];
                tail = tail.max(design.error_norm1(x));
            }
            out.tails[k] = tail;
        }
        out.sums[k] = total;
    }
}

/// Whether the x_i1 extensions of the last step are finite everywhere on it: every coefficient below 10³⁰⁰ in
/// magnitude, so that with `θ ∈ (0, 1)` no value can overflow.
fn bounded_extension<I: Integrator + Sync>(integrator: &I, offsets: &[usize], subsystems: usize) -> bool {
    parallel::all(0..subsystems, |i| bounded(integrator, offsets[i]))
}

/// Whether the extensions of `components` over the last step are finite everywhere on it (as above).
fn bounded_components<I: Integrator + Sync>(integrator: &I, components: std::ops::Range<usize>) -> bool {
    parallel::all(components, |c| bounded(integrator, c))
}

/// Whether the extension of component `c` over the last step is finite everywhere on it (as above).
fn bounded<I: Integrator>(integrator: &I, c: usize) -> bool {
    integrator.extension_coefficients(c).iter().all(|v| v.abs() < 1e300)
}

/// The index of the first grid point in the convergence window (`s ≥ window_start − 10⁻⁹ δ`, as
/// [`MetricGrid::sample`] decides it).
fn first_in_window(interval: f64, window_start: f64) -> u64 {
    let window = window_start - 1e-9 * interval;
    if window <= 0.0 {
        return 0;
    }
    let mut index = (window / interval).floor() as u64;
    while index > 0 && (index - 1) as f64 * interval >= window {
        index -= 1;
    }
    while (index as f64 * interval) < window {
        index += 1;
    }
    index
}

/// The time of grid point `index` on a grid of `interval`, when it is due before `until` (at `until` too when
/// `include_end`), clamped to `until` (within a billionth of the interval).
pub(crate) fn due(index: u64, interval: f64, until: f64, include_end: bool) -> Option<f64> {
    let s = index as f64 * interval;
    let slack = 1e-9 * interval;
    if s < until - slack || (include_end && s <= until + slack) { Some(s.min(until)) } else { None }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `first_in_window` is the first index [`due`]'s points put in the window, against a walk over every index.
    #[test]
    fn the_first_point_in_the_window_is_the_first_one_the_grid_puts_there() {
        for interval in [1e-3, 1e-2, 0.1, 0.3, 1.0 / 3.0, 0.7] {
            for window_start in [-1.0, 0.0, 1e-12, 0.5, 1.0, 2.0 / 3.0, 7.0, 13.999_999_999_9, 14.0, 14.3] {
                let window = window_start - 1e-9 * interval;
                let walked = (0u64..).find(|&k| k as f64 * interval >= window).unwrap();
                assert_eq!(first_in_window(interval, window_start), walked, "δ = {interval}, window at {window_start}");
            }
        }
    }
}
