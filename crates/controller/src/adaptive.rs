//! One subsystem's control law (eq. 13, 17) and parameter update laws.

use std::cell::Cell;
use std::sync::Arc;

use crate::backstepping::BacksteppingDesign;
use crate::basis::{Basis, GaussianRbf};
use crate::bounding::{BoundingFunction, StandardBound};
use crate::robust::RobustLaw;
use crate::settings::RobustChoice;

/// Optional projection of the estimates (Section III after eq. 13): keeps ‖θ̂_i‖ ≤ θ̄ and |λ̂_i| ≤ λ̄.
///
/// When an estimate sits on (or outside) its bound and the update law points outward, the outward component of
/// the update is removed: for θ̂ the Γ-weighted tangent projection `v − Γθ̂ (θ̂ᵀv)/(θ̂ᵀΓθ̂)`, for λ̂ the update
/// is set to zero. Off by default, as in the paper's simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// θ̄: bound on ‖θ̂_i‖.
    pub weight_bound: f64,
    /// λ̄: bound on |λ̂_i|.
    pub bounding_parameter_bound: f64,
}

/// An estimate that starts outside the [`Projection`]'s bound on it, which the projection never brings inside (it
/// only removes the outward part of an update on the bound's surface).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutsideProjection {
    /// ‖θ̂_i(0)‖ > θ̄.
    Weights {
        /// ‖θ̂_i(0)‖.
        norm: f64,
        /// θ̄.
        bound: f64,
    },
    /// |λ̂_i(0)| > λ̄.
    BoundingParameter {
        /// |λ̂_i(0)|.
        magnitude: f64,
        /// λ̄.
        bound: f64,
    },
}

impl std::fmt::Display for OutsideProjection {
    /// `‖θ̂_i(0)‖ = 3.1623 > θ̄ = 1`, `|λ̂_i(0)| = 3.0000 > λ̄ = 2`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Weights { norm, bound } => write!(f, "‖θ̂_i(0)‖ = {norm:.4} > θ̄ = {bound}"),
            Self::BoundingParameter { magnitude, bound } => write!(f, "|λ̂_i(0)| = {magnitude:.4} > λ̄ = {bound}"),
        }
    }
}

impl OutsideProjection {
    /// `‖θ̂_i(0)‖ = 3.1623 > θ̄ = 1 starts outside the projection's bound`, or both with `start … bounds`; empty for
    /// none.
    pub fn describe_all(outside: &[Self]) -> String {
        let listed: Vec<String> = outside.iter().map(ToString::to_string).collect();
        match listed.len() {
            0 => String::new(),
            1 => format!("{} starts outside the projection's bound", listed[0]),
            _ => format!("{} start outside the projection's bounds", listed.join(" and ")),
        }
    }
}

thread_local! {
    /// Set by [`AdaptiveController::update_laws`] when a projection changes an update law on this thread.
    static PROJECTION_ACTED: Cell<bool> = const { Cell::new(false) };
}

/// Whether a [`Projection`] changed an update law (removed the outward component of θ̂_i' or zeroed λ̂_i') on the
/// calling thread since the last call; clears the flag. A run evaluated on one thread, with the flag cleared before
/// it and still clear after it, computed exactly what the same run without projection computes: the projection was
/// the identity at every evaluation.
pub fn take_projection_acted() -> bool {
    PROJECTION_ACTED.with(|acted| acted.replace(false))
}

/// What [`AdaptiveController::control`] computes besides the control input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// u_i (eq. 13, 17).
    pub control: f64,
    /// z_i,n_i computed from the received state.
    pub last_error: f64,
    /// Ω_i at the received state.
    pub bounding_value: f64,
    /// The robust law's switching function s(z_in, Ω_i) (1 for the literal law).
    pub switching: f64,
}

/// What the control law (eq. 13) takes from the received state alone, besides π_i
/// ([`AdaptiveController::received_terms`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReceivedTerms {
    /// `−γ z_n − z_n−1 + Σ_k (∂α_n−1/∂x_k) x_k+1`: ū_i,1 without α_i and β_i.
    pub linear: f64,
    /// z_i,n_i.
    pub last_error: f64,
    /// Ω_i.
    pub bounding_value: f64,
}

