//! The breakpoints of a schedule and the segments between them.
//!
//! The closed loop's right-hand side is smooth between breakpoints but not across them, so every integrator steps
//! exactly onto each one (docs/model.md §5):
//! * window edges `t_h`, `t_h + t_d,h` (the delivered value switches), and the times where a kind's delivered value
//!   jumps ([`AnomalyKind::breakpoints`](crate::AnomalyKind::breakpoints));
//! * `t = 0`, where the constant pre-history meets the solution;
//! * propagated kinks: a kink of the solution at `s` reaches the delivered value at `s + τ` when a replay window with
//!   delay τ is active then. Each propagation raises the order of the discontinuous derivative by one; chains are
//!   followed [`MAX_KINK_PROPAGATIONS`] deep, past which the jump sits in a derivative no 4th/5th-order method sees.
//!   A chain from an edge `e` with one delay is computed as `e + k·τ`, never by repeated addition.
//!
//! Breakpoints closer than a few ulps are merged.

use crate::schedule::AnomalySchedule;

/// How many times a kink is propagated through replay delays (see the module documentation).
pub const MAX_KINK_PROPAGATIONS: usize = 8;

/// The segments `[b_k, b_k+1)` between consecutive breakpoints of a schedule over `[0, horizon]`, each with the set
/// of windows active on it.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentPlan {
    boundaries: Vec<f64>,
    active_offsets: Vec<usize>,
    active_windows: Vec<u32>,
}

#[derive(Clone, Copy)]
struct Kink {
    base: f64,
    delay: f64,
    count: u32,
    depth: usize,
}

impl Kink {
    fn value(&self) -> f64 {
        self.base + self.count as f64 * self.delay
    }
}

impl SegmentPlan {
    /// Plans the segments of `schedule` over `[0, horizon]`.
    pub fn new(schedule: &AnomalySchedule, horizon: f64) -> Self {
        let windows = schedule.windows();
        let mut edges = vec![0.0];
        let mut scratch = Vec::new();
        for window in windows {
            edges.push(window.start);
            edges.push(window.end());
            scratch.clear();
            window.kind.breakpoints(window.start, window.end(), &mut scratch);
            edges.extend(scratch.iter().copied().filter(|t| *t > window.start && *t < window.end()));
        }
        let mut delays: Vec<f64> = windows.iter().filter_map(|w| w.delay()).collect();
        delays.sort_by(f64::total_cmp);
        delays.dedup();
        let inside_replay =
            |t: f64, tau: f64| windows.iter().any(|w| w.delay() == Some(tau) && w.start < t && t < w.end());
        let mut points: Vec<f64> = edges.iter().copied().filter(|t| *t >= 0.0 && *t < horizon).collect();
        let mut queue: Vec<Kink> = points.iter().map(|&t| Kink { base: t, delay: 0.0, count: 0, depth: 0 }).collect();
        while let Some(kink) = queue.pop() {
            if kink.depth >= MAX_KINK_PROPAGATIONS {
                continue;
            }
            let value = kink.value();
            for &tau in &delays {
                let next = if kink.count > 0 && kink.delay == tau {
                    Kink { count: kink.count + 1, depth: kink.depth + 1, ..kink }
                } else {
                    Kink { base: value, delay: tau, count: 1, depth: kink.depth + 1 }
                };
                let t = next.value();
                if t < horizon && inside_replay(t, tau) {
                    points.push(t);
                    queue.push(next);
                }
            }
        }
        points.push(horizon);
        points.sort_by(f64::total_cmp);
        let mut boundaries: Vec<f64> = Vec::with_capacity(points.len());
        for t in points {
            if t < 0.0 || t > horizon {
                continue;
            }
            match boundaries.last() {
                Some(&last) if t - last <= merge_tolerance(t) => {
                    // Keep the horizon exact when something lands a few ulps before it.
                    if t == horizon {
                        *boundaries.last_mut().expect("non-empty") = horizon;
                    }
                }
                _ => boundaries.push(t),
            }
        }
        if boundaries.len() == 1 {
            // horizon == 0: one empty segment.
            boundaries.push(horizon);
        }
        let mut active_offsets = Vec::with_capacity(boundaries.len());
        let mut active_windows = Vec::new();
        active_offsets.push(0);
        for pair in boundaries.windows(2) {
            let middle = 0.5 * (pair[0] + pair[1]);
            for (index, window) in windows.iter().enumerate() {
                if window.is_active(middle) {
                    active_windows.push(index as u32);
                }
            }
            active_offsets.push(active_windows.len());
        }
        Self { boundaries, active_offsets, active_windows }
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.boundaries.len() - 1
    }

