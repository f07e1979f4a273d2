//! A subsystem's controller (eq. 3–19): γ_i, the RBF basis, Ω_i, the initial estimates, the adaptation gains and
//! the projection, each from the subsystem's block or `[defaults]`.

use std::ops::Range;
use std::sync::Arc;

use resilient_controller::{
    BasisChoice, BoundingChoice, CentreLayout, ControllerSettings, GaussianRbfSettings, Projection, RobustChoice,
    StandardBound, StandardRobustLaw,
};
use toml::Spanned;

use super::expressions::{Field, Scope};
use super::subsystems::Merged;
use super::{Builder, Result, field_context, span};
use crate::dynamics::ExpressionBound;
use crate::raw::{Number, Numbers};

impl Builder<'_> {
    pub(super) fn controller(
        &self,
        merged: &Merged<'_>,
        scope: &Scope<'_>,
        table: &str,
        order: usize,
        block: Range<usize>,
    ) -> Result<(ControllerSettings, Option<Arc<ExpressionBound>>)> {
        let (gain, from_defaults) = merged.get(|s| s.gain.as_ref()).ok_or_else(|| {
            self.error(block.clone(), table, "missing key `gain` (γ_i; set it here or in [defaults])")
        })?;
        let gain = self.positive(gain, &field_context(table, "gain", from_defaults))?;

        let mut basis = GaussianRbfSettings::default();
        // Field-wise: [defaults] basis first, then the subsystem's own keys.
        for (raw, from_defaults) in
            [(merged.defaults.and_then(|d| d.basis.as_ref()), true), (merged.own.basis.as_ref(), false)]
        {
            let Some(raw) = raw else { continue };
            let raw = raw.get_ref();
            let context = |key: &str| field_context(table, &format!("basis.{key}"), from_defaults);
            if let Some(count) = &raw.count {
                let value = *count.get_ref();
                if value < 0 {
                    return Err(self.error(span(count), context("count"), format!("must be ≥ 0, got {value}")));
                }
                basis.count = usize::try_from(value).unwrap_or(usize::MAX);
            }
            if let Some(width) = &raw.width {
                basis.width = self.positive(width, &context("width"))?;
            }
            if let Some(range) = &raw.range {
                let values = range.get_ref();
                if values.len() != 2 {
                    return Err(self.error(
                        span(range),
                        context("range"),
                        format!("give [low, high], got {} values", values.len()),
                    ));
                }
                let (low, high) =
                    (self.finite(&values[0], &context("range"))?, self.finite(&values[1], &context("range"))?);
                if high < low {
                    return Err(self.error(span(range), context("range"), format!("low {low} is above high {high}")));
                }
                basis.low = low;
                basis.high = high;
            }
            if let Some(layout) = &raw.layout {
                basis.layout = match self.keyword(layout, &context("layout"), &["diagonal", "grid"])? {
                    "grid" => CentreLayout::Grid,
                    _ => CentreLayout::Diagonal,
                };
            }
        }
        // The engine's own limit on the basis size (a `grid` grows as count^n), reported at the basis table.
        let probe = ControllerSettings { basis: BasisChoice::Gaussian(basis), ..ControllerSettings::paper(gain) };
        let weight_count = match probe.build(order) {
            Ok(controller) => controller.weight_count(),
            Err(e) => {
                let at = merged
                    .own
                    .basis
                    .as_ref()
                    .or(merged.defaults.and_then(|d| d.basis.as_ref()))
                    .map_or(block.clone(), span);
                return Err(self.error(at, format!("{table}, `basis`"), e.to_string()));
            }
        };
        let (bounding, bound) = match merged.get(|s| s.omega.as_ref()) {
            None => (BoundingChoice::Standard(StandardBound::EuclideanNorm), None),
            Some((text, from_defaults)) => match StandardBound::from_keyword(text.get_ref().trim()) {
                Some(standard) => (BoundingChoice::Standard(standard), None),
                None => {
                    let context = field_context(table, "omega", from_defaults);
                    let (expression, _) =
                        scope.expression(text, Field::Omega, &context, &["one", "norm", "norm1"], None)?;
                    let bound = Arc::new(ExpressionBound::new(expression));
                    (BoundingChoice::Custom(bound.clone()), Some(bound))
                }
            },
        };

        let vector = |key: &str,
                      numbers: Option<(&Spanned<Numbers>, bool)>,
                      default: f64,
                      non_negative: bool|
         -> Result<Vec<f64>> {
            let Some((numbers, from_defaults)) = numbers else { return Ok(vec![default]) };
            let context = field_context(table, key, from_defaults);
            let check =
                |n: &Number| if non_negative { self.non_negative(n, &context) } else { self.finite(n, &context) };
            match numbers.get_ref() {
                Numbers::Scalar(v) => {
                    let number = Spanned::new(span(numbers), *v);
                    Ok(vec![check(&number)?])
                }
                Numbers::Vector(values) => {
                    if values.len() != weight_count {
                        return Err(self.error(
                            span(numbers),
                            context.clone(),
                            format!(
                                "has {} values; give one number, or one per basis function ({weight_count})",
                                values.len()
                            ),
                        ));
                    }
                    values.iter().map(check).collect()
                }
            }
        };
        let initial_weights = vector("initial_weights", merged.get(|s| s.initial_weights.as_ref()), 1.0, false)?;
        let weight_adaptation_gain =
            vector("weight_adaptation_gain", merged.get(|s| s.weight_adaptation_gain.as_ref()), 1.0, true)?;
        let initial_bounding_parameter = match merged.get(|s| s.initial_bounding_parameter.as_ref()) {
            None => 1.0,
            Some((v, d)) => self.finite(v, &field_context(table, "initial_bounding_parameter", d))?,
        };
        let bounding_adaptation_gain = match merged.get(|s| s.bounding_adaptation_gain.as_ref()) {
            None => 1.0,
            Some((v, d)) => self.non_negative(v, &field_context(table, "bounding_adaptation_gain", d))?,
        };
        let projection = match merged.get(|s| s.projection.as_ref()) {
            None => None,
            Some((raw, d)) => {
                let get = |value: &Option<Number>, key: &str| -> Result<f64> {
                    let context = field_context(table, &format!("projection.{key}"), d);
                    match value {
                        Some(v) => self.positive(v, &context),
                        None => Err(self.error(span(raw), context, format!("missing key `{key}`"))),
                    }
                };
                Some(Projection {
                    weight_bound: get(&raw.get_ref().weight_bound, "weight_bound")?,
                    bounding_parameter_bound: get(&raw.get_ref().bounding_parameter_bound, "bounding_parameter_bound")?,
                })
            }
        };
        let robust = match merged.get(|s| s.robust.as_ref()) {
            None => StandardRobustLaw::Literal,
            Some((text, from_defaults)) => StandardRobustLaw::from_keyword(text.get_ref().trim())
                .map_err(|message| self.error(span(text), field_context(table, "robust", from_defaults), message))?,
        };
        let settings = ControllerSettings {
            gain,
            basis: BasisChoice::Gaussian(basis),
            robust: RobustChoice::Standard(robust),
            bounding,
            initial_weights,
            initial_bounding_parameter,
            weight_adaptation_gain,
            bounding_adaptation_gain,
            projection,
        };
        // Everything is checked above; the engine's own validation must agree.
        settings.build(order).map_err(|e| self.error(block, table, e.to_string()))?;
        Ok((settings, bound))
    }
}
