//! The subsystems (eq. 1–2): names and orders first, so every expression may refer to every subsystem, then each
//! one's initial state, dynamics and controller, merged with `[defaults]`.

use std::collections::HashMap;
use std::sync::Arc;

use resilient_model::NetworkBuilder;
use resilient_simulation::ClosedLoopSystem;

use super::expressions::{Field, Scope, constant_zero, is_identifier};
use super::{Builder, MAX_ORDER, MAX_SUBSYSTEMS, Result, field_context, span};
use crate::SubsystemExpressions;
use crate::dynamics::ExpressionSubsystem;
use crate::error::ScenarioFileError;
use crate::raw::{RawFile, RawSubsystem};

/// What the builder knows about a subsystem while reading the others' expressions.
pub(super) struct Declared {
    pub(super) name: String,
    pub(super) order: usize,
}

/// The declared subsystems in file order, with an index by name: lookups stay O(1) per name, so loading is linear
/// in the number of subsystems (the list alone made every lookup a scan).
#[derive(Default)]
pub(super) struct Declarations {
    list: Vec<Declared>,
    by_name: HashMap<String, usize>,
}

impl Declarations {
    pub(super) fn push(&mut self, declared: Declared) {
        self.by_name.insert(declared.name.clone(), self.list.len());
        self.list.push(declared);
    }

    /// The index of the subsystem named `name`.
    pub(super) fn position(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// Every name, for "did you mean" on the error path.
    pub(super) fn names(&self) -> Vec<&str> {
        self.list.iter().map(|d| d.name.as_str()).collect()
    }
}

impl std::ops::Deref for Declarations {
    type Target = [Declared];
    fn deref(&self) -> &[Declared] {
        &self.list
    }
}

/// A subsystem's merged settings: its own value, else the `[defaults]` one (flagged).
pub(super) struct Merged<'a> {
    pub(super) own: &'a RawSubsystem,
    pub(super) defaults: Option<&'a RawSubsystem>,
}

