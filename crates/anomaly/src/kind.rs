//! What an attacked channel delivers: the trait every anomaly kind implements.

use std::fmt::Debug;

use crate::descriptor::KindDescriptor;

/// Where the value an attacked channel delivers comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChannelSource {
    /// The current true state `x_j(t)` (then possibly corrupted).
    Current,
    /// The true state `τ` seconds ago, `x_j(t − τ)` (replay). Before `t = 0` the past is `x_j(0)`.
    Delayed(f64),
    /// The value the receiver holds: the true state sampled at the window's start, and again at every breakpoint
    /// where [`AnomalyKind::delivers`] says a fresh sample gets through (hold, packet drop).
    Held,
}

/// Everything an anomaly kind may use to corrupt one delivered component.
#[derive(Debug, Clone, Copy)]
pub struct CorruptionContext {
    /// Current time `t`.
    pub time: f64,
    /// Start `t_h` of the window.
    pub window_start: f64,
    /// Index of the window in its schedule.
    pub window: usize,
    /// The attacked channel (subsystem index).
    pub channel: usize,
    /// The component of the channel's state (0-based).
    pub component: usize,
    /// Start of the current segment between breakpoints: kinds whose corruption is piecewise constant (noise per
    /// packet) index it from here, not from `time`, so a stage evaluated at the segment's end stays on the segment.
    pub segment_start: f64,
}

/// A breakpoint inside a window at which a [`ChannelSource::Held`] kind may take a fresh sample.
#[derive(Debug, Clone, Copy)]
pub struct DeliveryContext {
    /// The breakpoint (a segment start inside the window).
    pub time: f64,
    /// Start `t_h` of the window.
    pub window_start: f64,
    /// Index of the window in its schedule.
    pub window: usize,
    /// The attacked channel.
    pub channel: usize,
}

/// A kind of network anomaly: how an attacked channel's delivered value differs from the truth.
///
/// The delivered value of an attacked channel during a window is
/// `corrupt(context, source value)`, where the source is given by [`source`](Self::source).
pub trait AnomalyKind: Send + Sync + Debug {
    /// The kind's descriptor: its name, parameter keys, magnitude and colour (the one the registry lists).
    fn descriptor(&self) -> &'static KindDescriptor;

    /// The kind's name (`replay`, …), from its descriptor.
    fn name(&self) -> &'static str {
        self.descriptor().name
    }

    /// Where the delivered value comes from.
    fn source(&self) -> ChannelSource;

    /// Corrupts one delivered component; the default delivers the source value unchanged.
    fn corrupt(&self, _context: &CorruptionContext, value: f64) -> f64 {
        value
    }

    /// Times inside `[start, end)` at which the delivered value jumps or kinks (besides the window's edges), which
    /// the integrators must step onto. Default: none.
    fn breakpoints(&self, _start: f64, _end: f64, _out: &mut Vec<f64>) {}

    /// For [`ChannelSource::Held`] kinds: whether a fresh sample reaches the receivers at the breakpoint
    /// `context.time` inside the window (the window's start always samples). Default: never.
    fn delivers(&self, _context: &DeliveryContext) -> bool {
        false
    }

    /// The kind's parameters, as `(name, value)`; per-component values are named `name1`, `name2`, … (1-based).
    fn parameters(&self) -> Vec<(String, f64)>;

    /// The kind's magnitude — the one parameter that says how strong it is (bias offset, ramp rate, scale gain,
    /// noise deviation, loss probability) — with its name; for per-component values the largest in magnitude.
    /// `None` for replay (its delay τ is varied on its own) and hold. Experiments vary it (`--vary magnitude`).
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        None
    }

    /// The same kind with magnitude `value` on every component; `None` when the kind has no magnitude.
    fn with_magnitude(&self, _value: f64) -> Option<std::sync::Arc<dyn AnomalyKind>> {
        None
    }

    /// Words that complete the descriptor's
    /// [`harmless_effect`](crate::descriptor::MagnitudeDescriptor::harmless_effect) for this window, when its
    /// parameters say more (packet drop: `every 0.02 s`, the sampling that goes on). Default: none.
    fn harmless_detail(&self) -> Option<String> {
        None
    }

    /// Checks the kind against the order of an attacked channel (e.g. one offset per state). Default: fine.
    fn check_order(&self, _order: usize) -> Result<(), String> {
        Ok(())
    }

    /// True for the replay of the paper, to which Theorems 1–2 apply.
    fn is_replay(&self) -> bool {
        false
    }
}