    /// True when there is no segment (never: a plan has at least one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Start of segment `k`.
    pub fn start(&self, k: usize) -> f64 {
        self.boundaries[k]
    }

    /// End of segment `k`.
    pub fn end(&self, k: usize) -> f64 {
        self.boundaries[k + 1]
    }

    /// The windows (indices into the schedule) active on segment `k`.
    pub fn active(&self, k: usize) -> &[u32] {
        &self.active_windows[self.active_offsets[k]..self.active_offsets[k + 1]]
    }

    /// All segment boundaries, `0 = b_0 < b_1 < … < b_K = horizon`.
    pub fn boundaries(&self) -> &[f64] {
        &self.boundaries
    }

    /// The segment containing `t` (the last one for `t ≥ horizon`).
    pub fn segment_at(&self, t: f64) -> usize {
        let k = self.boundaries.partition_point(|&b| b <= t);
        k.saturating_sub(1).min(self.len() - 1)
    }
}

fn merge_tolerance(t: f64) -> f64 {
    16.0 * f64::EPSILON * t.abs().max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{AnomalyWindow, ReplayMode};

    #[test]
    fn no_anomaly_is_one_segment() {
        let plan = SegmentPlan::new(&AnomalySchedule::none(), 15.0);
        assert_eq!(plan.boundaries(), &[0.0, 15.0]);
        assert!(plan.active(0).is_empty());
    }

    #[test]
    fn edges_and_propagated_kinks() {
        // One replay window [1, 2) with τ = 0.3: kinks at 1 + k·0.3 inside the window (1.3, 1.6, 1.9). The
        // pre-history kink at 0 does not propagate: no window reads x(0) at t = 0.3.
        let schedule =
            AnomalySchedule::new(vec![AnomalyWindow::replay(1.0, 1.0, 0.3, vec![0])], ReplayMode::Measurements, 1)
                .unwrap();
        let plan = SegmentPlan::new(&schedule, 3.0);
        let b = plan.boundaries();
        let expected = [0.0, 1.0, 1.3, 1.6, 1.9, 2.0, 3.0];
        assert_eq!(b.len(), expected.len(), "{b:?}");
        for (got, want) in b.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "{b:?}");
        }
        // 1.3 is computed as 1 + 1·0.3, 1.9 as 1 + 3·0.3, not by repeated addition.
        assert_eq!(b[4], 1.0 + 3.0 * 0.3);
        assert_eq!(plan.active(0), &[] as &[u32]);
        assert_eq!(plan.active(1), &[0]);
        assert_eq!(plan.active(4), &[0]);
        assert!(plan.active(5).is_empty());
        assert_eq!(plan.segment_at(1.0), 1);
        assert_eq!(plan.segment_at(0.99), 0);
        assert_eq!(plan.segment_at(3.0), plan.len() - 1);
    }

    #[test]
    fn pre_history_kink_reaches_an_early_window() {
        // Window [0.1, 1) with τ = 0.25: the kink at t = 0 shows at 0.25, 0.5, 0.75.
        let schedule =
            AnomalySchedule::new(vec![AnomalyWindow::replay(0.1, 0.9, 0.25, vec![0])], ReplayMode::Measurements, 1)
                .unwrap();
        let plan = SegmentPlan::new(&schedule, 1.0);
        for t in [0.25, 0.5, 0.75, 0.35, 0.6, 0.85] {
            assert!(plan.boundaries().iter().any(|b| (b - t).abs() < 1e-12), "{t} missing: {:?}", plan.boundaries());
        }
    }
}
