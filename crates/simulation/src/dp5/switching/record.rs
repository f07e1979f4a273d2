//! The record of a switching factor as applied, for a controller that later reads its own replayed measurements
//! (eq. 25, 27): the law applied to the same received values gives the same factor again, so over a replay window
//! the factor of τ earlier is replayed, Filippov's equivalent value included, and where the controller read
//! replayed values then, its own sign decides.

use std::collections::VecDeque;

/// One accepted step of one surface's switching factor as applied: linear from `from` to `to` over
/// `[start, end]`, or `truth = false` where the controller read replayed values then.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Piece {
    pub(super) start: f64,
    pub(super) end: f64,
    pub(super) from: f64,
    pub(super) to: f64,
    pub(super) truth: bool,
}

/// Per surface: the pieces of its applied switching factor over the last `keep` seconds, and the replay delay of
/// the current segment (NaN when its controller reads the present).
#[derive(Debug, Clone, Default)]
pub(super) struct Record {
    pub(super) pieces: Vec<VecDeque<Piece>>,
    pub(super) delays: Vec<f64>,
}

impl Record {
    /// The index of the piece whose replay holds time `t` (the piece holding `t − delay`): at a boundary the later
    /// one when `t` is the step's start (`opening`), else the earlier one (the step's interior lies in it). The
    /// boundaries are compared in the present, `p.end + delay` against `t`, the same sum [`next_jump`](Self::next_jump)
    /// lands on, so a step started on a jump never sees the piece before it by rounding (`t − delay` does not
    /// round-trip).
    pub(super) fn find(&self, k: usize, t: f64, delay: f64, opening: bool) -> Option<usize> {
        let pieces = &self.pieces[k];
        let tolerance = 8.0 * f64::EPSILON * t.abs().max(1.0);
        let i = if opening {
            pieces.partition_point(|p| p.end + delay <= t + tolerance)
        } else {
            pieces.partition_point(|p| p.end + delay < t)
        };
        (i < pieces.len() && pieces[i].start + delay <= t + tolerance).then_some(i)
    }

    /// The switching factor replayed at `t` for surface `k` (a step starting at `start`): the one applied at
    /// `t − τ` when the controller then read the truth.
    pub(super) fn replayed(&self, k: usize, t: f64, start: f64) -> Option<f64> {
        let delay = self.delays[k];
        if delay.is_nan() {
            return None;
        }
        let past = t - delay;
        let opening = t <= start + 8.0 * f64::EPSILON * t.abs().max(1.0);
        let piece = self.pieces[k][self.find(k, t, delay, opening)?];
        if !piece.truth {
            return None;
        }
        let length = piece.end - piece.start;
        let theta = if length > 0.0 { ((past - piece.start) / length).clamp(0.0, 1.0) } else { 1.0 };
        Some(piece.from + theta * (piece.to - piece.from))
    }

    /// The first time after `t` where surface `k`'s replayed factor jumps or changes source, if any.
    pub(super) fn next_jump(&self, k: usize, t: f64) -> Option<f64> {
        let delay = self.delays[k];
        if delay.is_nan() {
            return None;
        }
        let pieces = &self.pieces[k];
        let first = self.find(k, t, delay, true)?;
        // A jump within rounding of `t` has been reached (another surface, or the driver, landed there).
        let reached = t + 64.0 * f64::EPSILON * t.abs().max(1.0);
        (first + 1..pieces.len()).find_map(|j| {
            let (p, q) = (pieces[j - 1], pieces[j]);
            let jump = p.truth != q.truth || (p.truth && p.to != q.from) || p.end != q.start;
            (jump && p.end + delay > reached).then_some(p.end + delay)
        })
    }
}
