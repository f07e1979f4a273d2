//! The replay anomaly of the paper: during the window every reader of an attacked channel receives `x_j(t − τ_h)`
//! (Section II.B, eq. 25, 27).

use std::sync::Arc;

use crate::descriptor::{Colour, KindDescriptor, KindParameters, ParameterDescriptor, ParameterShape};
use crate::kind::{AnomalyKind, ChannelSource};

/// The replay anomaly: the attacked channels deliver the state τ_h seconds ago.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Replay {
    /// The delay τ_h > 0.
    pub delay: f64,
}

/// Replay's descriptor.
pub static DESCRIPTOR: KindDescriptor = KindDescriptor {
    name: "replay",
    summary: "x_j(t − τ): the state τ seconds ago (Section II.B)",
    parameters: &[ParameterDescriptor {
        key: "delay",
        meaning: "the replay delay τ_h in seconds",
        shape: ParameterShape::Positive,
        default: None,
    }],
    magnitude: None,
    colour: Colour::rgb(230, 159, 0),
    build,
};

fn build(parameters: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(Replay { delay: parameters.number("delay") })
}

impl AnomalyKind for Replay {
    fn descriptor(&self) -> &'static KindDescriptor {
        &DESCRIPTOR
    }

    fn source(&self) -> ChannelSource {
        ChannelSource::Delayed(self.delay)
    }

    fn parameters(&self) -> Vec<(String, f64)> {
        vec![("delay".to_string(), self.delay)]
    }

    fn is_replay(&self) -> bool {
        true
    }
}
