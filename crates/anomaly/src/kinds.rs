//! The anomaly kinds beyond replay (the paper's future work; docs/model.md §4): denial of service (hold, packet drop), false
//! data injection (bias, ramp, scaling) and measurement noise. Each is a small [`AnomalyKind`]; one schedule may mix
//! kinds and channels.
//!
//! | kind | delivered value during `[t_h, t_h + t_d)` |
//! |---|---|
//! | [`Hold`] | `x_j(t_h)`: the last value before the window, frozen (DoS) |
//! | [`PacketDrop`] | the channel is sampled every `period`; each sample after the first is lost with `probability`; receivers hold the last delivered one |
//! | [`Bias`] | `x_jk(t) + b_k` |
//! | [`Ramp`] | `x_jk(t) + r_k (t − t_h)` |
//! | [`Scale`] | `g_k x_jk(t)` |
//! | [`Noise`] | `x_jk(t) + σ_k ξ`, `ξ ~ N(0, 1)` drawn afresh every `period` (piecewise constant, so the ODE stays an ODE) |
//!
//! Per-component parameters take one value (every component) or one per component of the attacked channels.
//! Random kinds draw from a counter-based generator keyed by (seed, window, channel, component, packet), so a run is
//! reproducible and independent of evaluation order.

use std::sync::Arc;

use crate::kind::{AnomalyKind, ChannelSource, CorruptionContext, DeliveryContext};

/// One value for every component, or one per component.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentValues(pub Vec<f64>);

impl ComponentValues {
    /// The value for component `k` (0-based).
    #[inline]
    pub fn get(&self, k: usize) -> f64 {
        if self.0.len() == 1 { self.0[0] } else { self.0[k] }
    }

    fn parameters(&self, name: &str) -> Vec<(String, f64)> {
        if self.0.len() == 1 {
            vec![(name.to_string(), self.0[0])]
        } else {
            self.0.iter().enumerate().map(|(k, v)| (format!("{name}{}", k + 1), *v)).collect()
        }
    }

    /// The largest value in magnitude (keeping its sign).
    pub fn largest(&self) -> f64 {
        self.0.iter().copied().fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a })
    }

    fn check(&self, name: &str, order: usize) -> Result<(), String> {
        match self.0.len() {
            0 => Err(format!("`{name}` is empty; give one value or one per state")),
            1 => Ok(()),
            n if n == order => Ok(()),
            n => Err(format!(
                "`{name}` has {n} values but an attacked channel has {order} states; give one value or {order}"
            )),
        }
    }
}

/// The splitmix64 finaliser: a counter-based generator for reproducible draws (seeded kinds here, generated networks
/// in `resilient-cases`), the same on every platform and thread count.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform number in (0, 1) determined by its key alone.
fn uniform(key: [u64; 5]) -> f64 {
    let mut h = 0u64;
    for k in key {
        h = splitmix64(h ^ k);
    }
    ((h >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// The packet index of time `t` in a window starting at `start` with period `period` (0 at the start).
fn packet(t: f64, start: f64, period: f64) -> u64 {
    ((t - start) / period + 1e-9).floor().max(0.0) as u64
}

fn packet_times(start: f64, end: f64, period: f64, out: &mut Vec<f64>) {
    // Computed as start + k·period, never by repeated addition; capped so a tiny period cannot flood the plan.
    let count = ((end - start) / period).ceil().min(1e6) as u64;
    out.extend((1..count).map(|k| start + k as f64 * period).filter(|t| *t < end));
}

/// Denial of service: the receivers keep the last value they got before the window, `x_j(t_h)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Hold;

impl AnomalyKind for Hold {
    fn name(&self) -> &'static str {
        "hold"
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Held
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        Vec::new()
    }
}

/// Packet loss: during the window the channel delivers samples every `period` seconds, the first at `t_h`; each
/// later one is lost with `probability` (independently per channel); receivers hold the last delivered sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PacketDrop {
    /// Probability that a sample is lost, in [0, 1].
    pub probability: f64,
    /// Sampling period in seconds.
    pub period: f64,
    /// Seed of the losses.
    pub seed: u64,
}

impl AnomalyKind for PacketDrop {
    fn name(&self) -> &'static str {
        "drop"
    }
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        Some(("probability", self.probability))
    }
    fn with_magnitude(&self, value: f64) -> Option<Arc<dyn AnomalyKind>> {
        Some(Arc::new(PacketDrop { probability: value, ..*self }))
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Held
    }
    fn breakpoints(&self, start: f64, end: f64, out: &mut Vec<f64>) {
        packet_times(start, end, self.period, out);
    }
    fn delivers(&self, context: &DeliveryContext) -> bool {
        let k = ((context.time - context.window_start) / self.period).round();
        let on_packet = (context.window_start + k * self.period - context.time).abs() <= 1e-9 * self.period;
        on_packet
            && uniform([self.seed, 0xD7, context.window as u64, context.channel as u64, k as u64]) >= self.probability
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![
            ("probability".into(), self.probability),
            ("period".into(), self.period),
            ("seed".into(), self.seed as f64),
        ]
    }
    fn check_order(&self, _order: usize) -> Result<(), String> {
        if !(0.0..=1.0).contains(&self.probability) {
            return Err(format!("`probability` must be in [0, 1], got {}", self.probability));
        }
        if !self.period.is_finite() || self.period <= 0.0 {
            return Err(format!("`period` must be > 0, got {}", self.period));
        }
        Ok(())
    }
}