impl<'a> Merged<'a> {
    pub(super) fn get<T>(&self, field: impl Fn(&'a RawSubsystem) -> Option<&'a T>) -> Option<(&'a T, bool)> {
        field(self.own).map(|v| (v, false)).or_else(|| self.defaults.and_then(&field).map(|v| (v, true)))
    }
}

/// The validated subsystems: the closed loop, each subsystem's expressions, and the declarations the anomaly
/// windows resolve channel names against.
pub(super) struct Subsystems {
    pub(super) system: ClosedLoopSystem,
    pub(super) expressions: Vec<SubsystemExpressions>,
    pub(super) declared: Declarations,
}

impl Builder<'_> {
    /// The `[parameters]`, `[defaults]` and `[[subsystem]]` blocks.
    pub(super) fn subsystems(&self, raw: &RawFile) -> Result<Subsystems> {
        let mut global = Vec::new();
        self.parameters(&raw.parameters, "[parameters]", &mut global)?;
        let defaults = raw.defaults.as_ref().map(|d| d.get_ref());
        if let Some(d) = &raw.defaults {
            for (present, key) in [
                (d.get_ref().name.as_ref().map(span), "name"),
                (d.get_ref().interconnection.as_ref().map(span), "interconnection"),
            ] {
                if let Some(at) = present {
                    return Err(self.error(
                        at,
                        "[defaults]",
                        format!("`{key}` differs from subsystem to subsystem and has no default; set it in each [[subsystem]]"),
                    ));
                }
            }
        }
        if raw.subsystem.is_empty() {
            return Err(ScenarioFileError::whole_file(self.source.file, "the file defines no subsystem").with_help(
                "add a `[[subsystem]]` block for each subsystem, with name, order, initial_state, gain and nominal",
            ));
        }
        if raw.subsystem.len() > MAX_SUBSYSTEMS {
            return Err(ScenarioFileError::whole_file(
                self.source.file,
                format!("{} subsystems exceed the limit of {MAX_SUBSYSTEMS}", raw.subsystem.len()),
            ));
        }

        // Names and orders first: every expression may refer to every subsystem.
        let mut declared = Declarations::default();
        for (index, block) in raw.subsystem.iter().enumerate() {
            let table = format!("[[subsystem]] {}", index + 1);
            let own = block.get_ref();
            let merged = Merged { own, defaults };
            let name = own.name.as_ref().ok_or_else(|| self.error(span(block), &table, "missing key `name`"))?;
            let text = name.get_ref();
            if !is_identifier(text) {
                return Err(self.error(
                    span(name),
                    format!("{table}, `name`"),
                    format!("`{text}` cannot be used in expressions (`{text}.x1`): a name is letters, digits and `_`, not starting with a digit"),
                ));
            }
            if let Some(first) = declared.position(text) {
                return Err(self.error(
                    span(name),
                    format!("{table}, `name`"),
                    format!("`{text}` is already the name of [[subsystem]] {}", first + 1),
                ));
            }
            let table = format!("{table} (`{text}`)");
            let (order, from_defaults) = merged
                .get(|s| s.order.as_ref())
                .ok_or_else(|| self.error(span(block), &table, "missing key `order` (set it here or in [defaults])"))?;
            let context = field_context(&table, "order", from_defaults);
            let value = *order.get_ref();
            if value < 1 || value > MAX_ORDER as i64 {
                return Err(self.error(
                    span(order),
                    context,
                    format!("must be between 1 and {MAX_ORDER}, got {value}"),
                ));
            }
            declared.push(Declared { name: text.clone(), order: value as usize });
        }

        let mut network = NetworkBuilder::new();
        let mut controllers = Vec::with_capacity(declared.len());
        let mut initial_state = Vec::new();
        let mut expressions = Vec::with_capacity(declared.len());
        for (index, block) in raw.subsystem.iter().enumerate() {
            let own = block.get_ref();
            let merged = Merged { own, defaults };
            let table = format!("[[subsystem]] {} (`{}`)", index + 1, declared[index].name);
            let order = declared[index].order;
            let mut parameters = global.clone();
            if let Some(d) = defaults.and_then(|d| d.parameters.as_ref()) {
                self.parameters(d, "[defaults] parameters", &mut parameters)?;
            }
            if let Some(p) = own.parameters.as_ref() {
                self.parameters(p, &format!("{table} parameters"), &mut parameters)?;
            }
            let scope = Scope { builder: self, declared: &declared, index, parameters: &parameters };

            // x_i(0)
            let (state, from_defaults) = merged.get(|s| s.initial_state.as_ref()).ok_or_else(|| {
                self.error(span(block), &table, "missing key `initial_state` (set it here or in [defaults])")
            })?;
            let context = field_context(&table, "initial_state", from_defaults);
            if state.get_ref().len() != order {
                return Err(self.error(
                    span(state),
                    context,
                    format!("has {} values for a subsystem of order {order}", state.get_ref().len()),
                ));
            }
            for value in state.get_ref().iter() {
                initial_state.push(self.finite(value, &context)?);
            }

            // α_i, η_i, β_i
            let (nominal, from_defaults) = merged.get(|s| s.nominal.as_ref()).ok_or_else(|| {
                self.error(
                    span(block),
                    &table,
                    "missing key `nominal` (the nominal dynamics α_i; write \"0\" for none)",
                )
            })?;
            let (nominal, _) = scope.expression(
                nominal,
                Field::Nominal,
                &field_context(&table, "nominal", from_defaults),
                &[],
                None,
            )?;
            let uncertainty = match merged.get(|s| s.uncertainty.as_ref()) {
                Some((text, from_defaults)) => {
                    let context = field_context(&table, "uncertainty", from_defaults);
                    scope.expression(text, Field::Uncertainty, &context, &[], None)?.0
                }
                None => constant_zero(),
            };
            let (neighbours, terms, per_neighbour) = match &own.interconnection {
                None => (Vec::new(), Vec::new(), false),
                Some(value) => scope.interconnection(value, &format!("{table}, `interconnection`"))?,
            };
            let neighbour_orders: Vec<usize> = neighbours.iter().map(|&j| declared[j].order).collect();
            let dynamics = Arc::new(ExpressionSubsystem::new(order, nominal, uncertainty, terms, &neighbour_orders));
            network.add_subsystem(declared[index].name.clone(), dynamics.clone(), neighbours);

            // The controller.
            let (settings, bound) = self.controller(&merged, &scope, &table, order, span(block))?;
            controllers.push(settings);
            expressions.push(SubsystemExpressions { dynamics, bound, per_neighbour });
        }
        let network = network.build().map_err(|e| ScenarioFileError::whole_file(self.source.file, e.to_string()))?;
        let system = ClosedLoopSystem::new(network, controllers, initial_state)
            .map_err(|e| ScenarioFileError::whole_file(self.source.file, e.to_string()))?;

        Ok(Subsystems { system, expressions, declared })
    }
}
