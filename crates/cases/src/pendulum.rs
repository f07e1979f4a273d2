//! The paper's pendulum subsystem (Section V) as native dynamics.
//!
//! ```text
//! x_1' = x_2
//! x_2' = −(m g l / G) sin x_1 − (M_p / G) x_2 + u + η(x) + Σ_k χ_k(x_{j_k})
//! ```

use resilient_model::{Broadcast, NeighbourStates, PlantTerms, SubsystemDynamics};

/// An interconnection term χ_ij(x_j) of the paper's case study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coupling {
    /// sin x_j1 (β_1, β_4).
    Sine,
    /// x_j1 x_j2 (β_2, β_3).
    Product,
    /// cos(0.5 e^{x_j1}) (β_2, β_3).
    CosineOfExponential,
}

impl Coupling {
    /// χ(x) for a neighbour of state `x` whose sin x_1 is `sine` when known (its broadcast).
    #[inline]
    fn value(self, x: &[f64], sine: Option<f64>) -> f64 {
        match self {
            Coupling::Sine => sine.unwrap_or_else(|| x[0].sin()),
            Coupling::Product => x[0] * x[1],
            Coupling::CosineOfExponential => (0.5 * x[0].exp()).cos(),
        }
    }

    fn gradient(self, x: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|g| *g = 0.0);
        match self {
            Coupling::Sine => out[0] = x[0].cos(),
            Coupling::Product => {
                out[0] = x[1];
                out[1] = x[0];
            }
            Coupling::CosineOfExponential => {
                let e = 0.5 * x[0].exp();
                out[0] = -e.sin() * e;
            }
        }
    }

    /// The term as an expression in the neighbour's states `x1`, `x2`.
    pub fn expression(self) -> &'static str {
        match self {
            Coupling::Sine => "sin(x1)",
            Coupling::Product => "x1*x2",
            Coupling::CosineOfExponential => "cos(0.5*exp(x1))",
        }
    }
}

/// The model uncertainties η_i of the paper's case study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PendulumUncertainty {
    /// η = 0.
    None,
    /// η_1 = x_1 cos(x_2²).
    FirstTimesCosineOfSecondSquared,
    /// η_2 = 0.5 x_1 x_2.
    HalfProduct,
    /// η_3 = x_1 x_2.
    Product,
    /// η_4 = x_1 x_2².
    FirstTimesSecondSquared,
}

impl PendulumUncertainty {
    #[inline]
    fn value(self, x: &[f64]) -> f64 {
        match self {
            PendulumUncertainty::None => 0.0,
            PendulumUncertainty::FirstTimesCosineOfSecondSquared => x[0] * (x[1] * x[1]).cos(),
            PendulumUncertainty::HalfProduct => 0.5 * x[0] * x[1],
            PendulumUncertainty::Product => x[0] * x[1],
            PendulumUncertainty::FirstTimesSecondSquared => x[0] * x[1] * x[1],
        }
    }

    /// The uncertainty of subsystem `i` as the paper writes it: `x_31 x_32` for η_3 = x_1 x_2, `x_11 cos(x_12²)`.
    pub fn formula(self, i: usize) -> String {
        match self {
            PendulumUncertainty::None => "0".into(),
            PendulumUncertainty::FirstTimesCosineOfSecondSquared => format!("x_{i}1 cos(x_{i}2²)"),
            PendulumUncertainty::HalfProduct => format!("0.5 x_{i}1 x_{i}2"),
            PendulumUncertainty::Product => format!("x_{i}1 x_{i}2"),
            PendulumUncertainty::FirstTimesSecondSquared => format!("x_{i}1 x_{i}2²"),
        }
    }

    /// The degree of the uncertainty as a polynomial in the subsystem's states (2 for x_1 x_2); none when it is
    /// not a polynomial or is zero.
    pub fn polynomial_degree(self) -> Option<u32> {
        match self {
            PendulumUncertainty::None | PendulumUncertainty::FirstTimesCosineOfSecondSquared => None,
            PendulumUncertainty::HalfProduct | PendulumUncertainty::Product => Some(2),
            PendulumUncertainty::FirstTimesSecondSquared => Some(3),
        }
    }

