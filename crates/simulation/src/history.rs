//! The dense history of the recorded components, read by replay (docs/model.md §5).
//!
//! Every completed step appends one segment: a polynomial per recorded component in the local coordinate
//! `θ = (t − t_start)/h ∈ [0, 1]`, given by the integrator's own continuous extension (cubic Hermite for RK4, the
//! 4th-order dense output for Dormand–Prince), stored as power-basis coefficients. Segments are kept in a ring
//! buffer and pruned once they end more than `keep` seconds before the newest time, so memory is bounded by
//! `τ_max / h` segments per recorded component. Written by hand because the replay semantics (a constant initial
//! past, exact segment boundaries at breakpoints, pruning at `t − τ_max`) are the heart of this project.

use std::sync::atomic::{AtomicUsize, Ordering};

use resilient_anomaly::PastValues;

/// The maximum number of power-basis coefficients per component and segment (degree 4).
pub const MAX_COEFFICIENTS: usize = 5;

/// A ring buffer of polynomial segments of the recorded components.
#[derive(Debug, Clone)]
pub struct History {
    width: usize,
    coefficients: usize,
    initial_time: f64,
    initial: Vec<f64>,
    keep: f64,
    starts: Vec<f64>,
    steps: Vec<f64>,
    data: Vec<f64>,
    head: usize,
    len: usize,
    /// The logical index of the segment the last read found: reads come in time order, a few per step, so the
    /// next read is almost always in that segment or the one after it (checked, so a stale hint only costs the
    /// binary search).
    hint: SegmentHint,
}

/// [`History`]'s search hint: an atomic so that the parallel right-hand side of a large network may read the
/// history from several threads (relaxed: any value is correct, it only decides where the search starts).
#[derive(Debug, Default)]
struct SegmentHint(AtomicUsize);

impl Clone for SegmentHint {
    fn clone(&self) -> Self {
        Self(AtomicUsize::new(self.0.load(Ordering::Relaxed)))
    }
}

impl History {
    /// A history of `initial.len()` components whose past before `initial_time` is the constant `initial`, with
    /// `coefficients` (≤ [`MAX_COEFFICIENTS`]) per segment, keeping `keep` seconds, with room for `capacity`
    /// segments before it first grows.
    pub fn new(initial_time: f64, initial: Vec<f64>, coefficients: usize, keep: f64, capacity: usize) -> Self {
        assert!((1..=MAX_COEFFICIENTS).contains(&coefficients));
        let width = initial.len();
        let capacity = capacity.max(4);
        Self {
            width,
            coefficients,
            initial_time,
            initial,
            keep,
            starts: vec![0.0; capacity],
            steps: vec![0.0; capacity],
            data: vec![0.0; capacity * width * coefficients],
            head: 0,
            len: 0,
            hint: SegmentHint::default(),
        }
    }

    /// Forgets every segment and restarts from a new initial past.
    pub fn reset(&mut self, initial_time: f64, initial: &[f64]) {
        assert_eq!(initial.len(), self.width);
        self.initial_time = initial_time;
        self.initial.copy_from_slice(initial);
        self.head = 0;
        self.len = 0;
    }

    /// How long segments are kept after they end (the largest delay read).
    pub fn keep(&self) -> f64 {
        self.keep
    }

    /// Number of recorded components.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Coefficients per component and segment.
    pub fn coefficients(&self) -> usize {
        self.coefficients
    }

    /// Number of segments held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no segment is held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Segments the buffer can hold before it grows.
    pub fn capacity(&self) -> usize {
        self.starts.len()
    }

    /// Bytes held by the buffer.
    pub fn memory_bytes(&self) -> usize {
        8 * (self.starts.len() + self.steps.len() + self.data.len() + self.initial.len())
    }

    /// Appends the segment `[start, start + step]`; `fill` writes its coefficients, component after component
    /// (`width × coefficients` values, lowest degree first).
    pub fn push_segment(&mut self, start: f64, step: f64, fill: impl FnOnce(&mut [f64])) {
        if self.width == 0 {
            return;
        }
        if self.len == self.starts.len() {
            self.grow();
        }
        let physical = (self.head + self.len) % self.starts.len();
        self.starts[physical] = start;
        self.steps[physical] = step;
        let block = self.width * self.coefficients;
        fill(&mut self.data[physical * block..(physical + 1) * block]);
        self.len += 1;
    }

