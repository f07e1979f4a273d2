//! Dormand–Prince 5(4) across switching surfaces (a robust law that switches on z_in = 0, docs/model.md §3):
//! modes held over each step, located crossings, and Filippov's sliding mode.
//!
//! Each surface σ_k(t, y) = 0 of the system ([`DelaySystem::switching_surfaces`]) has a mode for the step:
//!
//! * [`Mode::Positive`] / [`Mode::Negative`]: the switching factor s_k is held at +1 / −1 in every stage, so the
//!   right-hand side is smooth inside the step and the error control never sees the jump;
//! * [`Mode::Sliding`]: s_k is Filippov's equivalent value s_eq ∈ [−1, 1], the one that keeps σ_k on the surface.
//!   The right-hand side is affine in s_k (u enters ẋ_i,n_i linearly, eq. 1), so σ̇_k = a_k + c_k s_k follows from
//!   the field at s_k = 0 and at s_k = 1: a_k is the derivative of σ_k along (1, f(s = 0)), c_k along
//!   (0, f(s = 1) − f(s = 0)), both by central differences of [`DelaySystem::switching_argument`] (exact up to
//!   rounding where σ_k is affine in the state, as z_in is), and s_eq = −a_k / c_k.
//!
//! After each accepted step the sign of every held mode's argument is checked at the step's end; where it changed
//! (or, sliding, where σ̇ at s = +1 turned non-negative or σ̇ at s = −1 non-positive, i.e. s_eq left [−1, 1]) the
//! crossing is located on the step's continuous extension by the Illinois method, the step is cut there (state,
//! continuous extension and history), and the mode is decided afresh from the measured field on both sides:
//! σ̇(+1) < 0 < σ̇(−1) slides; otherwise the side both point to. Where the argument does not depend on the current
//! s (a controller that reads replayed measurements computes z_in from delayed data), c_k = 0 and every crossing
//! is transversal: the same measurement decides it, without assuming either case. The first-same-as-last stage is
//! re-evaluated after every mode change. A run of [`ZENO_EVENTS`] crossings, each closer than
//! [`ZENO_STEP_FACTOR`] minimum steps after the previous one, stops with [`IntegrationError::SwitchingChatter`]
//! instead of grinding on.

use std::cell::RefCell;
use std::collections::VecDeque;

use super::Dp5;
use record::{Piece, Record};

mod record;
use crate::history::{History, MAX_COEFFICIENTS};
use crate::integrator::{IntegrationError, Integrator, IntegratorStatistics, StepOutcome};
use crate::system::DelaySystem;

/// The mode of one switching surface over a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// s = +1 (σ > 0).
    Positive,
    /// s = −1 (σ < 0).
    Negative,
    /// s = s_eq ∈ [−1, 1]: on the surface (Filippov).
    Sliding,
}

/// Relative step of the central differences of σ.
const PROBE: f64 = 1e-6;

/// At a segment's start, |σ| below this decides the mode by the measured field instead of σ's sign.
const ON_SURFACE: f64 = 1e-9;

/// Consecutive short crossings that stop the run ([`IntegrationError::SwitchingChatter`]).
pub const ZENO_EVENTS: u32 = 64;

/// A crossing closer than this many minimum steps after the previous one counts as short.
pub const ZENO_STEP_FACTOR: f64 = 100.0;

/// Illinois iterations at most (the bracket shrinks to a few ulps of t long before).
const ROOT_ITERATIONS: usize = 200;

/// Buffers of the sliding evaluation and its by-products.
#[derive(Debug, Clone, Default)]
struct SlidingWork {
    /// f(t, y) with the sliding surfaces at s = 1.
    raised: Vec<f64>,
    forward: Vec<f64>,
    backward: Vec<f64>,
    probe: Vec<f64>,
    /// Per surface, at the last evaluation where it slid: a_k = σ̇ at s = 0.
    drift: Vec<f64>,
    /// Per surface, at the last evaluation where it slid: c_k = ∂σ̇/∂s.
    slope: Vec<f64>,
    /// Right-hand-side evaluations beyond the one per stage the integrator counts.
    extra_evaluations: u64,
}

/// The system with every surface's switching factor set by its mode (or replayed from its record).
struct Moded<'a, S> {
    inner: &'a S,
    modes: &'a [Mode],
    record: &'a Record,
    /// The start of the step being taken.
    start: f64,
    work: RefCell<&'a mut SlidingWork>,
}

