//! Measurement noise: `x_jk + σ_k ξ`, `ξ ~ N(0, 1)` drawn afresh every `period` (piecewise constant, so the ODE
//! stays an ODE).

use std::sync::Arc;

use super::{ComponentValues, DEFAULT_PACKET_PERIOD, packet, packet_times, uniform};
use crate::descriptor::{
    Colour, KindDescriptor, KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterShape,
};
use crate::kind::{AnomalyKind, ChannelSource, CorruptionContext};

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

/// Noise's descriptor.
pub static DESCRIPTOR: KindDescriptor = KindDescriptor {
    name: "noise",
    summary: "x_jk + σ_k ξ, ξ ~ N(0, 1) redrawn every `period` (piecewise constant; seeded, counter-based)",
    parameters: &[
        ParameterDescriptor {
            key: "deviation",
            meaning: "the noise's standard deviation per state",
            shape: ParameterShape::PerState { non_negative: true },
            default: None,
        },
        ParameterDescriptor {
            key: "period",
            meaning: "the period between fresh draws in seconds",
            shape: ParameterShape::Positive,
            default: Some(DEFAULT_PACKET_PERIOD),
        },
        ParameterDescriptor {
            key: "seed",
            meaning: "the seed of the draws",
            shape: ParameterShape::Seed,
            default: Some(1.0),
        },
    ],
    magnitude: Some(MagnitudeDescriptor {
        key: "deviation",
        noun: "deviation",
        harmless: 0.0,
        harmless_effect: "no corruption",
        zero_effect: None,
    }),
    colour: Colour::rgb(213, 94, 0),
    build,
};

fn build(parameters: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(Noise {
        deviations: parameters.per_state("deviation"),
        period: parameters.number("period"),
        seed: parameters.seed("seed"),
    })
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
    fn descriptor(&self) -> &'static KindDescriptor {
        &DESCRIPTOR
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
}
