//! The dynamics of one subsystem (eq. 1–2).

use std::fmt::Debug;

/// The known and unknown dynamics of subsystem `i` (eq. 1–2).
///
/// The state `x` passed to every method is the subsystem's own state `x_i = (x_i1 … x_in_i)`; its length is
/// [`order`](Self::order). Implementations must not allocate: these methods run in the simulator's inner loop.
///
/// * [`nominal_dynamics`](Self::nominal_dynamics) — α_i(x_i), known to the controller;
/// * [`model_uncertainty`](Self::model_uncertainty) — η_i(x_i, t), used by the plant only;
/// * [`interconnection`](Self::interconnection) — β_i(x̄_i) = Σ_j χ_ij(x_j), known to the controller;
/// * [`plant_terms`](Self::plant_terms) — the three at once, for a subsystem that nothing attacked reaches;
/// * [`broadcast`](Self::broadcast) — optional: a term of the subsystem's own true state that its neighbours'
///   couplings read, taken once per evaluation for all of them.
///
/// The gradient methods feed the Lipschitz estimates of the resilience bounds (Assumption 1). They are optional:
/// the default returns `false` ("not provided") and callers fall back to another method.
pub trait SubsystemDynamics: Send + Sync + Debug {
    /// The order `n_i ≥ 1` of the subsystem.
    fn order(&self) -> usize;

    /// α_i(x_i): the nominal dynamics (eq. 1), known to the controller.
    fn nominal_dynamics(&self, x: &[f64]) -> f64;

    /// η_i(x_i, t): the model uncertainty (eq. 1), unknown to the controller.
    fn model_uncertainty(&self, x: &[f64], t: f64) -> f64;

    /// β_i(x̄_i) (eq. 2): the interconnection from the neighbours' states, in the order of the subsystem's
    /// neighbour list in the [`Network`](crate::Network).
    fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64;

    /// α_i(x_i), β_i(x̄_i) and η_i(x_i, t) in one call (eq. 1–2), for a subsystem whose controller receives the
    /// truth (neither its own channel nor a neighbour's is attacked): the simulator's right-hand side then makes one
    /// virtual call per subsystem instead of three. The default calls the three methods (compiled for each model,
    /// so they inline into it); an override, say to share a term between α_i and β_i, must return exactly what the
    /// three return, bit for bit.
    #[inline]
    fn plant_terms(&self, x: &[f64], neighbours: &NeighbourStates<'_>, t: f64) -> PlantTerms {
        PlantTerms {
            nominal: self.nominal_dynamics(x),
            interconnection: self.interconnection(neighbours),
            uncertainty: self.model_uncertainty(x, t),
        }
    }

    /// A term of the subsystem's own true state that its readers' couplings χ_ji(x_i) (eq. 2) and its own α_i may
    /// share (for the pendulum, sin x_i1), or `None` (the default) when there is none. When every subsystem of the
    /// network names the same [`Broadcast::term`], the simulator evaluates it once per right-hand side for every
    /// subsystem, before the subsystems' terms, and hands the values to [`plant_terms`](Self::plant_terms) and
    /// [`interconnection`](Self::interconnection) on the true states through [`NeighbourStates::broadcast`] and
    /// [`NeighbourStates::own_broadcast`]: a model may read its neighbours' values as its own term of their states.
    /// Everywhere else (received values, output samples, the bounds, a network whose subsystems name different
    /// terms) they are absent and a model computes the term itself. Reading it must give bit for bit what computing
    /// it gives.
    fn broadcast(&self) -> Option<Broadcast> {
        None
    }

    /// Writes ∂α_i/∂x_ik into `gradient` (length `n_i`) and returns `true`, or returns `false` when the model does
    /// not provide its gradient.
    fn nominal_gradient(&self, _x: &[f64], _gradient: &mut [f64]) -> bool {
        false
    }