impl<S: DelaySystem> DelaySystem for Moded<'_, S> {
    type Scratch = S::Scratch;

    fn dimension(&self) -> usize {
        self.inner.dimension()
    }

    fn recorded_components(&self) -> &[usize] {
        self.inner.recorded_components()
    }

    fn scratch(&self) -> S::Scratch {
        self.inner.scratch()
    }

    fn max_step(&self) -> f64 {
        self.inner.max_step()
    }

    fn rhs(&self, t: f64, y: &[f64], past: &History, scratch: &mut S::Scratch, dydt: &mut [f64]) {
        let system = self.inner;
        let mut sliding = false;
        for (k, mode) in self.modes.iter().enumerate() {
            let held = match (self.record.replayed(k, t, self.start), mode) {
                (Some(replayed), _) => replayed,
                (None, Mode::Positive) => 1.0,
                (None, Mode::Negative) => -1.0,
                (None, Mode::Sliding) => {
                    sliding = true;
                    0.0
                }
            };
            system.hold_switching(scratch, k, Some(held));
        }
        system.rhs(t, y, past, scratch, dydt);
        if !sliding {
            return;
        }
        let mut work = self.work.borrow_mut();
        let work = &mut **work;
        for (k, mode) in self.modes.iter().enumerate() {
            if *mode == Mode::Sliding && self.record.replayed(k, t, self.start).is_none() {
                system.hold_switching(scratch, k, Some(1.0));
            }
        }
        system.rhs(t, y, past, scratch, &mut work.raised);
        work.extra_evaluations += 1;
        let delta = PROBE;
        for (j, &value) in y.iter().enumerate() {
            work.forward[j] = value + delta * dydt[j];
            work.backward[j] = value - delta * dydt[j];
        }
        work.probe.copy_from_slice(y);
        for (k, mode) in self.modes.iter().enumerate() {
            if *mode != Mode::Sliding || self.record.replayed(k, t, self.start).is_some() {
                continue;
            }
            let ahead = system.switching_argument(k, t + delta, &work.forward, past, scratch);
            let behind = system.switching_argument(k, t - delta, &work.backward, past, scratch);
            let drift = (ahead - behind) / (2.0 * delta);
            let components = system.switched_components(k);
            for &j in components {
                work.probe[j] = y[j] + delta * (work.raised[j] - dydt[j]);
            }
            let raised = system.switching_argument(k, t, &work.probe, past, scratch);
            for &j in components {
                work.probe[j] = y[j] - delta * (work.raised[j] - dydt[j]);
            }
            let lowered = system.switching_argument(k, t, &work.probe, past, scratch);
            for &j in components {
                work.probe[j] = y[j];
            }
            let slope = (raised - lowered) / (2.0 * delta);
            work.drift[k] = drift;
            work.slope[k] = slope;
            let equivalent = if slope != 0.0 { (-drift / slope).clamp(-1.0, 1.0) } else { 0.0 };
            for &j in components {
                dydt[j] += equivalent * (work.raised[j] - dydt[j]);
            }
        }
    }
}

/// What a located event watches, as a function positive before the event and non-positive after it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Watch {
    /// `sign · σ` in a held mode of that sign.
    Crossing(f64),
    /// −σ̇(s = +1) while sliding: the field at s = +1 no longer drives σ down.
    LeavingUpward,
    /// σ̇(s = −1) while sliding: the field at s = −1 no longer drives σ up.
    LeavingDownward,
}

/// [`Dp5`] with held modes, located crossings and sliding on the system's switching surfaces, and a replayed
/// controller's switching reproduced from the record of what it applied τ earlier.
#[derive(Debug, Clone)]
pub struct SwitchedDp5 {
    dp5: Dp5,
    modes: Vec<Mode>,
    /// The modes over the step just taken (while deciding new ones).
    previous: Vec<Mode>,
    /// Per surface, the switching factor applied at the current time.
    current: Vec<f64>,
    record: Record,
    work: SlidingWork,
    /// The state at an interpolated point.
    point: Vec<f64>,
    /// The derivative of a measuring evaluation.
    rate: Vec<f64>,
    /// The stop time set by the driver (the integrator may land on a replayed jump before it).
    stop: f64,
    events: u64,
    short_events: u32,
    /// Per surface, what the step's end check watches and its value there.
    watches: Vec<Option<(Watch, f64)>>,
    /// Per surface, whether its mode is decided afresh.
    decided: Vec<bool>,
}