    /// Shortens the newest segment to `[start, start + step]` (`step` at most its length), keeping its polynomial:
    /// in the new local coordinate θ' = θ · h / `step`, the coefficient of θ^k scales by (`step` / h)^k. An event
    /// inside a step ends the step there.
    pub fn truncate_last(&mut self, step: f64) {
        if self.width == 0 || self.len == 0 {
            return;
        }
        let physical = (self.head + self.len - 1) % self.starts.len();
        let ratio = step / self.steps[physical];
        self.steps[physical] = step;
        let block = self.width * self.coefficients;
        for component in self.data[physical * block..(physical + 1) * block].chunks_exact_mut(self.coefficients) {
            let mut scale = 1.0;
            for c in component.iter_mut() {
                *c *= scale;
                scale *= ratio;
            }
        }
    }

    /// Drops the segments that end before `now − keep` (always keeping the newest one), with a margin of a few
    /// ulps so a segment ending exactly at `now − keep` survives rounding.
    pub fn prune(&mut self, now: f64) {
        let horizon = now - self.keep - 64.0 * f64::EPSILON * now.abs().max(1.0);
        while self.len > 1 {
            let oldest = self.head;
            if self.starts[oldest] + self.steps[oldest] < horizon {
                self.head = (self.head + 1) % self.starts.len();
                self.len -= 1;
            } else {
                break;
            }
        }
    }

    fn grow(&mut self) {
        let old_capacity = self.starts.len();
        let new_capacity = old_capacity * 2;
        let block = self.width * self.coefficients;
        let mut starts = vec![0.0; new_capacity];
        let mut steps = vec![0.0; new_capacity];
        let mut data = vec![0.0; new_capacity * block];
        for logical in 0..self.len {
            let physical = (self.head + logical) % old_capacity;
            starts[logical] = self.starts[physical];
            steps[logical] = self.steps[physical];
            data[logical * block..(logical + 1) * block]
                .copy_from_slice(&self.data[physical * block..(physical + 1) * block]);
        }
        self.starts = starts;
        self.steps = steps;
        self.data = data;
        self.head = 0;
    }

    #[inline]
    fn physical(&self, logical: usize) -> usize {
        let index = self.head + logical;
        if index >= self.starts.len() { index - self.starts.len() } else { index }
    }

    /// The logical index of the segment containing `t` (the nearest one when outside).
    #[inline]
    fn find(&self, t: f64) -> usize {
        // The last segment whose start is ≤ t: the hinted one or the next when it holds t, else by binary search.
        let holds = |logical: usize| {
            logical < self.len
                && self.starts[self.physical(logical)] <= t
                && (logical + 1 == self.len || self.starts[self.physical(logical + 1)] > t)
        };
        let hint = self.hint.0.load(Ordering::Relaxed);
        if holds(hint) {
            return hint;
        }
        // Stored only when it changes: threads of a large network's parallel right-hand side that read the same
        // segment leave the hint's cache line shared.
        if holds(hint + 1) {
            self.hint.0.store(hint + 1, Ordering::Relaxed);
            return hint + 1;
        }
        let (mut low, mut high) = (0usize, self.len);
        while high - low > 1 {
            let middle = (low + high) / 2;
            if self.starts[self.physical(middle)] <= t {
                low = middle;
            } else {
                high = middle;
            }
        }
        self.hint.0.store(low, Ordering::Relaxed);
        low
    }

    /// The value of component `slot` at `t`.
    pub fn value(&self, slot: usize, t: f64) -> f64 {
        let mut out = [0.0];
        self.past(slot, t, &mut out);
        out[0]
    }
}

impl PastValues for History {
    /// Values of slots `first_slot..first_slot + out.len()` at `t`: the constant initial past for
    /// `t ≤ initial_time`, else the segment containing `t` (extrapolating the newest segment past its end, which
    /// the integrators' step limits rule out).
    #[inline]
    fn past(&self, first_slot: usize, t: f64, out: &mut [f64]) {
        if t <= self.initial_time || self.len == 0 {
            out.copy_from_slice(&self.initial[first_slot..first_slot + out.len()]);
            return;
        }
        let logical = self.find(t);
        let physical = self.physical(logical);
        debug_assert!(
            logical > 0 || t >= self.starts[physical] - 1e-9 * self.steps[physical],
            "history read at t = {t} before its oldest segment at {} (pruned too early)",
            self.starts[physical]
        );
        let theta = (t - self.starts[physical]) / self.steps[physical];
        let block = self.width * self.coefficients;
        let base = physical * block + first_slot * self.coefficients;
        let coefficients = &self.data[base..base + out.len() * self.coefficients];
        for (value, c) in out.iter_mut().zip(coefficients.chunks_exact(self.coefficients)) {
            let mut acc = c[self.coefficients - 1];
            for k in (0..self.coefficients - 1).rev() {
                acc = acc * theta + c[k];
            }
            *value = acc;
        }
    }
}