/// The adaptive backstepping controller of one subsystem (eq. 13, 17), validated from
/// [`ControllerSettings`](crate::ControllerSettings).
#[derive(Debug, Clone)]
pub struct AdaptiveController {
    pub(crate) design: Arc<BacksteppingDesign>,
    pub(crate) basis: Arc<dyn Basis>,
    /// The same basis as its concrete type when it is the built-in Gaussian one, called without a virtual call
    /// (and inlined) in [`control`](Self::control).
    pub(crate) gaussian: Option<Arc<GaussianRbf>>,
    pub(crate) bounding: Arc<dyn BoundingFunction>,
    /// The same bounding function when it is a built-in one, likewise.
    pub(crate) standard_bound: Option<StandardBound>,
    pub(crate) initial_weights: Arc<[f64]>,
    pub(crate) initial_bounding_parameter: f64,
    pub(crate) weight_adaptation_gain: Arc<[f64]>,
    pub(crate) bounding_adaptation_gain: f64,
    pub(crate) projection: Option<Projection>,
    pub(crate) robust: RobustChoice,
}

impl AdaptiveController {
    /// The backstepping constants.
    pub fn design(&self) -> &BacksteppingDesign {
        &self.design
    }

    /// The basis π_i.
    pub fn basis(&self) -> &Arc<dyn Basis> {
        &self.basis
    }

    /// The bounding function Ω_i.
    pub fn bounding_function(&self) -> &Arc<dyn BoundingFunction> {
        &self.bounding
    }

    /// Number of weights `p_i`.
    pub fn weight_count(&self) -> usize {
        self.initial_weights.len()
    }

    /// θ̂_i(0).
    pub fn initial_weights(&self) -> &[f64] {
        &self.initial_weights
    }

    /// λ̂_i(0).
    pub fn initial_bounding_parameter(&self) -> f64 {
        self.initial_bounding_parameter
    }

    /// The diagonal of Γ_i.
    pub fn weight_adaptation_gain(&self) -> &[f64] {
        &self.weight_adaptation_gain
    }

    /// ζ_i.
    pub fn bounding_adaptation_gain(&self) -> f64 {
        self.bounding_adaptation_gain
    }

    /// The projection, if enabled.
    pub fn projection(&self) -> Option<Projection> {
        self.projection
    }

    /// The initial estimates that start outside the projection's bounds (none without projection).
    pub fn estimates_outside_projection(&self) -> Vec<OutsideProjection> {
        let Some(projection) = self.projection else {
            return Vec::new();
        };
        let norm = self.initial_weights.iter().map(|w| w * w).sum::<f64>().sqrt();
        let magnitude = self.initial_bounding_parameter.abs();
        let mut outside = Vec::new();
        if norm > projection.weight_bound {
            outside.push(OutsideProjection::Weights { norm, bound: projection.weight_bound });
        }
        if magnitude > projection.bounding_parameter_bound {
            outside
                .push(OutsideProjection::BoundingParameter { magnitude, bound: projection.bounding_parameter_bound });
        }
        outside
    }

    /// The robust law.
    pub fn robust_law(&self) -> &dyn RobustLaw {
        match &self.robust {
            RobustChoice::Standard(law) => law,
            RobustChoice::Custom(law) => law.as_ref(),
        }
    }

    /// s(z_in, Ω_i) of the robust law.
    #[inline]
    fn switching(&self, last_error: f64, bounding_value: f64) -> f64 {
        match &self.robust {
            RobustChoice::Standard(law) => law.switching(last_error, bounding_value),
            RobustChoice::Custom(law) => law.switching(last_error, bounding_value),
        }
    }

