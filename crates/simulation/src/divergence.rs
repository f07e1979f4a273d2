//! Divergence (docs/model.md §5): the first time any |x| exceeds the threshold or any value becomes non-finite,
//! located on the integrator's continuous extension; the run stops there and says when and which state.

use crate::closed_loop::ClosedLoop;
use crate::integrator::Integrator;
use crate::parallel::fold;

/// Where and why a run diverged (docs/model.md §5): the first time any |x| exceeded the threshold or any value became
/// non-finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// The time in seconds.
    pub time: f64,
    /// The offending signal: `x3_1`, `theta2_5`, `lambda1`, `u4`, … or `step size` when the adaptive integrator's
    /// step collapsed (then `value` is the step size). When values became non-finite, the plant state that escaped:
    /// of those non-finite, the one largest at the last finite state.
    pub state: String,
    /// Its value when finite (above the threshold), `None` when it became NaN or infinite.
    pub value: Option<f64>,
    /// When a value became non-finite: the plant state largest in magnitude at the last finite state, and its
    /// value (usually the subsystem that blew up and took the others with it through an interconnection).
    pub largest: Option<(String, f64)>,
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.value {
            Some(step) if self.state == "step size" => {
                write!(f, "diverged at t = {:.4} s (the adaptive step size collapsed to {step:.1e} s", self.time)?;
                if let Some((state, value)) = &self.largest {
                    write!(f, "; largest state: {state} = {value:.3e}")?;
                }
                write!(f, ")")
            }
            Some(v) => write!(f, "diverged at t = {:.4} s ({} = {:.3e})", self.time, self.state, v),
            None => match &self.largest {
                Some((state, value)) if *state == self.state => write!(
                    f,
                    "diverged at t = {:.4} s ({state} escaped: {value:.3e} at the last finite state, then non-finite)",
                    self.time
                ),
                Some((state, value)) => write!(
                    f,
                    "diverged at t = {:.4} s ({} became non-finite; largest state just before: {state} = {value:.3e})",
                    self.time, self.state
                ),
                None => write!(f, "diverged at t = {:.4} s ({} became non-finite)", self.time, self.state),
            },
        }
    }
}

/// Watches the step ends for a divergence, and the largest |x| on the way.
#[derive(Debug)]
pub(crate) struct DivergenceWatch {
    threshold: f64,
    /// The largest |x_ik| of x(0) (set by the driver) and the step ends.
    pub(crate) max_abs_state: f64,
    /// The divergence, once found.
    pub(crate) divergence: Option<Divergence>,
    /// The time of the last finite state, where the end-of-run metrics are evaluated after a divergence.
    pub(crate) evaluation_time: Option<f64>,
}

impl DivergenceWatch {
    pub(crate) fn new(threshold: f64) -> Self {
        Self { threshold, max_abs_state: 0.0, divergence: None, evaluation_time: None }
    }

    /// Records a divergence found elsewhere (a sample, a metric point) at `time`, where the state was last finite.
    pub(crate) fn found(&mut self, divergence: Divergence, evaluation_time: f64) {
        self.divergence = Some(divergence);
        self.evaluation_time = Some(evaluation_time);
    }