/// False data injection: a constant offset `b_k` on each delivered state.
#[derive(Debug, Clone, PartialEq)]
pub struct Bias {
    /// Offsets b_k.
    pub offsets: ComponentValues,
}

impl AnomalyKind for Bias {
    fn name(&self) -> &'static str {
        "bias"
    }
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        Some(("offset", self.offsets.largest()))
    }
    fn with_magnitude(&self, value: f64) -> Option<Arc<dyn AnomalyKind>> {
        Some(Arc::new(Bias { offsets: ComponentValues(vec![value]) }))
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Current
    }
    #[inline]
    fn corrupt(&self, context: &CorruptionContext, value: f64) -> f64 {
        value + self.offsets.get(context.component)
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        self.offsets.parameters("offset")
    }
    fn check_order(&self, order: usize) -> Result<(), String> {
        self.offsets.check("offset", order)
    }
}

/// False data injection growing in time: an offset `r_k (t − t_h)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ramp {
    /// Rates r_k per second.
    pub rates: ComponentValues,
}

impl AnomalyKind for Ramp {
    fn name(&self) -> &'static str {
        "ramp"
    }
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        Some(("rate", self.rates.largest()))
    }
    fn with_magnitude(&self, value: f64) -> Option<Arc<dyn AnomalyKind>> {
        Some(Arc::new(Ramp { rates: ComponentValues(vec![value]) }))
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Current
    }
    #[inline]
    fn corrupt(&self, context: &CorruptionContext, value: f64) -> f64 {
        value + self.rates.get(context.component) * (context.time - context.window_start)
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        self.rates.parameters("rate")
    }
    fn check_order(&self, order: usize) -> Result<(), String> {
        self.rates.check("rate", order)
    }
}

/// False data injection by scaling: the delivered state is `g_k x_jk`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    /// Gains g_k.
    pub gains: ComponentValues,
}

impl AnomalyKind for Scale {
    fn name(&self) -> &'static str {
        "scale"
    }
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        Some(("gain", self.gains.largest()))
    }
    fn with_magnitude(&self, value: f64) -> Option<Arc<dyn AnomalyKind>> {
        Some(Arc::new(Scale { gains: ComponentValues(vec![value]) }))
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Current
    }
    #[inline]
    fn corrupt(&self, context: &CorruptionContext, value: f64) -> f64 {
        value * self.gains.get(context.component)
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        self.gains.parameters("gain")
    }
    fn check_order(&self, order: usize) -> Result<(), String> {
        self.gains.check("gain", order)
    }
}