    /// The control input of eq. 13/17, `u = ū_1 + ū_2 + ū_3` with
    /// `ū_1 = −γ z_n − z_n−1 − α(x) − β(x̄) + Σ_k (∂α_n−1/∂x_k) x_k+1`, `ū_2 = −θ̂ᵀπ(x)`, `ū_3 = −λ̂ Ω(x) s` with
    /// s the robust law's switching function (s = 1 as printed; [`RobustLaw`]),
    /// all evaluated at the state the controller received (`received`, with `nominal` = α(received) and
    /// `interconnection` = β of the received neighbour states). `basis_values` (length `p_i`) receives π(received)
    /// for [`update_laws`](Self::update_laws). The same as [`received_terms`](Self::received_terms) followed by
    /// [`control_from_terms`](Self::control_from_terms).
    #[inline(always)]
    pub fn control(
        &self,
        received: &[f64],
        nominal: f64,
        interconnection: f64,
        weights: &[f64],
        bounding_parameter: f64,
        basis_values: &mut [f64],
    ) -> ControlOutput {
        let terms = self.received_terms(received, basis_values);
        self.control_from_terms(&terms, nominal, interconnection, weights, bounding_parameter, basis_values)
    }

    /// The part of the control law (eq. 13) that depends on the received state alone: the linear part of ū_1,
    /// z_n, Ω(received), and π(received) into `basis_values` (length `p_i`). A caller evaluating many subsystems
    /// can take these for several before [`control_from_terms`](Self::control_from_terms), so that the basis of
    /// one and the weighted sum of another overlap.
    #[inline(always)]
    pub fn received_terms(&self, received: &[f64], basis_values: &mut [f64]) -> ReceivedTerms {
        let (linear, last_error) = self.design.linear_control(received);
        match &self.gaussian {
            Some(gaussian) => gaussian.evaluate(received, basis_values),
            None => self.basis.evaluate(received, basis_values),
        }
        let bounding_value = match self.standard_bound {
            Some(bound) => bound.evaluate(received),
            None => self.bounding.evaluate(received),
        };
        ReceivedTerms { linear, last_error, bounding_value }
    }

    /// The control input of eq. 13/17 (see [`control`](Self::control)) from the terms of the received state and
    /// `basis_values` = π(received), with the estimates `weights`, `bounding_parameter`.
    #[inline(always)]
    pub fn control_from_terms(
        &self,
        terms: &ReceivedTerms,
        nominal: f64,
        interconnection: f64,
        weights: &[f64],
        bounding_parameter: f64,
        basis_values: &[f64],
    ) -> ControlOutput {
        let ReceivedTerms { linear, last_error, bounding_value } = *terms;
        let approximation = weighted_sum(weights, basis_values);
        let switching = self.switching(last_error, bounding_value);
        let control =
            linear - nominal - interconnection - approximation - bounding_parameter * bounding_value * switching;
        ControlOutput { control, last_error, bounding_value, switching }
    }

    /// The update laws of eq. 17: writes θ̂_i' = Γ_i z_n π_i into `weight_rate` and returns λ̂_i' = ζ_i z_n Ω_i s,
    /// projected when [`Projection`] is on (using the current estimates `weights`, `bounding_parameter`).
    #[inline(always)]
    pub fn update_laws(
        &self,
        output: &ControlOutput,
        basis_values: &[f64],
        weights: &[f64],
        bounding_parameter: f64,
        weight_rate: &mut [f64],
    ) -> f64 {
        let z = output.last_error;
        // Indexed over one length: no minimum of three lengths to take, and a loop short enough to run unvectorised.
        let p = weight_rate.len();
        let (gains, values) = (&self.weight_adaptation_gain[..p], &basis_values[..p]);
        for k in 0..p {
            weight_rate[k] = gains[k] * z * values[k];
        }
        let mut bounding_rate = self.bounding_adaptation_gain * z * output.bounding_value * output.switching;
        if let Some(projection) = self.projection {
            if on_or_outside(weights, projection.weight_bound) {
                let outward: f64 = weights.iter().zip(weight_rate.iter()).map(|(w, r)| w * r).sum();
                if outward > 0.0 {
                    let weighted: f64 =
                        weights.iter().zip(self.weight_adaptation_gain.iter()).map(|(w, g)| w * g * w).sum();
                    if weighted > 0.0 {
                        PROJECTION_ACTED.with(|acted| acted.set(true));
                        for ((rate, gain), w) in
                            weight_rate.iter_mut().zip(self.weight_adaptation_gain.iter()).zip(weights)
                        {
                            *rate -= gain * w * outward / weighted;
                        }
                    }
                }
            }
            if bounding_parameter.abs() >= projection.bounding_parameter_bound
                && bounding_parameter * bounding_rate > 0.0
            {
                PROJECTION_ACTED.with(|acted| acted.set(true));
                bounding_rate = 0.0;
            }
        }
        bounding_rate
    }
}