    /// Checks the step just taken. Returns how far the step's samples are valid: `(until, include_end)`, the step's
    /// end when nothing diverged (`include_end` = `last`, the run's last step), else the crossing of the threshold or
    /// the step's start.
    pub(crate) fn check_step<I: Integrator>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        last: bool,
    ) -> (f64, bool) {
        let t = integrator.time();
        let t_previous = integrator.previous_time();
        let plant = closed_loop.plant_dimension();
        let state = integrator.state();
        // The usual step: one pass without an early exit over everything, which finds nothing to report (in
        // parallel chunks on a large state: `&` and `max` give the same result in any order).
        let limit = self.threshold.min(f64::MAX);
        let within = |values: &[f64]| {
            let (mut clean, mut largest) = (true, 0.0f64);
            for value in values {
                let magnitude = value.abs();
                clean &= magnitude <= limit;
                largest = largest.max(magnitude);
            }
            (clean, largest)
        };
        let (clean, largest) = fold(&state[..plant], within, |(a, x), (b, y)| (a & b, x.max(y)));
        let both = |a, b| a & b;
        let clean = clean & fold(&state[plant..], all_finite, both) & fold(integrator.derivative(), all_finite, both);
        if clean {
            self.max_abs_state = self.max_abs_state.max(largest);
            return (t, last);
        }
        // Divergence: the first component above the threshold (plant) or non-finite (anything).
        let mut offending = None;
        for (index, value) in state.iter().enumerate() {
            if !value.is_finite() {
                offending = Some((index, None, false));
                break;
            }
            if index < plant {
                let magnitude = value.abs();
                if magnitude > self.threshold {
                    offending = Some((index, Some(*value), false));
                    break;
                }
                self.max_abs_state = self.max_abs_state.max(magnitude);
            }
        }
        // A finite state with a non-finite derivative (e.g. exp overflowing in a coupling) makes the step's
        // continuous extension unusable too.
        if offending.is_none()
            && let Some(index) = integrator.derivative().iter().position(|v| !v.is_finite())
        {
            offending = Some((index, None, true));
        }
        let Some((index, value, rate)) = offending else {
            return (t, last);
        };
        let label = closed_loop.component_label(index);
        let label = if rate { format!("d{label}/dt") } else { label };
        let (until, include_end) = match value {
            Some(_) => {
                // Above the threshold: locate the crossing on the continuous extension.
                let time = crossing_time(integrator, index, t_previous, t, self.threshold);
                let value = Some(integrator.interpolate_component(time, index));
                self.divergence = Some(Divergence { time, state: label, value, largest: None });
                (time, false)
            }
            None => {
                // Non-finite at the step end: the extension is unusable, the step start is the last finite state.
                // One overflow usually turns every coupled state non-finite within the same step, so the first
                // non-finite index says nothing; the state named is the one that escaped: of the plant states
                // non-finite now, the largest at the step start (the first on ties).
                // One pass: the largest plant state at the step start overall, and among those now non-finite
                // (a derivative-only failure, `rate`, names no state).
                let mut largest: Option<(usize, f64)> = None;
                let mut escaped: Option<(usize, f64)> = None;
                for c in 0..plant {
                    let v = integrator.interpolate_component(t_previous, c);
                    let larger = |best: Option<(usize, f64)>| best.is_none_or(|(_, b)| v.abs() > b.abs());
                    if larger(largest) {
                        largest = Some((c, v));
                    }
                    if !rate && !state[c].is_finite() && larger(escaped) {
                        escaped = Some((c, v));
                    }
                }
                let label = escaped.map_or(label, |(c, _)| closed_loop.component_label(c));
                let largest = largest.map(|(c, v)| (closed_loop.component_label(c), v));
                self.divergence = Some(Divergence { time: t, state: label, value: None, largest });
                (t_previous, true)
            }
        };
        self.evaluation_time = Some(until);
        (until, include_end)
    }

    /// The integrator could not continue at `time` (its step size collapsed to `step`): a divergence there, naming
    /// the largest plant state, unless one was found already.
    pub(crate) fn step_size_collapsed<I: Integrator>(
        &mut self,
        closed_loop: &ClosedLoop<'_>,
        integrator: &I,
        time: f64,
        step: f64,
    ) {
        if self.divergence.is_none() {
            let plant = closed_loop.plant_dimension();
            let largest = (0..plant)
                .map(|c| (c, integrator.state()[c]))
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .map(|(c, v)| (closed_loop.component_label(c), v));
            self.found(Divergence { time, state: "step size".into(), value: Some(step), largest }, time);
        }
    }
}

/// Whether every value is finite: v·0 is ±0 for a finite v and NaN otherwise, and a NaN survives every sum. Four
/// independent sums, so the loop runs on vector instructions.
fn all_finite(values: &[f64]) -> bool {
    let mut lanes = [0.0f64; 4];
    let chunks = values.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (lane, value) in lanes.iter_mut().zip(chunk) {
            *lane += value * 0.0;
        }
    }
    let tail: f64 = rest.iter().map(|value| value * 0.0).sum();
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail == 0.0
}

/// The first time in `[a, b]` where |component| exceeds `threshold`, by bisection on the continuous extension.
fn crossing_time<I: Integrator>(integrator: &I, component: usize, a: f64, b: f64, threshold: f64) -> f64 {
    let (mut low, mut high) = (a, b);
    if integrator.interpolate_component(low, component).abs() > threshold {
        return low;
    }
    for _ in 0..60 {
        let middle = 0.5 * (low + high);
        if integrator.interpolate_component(middle, component).abs() > threshold {
            high = middle;
        } else {
            low = middle;
        }
        if high - low <= 1e-14 * b.abs().max(1.0) {
            break;
        }
    }
    high
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn all_finite_finds_any_non_finite_value_at_any_position() {
        for length in 0..11 {
            let mut values: Vec<f64> = (0..length).map(|k| 1e300 * (k as f64 - 4.5)).collect();
            assert!(all_finite(&values), "length {length}");
            for position in 0..length {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let kept = std::mem::replace(&mut values[position], bad);
                    assert!(!all_finite(&values), "{bad} at {position} of {length}");
                    values[position] = kept;
                }
            }
        }
        assert!(all_finite(&[f64::MAX, -f64::MAX, -0.0, f64::MIN_POSITIVE]));
    }
}
