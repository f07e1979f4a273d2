//! Controllers for tests.

use resilient_controller::{BasisChoice, BoundingChoice, ControllerSettings, GaussianRbfSettings, StandardBound};

/// A controller without approximator or bounding term: u = −γ z_n − z_{n−1} − α − β + d·x.
pub fn plain_controller(gain: f64) -> ControllerSettings {
    ControllerSettings {
        gain,
        basis: BasisChoice::Gaussian(GaussianRbfSettings { count: 0, ..Default::default() }),
        bounding: BoundingChoice::Standard(StandardBound::One),
        initial_weights: vec![0.0],
        initial_bounding_parameter: 0.0,
        weight_adaptation_gain: vec![0.0],
        bounding_adaptation_gain: 0.0,
        projection: None,
        ..ControllerSettings::paper(gain)
    }
}
