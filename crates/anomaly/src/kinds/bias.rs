//! False data injection: a constant offset on each delivered state, `x_jk + b_k`.

use std::sync::Arc;

use super::ComponentValues;
use crate::descriptor::{
    Colour, KindDescriptor, KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterShape,
};
use crate::kind::{AnomalyKind, ChannelSource, CorruptionContext};

/// False data injection: a constant offset `b_k` on each delivered state.
#[derive(Debug, Clone, PartialEq)]
pub struct Bias {
    /// Offsets b_k.
    pub offsets: ComponentValues,
}

/// The descriptor of `bias`.
pub static DESCRIPTOR: KindDescriptor = KindDescriptor {
    name: "bias",
    summary: "x_jk + b_k",
    parameters: &[ParameterDescriptor {
        key: "offset",
        meaning: "the injected offset per state",
        shape: ParameterShape::PerState { non_negative: false },
        default: None,
    }],
    magnitude: Some(MagnitudeDescriptor {
        key: "offset",
        noun: "offset",
        harmless: 0.0,
        harmless_effect: "no corruption",
        zero_effect: None,
    }),
    colour: Colour::rgb(0, 158, 115),
    build,
};

fn build(parameters: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(Bias { offsets: parameters.per_state("offset") })
}

impl AnomalyKind for Bias {
    fn descriptor(&self) -> &'static KindDescriptor {
        &DESCRIPTOR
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
