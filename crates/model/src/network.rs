//! The interconnected network: subsystems, the neighbour graph and the state layout.

use std::sync::Arc;

use crate::subsystem::{NeighbourStates, SubsystemDynamics};

/// Why a network could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// The network has no subsystem.
    #[error("the network has no subsystem")]
    Empty,
    /// A subsystem has order zero.
    #[error("subsystem {index} (`{name}`) has order 0; the order must be at least 1")]
    ZeroOrder {
        /// Index of the subsystem.
        index: usize,
        /// Name of the subsystem.
        name: String,
    },
    /// A neighbour index is out of range.
    #[error("subsystem {index} (`{name}`) lists neighbour {neighbour}, but the network has {count} subsystems")]
    UnknownNeighbour {
        /// Index of the subsystem.
        index: usize,
        /// Name of the subsystem.
        name: String,
        /// The offending neighbour index.
        neighbour: usize,
        /// Number of subsystems.
        count: usize,
    },
    /// A subsystem lists itself as a neighbour (eq. 2 sums over the other subsystems).
    #[error(
        "subsystem {index} (`{name}`) lists itself as a neighbour; self-interconnections belong in its nominal dynamics"
    )]
    SelfLoop {
        /// Index of the subsystem.
        index: usize,
        /// Name of the subsystem.
        name: String,
    },
    /// A subsystem lists the same neighbour twice.
    #[error("subsystem {index} (`{name}`) lists neighbour {neighbour} twice")]
    DuplicateNeighbour {
        /// Index of the subsystem.
        index: usize,
        /// Name of the subsystem.
        name: String,
        /// The repeated neighbour.
        neighbour: usize,
    },
    /// Two subsystems have the same name.
    #[error("two subsystems are named `{name}`")]
    DuplicateName {
        /// The repeated name.
        name: String,
    },
}

/// `M` interconnected subsystems (eq. 1–2) and the neighbour graph `N_i`.
///
/// Subsystem `i` broadcasts its state on channel `i`; its own controller and the controller of every subsystem
/// that lists `i` as a neighbour read that channel. The graph is stored as compressed sparse rows in both
/// directions (neighbours of `i`, readers of `j`), so the cost of everything that walks it is linear in the number
/// of subsystems plus edges.
///
/// The network-wide plant state is one flat vector: subsystem `i`'s state occupies
/// `state_offsets()[i]..state_offsets()[i + 1]`.
#[derive(Debug, Clone)]
pub struct Network {
    names: String,
    name_offsets: Vec<u32>,
    subsystems: Vec<Arc<dyn SubsystemDynamics>>,
    state_offsets: Vec<usize>,
    neighbour_offsets: Vec<usize>,
    neighbours: Vec<u32>,
    reader_offsets: Vec<usize>,
    readers: Vec<u32>,
}

/// Collects subsystems and their neighbour lists, then validates them into a [`Network`].
#[derive(Debug, Default)]
pub struct NetworkBuilder {
    names: Vec<String>,
    subsystems: Vec<Arc<dyn SubsystemDynamics>>,
    neighbour_lists: Vec<Vec<usize>>,
}

impl NetworkBuilder {
    /// An empty builder.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a subsystem named `name` whose interconnection β_i reads `neighbours` (subsystem indices, in the order
    /// the dynamics' [`NeighbourStates`] expects). Returns the new subsystem's index.
    pub fn add_subsystem(
        &mut self,
        name: impl Into<String>,
        dynamics: Arc<dyn SubsystemDynamics>,
        neighbours: Vec<usize>,
    ) -> usize {
        self.names.push(name.into());
        self.subsystems.push(dynamics);
        self.neighbour_lists.push(neighbours);
        self.names.len() - 1
    }

