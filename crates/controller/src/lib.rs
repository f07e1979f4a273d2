//! The distributed adaptive controller of Section III (eq. 3–19).
//!
//! * [`BacksteppingDesign`] — the exact linear algebra of the recursive design for a chain of integrators of any
//!   order: `z = T x` (eq. 3, 8), `x = C z` with `C = T⁻¹` (the `c_i,j,k` of eq. 19), and the coefficients `b_i,n,k`
//!   of the linear part of ū_i,1 in `z` (eq. 19), plus the constants `c_i,m`, `b_i,m` of eq. 23–24.
//! * [`Basis`] — the approximator's basis π_i (Assumption 2); [`GaussianRbf`] is the default (docs/model.md §3).
//! * [`BoundingFunction`] — the bounding function Ω_i (Assumptions 3–4); [`StandardBound`] holds the built-ins.
//! * [`RobustLaw`] — the switching function of the robust term ū_i,3 and of λ̂_i's update, the open choice of
//!   eq. 13, 17; [`StandardRobustLaw`] holds `literal` (as printed), `sign` and `smooth:ε`.
//! * [`AdaptiveController`] — one subsystem's control law (eq. 13, 17) and update laws, with optional
//!   [`Projection`].
//! * [`ControllerSettings`] — the plain data a scenario gives for one controller, validated into an
//!   [`AdaptiveController`].

mod adaptive;
mod backstepping;
mod basis;
mod bounding;
mod robust;
mod settings;

pub use adaptive::{
    AdaptiveController, ControlOutput, OutsideProjection, Projection, ReceivedTerms, take_projection_acted,
};
pub use backstepping::BacksteppingDesign;
pub use basis::{Basis, CentreLayout, GaussianRbf};
pub use bounding::{BoundingFunction, StandardBound};
pub use robust::{RobustLaw, StandardRobustLaw};
pub use settings::{
    BasisChoice, BoundingChoice, ControllerCache, ControllerError, ControllerSettings, GaussianRbfSettings,
    RobustChoice,
};