/// θ̂ᵀπ = Σ_k θ̂_k π_k, summed in the order k = 0, 1, …, p − 1 from the neutral element of `f64`'s
/// [`Sum`](std::iter::Sum), exactly as `weights.iter().zip(basis_values).map(|(w, p)| w * p).sum()`; the products
/// are taken two at a time (one vector instruction), the additions one after the other. `basis_values` holds at
/// least `weights.len()` values.
#[inline(always)]
fn weighted_sum(weights: &[f64], basis_values: &[f64]) -> f64 {
    let basis_values = &basis_values[..weights.len()];
    let mut sum = std::iter::empty::<f64>().sum::<f64>();
    let pairs = weights.chunks_exact(2);
    let rest = pairs.remainder();
    for (w, b) in pairs.zip(basis_values.chunks_exact(2)) {
        let (first, second) = (w[0] * b[0], w[1] * b[1]);
        sum += first;
        sum += second;
    }
    if let [w] = rest {
        sum += w * basis_values[basis_values.len() - 1];
    }
    sum
}

/// Whether ‖θ̂‖² ≥ θ̄², decided exactly as the sum `Σ_k θ̂_k²` taken in order decides it. A four-lane sum (no
/// chain of dependent additions) answers wherever it lies farther from θ̄² than the two sums can differ: both sum the
/// same rounded squares, so each lies within (p − 1)u of their exact sum S in relative terms (u = 2⁻⁵³), and they
/// differ by less than 4pu·S; the margin below is twice that. Inside the margin, or on NaN, the ordered sum decides.
#[inline]
fn on_or_outside(weights: &[f64], bound: f64) -> bool {
    let limit = bound * bound;
    let mut lanes = [0.0f64; 4];
    let chunks = weights.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (lane, w) in lanes.iter_mut().zip(chunk) {
            *lane += w * w;
        }
    }
    let mut fast = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
    for w in rest {
        fast += w * w;
    }
    let margin = 4.0 * weights.len() as f64 * f64::EPSILON * fast;
    if fast > limit + margin {
        return true;
    }
    if fast < limit - margin {
        return false;
    }
    weights.iter().map(|w| w * w).sum::<f64>() >= limit
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BasisChoice, BoundingChoice, ControllerSettings, GaussianRbfSettings, StandardBound};
    use approx::assert_abs_diff_eq;

    fn controller(projection: Option<Projection>) -> AdaptiveController {
        controller_with(projection, crate::StandardRobustLaw::Literal)
    }

    fn controller_with(projection: Option<Projection>, robust: crate::StandardRobustLaw) -> AdaptiveController {
        ControllerSettings {
            robust: crate::RobustChoice::Standard(robust),
            gain: 2.0,
            basis: BasisChoice::Gaussian(GaussianRbfSettings { count: 3, ..Default::default() }),
            bounding: BoundingChoice::Standard(StandardBound::EuclideanNorm),
            projection,
            ..ControllerSettings::paper(2.0)
        }
        .build(2)
        .unwrap()
    }

    #[test]
    fn control_law_is_eq_13() {
        let c = controller(None);
        let x = [0.3, -0.2];
        let weights = [0.5, -1.0, 2.0];
        let mut pi = [0.0; 3];
        let out = c.control(&x, 0.7, -0.4, &weights, 1.5, &mut pi);
        // z1 = 0.3, z2 = −0.2 + 2·0.3 = 0.4; ū_1 = −2·0.4 − 0.3 − 0.7 + 0.4 + (−2)(−0.2)
        let u1 = -2.0 * 0.4 - 0.3 - 0.7 + 0.4 + 0.4;
        let approx: f64 = weights.iter().zip(&pi).map(|(w, p)| w * p).sum();
        let omega = (0.09f64 + 0.04).sqrt();
        assert_abs_diff_eq!(out.last_error, 0.4, epsilon = 1e-15);
        assert_abs_diff_eq!(out.control, u1 - approx - 1.5 * omega, epsilon = 1e-14);
        let mut rate = [0.0; 3];
        let lambda_rate = c.update_laws(&out, &pi, &weights, 1.5, &mut rate);
        assert_abs_diff_eq!(lambda_rate, 0.4 * omega, epsilon = 1e-15);
        for k in 0..3 {
            assert_abs_diff_eq!(rate[k], 0.4 * pi[k], epsilon = 1e-15);
        }
    }

    /// The same point as [`control_law_is_eq_13`] with x = (0.3, −0.7): z1 = 0.3, z2 = −0.7 + 0.6 = −0.1 < 0,
    /// where the literal law and the sign law part: ū_3 = −λ̂ Ω s and λ̂' = ζ z2 Ω s with s = 1 (literal),
    /// s = sgn(−0.1) = −1 (sign, so λ̂' = ζ |z2| Ω > 0), s = tanh(−0.1 Ω / 0.05) (smooth:0.05).
    #[test]
    fn robust_laws_by_hand_where_the_last_error_is_negative() {
        use crate::StandardRobustLaw::{Literal, Sign, Smooth};
        let x = [0.3, -0.7];
        let weights = [0.5, -1.0, 2.0];
        let omega = (0.09f64 + 0.49).sqrt();
        let z2 = -0.1;
        let u1 = -2.0 * z2 - 0.3 - 0.7 + 0.4 + (-2.0) * (-0.7);
        for (law, s) in [(Literal, 1.0), (Sign, -1.0), (Smooth { epsilon: 0.05 }, (z2 * omega / 0.05f64).tanh())] {
            let c = controller_with(None, law);
            let mut pi = [0.0; 3];
            let out = c.control(&x, 0.7, -0.4, &weights, 1.5, &mut pi);
            let approx: f64 = weights.iter().zip(&pi).map(|(w, p)| w * p).sum();
            assert_abs_diff_eq!(out.last_error, z2, epsilon = 1e-15);
            assert_abs_diff_eq!(out.switching, s, epsilon = 1e-15);
            assert_abs_diff_eq!(out.control, u1 - approx - 1.5 * omega * s, epsilon = 1e-14);
            let mut rate = [0.0; 3];
            let lambda_rate = c.update_laws(&out, &pi, &weights, 1.5, &mut rate);
            assert_abs_diff_eq!(lambda_rate, z2 * omega * s, epsilon = 1e-15);
        }
        // The sign law's λ̂' is ζ |z_n| Ω: it never decreases λ̂.
        let c = controller_with(None, Sign);
        let mut pi = [0.0; 3];
        let out = c.control(&x, 0.7, -0.4, &weights, 1.5, &mut pi);
        let lambda_rate = c.update_laws(&out, &pi, &weights, 1.5, &mut [0.0; 3]);
        assert_abs_diff_eq!(lambda_rate, 0.1 * omega, epsilon = 1e-15);
    }

    /// The pairwise products summed in order are the iterator's sum bit for bit, signed zeros included.
    #[test]
    fn the_weighted_sum_is_the_ordered_sum() {
        let ordered = |w: &[f64], b: &[f64]| w.iter().zip(b).map(|(w, p)| w * p).sum::<f64>();
        for p in 0..13 {
            for k in 0..300 {
                let value = |j: usize, scale: f64| scale * ((k * 37 + j * 11) as f64 * 0.618).sin().powi(3) * 1e3;
                let w: Vec<f64> = (0..p).map(|j| value(j, 1.0)).collect();
                let b: Vec<f64> = (0..p).map(|j| value(j + 5, 1e-3)).collect();
                assert_eq!(weighted_sum(&w, &b).to_bits(), ordered(&w, &b).to_bits(), "p = {p}, k = {k}");
            }
            for zero in [0.0, -0.0] {
                let (w, b) = (vec![zero; p], vec![1.0; p]);
                assert_eq!(weighted_sum(&w, &b).to_bits(), ordered(&w, &b).to_bits(), "zeros, p = {p}");
            }
        }
    }

    #[test]
    fn the_boundary_test_decides_as_the_ordered_sum() {
        let ordered = |w: &[f64], bound: f64| w.iter().map(|v| v * v).sum::<f64>() >= bound * bound;
        for p in [1, 3, 4, 10, 37, 100] {
            for k in 0..200 {
                let w: Vec<f64> =
                    (0..p).map(|j| 3.0 * ((k * 31 + j * 7) as f64 * 0.618).sin() + 1e-3 * j as f64).collect();
                let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
                // Far inside, far outside, and the bounds whose squares straddle the ordered sum ulp by ulp.
                let mut bounds = vec![0.5 * norm, 2.0 * norm, norm];
                let (mut below, mut above) = (norm, norm);
                for _ in 0..8 {
                    below = below.next_down();
                    above = above.next_up();
                    bounds.extend([below, above]);
                }
                for bound in bounds {
                    assert_eq!(on_or_outside(&w, bound), ordered(&w, bound), "p = {p}, k = {k}, θ̄ = {bound}");
                }
            }
        }
        assert!(!on_or_outside(&[f64::NAN, 1.0], 1.0) && on_or_outside(&[f64::INFINITY], 1.0));
    }

    /// Only the estimates that start outside their own bound are named (λ̂(0) = 1 inside λ̄ = 2 is not).
    #[test]
    fn the_estimates_outside_the_projection_are_each_named() {
        let projection = Projection { weight_bound: 1.0, bounding_parameter_bound: 2.0 };
        let mut c = controller(Some(projection));
        let outside = c.estimates_outside_projection();
        assert_eq!(outside, [OutsideProjection::Weights { norm: 3f64.sqrt(), bound: 1.0 }]);
        assert_eq!(
            OutsideProjection::describe_all(&outside),
            "‖θ̂_i(0)‖ = 1.7321 > θ̄ = 1 starts outside the projection's bound"
        );
        c.initial_bounding_parameter = -3.0;
        assert_eq!(
            OutsideProjection::describe_all(&c.estimates_outside_projection()),
            "‖θ̂_i(0)‖ = 1.7321 > θ̄ = 1 and |λ̂_i(0)| = 3.0000 > λ̄ = 2 start outside the projection's bounds"
        );
        c.projection = Some(Projection { weight_bound: 2.0, bounding_parameter_bound: 3.0 });
        assert!(c.estimates_outside_projection().is_empty(), "on the bound is inside");
        assert!(controller(None).estimates_outside_projection().is_empty());
    }

    #[test]
    fn projection_removes_the_outward_component() {
        let c = controller(Some(Projection { weight_bound: 1.0, bounding_parameter_bound: 1.0 }));
        let weights = [1.0, 0.0, 0.0]; // on the sphere ‖θ̂‖ = θ̄
        let out = ControlOutput { control: 0.0, last_error: 1.0, bounding_value: 1.0, switching: 1.0 };
        let pi = [0.5, 0.5, 0.0];
        let mut rate = [0.0; 3];
        take_projection_acted();
        let lambda_rate = c.update_laws(&out, &pi, &weights, 1.0, &mut rate);
        assert_abs_diff_eq!(rate[0], 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(rate[1], 0.5, epsilon = 1e-15);
        assert_eq!(lambda_rate, 0.0);
        assert!(take_projection_acted() && !take_projection_acted(), "the flag is raised, then cleared by reading");
        // Inward updates are left alone, and the flag stays down.
        let out = ControlOutput { last_error: -1.0, ..out };
        let lambda_rate = c.update_laws(&out, &pi, &weights, 1.0, &mut rate);
        assert_abs_diff_eq!(rate[0], -0.5, epsilon = 1e-15);
        assert_eq!(lambda_rate, -1.0);
        assert!(!take_projection_acted());
    }
}