    /// Validates the graph (indices in range, no self-loop, no duplicate, orders ≥ 1, unique names).
    pub fn build(self) -> Result<Network, NetworkError> {
        let count = self.subsystems.len();
        if count == 0 {
            return Err(NetworkError::Empty);
        }
        let mut seen_names = std::collections::HashSet::with_capacity(count);
        for name in &self.names {
            if !seen_names.insert(name.as_str()) {
                return Err(NetworkError::DuplicateName { name: name.clone() });
            }
        }
        let mut state_offsets = Vec::with_capacity(count + 1);
        state_offsets.push(0);
        for (index, dynamics) in self.subsystems.iter().enumerate() {
            let order = dynamics.order();
            if order == 0 {
                return Err(NetworkError::ZeroOrder { index, name: self.names[index].clone() });
            }
            state_offsets.push(state_offsets[index] + order);
        }
        let mut neighbour_offsets = Vec::with_capacity(count + 1);
        neighbour_offsets.push(0);
        let mut neighbours = Vec::new();
        let mut reader_counts = vec![0usize; count];
        for (index, list) in self.neighbour_lists.iter().enumerate() {
            let name = || self.names[index].clone();
            for (position, &neighbour) in list.iter().enumerate() {
                if neighbour >= count {
                    return Err(NetworkError::UnknownNeighbour { index, name: name(), neighbour, count });
                }
                if neighbour == index {
                    return Err(NetworkError::SelfLoop { index, name: name() });
                }
                if list[..position].contains(&neighbour) {
                    return Err(NetworkError::DuplicateNeighbour { index, name: name(), neighbour });
                }
                neighbours.push(neighbour as u32);
                reader_counts[neighbour] += 1;
            }
            neighbour_offsets.push(neighbours.len());
        }
        // Transpose: the readers of channel j (besides j's own controller).
        let mut reader_offsets = Vec::with_capacity(count + 1);
        reader_offsets.push(0);
        for j in 0..count {
            reader_offsets.push(reader_offsets[j] + reader_counts[j]);
        }
        let mut fill = reader_offsets[..count].to_vec();
        let mut readers = vec![0u32; neighbours.len()];
        for i in 0..count {
            for &j in &neighbours[neighbour_offsets[i]..neighbour_offsets[i + 1]] {
                readers[fill[j as usize]] = i as u32;
                fill[j as usize] += 1;
            }
        }
        let mut subsystems = self.subsystems;
        subsystems.shrink_to_fit();
        neighbours.shrink_to_fit();
        // All names in one buffer: a network of 10⁵ subsystems holds no 10⁵ small strings.
        let mut name_offsets = Vec::with_capacity(count + 1);
        name_offsets.push(0u32);
        let mut names = String::with_capacity(self.names.iter().map(String::len).sum());
        for name in &self.names {
            names.push_str(name);
            name_offsets.push(names.len() as u32);
        }
        Ok(Network {
            names,
            name_offsets,
            subsystems,
            state_offsets,
            neighbour_offsets,
            neighbours,
            reader_offsets,
            readers,
        })
    }
}

impl Network {
    /// Number of subsystems `M`.
    pub fn len(&self) -> usize {
        self.subsystems.len()
    }

    /// Always false: a network has at least one subsystem.
    pub fn is_empty(&self) -> bool {
        self.subsystems.is_empty()
    }

    /// The name of subsystem `i`.
    pub fn name(&self, i: usize) -> &str {
        &self.names[self.name_offsets[i] as usize..self.name_offsets[i + 1] as usize]
    }

    /// All subsystem names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        (0..self.len()).map(|i| self.name(i))
    }

    /// The index of the subsystem named `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        (0..self.len()).find(|&i| self.name(i) == name)
    }

    /// The dynamics of subsystem `i`.
    pub fn subsystem(&self, i: usize) -> &dyn SubsystemDynamics {
        self.subsystems[i].as_ref()
    }

    /// The shared handle to the dynamics of subsystem `i`.
    pub fn subsystem_handle(&self, i: usize) -> &Arc<dyn SubsystemDynamics> {
        &self.subsystems[i]
    }

    /// The order `n_i` of subsystem `i`.
    pub fn order(&self, i: usize) -> usize {
        self.state_offsets[i + 1] - self.state_offsets[i]
    }

    /// The largest order `n_m = max n_i` (Theorem 1).
    pub fn max_order(&self) -> usize {
        (0..self.len()).map(|i| self.order(i)).max().unwrap_or(0)
    }

    /// Offsets of the subsystems' blocks in the flat plant-state vector (length `M + 1`).
    pub fn state_offsets(&self) -> &[usize] {
        &self.state_offsets
    }

    /// Total plant dimension `Σ n_i`.
    pub fn state_dimension(&self) -> usize {
        self.state_offsets[self.len()]
    }

    /// The neighbours `N_i` of subsystem `i`, in the order its interconnection reads them.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.neighbours[self.neighbour_offsets[i]..self.neighbour_offsets[i + 1]]
    }

    /// The subsystems whose controllers read channel `j` through their interconnection (not counting `j` itself).
    pub fn readers(&self, j: usize) -> &[u32] {
        &self.readers[self.reader_offsets[j]..self.reader_offsets[j + 1]]
    }

    /// Number of directed edges `Σ |N_i|`.
    pub fn edge_count(&self) -> usize {
        self.neighbours.len()
    }

    /// The block of subsystem `i` in a flat plant-state vector.
    #[inline]
    pub fn block<'a>(&self, states: &'a [f64], i: usize) -> &'a [f64] {
        &states[self.state_offsets[i]..self.state_offsets[i + 1]]
    }

    /// The view of subsystem `i`'s neighbours in a flat plant-state vector.
    #[inline]
    pub fn neighbour_states<'a>(&'a self, states: &'a [f64], i: usize) -> NeighbourStates<'a> {
        NeighbourStates::new(states, &self.state_offsets, self.neighbours(i))
    }

    /// The 1-based label of state `k` (0-based) of subsystem `i`, as in the trajectory files: `x{i+1}_{k+1}`.
    pub fn state_label(&self, i: usize, k: usize) -> String {
        state_label(i, k)
    }

    /// The subsystem and 0-based component of a flat plant-state index.
    pub fn locate(&self, index: usize) -> (usize, usize) {
        let i = self.state_offsets.partition_point(|&o| o <= index) - 1;
        (i, index - self.state_offsets[i])
    }
}

