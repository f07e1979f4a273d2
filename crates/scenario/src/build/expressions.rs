//! The expressions of a subsystem (α_i, η_i, β_i, Ω_i): which names each may use, parsed and compiled with every
//! error at its position in the file.

use resilient_text::suggest::closest;
use toml::Spanned;

use super::subsystems::Declarations;
use super::{Builder, Result, span};
use crate::expression::{CONSTANTS, Expression, Input, Resolved, Variable, parse};
use crate::raw::RawInterconnection;

/// Which expression is being read: decides which names it may use.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Field {
    Nominal,
    Uncertainty,
    Omega,
    /// An interconnection; `Some(j)` for the term χ_ij of one neighbour.
    Interconnection(Option<usize>),
}

impl Field {
    fn key(self) -> &'static str {
        match self {
            Field::Nominal => "nominal",
            Field::Uncertainty => "uncertainty",
            Field::Omega => "omega",
            Field::Interconnection(_) => "interconnection",
        }
    }
}

pub(super) fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_') && chars.all(|c| c.is_alphanumeric() || c == '_')
}

/// `x1`, `x2`, … → the 0-based component.
pub(super) fn state_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix('x')?;
    if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    digits.parse::<usize>().ok()?.checked_sub(1)
}

pub(super) fn state_names(order: usize) -> String {
    match order {
        1 => "x1".into(),
        2 => "x1, x2".into(),
        3 => "x1, x2, x3".into(),
        n => format!("x1 … x{n}"),
    }
}

pub(super) fn constant_zero() -> Expression {
    let parsed = parse("0", &|_| Err(String::new())).expect("`0` parses");
    Expression::compile("0", &parsed, |_| Input::Time).expect("`0` compiles")
}

/// The names an expression of one subsystem may use.
pub(super) struct Scope<'a> {
    pub(super) builder: &'a Builder<'a>,
    pub(super) declared: &'a Declarations,
    pub(super) index: usize,
    pub(super) parameters: &'a [(String, f64)],
}