impl SwitchedDp5 {
    /// Wraps `dp5`.
    pub fn new(dp5: Dp5) -> Self {
        Self {
            dp5,
            modes: Vec::new(),
            previous: Vec::new(),
            current: Vec::new(),
            record: Record::default(),
            work: SlidingWork::default(),
            point: Vec::new(),
            rate: Vec::new(),
            stop: f64::INFINITY,
            events: 0,
            short_events: 0,
            watches: Vec::new(),
            decided: Vec::new(),
        }
    }

    /// The current modes, one per switching surface.
    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    /// Crossings located so far (each a cut step or a mode change at a step's end).
    pub fn events(&self) -> u64 {
        self.events
    }

    fn size<S: DelaySystem>(&mut self, system: &S) {
        let surfaces = system.switching_surfaces();
        if self.modes.len() != surfaces {
            self.modes = vec![Mode::Positive; surfaces];
            self.previous = vec![Mode::Positive; surfaces];
            self.current = vec![1.0; surfaces];
            self.record.pieces = vec![VecDeque::new(); surfaces];
            self.record.delays = vec![f64::NAN; surfaces];
        }
        let n = system.dimension();
        let work = &mut self.work;
        for buffer in
            [&mut work.raised, &mut work.forward, &mut work.backward, &mut work.probe, &mut self.point, &mut self.rate]
        {
            buffer.resize(n, 0.0);
        }
        work.drift.resize(surfaces, 0.0);
        work.slope.resize(surfaces, 0.0);
    }

    /// The factor surface `k` applies at the last measured point in `mode`.
    fn applied(&self, k: usize, mode: Mode) -> f64 {
        match mode {
            Mode::Positive => 1.0,
            Mode::Negative => -1.0,
            Mode::Sliding => {
                let (drift, slope) = (self.work.drift[k], self.work.slope[k]);
                if slope != 0.0 { (-drift / slope).clamp(-1.0, 1.0) } else { 0.0 }
            }
        }
    }

    /// Evaluates the moded right-hand side at `(t, y)` into `rate` (for its sliding by-products), for a step
    /// starting at `start`.
    #[allow(clippy::too_many_arguments)]
    fn measure<S: DelaySystem>(
        &mut self,
        system: &S,
        modes: &[Mode],
        (t, start): (f64, f64),
        y: &[f64],
        history: &History,
        scratch: &mut S::Scratch,
    ) {
        let moded = Moded { inner: system, modes, record: &self.record, start, work: RefCell::new(&mut self.work) };
        moded.rhs(t, y, history, scratch, &mut self.rate);
        self.work.extra_evaluations += 1;
    }

    /// Decides the modes of `surfaces` at `(t, y)` from the measured field on both sides.
    fn decide<S: DelaySystem>(
        &mut self,
        system: &S,
        surfaces: &[bool],
        t: f64,
        y: &[f64],
        history: &History,
        scratch: &mut S::Scratch,
    ) {
        let mut trial = std::mem::take(&mut self.modes);
        for (mode, &decide) in trial.iter_mut().zip(surfaces) {
            if decide {
                *mode = Mode::Sliding;
            }
        }
        self.measure(system, &trial, (t, t), y, history, scratch);
        for (k, mode) in trial.iter_mut().enumerate() {
            if !surfaces[k] {
                continue;
            }
            if self.record.replayed(k, t, t).is_some() {
                // The record drives it; its own sign takes over where the record ends (a landing).
                *mode = self.previous_or(k, *mode);
                continue;
            }
            let (drift, slope) = (self.work.drift[k], self.work.slope[k]);
            let (upper, lower) = (drift + slope, drift - slope);
            *mode = if upper < 0.0 && lower > 0.0 {
                Mode::Sliding
            } else if upper >= 0.0 && lower >= 0.0 {
                Mode::Positive
            } else if upper <= 0.0 && lower <= 0.0 {
                Mode::Negative
            } else if drift >= 0.0 {
                Mode::Positive
            } else {
                Mode::Negative
            };
        }
        self.modes = trial;
    }