    /// The uncertainty as an expression in `x1`, `x2`.
    pub fn expression(self) -> &'static str {
        match self {
            PendulumUncertainty::None => "0",
            PendulumUncertainty::FirstTimesCosineOfSecondSquared => "x1*cos(x2^2)",
            PendulumUncertainty::HalfProduct => "0.5*x1*x2",
            PendulumUncertainty::Product => "x1*x2",
            PendulumUncertainty::FirstTimesSecondSquared => "x1*x2^2",
        }
    }
}

/// A damped pendulum with an uncertainty and couplings to its neighbours (one [`Coupling`] per neighbour, in the
/// order of the subsystem's neighbour list).
#[derive(Debug, Clone, PartialEq)]
pub struct Pendulum {
    mass: f64,
    length: f64,
    gravity: f64,
    reference_gravity: f64,
    damping: f64,
    uncertainty: PendulumUncertainty,
    couplings: Vec<Coupling>,
    /// m g l / G, the coefficient of −sin x_1 in α_i.
    stiffness: f64,
    /// M_p / G, the coefficient of −x_2 in α_i.
    damping_rate: f64,
}

impl Pendulum {
    /// The paper's constants g = 10, G = 9.81, M_p = 2 with mass `mass` and length `length`.
    pub fn paper(mass: f64, length: f64, uncertainty: PendulumUncertainty, couplings: Vec<Coupling>) -> Self {
        let (gravity, reference_gravity, damping) = (10.0, 9.81, 2.0);
        Self {
            mass,
            length,
            gravity,
            reference_gravity,
            damping,
            uncertainty,
            couplings,
            stiffness: mass * gravity * length / reference_gravity,
            damping_rate: damping / reference_gravity,
        }
    }

    /// Mass m_i.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Length l_i.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// g (10 in the paper).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// G (9.81 in the paper).
    pub fn reference_gravity(&self) -> f64 {
        self.reference_gravity
    }

    /// The damping constant the paper calls M (2), here M_p to keep M for the number of subsystems.
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// η_i.
    pub fn uncertainty(&self) -> PendulumUncertainty {
        self.uncertainty
    }

    /// χ_ij, one per neighbour.
    pub fn couplings(&self) -> &[Coupling] {
        &self.couplings
    }

    /// α_i = −(m g l / G) sin x_1 − (M_p / G) x_2 with sin x_1 = `sine`.
    #[inline]
    fn nominal_from_sine(&self, sine: f64, x: &[f64]) -> f64 {
        -self.stiffness * sine - self.damping_rate * x[1]
    }
}

impl SubsystemDynamics for Pendulum {
    fn order(&self) -> usize {
        2
    }