    /// Writes ∂β_i/∂x_jk into `gradient`, laid out neighbour after neighbour (the neighbour's states in order), and
    /// returns `true`, or returns `false` when the model does not provide its gradient.
    fn interconnection_gradient(&self, _neighbours: &NeighbourStates<'_>, _gradient: &mut [f64]) -> bool {
        false
    }
}

/// A term of a subsystem's own state that its neighbours' couplings and its own α_i share
/// ([`SubsystemDynamics::broadcast`]).
#[derive(Clone, Copy, Debug)]
pub struct Broadcast {
    /// What the term is, in the subsystem's own states (`"sin x_1"`): subsystems that name the same term compute the
    /// same function of their state.
    pub term: &'static str,
    /// The term at the subsystem's state `x`.
    pub value: fn(&[f64]) -> f64,
}

/// What [`SubsystemDynamics::plant_terms`] returns: the three terms of x_i,n_i' besides the control (eq. 1–2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantTerms {
    /// α_i(x_i).
    pub nominal: f64,
    /// β_i(x̄_i).
    pub interconnection: f64,
    /// η_i(x_i, t).
    pub uncertainty: f64,
}

/// The states of a subsystem's neighbours, read from a flat network-wide plant-state vector without copying.
///
/// `state(k)` is the state of the `k`-th neighbour in the subsystem's neighbour list. The same view serves the
/// plant (true states) and the controller (the values received over the network, docs/model.md §4).
#[derive(Clone, Copy, Debug)]
pub struct NeighbourStates<'a> {
    states: &'a [f64],
    offsets: &'a [usize],
    neighbours: &'a [u32],
    /// Every subsystem's [`SubsystemDynamics::broadcast`] at `states` (all the same term), or empty.
    broadcasts: &'a [f64],
    /// The subsystem whose neighbours these are (for [`Self::own_broadcast`]).
    subsystem: usize,
}

impl<'a> NeighbourStates<'a> {
    /// A view of `neighbours` (subsystem indices) into `states`, a flat vector laid out by `offsets`
    /// (`offsets[j]..offsets[j + 1]` is subsystem `j`'s block), without broadcast terms.
    pub fn new(states: &'a [f64], offsets: &'a [usize], neighbours: &'a [u32]) -> Self {
        Self { states, offsets, neighbours, broadcasts: &[], subsystem: usize::MAX }
    }

    /// The same view with every subsystem's [`SubsystemDynamics::broadcast`] at `states`, all of one term (or empty
    /// for none), `subsystem` being the one whose neighbours these are.
    pub fn with_broadcasts(self, broadcasts: &'a [f64], subsystem: usize) -> Self {
        Self { broadcasts, subsystem, ..self }
    }

    /// The [`SubsystemDynamics::broadcast`] of the `k`-th neighbour, when the view carries it.
    #[inline]
    pub fn broadcast(&self, k: usize) -> Option<f64> {
        self.broadcasts.get(self.neighbours[k] as usize).copied()
    }

    /// The subsystem's own [`SubsystemDynamics::broadcast`], when the view carries it.
    #[inline]
    pub fn own_broadcast(&self) -> Option<f64> {
        self.broadcasts.get(self.subsystem).copied()
    }

    /// Number of neighbours.
    pub fn len(&self) -> usize {
        self.neighbours.len()
    }

    /// True when the subsystem has no neighbour.
    pub fn is_empty(&self) -> bool {
        self.neighbours.is_empty()
    }

    /// The state of the `k`-th neighbour.
    #[inline]
    pub fn state(&self, k: usize) -> &'a [f64] {
        let j = self.neighbours[k] as usize;
        &self.states[self.offsets[j]..self.offsets[j + 1]]
    }

    /// The network index of the `k`-th neighbour.
    pub fn subsystem(&self, k: usize) -> usize {
        self.neighbours[k] as usize
    }

    /// Total number of neighbour states (the dimension `n̄_i` of x̄_i).
    pub fn dimension(&self) -> usize {
        self.neighbours.iter().map(|&j| self.offsets[j as usize + 1] - self.offsets[j as usize]).sum()
    }
}
