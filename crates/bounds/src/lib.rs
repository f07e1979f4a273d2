//! The resilience bounds of the paper (Section IV): how long an anomaly may last (Theorem 1, eq. 20–24) and how
//! long the system must rest between anomalies (Theorem 2, eq. 91–92), with every intermediate constant.
//!
//! * [`BoundInputs`] — the plain inputs (γ, c_m, b_m, L_α, L_β, L_π, L_Ω, θ̄, λ̄, ϑ_i, z_i(0), t_d,h; M and n_m
//!   from z_i(0)); [`BoundInputs::duration_bound`] gives [`DurationBound`] (w1, w2, w3, t_d*),
//!   [`BoundInputs::resting_bound`] gives [`RestingBound`] (s_i, ρ1, ρ2, κ, t_r* per window).
//! * [`Bound`] / [`Magnitude`] — a bound is a positive number held in log10 (Theorem 2 overflows f64 for the
//!   paper's case: `≈ 10^411 s`), or a reason why there is none.
//! * [`lipschitz`] — Lipschitz constants in the paper's sense estimated over a [`StateBox`] from gradients:
//!   sampled suprema, hence lower estimates of the true constants.
//! * [`analyse`] — everything for a [`Scenario`](resilient_simulation::Scenario): its constants, the default box
//!   from a baseline run, the four Lipschitz constants (or the user's), both theorems per window, and the checks
//!   of their assumptions (γ > 1, ‖θ̂‖ < θ̄, the run staying in the box, replay-only windows) in a
//!   [`BoundsReport`] with a JSON form.
//! * [`Variant`] — the bounds three ways (docs/bounds.md): `paper` as printed, `topology` (D_β from the neighbour
//!   graph, [`Interconnection`], in place of `M L_β`; max_i γ_i where γ makes a term grow; ρ1 mended) and
//!   `attacked` (D_β over each window's attacked channels); a [`Coupling`] holds a variant's constants,
//!   [`BoundsReport::variants`] the results and [`BoundsReport::variants_table`] them side by side.
//!
//! ```
//! use resilient_bounds::{BoundInputs, LipschitzConstants};
//!
//! let inputs = BoundInputs {
//!     gain: 2.0,
//!     c_max: 3.0,
//!     b_max: 4.0,
//!     lipschitz: LipschitzConstants { alpha: 1.0, beta: 1.0, pi: 1.0, omega: 1.0 },
//!     theta_bar: 1.0,
//!     lambda_bar: 1.0,
//!     vartheta: vec![1.0, 1.0],
//!     initial_errors: vec![vec![3.0, 8.0], vec![3.0, 8.0]],
//!     durations: vec![0.5],
//! };
//! let theorem1 = inputs.duration_bound().unwrap();
//! let theorem2 = inputs.resting_bound().unwrap();
//! assert!(theorem1.t_d_bound.value().unwrap() < 0.01);
//! assert!(theorem2.required[0].log10().unwrap() > 10.0);
//! ```

mod analysis;
mod checks;
mod error;
mod estimates;
pub mod lipschitz;
mod magnitude;
mod progress;
mod report;
mod run_check;
mod text;
mod theorem_bound;
mod theorems;
mod variants;

pub use analysis::{
    AnalysisOptions, BoxChoice, LipschitzOverrides, ParameterBounds, analyse, analyse_all, analyse_reporting,
};
pub use error::BoundsError;
pub use lipschitz::{SamplingSettings, StateBox};
pub use magnitude::{Bound, Magnitude};
pub use progress::{AnalysisProgress, AnalysisStage, Silent};
pub use report::{
    AssumptionCheck, BoundsReport, BoxExit, BoxReport, BoxSource, CheckStatus, LipschitzEstimate, LipschitzMethod,
    LipschitzReport, RunCheck, SubsystemLipschitz, WindowReport,
};
pub use theorem_bound::{Theorem, TheoremBound};
pub use theorems::{BoundInputs, Coupling, DurationBound, LipschitzConstants, RestingBound};
pub use variants::{
    Interconnection, Variant, VariantBounds, VariantWindow, VariantWindowInput, coupling, variant_bounds,
};