/// Measurement noise: `σ_k ξ` added, `ξ ~ N(0, 1)` drawn afresh every `period` seconds (Box–Muller from the
/// counter-based generator).
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    /// Standard deviations σ_k.
    pub deviations: ComponentValues,
    /// Period between fresh draws in seconds.
    pub period: f64,
    /// Seed.
    pub seed: u64,
}

impl Noise {
    /// The standard normal draw for a (window, channel, component, packet).
    pub fn draw(&self, window: usize, channel: usize, component: usize, packet: u64) -> f64 {
        let key = |salt: u64| [self.seed, salt, window as u64, ((channel as u64) << 20) ^ component as u64, packet];
        let (u1, u2) = (uniform(key(0x4E1)), uniform(key(0x4E2)));
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

impl AnomalyKind for Noise {
    fn name(&self) -> &'static str {
        "noise"
    }
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        Some(("deviation", self.deviations.largest()))
    }
    fn with_magnitude(&self, value: f64) -> Option<Arc<dyn AnomalyKind>> {
        Some(Arc::new(Noise { deviations: ComponentValues(vec![value]), ..self.clone() }))
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Current
    }
    fn breakpoints(&self, start: f64, end: f64, out: &mut Vec<f64>) {
        packet_times(start, end, self.period, out);
    }
    #[inline]
    fn corrupt(&self, context: &CorruptionContext, value: f64) -> f64 {
        let k = packet(context.segment_start, context.window_start, self.period);
        value
            + self.deviations.get(context.component) * self.draw(context.window, context.channel, context.component, k)
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        let mut p = self.deviations.parameters("deviation");
        p.push(("period".into(), self.period));
        p.push(("seed".into(), self.seed as f64));
        p
    }
    fn check_order(&self, order: usize) -> Result<(), String> {
        if let Some(bad) = self.deviations.0.iter().find(|d| **d < 0.0) {
            return Err(format!("`deviation` must be ≥ 0, got {bad}"));
        }
        if !self.period.is_finite() || self.period <= 0.0 {
            return Err(format!("`period` must be > 0, got {}", self.period));
        }
        self.deviations.check("deviation", order)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_standard_normal_and_reproducible() {
        let noise = Noise { deviations: ComponentValues(vec![1.0]), period: 0.01, seed: 42 };
        let draws: Vec<f64> = (0..20000).map(|k| noise.draw(0, 3, 1, k)).collect();
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let variance = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / draws.len() as f64;
        // Standard errors: mean 1/√n ≈ 0.007, variance √(2/n) ≈ 0.01.
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((variance - 1.0).abs() < 0.05, "{variance}");
        assert_eq!(noise.draw(0, 3, 1, 17), noise.draw(0, 3, 1, 17));
        assert_ne!(noise.draw(0, 3, 1, 17), noise.draw(0, 3, 0, 17));
        let other = Noise { seed: 43, ..noise.clone() };
        assert_ne!(noise.draw(0, 3, 1, 17), other.draw(0, 3, 1, 17));
    }

    #[test]
    fn packet_drop_loses_the_stated_fraction() {
        let kind = PacketDrop { probability: 0.3, period: 0.01, seed: 7 };
        let delivered = (1..10001)
            .filter(|&k| {
                kind.delivers(&DeliveryContext {
                    time: 1.0 + k as f64 * 0.01,
                    window_start: 1.0,
                    window: 0,
                    channel: 2,
                })
            })
            .count();
        // Binomial(10000, 0.7): standard deviation ≈ 46.
        assert!((delivered as f64 - 7000.0).abs() < 250.0, "{delivered}");
        // Off a packet time, nothing is delivered.
        assert!(!kind.delivers(&DeliveryContext { time: 1.005, window_start: 1.0, window: 0, channel: 2 }));
    }

    #[test]
    fn component_values_are_checked_against_the_order() {
        let bias = Bias { offsets: ComponentValues(vec![0.1, 0.2, 0.3]) };
        assert!(bias.check_order(3).is_ok());
        assert!(bias.check_order(2).unwrap_err().contains("3 values"));
        assert!(Bias { offsets: ComponentValues(vec![0.5]) }.check_order(4).is_ok());
        assert_eq!(bias.parameters()[2], ("offset3".to_string(), 0.3));
    }
}
