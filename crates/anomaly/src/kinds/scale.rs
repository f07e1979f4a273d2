//! False data injection by scaling: `g_k x_jk`.

use std::sync::Arc;

use super::ComponentValues;
use crate::descriptor::{
    Colour, KindDescriptor, KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterShape,
};
use crate::kind::{AnomalyKind, ChannelSource, CorruptionContext};

/// False data injection by scaling: the delivered state is `g_k x_jk`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    /// Gains g_k.
    pub gains: ComponentValues,
}

/// The descriptor of `scale`.
pub static DESCRIPTOR: KindDescriptor = KindDescriptor {
    name: "scale",
    summary: "g_k x_jk",
    parameters: &[ParameterDescriptor {
        key: "gain",
        meaning: "the factor on each delivered state",
        shape: ParameterShape::PerState { non_negative: false },
        default: None,
    }],
    magnitude: Some(MagnitudeDescriptor {
        key: "gain",
        noun: "gain",
        harmless: 1.0,
        harmless_effect: "no corruption",
        zero_effect: Some("the channel reads 0"),
    }),
    colour: Colour::rgb(0, 114, 178),
    build,
};

fn build(parameters: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(Scale { gains: parameters.per_state("gain") })
}

impl AnomalyKind for Scale {
    fn descriptor(&self) -> &'static KindDescriptor {
        &DESCRIPTOR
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
