//! Subsystems and bounding functions defined by expressions: the same engine interfaces as native Rust models.

use resilient_controller::BoundingFunction;
use resilient_model::{NeighbourStates, SubsystemDynamics};

use crate::expression::{Expression, Input, Inputs};

/// What one evaluation reads: the subsystem's own state, the time, the neighbours' states.
struct Context<'a, 'b> {
    state: &'a [f64],
    time: f64,
    neighbours: Option<&'a NeighbourStates<'b>>,
}

impl Inputs for Context<'_, '_> {
    #[inline]
    fn value(&self, input: Input) -> f64 {
        match input {
            Input::State(k) => self.state[k as usize],
            Input::Time => self.time,
            Input::NeighbourState { neighbour, component } => match self.neighbours {
                Some(neighbours) => neighbours.state(neighbour as usize)[component as usize],
                // Scenario validation allows neighbour states in interconnections only.
                None => f64::NAN,
            },
        }
    }
}

fn own(state: &[f64]) -> Context<'_, 'static> {
    Context { state, time: 0.0, neighbours: None }
}

/// A subsystem (eq. 1–2) whose α_i, η_i and β_i are expressions of a scenario file.
///
/// * `nominal` α_i(x_i) reads `x1 … xn`;
/// * `uncertainty` η_i(x_i, t) reads `x1 … xn` and `t`;
/// * the interconnection β_i(x̄_i) = Σ_j χ_ij(x_j) is a list of terms summed in order, each reading neighbour states
///   (`Input::NeighbourState`, by position in the neighbour list `N_i`).
#[derive(Debug, Clone)]
pub struct ExpressionSubsystem {
    order: usize,
    nominal: Expression,
    uncertainty: Expression,
    interconnection: Vec<Expression>,
    /// Start of each neighbour's block in the gradient of β_i (neighbour after neighbour).
    neighbour_offsets: Vec<usize>,
}

impl ExpressionSubsystem {
    /// A subsystem of order `order`; `neighbour_orders` are the orders of its neighbours, in the order of its
    /// neighbour list (for the layout of the interconnection's gradient).
    pub fn new(
        order: usize,
        nominal: Expression,
        uncertainty: Expression,
        interconnection: Vec<Expression>,
        neighbour_orders: &[usize],
    ) -> Self {
        let mut neighbour_offsets = Vec::with_capacity(neighbour_orders.len() + 1);
        neighbour_offsets.push(0);
        for order in neighbour_orders {
            neighbour_offsets.push(neighbour_offsets.last().expect("non-empty") + order);
        }
        Self { order, nominal, uncertainty, interconnection, neighbour_offsets }
    }

    /// α_i.
    pub fn nominal(&self) -> &Expression {
        &self.nominal
    }

    /// η_i.
    pub fn uncertainty(&self) -> &Expression {
        &self.uncertainty
    }

    /// The terms of β_i, summed in this order.
    pub fn interconnection_terms(&self) -> &[Expression] {
        &self.interconnection
    }
}

impl SubsystemDynamics for ExpressionSubsystem {
    fn order(&self) -> usize {
        self.order
    }

    #[inline]
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        self.nominal.evaluate(&own(x))
    }

    #[inline]
    fn model_uncertainty(&self, x: &[f64], t: f64) -> f64 {
        self.uncertainty.evaluate(&Context { state: x, time: t, neighbours: None })
    }

    #[inline]
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
        let context = Context { state: &[], time: 0.0, neighbours: Some(neighbours) };
        let mut terms = self.interconnection.iter();
        match terms.next() {
            None => 0.0,
            Some(first) => terms.fold(first.evaluate(&context), |sum, term| sum + term.evaluate(&context)),
        }
    }

    fn nominal_gradient(&self, x: &[f64], gradient: &mut [f64]) -> bool {
        gradient.iter_mut().for_each(|g| *g = 0.0);
        self.nominal.gradient(&own(x), |input, d| {
            if let Input::State(k) = input {
                gradient[k as usize] += d;
            }
        })
    }

    fn interconnection_gradient(&self, neighbours: &NeighbourStates<'_>, gradient: &mut [f64]) -> bool {
        gradient.iter_mut().for_each(|g| *g = 0.0);
        let context = Context { state: &[], time: 0.0, neighbours: Some(neighbours) };
        let offsets = &self.neighbour_offsets;
        self.interconnection.iter().all(|term| {
            term.gradient(&context, |input, d| {
                if let Input::NeighbourState { neighbour, component } = input {
                    gradient[offsets[neighbour as usize] + component as usize] += d;
                }
            })
        })
    }
}

/// A bounding function Ω_i(x_i) given as an expression in `x1 … xn` (Assumptions 3–4).
#[derive(Debug, Clone)]
pub struct ExpressionBound {
    expression: Expression,
}

impl ExpressionBound {
    /// Ω = `expression`.
    pub fn new(expression: Expression) -> Self {
        Self { expression }
    }

    /// The expression.
    pub fn expression(&self) -> &Expression {
        &self.expression
    }
}

impl BoundingFunction for ExpressionBound {
    #[inline]
    fn evaluate(&self, x: &[f64]) -> f64 {
        self.expression.evaluate(&own(x))
    }

    fn gradient(&self, x: &[f64], out: &mut [f64]) -> bool {
        out.iter_mut().for_each(|g| *g = 0.0);
        self.expression.gradient(&own(x), |input, d| {
            if let Input::State(k) = input {
                out[k as usize] += d;
            }
        })
    }

    fn describe(&self) -> String {
        self.expression.text().to_string()
    }
}