    /// The mode surface `k` had before a decision set it to `trial`.
    fn previous_or(&self, k: usize, trial: Mode) -> Mode {
        self.previous.get(k).copied().unwrap_or(trial)
    }

    /// Decides the modes of `surfaces` at the current point by the sign of their argument, or, on the surface,
    /// by the measured field; `surfaces` is cleared of those decided by sign.
    fn decide_by_sign<S: DelaySystem>(
        &mut self,
        system: &S,
        surfaces: &mut [bool],
        history: &History,
        scratch: &mut S::Scratch,
    ) {
        let t = self.dp5.t;
        let y = std::mem::take(&mut self.dp5.y);
        for (k, decide) in surfaces.iter_mut().enumerate() {
            if !*decide {
                continue;
            }
            let argument = system.switching_argument(k, t, &y, history, scratch);
            if argument.abs() > ON_SURFACE {
                self.modes[k] = if argument > 0.0 { Mode::Positive } else { Mode::Negative };
                *decide = false;
            }
        }
        if surfaces.contains(&true) {
            self.decide(system, surfaces, t, &y, history, scratch);
        }
        self.dp5.y = y;
    }

    /// The watched function of surface `k` at `t` inside the last step.
    fn watched<S: DelaySystem>(
        &mut self,
        system: &S,
        k: usize,
        watch: Watch,
        t: f64,
        history: &History,
        scratch: &mut S::Scratch,
    ) -> f64 {
        let mut point = std::mem::take(&mut self.point);
        self.dp5.interpolate(t, &mut point);
        let value = match watch {
            Watch::Crossing(sign) => sign * system.switching_argument(k, t, &point, history, scratch),
            Watch::LeavingUpward | Watch::LeavingDownward => {
                let modes = std::mem::take(&mut self.modes);
                self.measure(system, &modes, (t, self.dp5.t_previous), &point, history, scratch);
                self.modes = modes;
                let (drift, slope) = (self.work.drift[k], self.work.slope[k]);
                if watch == Watch::LeavingUpward { -(drift + slope) } else { drift - slope }
            }
        };
        self.point = point;
        value
    }

    /// The Illinois method on `[a, b]` with `fa > 0 ≥ fb`: the first point found at or past the event.
    #[allow(clippy::too_many_arguments)]
    fn locate<S: DelaySystem>(
        &mut self,
        system: &S,
        k: usize,
        watch: Watch,
        (mut a, mut fa): (f64, f64),
        (mut b, mut fb): (f64, f64),
        history: &History,
        scratch: &mut S::Scratch,
    ) -> f64 {
        let tolerance = 4.0 * f64::EPSILON * b.abs().max(1.0);
        let mut retained = 0i8;
        for _ in 0..ROOT_ITERATIONS {
            if fb == 0.0 || b - a <= tolerance {
                break;
            }
            let mut c = (a * fb - b * fa) / (fb - fa);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            let fc = self.watched(system, k, watch, c, history, scratch);
            if fc > 0.0 {
                (a, fa) = (c, fc);
                if retained == 1 {
                    fb *= 0.5;
                }
                retained = 1;
            } else {
                (b, fb) = (c, fc);
                if retained == -1 {
                    fa *= 0.5;
                }
                retained = -1;
            }
        }
        b
    }

    /// Ends the last step at `t` inside it: state, continuous extension and the history's newest segment.
    fn cut(&mut self, t: f64, history: &mut History) {
        let mut point = std::mem::take(&mut self.point);
        self.dp5.interpolate(t, &mut point);
        let dp5 = &mut self.dp5;
        let step = t - dp5.t_previous;
        let ratio = step / (dp5.t - dp5.t_previous);
        // Coefficient j scales by ratio^j (the dense output is coefficient-major: row j holds every component's).
        let n = dp5.dimension();
        let mut scale = 1.0;
        for row in dp5.dense.chunks_exact_mut(n.max(1)) {
            for c in row.iter_mut() {
                *c *= scale;
            }
            scale *= ratio;
        }
        dp5.y.copy_from_slice(&point);
        dp5.t = t;
        history.truncate_last(step);
        self.point = point;
    }

