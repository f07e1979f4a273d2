//! Packet loss: the channel is sampled every `period`; each sample after the first is lost with `probability`;
//! receivers hold the last delivered one.

use std::sync::Arc;

use resilient_text::number;

use super::{DEFAULT_PACKET_PERIOD, packet_times, uniform};
use crate::descriptor::{
    Colour, KindDescriptor, KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterShape,
};
use crate::kind::{AnomalyKind, ChannelSource, DeliveryContext};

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

/// Packet drop's descriptor.
pub static DESCRIPTOR: KindDescriptor = KindDescriptor {
    name: "drop",
    summary: "samples every `period`; each after the first is lost with `probability`; receivers hold the last \
              delivered one",
    parameters: &[
        ParameterDescriptor {
            key: "probability",
            meaning: "the chance that a sample is lost",
            shape: ParameterShape::Probability,
            default: None,
        },
        ParameterDescriptor {
            key: "period",
            meaning: "the sampling period in seconds",
            shape: ParameterShape::Positive,
            default: Some(DEFAULT_PACKET_PERIOD),
        },
        ParameterDescriptor {
            key: "seed",
            meaning: "the seed of the losses",
            shape: ParameterShape::Seed,
            default: Some(1.0),
        },
    ],
    magnitude: Some(MagnitudeDescriptor {
        key: "probability",
        noun: "loss probability",
        harmless: 0.0,
        harmless_effect: "no sample lost, though the channel is still sampled",
        zero_effect: None,
    }),
    colour: Colour::rgb(204, 121, 167),
    build,
};

fn build(parameters: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(PacketDrop {
        probability: parameters.number("probability"),
        period: parameters.number("period"),
        seed: parameters.seed("seed"),
    })
}

impl AnomalyKind for PacketDrop {
    fn descriptor(&self) -> &'static KindDescriptor {
        &DESCRIPTOR
    }
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        Some(("probability", self.probability))
    }
    fn with_magnitude(&self, value: f64) -> Option<Arc<dyn AnomalyKind>> {
        Some(Arc::new(PacketDrop { probability: value, ..*self }))
    }
    fn harmless_detail(&self) -> Option<String> {
        Some(format!("every {} s", number::short(self.period)))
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