/// Power-basis coefficients of the cubic Hermite interpolant on `[0, 1]` through `(y0, y1)` with derivatives
/// `(f0, f1)` (per unit time) over a step `h`.
#[inline]
pub fn hermite_coefficients(y0: f64, y1: f64, f0: f64, f1: f64, h: f64) -> [f64; 4] {
    let dy = y1 - y0;
    [y0, h * f0, 3.0 * dy - h * (2.0 * f0 + f1), -2.0 * dy + h * (f0 + f1)]
}

/// The cubic Hermite interpolant at `θ ∈ [0, 1]`.
#[inline]
pub fn hermite(y0: f64, y1: f64, f0: f64, f1: f64, h: f64, theta: f64) -> f64 {
    let c = hermite_coefficients(y0, y1, f0, f1, h);
    c[0] + theta * (c[1] + theta * (c[2] + theta * c[3]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic(t: f64) -> f64 {
        1.0 - 2.0 * t + 0.5 * t * t * t
    }
    fn cubic_rate(t: f64) -> f64 {
        -2.0 + 1.5 * t * t
    }

    #[test]
    fn hermite_reproduces_cubics_and_the_initial_past() {
        let mut history = History::new(0.0, vec![cubic(0.0)], 4, 0.5, 2);
        let h = 0.1;
        for k in 0..30 {
            let (a, b) = (k as f64 * h, (k + 1) as f64 * h);
            history.push_segment(a, h, |c| {
                c.copy_from_slice(&hermite_coefficients(cubic(a), cubic(b), cubic_rate(a), cubic_rate(b), h))
            });
            history.prune(b);
        }
        // Pruned to roughly keep / h segments, grown from capacity 4.
        assert!(history.len() <= 7, "{}", history.len());
        for t in [2.55, 2.71, 2.999, 3.0] {
            assert!((history.value(0, t) - cubic(t)).abs() < 1e-12, "t = {t}");
        }
        assert_eq!(history.value(0, -1.0), 1.0);
        assert_eq!(history.value(0, 0.0), 1.0);
    }

    /// The hinted search finds what the binary search finds, whatever the order of the reads: each segment holds
    /// a constant equal to its index (so the value read names the segment found), steps of uneven length, reads
    /// forwards, backwards, on segment starts and at random over the kept segments, and after a reset.
    #[test]
    fn the_hinted_search_finds_the_segment_a_binary_search_finds() {
        let mut history = History::new(0.0, vec![-1.0], 1, 1.0, 4);
        let (mut start, mut starts) = (0.0, Vec::new());
        for k in 0..40 {
            let step = 0.01 + 0.02 * ((k * 7 % 5) as f64);
            history.push_segment(start, step, |c| c[0] = k as f64);
            starts.push(start);
            start += step;
            history.prune(start);
        }
        let expected = |t: f64| {
            if t <= 0.0 {
                return -1.0;
            }
            // The last kept segment starting at or before t.
            let first = starts.len() - history.len();
            (first + starts[first..].iter().rposition(|&s| s <= t).expect("t within the kept segments")) as f64
        };
        let (oldest, newest) = (starts[starts.len() - history.len()], start);
        let span = newest - oldest;
        let mut times: Vec<f64> = (0..200).map(|k| oldest + span * k as f64 / 199.0).collect();
        times.extend(times.clone().into_iter().rev());
        times.extend(starts.iter().rev().take(history.len()));
        times.extend((0..200).map(|k| oldest + span * ((k * 37 % 101) as f64 / 100.0)));
        for &t in &times {
            assert_eq!(history.value(0, t), expected(t), "t = {t}");
        }
        history.reset(0.0, &[-1.0]);
        assert_eq!(history.value(0, 0.5), -1.0);
    }
}
