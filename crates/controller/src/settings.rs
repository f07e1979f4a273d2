//! The plain data describing one controller, and its validation into an [`AdaptiveController`].

use std::collections::HashMap;
use std::sync::Arc;

use crate::adaptive::{AdaptiveController, Projection};
use crate::backstepping::BacksteppingDesign;
use crate::basis::{Basis, CentreLayout, GaussianRbf};
use crate::bounding::{BoundingFunction, StandardBound};
use crate::robust::{RobustLaw, StandardRobustLaw};

/// The Gaussian radial basis of docs/model.md §3: `count` centres on `[low, high]`, width σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianRbfSettings {
    /// Number of centres (per axis for [`CentreLayout::Grid`]). Default 10.
    pub count: usize,
    /// Width σ. Default 0.5.
    pub width: f64,
    /// Lower end of the centre range. Default −1.
    pub low: f64,
    /// Upper end of the centre range. Default 1.
    pub high: f64,
    /// Centre layout. Default [`CentreLayout::Diagonal`].
    pub layout: CentreLayout,
}

impl Default for GaussianRbfSettings {
    fn default() -> Self {
        Self { count: 10, width: 0.5, low: -1.0, high: 1.0, layout: CentreLayout::Diagonal }
    }
}

/// Which basis π_i a controller uses.
#[derive(Debug, Clone)]
pub enum BasisChoice {
    /// Gaussian radial basis functions (the default).
    Gaussian(GaussianRbfSettings),
    /// A user-supplied basis.
    Custom(Arc<dyn Basis>),
}

/// Which bounding function Ω_i a controller uses.
#[derive(Debug, Clone)]
pub enum BoundingChoice {
    /// A built-in one.
    Standard(StandardBound),
    /// A user-supplied one (e.g. an expression from a scenario file).
    Custom(Arc<dyn BoundingFunction>),
}

/// Which robust law a controller uses.
#[derive(Debug, Clone)]
pub enum RobustChoice {
    /// A built-in one (the default: [`StandardRobustLaw::Literal`]).
    Standard(StandardRobustLaw),
    /// A user-supplied one.
    Custom(Arc<dyn RobustLaw>),
}

/// One subsystem's controller as a scenario states it; [`build`](Self::build) validates it.
#[derive(Debug, Clone)]
pub struct ControllerSettings {
    /// The backstepping gain γ_i (Theorems 1–2 assume γ > 1).
    pub gain: f64,
    /// The basis π_i.
    pub basis: BasisChoice,
    /// The bounding function Ω_i.
    pub bounding: BoundingChoice,
    /// θ̂_i(0): one value for every weight, or one per weight.
    pub initial_weights: Vec<f64>,
    /// λ̂_i(0).
    pub initial_bounding_parameter: f64,
    /// The diagonal of Γ_i: one value for every weight, or one per weight.
    pub weight_adaptation_gain: Vec<f64>,
    /// ζ_i.
    pub bounding_adaptation_gain: f64,
    /// Optional projection of the estimates.
    pub projection: Option<Projection>,
    /// The robust law of ū_i,3 and λ̂_i' (docs/model.md §3).
    pub robust: RobustChoice,
}

impl ControllerSettings {
    /// The paper's settings (Section V) with gain γ: 10 Gaussian RBFs on [−1, 1] with σ = 0.5, Ω = ‖x‖₂,
    /// θ̂(0) = 1, λ̂(0) = 1, Γ = I, ζ = 1, no projection.
    pub fn paper(gain: f64) -> Self {
        Self {
            gain,
            basis: BasisChoice::Gaussian(GaussianRbfSettings::default()),
            bounding: BoundingChoice::Standard(StandardBound::EuclideanNorm),
            initial_weights: vec![1.0],
            initial_bounding_parameter: 1.0,
            weight_adaptation_gain: vec![1.0],
            bounding_adaptation_gain: 1.0,
            projection: None,
            robust: RobustChoice::Standard(StandardRobustLaw::Literal),
        }
    }

