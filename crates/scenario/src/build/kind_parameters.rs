//! A window's kind parameters, validated from its kind's descriptor alone: keys of other kinds refused, missing keys
//! reported or their defaults filled in, every value checked against its shape at its position in the file.

use std::sync::Arc;

use resilient_anomaly::descriptor::MAX_SEED;
use resilient_anomaly::{
    AnomalyKind, ComponentValues, KindDescriptor, KindParameters, ParameterShape, ParameterValue, registry,
};
use toml::Spanned;

use super::{Builder, Result, span};
use crate::error::{Found, TypeMismatch};
use crate::raw::{Number, RawAnomaly, RawValue};

/// "expected …, got …" for a value of the wrong type.
fn mismatch(expected: &str, value: &RawValue) -> String {
    let found = match value {
        RawValue::Integer(v) => Found::Integer(i128::from(*v)),
        RawValue::Float(v) => Found::Float(*v),
        RawValue::Array(items) => Found::List(Some(items.len())),
        RawValue::Other(found) => found.clone(),
    };
    TypeMismatch::new(expected, found).to_string()
}

impl Builder<'_> {
    /// The window's kind built from its parameters (keys that belong to other kinds are refused).
    pub(super) fn kind_parameters(
        &self,
        kind: &'static KindDescriptor,
        raw: &RawAnomaly,
        block: &Spanned<RawAnomaly>,
        table: &str,
        orders: &[usize],
    ) -> Result<Arc<dyn AnomalyKind>> {
        let here = |key: &str| format!("{table}, `{key}`");
        for key in registry::parameter_keys() {
            if let Some(value) = raw.parameter(key)
                && kind.parameter(key).is_none()
            {
                let expected = if kind.parameters.is_empty() {
                    format!("kind `{}` takes no parameter", kind.name)
                } else {
                    let keys: Vec<String> = kind.keys().map(|k| format!("`{k}`")).collect();
                    format!("kind `{}` takes {}", kind.name, keys.join(", "))
                };
                return Err(self.error(
                    span(value),
                    here(key),
                    format!("`{key}` does not apply to this window: {expected}"),
                ));
            }
        }
        let mut values = Vec::with_capacity(kind.parameters.len());
        for parameter in kind.parameters {
            let value = match raw.parameter(parameter.key) {
                Some(value) => self.parameter_value(parameter.shape, value, &here(parameter.key), orders)?,
                None => ParameterValue::default_of(parameter).ok_or_else(|| {
                    self.error(
                        span(block),
                        table,
                        format!("missing key `{}` ({}) for kind `{}`", parameter.key, parameter.meaning, kind.name),
                    )
                })?,
            };
            values.push((parameter.key, value));
        }
        Ok((kind.build)(&KindParameters::new(kind.name, values)))
    }

    /// One value checked against its shape; `orders` are those of the attacked channels.
    fn parameter_value(
        &self,
        shape: ParameterShape,
        value: &Spanned<RawValue>,
        context: &str,
        orders: &[usize],
    ) -> Result<ParameterValue> {
        match shape {
            ParameterShape::Positive => {
                Ok(ParameterValue::Number(self.positive(&self.number(value, context)?, context)?))
            }
            ParameterShape::Probability => {
                let p = self.finite(&self.number(value, context)?, context)?;
                if !(0.0..=1.0).contains(&p) {
                    return Err(self.error(span(value), context, format!("must be in [0, 1], got {p}")));
                }
                Ok(ParameterValue::Number(p))
            }
            ParameterShape::PerState { non_negative } => {
                let values = self.per_state(value, context, orders)?;
                if non_negative && let Some(bad) = values.0.iter().find(|v| **v < 0.0) {
                    return Err(self.error(span(value), context, format!("must be ≥ 0, got {bad}")));
                }
                Ok(ParameterValue::PerState(values))
            }
            ParameterShape::Seed => match value.get_ref() {
                // Summaries and manifests record parameters as f64: seeds above 2^53 would print rounded.
                RawValue::Integer(seed) if (0..=MAX_SEED as i64).contains(seed) => {
                    Ok(ParameterValue::Seed(*seed as u64))
                }
                RawValue::Integer(seed) if *seed > MAX_SEED as i64 => Err(self.error(
                    span(value),
                    context,
                    format!("must be at most 2^53 = {MAX_SEED} (summaries record it exactly), got {seed}"),
                )),
                RawValue::Integer(seed) => Err(self.error(span(value), context, format!("must be ≥ 0, got {seed}"))),
                other => Err(self.error(span(value), context, mismatch("an integer", other))),
            },
        }
    }

    /// A number (an integer reads as one), or a type error.
    fn number(&self, value: &Spanned<RawValue>, context: &str) -> Result<Number> {
        match value.get_ref() {
            RawValue::Integer(v) => Ok(Spanned::new(span(value), *v as f64)),
            RawValue::Float(v) => Ok(Spanned::new(span(value), *v)),
            other => Err(self.error(span(value), context, mismatch("a number", other))),
        }
    }

    /// One finite value for every state, or one per state of every attacked channel.
    fn per_state(&self, value: &Spanned<RawValue>, context: &str, orders: &[usize]) -> Result<ComponentValues> {
        let numbers = match value.get_ref() {
            RawValue::Array(list) => {
                list.iter().map(|n| self.finite(&self.number(n, context)?, context)).collect::<Result<Vec<_>>>()?
            }
            RawValue::Integer(_) | RawValue::Float(_) => vec![self.finite(&self.number(value, context)?, context)?],
            other @ RawValue::Other(_) => {
                return Err(self.error(span(value), context, mismatch("a number or a list of numbers", other)));
            }
        };
        if numbers.is_empty() {
            return Err(self.error(span(value), context, "is empty: give one value or one per state"));
        }
        if numbers.len() > 1
            && let Some(order) = orders.iter().find(|o| **o != numbers.len())
        {
            return Err(self.error(
                span(value),
                context,
                format!(
                    "has {} values but an attacked channel has {order} states: give one value or one per state",
                    numbers.len()
                ),
            ));
        }
        Ok(ComponentValues(numbers))
    }
}
