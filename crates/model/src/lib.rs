//! The plant of the paper (Section II.A): `M` interconnected strict-feedback subsystems of any order `n_i`,
//!
//! ```text
//! x_ij' = x_i,j+1                                     (j < n_i)
//! x_in' = α_i(x_i) + u_i + η_i(x_i, t) + β_i(x̄_i)     (eq. 1)
//! β_i(x̄_i) = Σ_{j ∈ N_i} χ_ij(x_j)                    (eq. 2)
//! ```
//!
//! * [`SubsystemDynamics`] is what a user implements for a subsystem: its nominal dynamics α_i and its
//!   interconnection β_i (both known to the controller) and its model uncertainty η_i (known to the plant only).
//! * [`Network`] holds the subsystems, the neighbour graph `N_i` in compressed sparse rows, and the layout of the
//!   network's flat plant-state vector.
//! * [`NeighbourStates`] is the allocation-free view through which β_i reads its neighbours' states.

mod network;
mod subsystem;

pub use network::{Network, NetworkBuilder, NetworkError, state_label};
pub use subsystem::{Broadcast, NeighbourStates, PlantTerms, SubsystemDynamics};