/// The 1-based label of state `k` (0-based) of subsystem `i` (0-based): `x{i+1}_{k+1}`, as trajectories name it.
pub fn state_label(i: usize, k: usize) -> String {
    format!("x{}_{}", i + 1, k + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Chain(usize);
    impl SubsystemDynamics for Chain {
        fn order(&self) -> usize {
            self.0
        }
        fn nominal_dynamics(&self, _x: &[f64]) -> f64 {
            0.0
        }
        fn model_uncertainty(&self, _x: &[f64], _t: f64) -> f64 {
            0.0
        }
        fn interconnection(&self, neighbours: &NeighbourStates<'_>) -> f64 {
            (0..neighbours.len()).map(|k| neighbours.state(k)[0]).sum()
        }
    }

    fn chain(order: usize) -> Arc<dyn SubsystemDynamics> {
        Arc::new(Chain(order))
    }

    #[test]
    fn layout_and_transpose() {
        let mut builder = NetworkBuilder::new();
        builder.add_subsystem("a", chain(2), vec![1]);
        builder.add_subsystem("b", chain(3), vec![0, 2]);
        builder.add_subsystem("c", chain(1), vec![1]);
        let network = builder.build().unwrap();
        assert_eq!(network.state_offsets(), &[0, 2, 5, 6]);
        assert_eq!(network.max_order(), 3);
        assert_eq!(network.readers(0), &[1]);
        assert_eq!(network.readers(1), &[0, 2]);
        assert_eq!(network.readers(2), &[1]);
        assert_eq!(network.locate(4), (1, 2));
        assert_eq!(network.locate(5), (2, 0));
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let view = network.neighbour_states(&x, 1);
        assert_eq!(view.state(0), &[1.0, 2.0]);
        assert_eq!(view.state(1), &[6.0]);
        assert_eq!(view.dimension(), 3);
        assert_eq!(network.subsystem(1).interconnection(&view), 7.0);
    }

    #[test]
    fn rejects_bad_graphs() {
        let mut builder = NetworkBuilder::new();
        builder.add_subsystem("a", chain(2), vec![0]);
        assert!(matches!(builder.build(), Err(NetworkError::SelfLoop { index: 0, .. })));
        let mut builder = NetworkBuilder::new();
        builder.add_subsystem("a", chain(2), vec![3]);
        assert!(matches!(builder.build(), Err(NetworkError::UnknownNeighbour { neighbour: 3, .. })));
        let mut builder = NetworkBuilder::new();
        builder.add_subsystem("a", chain(0), vec![]);
        assert!(matches!(builder.build(), Err(NetworkError::ZeroOrder { .. })));
        let mut builder = NetworkBuilder::new();
        builder.add_subsystem("a", chain(1), vec![1, 1]);
        builder.add_subsystem("b", chain(1), vec![]);
        assert!(matches!(builder.build(), Err(NetworkError::DuplicateNeighbour { .. })));
        let mut builder = NetworkBuilder::new();
        builder.add_subsystem("a", chain(1), vec![]);
        builder.add_subsystem("a", chain(1), vec![]);
        assert!(matches!(builder.build(), Err(NetworkError::DuplicateName { .. })));
        assert!(matches!(NetworkBuilder::new().build(), Err(NetworkError::Empty)));
    }
}