    #[inline]
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        self.nominal_from_sine(x[0].sin(), x)
    }

    #[inline]
    fn model_uncertainty(&self, x: &[f64], _t: f64) -> f64 {
        self.uncertainty.value(x)
    }

    #[inline]
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
        let chi = |(k, coupling): (usize, &Coupling)| coupling.value(neighbours.state(k), neighbours.broadcast(k));
        self.couplings.iter().enumerate().map(chi).sum()
    }

    /// sin x_1, shared by α_i and the sine couplings of its neighbours.
    fn broadcast(&self) -> Option<Broadcast> {
        Some(Broadcast { term: "sin x_1", value: |x| x[0].sin() })
    }

    /// The three terms, α_i from the broadcast sin x_1 when the view carries it.
    #[inline]
    fn plant_terms(&self, x: &[f64], neighbours: &NeighbourStates<'_>, t: f64) -> PlantTerms {
        let sine = neighbours.own_broadcast().unwrap_or_else(|| x[0].sin());
        PlantTerms {
            nominal: self.nominal_from_sine(sine, x),
            interconnection: self.interconnection(neighbours),
            uncertainty: self.model_uncertainty(x, t),
        }
    }

    fn nominal_gradient(&self, x: &[f64], gradient: &mut [f64]) -> bool {
        gradient[0] = -self.stiffness * x[0].cos();
        gradient[1] = -self.damping_rate;
        true
    }

    fn interconnection_gradient(&self, neighbours: &NeighbourStates<'_>, gradient: &mut [f64]) -> bool {
        let mut at = 0;
        for (k, coupling) in self.couplings.iter().enumerate() {
            let state = neighbours.state(k);
            coupling.gradient(state, &mut gradient[at..at + state.len()]);
            at += state.len();
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn gradients_match_finite_differences() {
        let x = [0.7, -1.3];
        for coupling in [Coupling::Sine, Coupling::Product, Coupling::CosineOfExponential] {
            let mut g = [0.0; 2];
            coupling.gradient(&x, &mut g);
            for j in 0..2 {
                let h = 1e-6;
                let (mut a, mut b) = (x, x);
                a[j] += h;
                b[j] -= h;
                let difference = coupling.value(&a, None) - coupling.value(&b, None);
                assert_abs_diff_eq!(g[j], difference / (2.0 * h), epsilon = 1e-8);
            }
        }
        let p = Pendulum::paper(15.0, 0.5, PendulumUncertainty::None, vec![]);
        let mut g = [0.0; 2];
        assert!(p.nominal_gradient(&x, &mut g));
        assert_abs_diff_eq!(g[0], -(15.0 * 10.0 * 0.5 / 9.81) * 0.7f64.cos());
        assert_abs_diff_eq!(g[1], -2.0 / 9.81);
    }

    /// A view carrying the subsystems' broadcasts (sin x_j1) gives bit for bit the terms a pendulum computes
    /// without them, for every coupling and uncertainty.
    #[test]
    fn broadcast_terms_are_the_computed_ones_bit_for_bit() {
        let states = [0.7, -1.3, 2.9, 0.4, -3.1, 1.7, 1e-9, -0.2];
        let offsets = [0, 2, 4, 6, 8];
        let neighbours = [1u32, 2, 3];
        let couplings = vec![Coupling::Sine, Coupling::Product, Coupling::Sine];
        let uncertainties = [
            PendulumUncertainty::None,
            PendulumUncertainty::FirstTimesCosineOfSecondSquared,
            PendulumUncertainty::HalfProduct,
            PendulumUncertainty::Product,
            PendulumUncertainty::FirstTimesSecondSquared,
        ];
        for uncertainty in uncertainties {
            let pendulums: Vec<Pendulum> =
                (0..4).map(|_| Pendulum::paper(2.0, 0.75, uncertainty, couplings.clone())).collect();
            let broadcasts: Vec<f64> =
                (0..4).map(|j| (pendulums[j].broadcast().unwrap().value)(&states[2 * j..2 * j + 2])).collect();
            let x = &states[0..2];
            let plain = NeighbourStates::new(&states, &offsets, &neighbours);
            let shared = plain.with_broadcasts(&broadcasts, 0);
            let computed = PlantTerms {
                nominal: pendulums[0].nominal_dynamics(x),
                interconnection: pendulums[0].interconnection(&plain),
                uncertainty: pendulums[0].model_uncertainty(x, 0.3),
            };
            for terms in [pendulums[0].plant_terms(x, &shared, 0.3), pendulums[0].plant_terms(x, &plain, 0.3)] {
                assert_eq!(terms.nominal.to_bits(), computed.nominal.to_bits(), "{uncertainty:?}");
                assert_eq!(terms.interconnection.to_bits(), computed.interconnection.to_bits(), "{uncertainty:?}");
                assert_eq!(terms.uncertainty.to_bits(), computed.uncertainty.to_bits(), "{uncertainty:?}");
            }
            assert_eq!(shared.own_broadcast(), Some(0.7f64.sin()));
            assert_eq!(plain.own_broadcast(), None);
            assert_eq!((plain.broadcast(1), shared.broadcast(1)), (None, Some((-3.1f64).sin())));
        }
    }
}