    /// Re-evaluates the first stage in the current modes.
    fn refresh<S: DelaySystem>(&mut self, system: &S, history: &History, scratch: &mut S::Scratch) {
        let start = self.dp5.t;
        let moded = Moded {
            inner: system,
            modes: &self.modes,
            record: &self.record,
            start,
            work: RefCell::new(&mut self.work),
        };
        self.dp5.restart(&moded, history, scratch);
    }

    /// Appends the step `[t0, t]` to every surface's record (the last measurement is at `t`, with the modes of
    /// the step in `previous` and the new ones in `modes`) and drops what no replay can read any more.
    fn record_step(&mut self, t0: f64, t: f64, keep: f64) {
        for k in 0..self.modes.len() {
            let to = self.applied(k, self.previous[k]);
            let piece = Piece { start: t0, end: t, from: self.current[k], to, truth: self.record.delays[k].is_nan() };
            let pieces = &mut self.record.pieces[k];
            pieces.push_back(piece);
            while pieces.len() > 1 && pieces[0].end < t - keep - 1e-9 * t.abs().max(1.0) {
                pieces.pop_front();
            }
            self.current[k] = self.applied(k, self.modes[k]);
        }
    }
}

impl Integrator for SwitchedDp5 {
    fn reset(&mut self, t: f64, y: Vec<f64>) {
        self.dp5.reset(t, y);
        self.modes.clear();
        self.events = 0;
        self.short_events = 0;
        self.work.extra_evaluations = 0;
    }

    /// Decides every surface's mode (by its argument's sign, or on the surface by the measured field), then
    /// evaluates the derivative in those modes.
    fn restart<S: DelaySystem>(&mut self, system: &S, history: &History, scratch: &mut S::Scratch) {
        self.size(system);
        let t = self.dp5.t;
        for k in 0..self.modes.len() {
            self.record.delays[k] = system.switching_delay(k, t).unwrap_or(f64::NAN);
        }
        let mut surfaces = std::mem::take(&mut self.decided);
        surfaces.clear();
        surfaces.resize(self.modes.len(), true);
        self.decide_by_sign(system, &mut surfaces, history, scratch);
        for k in 0..self.modes.len() {
            self.current[k] = self.applied(k, self.modes[k]);
        }
        self.decided = surfaces;
        self.refresh(system, history, scratch);
    }

    fn set_stop_time(&mut self, stop: f64) {
        self.stop = stop;
        self.dp5.set_stop_time(stop);
    }

