//! Denial of service: the receivers keep the last value they got before the window.

use std::sync::Arc;

use crate::descriptor::{Colour, KindDescriptor, KindParameters};
use crate::kind::{AnomalyKind, ChannelSource};

/// Denial of service: the receivers keep the last value they got before the window, `x_j(t_h)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Hold;

/// Hold's descriptor.
pub static DESCRIPTOR: KindDescriptor = KindDescriptor {
    name: "hold",
    summary: "x_j(t_h): the last value before the window, frozen (denial of service)",
    parameters: &[],
    magnitude: None,
    colour: Colour::rgb(86, 180, 233),
    build,
};

fn build(_: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(Hold)
}

impl AnomalyKind for Hold {
    fn descriptor(&self) -> &'static KindDescriptor {
        &DESCRIPTOR
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Held
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        Vec::new()
    }
}
