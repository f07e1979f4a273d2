//! False data injection growing in time: `x_jk + r_k (t − t_h)`.

use std::sync::Arc;

use super::ComponentValues;
use crate::descriptor::{
    Colour, KindDescriptor, KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterShape,
};
use crate::kind::{AnomalyKind, ChannelSource, CorruptionContext};

/// False data injection growing in time: an offset `r_k (t − t_h)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ramp {
    /// Rates r_k per second.
    pub rates: ComponentValues,
}

/// The descriptor of `ramp`.
pub static DESCRIPTOR: KindDescriptor = KindDescriptor {
    name: "ramp",
    summary: "x_jk + r_k (t − t_h)",
    parameters: &[ParameterDescriptor {
        key: "rate",
        meaning: "the offset's growth per second, per state",
        shape: ParameterShape::PerState { non_negative: false },
        default: None,
    }],
    magnitude: Some(MagnitudeDescriptor {
        key: "rate",
        noun: "rate",
        harmless: 0.0,
        harmless_effect: "no corruption",
        zero_effect: None,
    }),
    colour: Colour::rgb(240, 228, 66),
    build,
};

fn build(parameters: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(Ramp { rates: parameters.per_state("rate") })
}

impl AnomalyKind for Ramp {
    fn descriptor(&self) -> &'static KindDescriptor {
        &DESCRIPTOR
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