    fn step<S: DelaySystem>(
        &mut self,
        system: &S,
        history: &mut History,
        scratch: &mut S::Scratch,
    ) -> Result<StepOutcome, IntegrationError> {
        let start = self.dp5.t;
        // Land on the next jump of a replayed switching factor.
        let landing = (0..self.modes.len()).filter_map(|k| self.record.next_jump(k, start)).fold(self.stop, f64::min);
        // A jump a few ulps before the stop time (the driver's breakpoint at the same instant, `t_0 + τ`, computed
        // another way) is the stop: landing on both would leave a step of a few ulps, which collapses DP5's step.
        let landing =
            if self.stop - landing <= 64.0 * f64::EPSILON * self.stop.abs().max(1.0) { self.stop } else { landing };
        self.dp5.set_stop_time(landing);
        let result = {
            let moded = Moded {
                inner: system,
                modes: &self.modes,
                record: &self.record,
                start,
                work: RefCell::new(&mut self.work),
            };
            self.dp5.step(&moded, history, scratch)
        };
        self.dp5.set_stop_time(self.stop);
        let mut outcome = result?;
        let mut landed = landing < self.stop && outcome == StepOutcome::StopReached;
        if landed {
            outcome = StepOutcome::Internal;
        }
        let (t0, t1) = (self.dp5.t_previous, self.dp5.t);
        // What each surface watches and its value at the step's end; a sliding surface's comes from the last stage
        // (at the step's end), which left its a_k, c_k in `work`. A surface replaying its record watches nothing.
        let mut watches = std::mem::take(&mut self.watches);
        watches.clear();
        for k in 0..self.modes.len() {
            if self.record.replayed(k, t1, t0).is_some() {
                watches.push(None);
                continue;
            }
            let (drift, slope) = (self.work.drift[k], self.work.slope[k]);
            watches.push(Some(match self.modes[k] {
                Mode::Positive => {
                    (Watch::Crossing(1.0), system.switching_argument(k, t1, &self.dp5.y, history, scratch))
                }
                Mode::Negative => {
                    (Watch::Crossing(-1.0), -system.switching_argument(k, t1, &self.dp5.y, history, scratch))
                }
                Mode::Sliding if drift + slope >= 0.0 => (Watch::LeavingUpward, -(drift + slope)),
                Mode::Sliding => (Watch::LeavingDownward, drift - slope),
            }));
        }
        let mut earliest: Option<(f64, usize)> = None;
        let mut decided = std::mem::take(&mut self.decided);
        decided.clear();
        decided.resize(self.modes.len(), false);
        for (k, watch) in watches.iter().enumerate() {
            let Some((watch, end)) = *watch else { continue };
            if end > 0.0 {
                continue;
            }
            let start = self.watched(system, k, watch, t0, history, scratch);
            let t = if start > 0.0 {
                self.locate(system, k, watch, (t0, start), (t1, end), history, scratch)
            } else if end < start {
                // The decided mode drives the watched function further to the far side: the measured field did
                // not show how to stay on the surface. A short cut, counted by the Zeno guard, decides again.
                t0 + (0.5 * (t1 - t0)).min(0.5 * ZENO_STEP_FACTOR * self.dp5.min_step)
            } else {
                // On the far side at the start by rounding after a decision, and moving back: nothing to locate.
                continue;
            };
            if earliest.is_none_or(|(first, _)| t < first) {
                earliest = Some((t, k));
            }
        }
        self.watches = watches;
        let tolerance = 4.0 * f64::EPSILON * t1.abs().max(1.0);
        match earliest {
            Some((t, k)) if t < t1 - tolerance => {
                self.cut(t, history);
                outcome = StepOutcome::Internal;
                landed = false;
                decided.iter_mut().for_each(|d| *d = false);
                decided[k] = true;
            }
            Some((_, k)) => decided[k] = true,
            None => {}
        }
        self.previous.copy_from_slice(&self.modes);
        let t = self.dp5.t;
        if decided.contains(&true) {
            self.events += 1;
            if t - t0 < ZENO_STEP_FACTOR * self.dp5.min_step {
                self.short_events += 1;
                if self.short_events >= ZENO_EVENTS {
                    let surface = decided.iter().position(|&d| d).unwrap_or(0);
                    return Err(IntegrationError::SwitchingChatter { time: t, surface: surface + 1 });
                }
            } else {
                self.short_events = 0;
            }
            let y = std::mem::take(&mut self.dp5.y);
            self.decide(system, &decided, t, &y, history, scratch);
            self.dp5.y = y;
        } else {
            self.short_events = 0;
        }
        if landed {
            // The replayed factor jumps here: the surfaces that now read their own replayed sign decide by it.
            for (k, d) in decided.iter_mut().enumerate() {
                *d = !self.record.delays[k].is_nan();
            }
            self.decide_by_sign(system, &mut decided, history, scratch);
        }
        self.record_step(t0, t, history.keep());
        let changed = landed || self.previous != self.modes;
        self.decided = decided;
        if changed {
            self.refresh(system, history, scratch);
        }
        Ok(outcome)
    }

    fn time(&self) -> f64 {
        self.dp5.time()
    }

    fn previous_time(&self) -> f64 {
        self.dp5.previous_time()
    }

    fn state(&self) -> &[f64] {
        self.dp5.state()
    }

    fn derivative(&self) -> &[f64] {
        self.dp5.derivative()
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        self.dp5.interpolate(t, out);
    }

    fn interpolate_component(&self, t: f64, component: usize) -> f64 {
        self.dp5.interpolate_component(t, component)
    }

    fn interpolate_each(&self, t: f64, components: impl Iterator<Item = usize>, write: impl FnMut(usize, f64)) {
        self.dp5.interpolate_each(t, components, write);
    }

    fn extension_coefficients(&self, component: usize) -> [f64; MAX_COEFFICIENTS] {
        self.dp5.extension_coefficients(component)
    }

    fn statistics(&self) -> IntegratorStatistics {
        let mut statistics = self.dp5.statistics();
        statistics.rhs_evaluations += self.work.extra_evaluations;
        statistics.switching_events = self.events;
        statistics
    }

    fn history_coefficients(&self) -> usize {
        self.dp5.history_coefficients()
    }
}