impl Scope<'_> {
    fn own_order(&self) -> usize {
        self.declared[self.index].order
    }

    fn allowed(&self, field: Field) -> String {
        let mut parts = Vec::new();
        match field {
            Field::Interconnection(Some(j)) => {
                parts.push(format!(
                    "{0}.x1 … {0}.x{1} (the neighbour's states)",
                    self.declared[j].name, self.declared[j].order
                ));
            }
            Field::Interconnection(None) => parts.push("<neighbour>.x1, … (the neighbours' states)".into()),
            _ => parts.push(format!("{} (own states)", state_names(self.own_order()))),
        }
        if field == Field::Uncertainty {
            parts.push("t (time)".into());
        }
        if !self.parameters.is_empty() {
            parts.push(format!(
                "parameters {}",
                self.parameters.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ")
            ));
        }
        parts.push("pi".into());
        parts.join("; ")
    }

    fn resolve(&self, name: &str, field: Field) -> std::result::Result<Resolved, String> {
        let own = &self.declared[self.index];
        if let Some((subsystem, state)) = name.split_once('.') {
            let Field::Interconnection(only) = field else {
                return Err(match field {
                    Field::Nominal => format!(
                        "`{name}`: the nominal dynamics α_i(x_i) read the subsystem's own states only (eq. 1); neighbour states belong in `interconnection`"
                    ),
                    Field::Uncertainty => format!(
                        "`{name}`: the uncertainty η_i(x_i, t) reads the subsystem's own states and t only (eq. 1); neighbour states belong in `interconnection`"
                    ),
                    _ => format!("`{name}`: Ω_i(x_i) reads the subsystem's own states only"),
                });
            };
            let Some(j) = self.declared.position(subsystem) else {
                let hint = closest(subsystem, &self.declared.names())
                    .map(|s| format!(" (did you mean `{s}`?)"))
                    .unwrap_or_default();
                return Err(format!("no subsystem is named `{subsystem}`{hint}"));
            };
            if j == self.index {
                return Err(format!(
                    "`{name}` is the subsystem's own state: a subsystem is not its own neighbour (eq. 2 sums over j ≠ i); self-interconnections belong in `nominal`, as `{state}`"
                ));
            }
            if let Some(only) = only
                && only != j
            {
                return Err(format!(
                    "the term for neighbour `{}` reads `{subsystem}`'s state: χ_ij reads x_j only (eq. 2); give a term per neighbour, or one expression for β_i",
                    self.declared[only].name
                ));
            }
            let order = self.declared[j].order;
            return match state_index(state) {
                Some(k) if k < order => Ok(Resolved::Variable(Variable::NeighbourState { subsystem: j, component: k })),
                _ => Err(format!("`{subsystem}` has order {order}: its states are {}", {
                    let names = state_names(order);
                    names.split(", ").map(|s| format!("{subsystem}.{s}")).collect::<Vec<_>>().join(", ")
                })),
            };
        }
        if let Some(k) = state_index(name) {
            if let Field::Interconnection(only) = field {
                let example = only.map_or_else(|| "<neighbour>".to_string(), |j| self.declared[j].name.clone());
                return Err(format!(
                    "`{name}`: the interconnection β_i reads the neighbours' states only (eq. 2): write `{example}.{name}`; terms in the subsystem's own state belong in `nominal`"
                ));
            }
            return if k < own.order {
                Ok(Resolved::Variable(Variable::State(k)))
            } else {
                Err(format!(
                    "`{name}`: the subsystem has order {}, its states are {}",
                    own.order,
                    state_names(own.order)
                ))
            };
        }
        if name == "t" {
            return if field == Field::Uncertainty {
                Ok(Resolved::Variable(Variable::Time))
            } else {
                Err(format!(
                    "`t`: {} does not depend on time; only the uncertainty η_i(x_i, t) does (eq. 1)",
                    match field {
                        Field::Nominal => "the nominal dynamics α_i(x_i)",
                        Field::Omega => "Ω_i(x_i)",
                        _ => "the interconnection β_i(x̄_i)",
                    }
                ))
            };
        }
        if let Some((_, value)) = self.parameters.iter().find(|(n, _)| n == name) {
            return Ok(Resolved::Constant(*value));
        }
        if let Some((_, value)) = CONSTANTS.iter().find(|(n, _)| *n == name) {
            return Ok(Resolved::Constant(*value));
        }
        let mut candidates: Vec<String> = self.parameters.iter().map(|(n, _)| n.clone()).collect();
        match field {
            Field::Interconnection(Some(j)) => {
                candidates.extend((1..=self.declared[j].order).map(|k| format!("{}.x{k}", self.declared[j].name)));
            }
            Field::Interconnection(None) => {}
            _ => candidates.extend((1..=own.order).map(|k| format!("x{k}"))),
        }
        if field == Field::Uncertainty {
            candidates.push("t".into());
        }
        let candidates: Vec<&str> = candidates.iter().map(String::as_str).collect();
        let hint = closest(name, &candidates).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
        Err(format!("unknown name `{name}`{hint}"))
    }

    /// Parses and compiles one expression, reporting errors at their position in the file. Neighbour states are
    /// read by position in the neighbour list: `position` for a term of one neighbour, otherwise the neighbours the
    /// expression reads, in network order (returned).
    pub(super) fn expression(
        &self,
        text: &Spanned<String>,
        field: Field,
        context: &str,
        keywords: &[&str],
        position: Option<u32>,
    ) -> Result<(Expression, Vec<usize>)> {
        let value = text.get_ref();
        let parsed = parse(value, &|name| self.resolve(name, field)).map_err(|e| {
            let builder = self.builder;
            let exact = builder.source.string_range(span(text), value, e.span.start..e.span.end);
            let mut error = match exact {
                Some(at) => builder.source.error(at, Some(context.to_string()), e.message.clone()),
                None => builder.source.error(
                    span(text),
                    Some(context.to_string()),
                    format!(
                        "{} (at character {} of the expression)",
                        e.message,
                        value[..e.span.start].chars().count() + 1
                    ),
                ),
            };
            let word = value.trim();
            let token = &value[e.span.start..e.span.end];
            let is_name = !token.is_empty() && token.split('.').all(is_identifier);
            if !keywords.is_empty() && is_identifier(word) {
                let list = keywords.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
                error.message = format!("unknown bounding function `{word}`");
                error.help = Some(match closest(word, keywords) {
                    Some(s) => format!(
                        "did you mean `{s}`? omega is {list} or an expression in {}",
                        state_names(self.own_order())
                    ),
                    None => format!("omega is {list} or an expression in {}", state_names(self.own_order())),
                });
            } else if is_name && e.message.starts_with("unknown name") {
                error.help = Some(format!("the names allowed in `{}` are {}", field.key(), self.allowed(field)));
            }
            error
        })?;
        let neighbours = self.neighbours_of(&parsed.variables);
        let expression = Expression::compile(value, &parsed, |variable| match variable {
            Variable::State(k) => Input::State(k as u32),
            Variable::Time => Input::Time,
            Variable::NeighbourState { subsystem, component } => Input::NeighbourState {
                neighbour: position
                    .unwrap_or_else(|| neighbours.iter().position(|&j| j == subsystem).expect("listed") as u32),
                component: component as u32,
            },
        })
        .map_err(|message| self.builder.error(span(text), context, message))?;
        Ok((expression, neighbours))
    }

    fn neighbours_of(&self, variables: &[Variable]) -> Vec<usize> {
        let mut neighbours: Vec<usize> = variables
            .iter()
            .filter_map(|v| match v {
                Variable::NeighbourState { subsystem, .. } => Some(*subsystem),
                _ => None,
            })
            .collect();
        neighbours.sort_unstable();
        neighbours.dedup();
        neighbours
    }

    /// β_i: the neighbour list N_i and the terms. One expression reads its neighbours in network order; a table
    /// lists them in the file's order, one term each. The flag says which form was used.
    pub(super) fn interconnection(
        &self,
        value: &Spanned<RawInterconnection>,
        context: &str,
    ) -> Result<(Vec<usize>, Vec<Expression>, bool)> {
        match value.get_ref() {
            RawInterconnection::One(text) => {
                let spanned = Spanned::new(span(value), text.clone());
                let (expression, neighbours) =
                    self.expression(&spanned, Field::Interconnection(None), context, &[], None)?;
                Ok((neighbours, vec![expression], false))
            }
            RawInterconnection::PerNeighbour(terms) => {
                let mut neighbours = Vec::with_capacity(terms.len());
                let mut expressions = Vec::with_capacity(terms.len());
                for (key, text) in terms {
                    let name = key.get_ref();
                    let here = format!("{context}.{name}");
                    let Some(j) = self.declared.position(name) else {
                        let mut error = self.builder.error(span(key), &here, format!("no subsystem is named `{name}`"));
                        if let Some(s) = closest(name, &self.declared.names()) {
                            error = error.with_help(format!(
                                "did you mean `{s}`? the keys of `interconnection` are neighbour names"
                            ));
                        }
                        return Err(error);
                    };
                    if j == self.index {
                        return Err(self.builder.error(
                            span(key),
                            &here,
                            "a subsystem is not its own neighbour (eq. 2 sums over j ≠ i); self-interconnections belong in `nominal`",
                        ));
                    }
                    let position = neighbours.len() as u32;
                    let (expression, _) =
                        self.expression(text, Field::Interconnection(Some(j)), &here, &[], Some(position))?;
                    neighbours.push(j);
                    expressions.push(expression);
                }
                Ok((neighbours, expressions, true))
            }
        }
    }
}