    /// True when both settings build the same controller (custom bases and bounding functions compare by identity).
    pub fn same_as(&self, other: &Self) -> bool {
        let basis = match (&self.basis, &other.basis) {
            (BasisChoice::Gaussian(a), BasisChoice::Gaussian(b)) => a == b,
            (BasisChoice::Custom(a), BasisChoice::Custom(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        let bounding = match (&self.bounding, &other.bounding) {
            (BoundingChoice::Standard(a), BoundingChoice::Standard(b)) => a == b,
            (BoundingChoice::Custom(a), BoundingChoice::Custom(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        let robust = match (&self.robust, &other.robust) {
            (RobustChoice::Standard(a), RobustChoice::Standard(b)) => a == b,
            (RobustChoice::Custom(a), RobustChoice::Custom(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        basis
            && bounding
            && robust
            && self.gain.to_bits() == other.gain.to_bits()
            && bits(&self.initial_weights) == bits(&other.initial_weights)
            && self.initial_bounding_parameter.to_bits() == other.initial_bounding_parameter.to_bits()
            && bits(&self.weight_adaptation_gain) == bits(&other.weight_adaptation_gain)
            && self.bounding_adaptation_gain.to_bits() == other.bounding_adaptation_gain.to_bits()
            && self.projection == other.projection
    }

    /// Validates the settings for a subsystem of order `order` and builds the controller.
    pub fn build(&self, order: usize) -> Result<AdaptiveController, ControllerError> {
        self.build_cached(order, &mut ControllerCache::default())
    }

    /// Like [`build`](Self::build), sharing identical designs, bases and weight vectors with the controllers built
    /// before through the same `cache` (a network of 10⁵ identical controllers then holds one copy of each).
    pub fn build_cached(
        &self,
        order: usize,
        cache: &mut ControllerCache,
    ) -> Result<AdaptiveController, ControllerError> {
        if order == 0 {
            return Err(ControllerError::ZeroOrder);
        }
        check_finite("gain", self.gain)?;
        if self.gain <= 0.0 {
            return Err(ControllerError::Invalid { field: "gain", message: format!("must be > 0, got {}", self.gain) });
        }
        let (basis, gaussian): (Arc<dyn Basis>, Option<Arc<GaussianRbf>>) = match &self.basis {
            BasisChoice::Gaussian(settings) if cache.bases.contains_key(&gaussian_key(order, settings)) => {
                let gaussian = cache.bases[&gaussian_key(order, settings)].clone();
                (gaussian.clone(), Some(gaussian))
            }
            BasisChoice::Gaussian(settings) => {
                check_finite("basis.width", settings.width)?;
                check_finite("basis.low", settings.low)?;
                check_finite("basis.high", settings.high)?;
                if settings.width <= 0.0 {
                    return Err(ControllerError::Invalid {
                        field: "basis.width",
                        message: format!("must be > 0, got {}", settings.width),
                    });
                }
                if settings.high < settings.low {
                    return Err(ControllerError::Invalid {
                        field: "basis.range",
                        message: format!("low {} is above high {}", settings.low, settings.high),
                    });
                }
                let total = match settings.layout {
                    CentreLayout::Diagonal => Some(settings.count),
                    CentreLayout::Grid => settings.count.checked_pow(order as u32),
                };
                match total {
                    Some(total) if total <= MAX_BASIS_FUNCTIONS => {}
                    _ => {
                        return Err(ControllerError::Invalid {
                            field: "basis.count",
                            message: format!(
                                "{} centres{} exceed the limit of {MAX_BASIS_FUNCTIONS} basis functions",
                                settings.count,
                                if settings.layout == CentreLayout::Grid { " per axis" } else { "" }
                            ),
                        });
                    }
                }
                let gaussian = Arc::new(match settings.layout {
                    CentreLayout::Diagonal => {
                        GaussianRbf::diagonal(order, settings.count, settings.low, settings.high, settings.width)
                    }
                    CentreLayout::Grid => {
                        GaussianRbf::grid(order, settings.count, settings.low, settings.high, settings.width)
                    }
                });
                cache.bases.insert(gaussian_key(order, settings), gaussian.clone());
                (gaussian.clone(), Some(gaussian))
            }
            BasisChoice::Custom(basis) => {
                if basis.input_dimension() != order {
                    return Err(ControllerError::Invalid {
                        field: "basis",
                        message: format!(
                            "the basis takes {} inputs but the subsystem has order {order}",
                            basis.input_dimension()
                        ),
                    });
                }
                (basis.clone(), None)
            }
        };
        let p = basis.len();
        let standard_bound = match &self.bounding {
            BoundingChoice::Standard(kind) => Some(*kind),
            BoundingChoice::Custom(_) => None,
        };
        let bounding: Arc<dyn BoundingFunction> = match &self.bounding {
            BoundingChoice::Standard(kind) => {
                cache.bounds.entry(*kind).or_insert_with(|| Arc::new(*kind) as Arc<dyn BoundingFunction>).clone()
            }
            BoundingChoice::Custom(function) => function.clone(),
        };
        let initial_weights = expand("initial_weights", &self.initial_weights, p)?;
        let weight_adaptation_gain = expand("weight_adaptation_gain", &self.weight_adaptation_gain, p)?;
        if let Some(bad) = weight_adaptation_gain.iter().find(|g| **g < 0.0) {
            return Err(ControllerError::Invalid {
                field: "weight_adaptation_gain",
                message: format!("Γ must be positive semi-definite, got a diagonal entry {bad}"),
            });
        }
        check_finite("initial_bounding_parameter", self.initial_bounding_parameter)?;
        check_finite("bounding_adaptation_gain", self.bounding_adaptation_gain)?;
        if self.bounding_adaptation_gain < 0.0 {
            return Err(ControllerError::Invalid {
                field: "bounding_adaptation_gain",
                message: format!("ζ must be ≥ 0, got {}", self.bounding_adaptation_gain),
            });
        }
        if let Some(projection) = self.projection {
            for (field, value) in [
                ("projection.weight_bound", projection.weight_bound),
                ("projection.bounding_parameter_bound", projection.bounding_parameter_bound),
            ] {
                check_finite(field, value)?;
                if value <= 0.0 {
                    return Err(ControllerError::Invalid { field, message: format!("must be > 0, got {value}") });
                }
            }
        }
        let design = cache
            .designs
            .entry((order, self.gain.to_bits()))
            .or_insert_with(|| Arc::new(BacksteppingDesign::new(order, self.gain)))
            .clone();
        Ok(AdaptiveController {
            design,
            basis,
            gaussian,
            bounding,
            standard_bound,
            initial_weights: cache.share(initial_weights),
            initial_bounding_parameter: self.initial_bounding_parameter,
            weight_adaptation_gain: cache.share(weight_adaptation_gain),
            bounding_adaptation_gain: self.bounding_adaptation_gain,
            projection: self.projection,
            robust: self.robust.clone(),
        })
    }
}

/// Shares identical parts between controllers (see [`ControllerSettings::build_cached`]).
#[derive(Debug, Default)]
pub struct ControllerCache {
    designs: HashMap<(usize, u64), Arc<BacksteppingDesign>>,
    bases: HashMap<GaussianKey, Arc<GaussianRbf>>,
    vectors: HashMap<Vec<u64>, Arc<[f64]>>,
    bounds: HashMap<StandardBound, Arc<dyn BoundingFunction>>,
}

impl ControllerCache {
    fn share(&mut self, values: Vec<f64>) -> Arc<[f64]> {
        let key: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
        self.vectors.entry(key).or_insert_with(|| Arc::from(values)).clone()
    }
}

/// Order, count, width, low, high (bit patterns) and grid layout of a Gaussian basis.
type GaussianKey = (usize, usize, u64, u64, u64, bool);

fn gaussian_key(order: usize, s: &GaussianRbfSettings) -> GaussianKey {
    (order, s.count, s.width.to_bits(), s.low.to_bits(), s.high.to_bits(), s.layout == CentreLayout::Grid)
}

/// The largest basis a controller may have (a guard against `grid` layouts that explode as `count^n`).
pub const MAX_BASIS_FUNCTIONS: usize = 4096;

fn check_finite(field: &'static str, value: f64) -> Result<(), ControllerError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ControllerError::Invalid { field, message: format!("must be a finite number, got {value}") })
    }
}

fn expand(field: &'static str, values: &[f64], p: usize) -> Result<Vec<f64>, ControllerError> {
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(ControllerError::Invalid { field, message: format!("must be finite, got {bad}") });
    }
    match values.len() {
        1 => Ok(vec![values[0]; p]),
        n if n == p => Ok(values.to_vec()),
        n => Err(ControllerError::Invalid {
            field,
            message: format!("has {n} values; give one value or one per basis function ({p})"),
        }),
    }
}

/// Why controller settings are invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// The subsystem has order 0.
    #[error("a controller needs a subsystem of order at least 1")]
    ZeroOrder,
    /// A field is out of range.
    #[error("`{field}` {message}")]
    Invalid {
        /// The settings field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_settings_build() {
        let c = ControllerSettings::paper(1.5).build(2).unwrap();
        assert_eq!(c.weight_count(), 10);
        assert_eq!(c.initial_weights(), &[1.0; 10]);
        assert_eq!(c.weight_adaptation_gain(), &[1.0; 10]);
        assert_eq!(c.design().gain(), 1.5);
    }

    #[test]
    fn rejects_bad_settings() {
        let mut s = ControllerSettings::paper(2.0);
        s.initial_weights = vec![1.0, 2.0];
        assert!(matches!(s.build(2), Err(ControllerError::Invalid { field: "initial_weights", .. })));
        let mut s = ControllerSettings::paper(2.0);
        s.basis = BasisChoice::Gaussian(GaussianRbfSettings { width: 0.0, ..Default::default() });
        assert!(matches!(s.build(2), Err(ControllerError::Invalid { field: "basis.width", .. })));
        let mut s = ControllerSettings::paper(f64::NAN);
        assert!(s.build(2).is_err());
        s.gain = -1.0;
        assert!(s.build(2).is_err());
        let mut s = ControllerSettings::paper(2.0);
        s.basis =
            BasisChoice::Gaussian(GaussianRbfSettings { count: 100, layout: CentreLayout::Grid, ..Default::default() });
        assert!(matches!(s.build(3), Err(ControllerError::Invalid { field: "basis.count", .. })));
    }
}
