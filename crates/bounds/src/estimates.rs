//! The four Lipschitz constants of a scenario over its box: given, or per subsystem the sampled supremum of the
//! gradient norm (Assumptions 1, 2, 4; eq. 22), estimated in parallel.

use resilient_model::NeighbourStates;
use resilient_simulation::Scenario;

use crate::analysis::LipschitzOverrides;
use crate::error::BoundsError;
use crate::lipschitz::{
    Maximum, NonFinite, SamplingSettings, StateBox, central_gradient, central_jacobian, lipschitz_euclidean,
    lipschitz_sum_norm,
};
use crate::progress::{AnalysisProgress, AnalysisStage};
use crate::report::{LipschitzEstimate, LipschitzMethod, LipschitzReport, SubsystemLipschitz};

fn non_finite(constant: &'static str, i: usize) -> impl FnOnce(NonFinite) -> BoundsError {
    move |e| BoundsError::NonFiniteGradient { constant, subsystem: i + 1, point: e.point }
}

fn subsystem_estimate(maximum: Maximum, method: LipschitzMethod, region: StateBox) -> SubsystemLipschitz {
    SubsystemLipschitz {
        value: maximum.value,
        method,
        region,
        point: maximum.point,
        samples: maximum.samples,
        evaluations: maximum.evaluations,
    }
}

fn constant_estimate(region: StateBox) -> SubsystemLipschitz {
    SubsystemLipschitz {
        value: 0.0,
        method: LipschitzMethod::Constant,
        region,
        point: Vec::new(),
        samples: 0,
        evaluations: 0,
    }
}

fn combine(given: Option<f64>, subsystems: Vec<SubsystemLipschitz>) -> LipschitzEstimate {
    match given {
        Some(value) => LipschitzEstimate { value, given: true, subsystems: Vec::new(), attained_by: None },
        None => {
            let mut attained_by = 0;
            for (i, s) in subsystems.iter().enumerate() {
                if s.value > subsystems[attained_by].value {
                    attained_by = i;
                }
            }
            LipschitzEstimate {
                value: subsystems[attained_by].value,
                given: false,
                subsystems,
                attained_by: Some(attained_by),
            }
        }
    }
}

fn method(exact: bool) -> LipschitzMethod {
    if exact { LipschitzMethod::ExactGradient } else { LipschitzMethod::CentralDifferences }
}

/// One subsystem's estimates of L_α_i, L_β_i, L_π_i, L_Ω_i (`None` where the constant is given).
type SubsystemConstants = [Option<SubsystemLipschitz>; 4];

/// The four constants: given, or per subsystem the sampled supremum of the gradient norm in its box. Subsystems are
/// estimated in parallel (each estimate is deterministic, so the result does not depend on the threads); the first
/// failing subsystem in network order is reported. The number of subsystems done goes to `progress`.
pub(crate) fn estimate_constants(
    scenario: &Scenario,
    overrides: &LipschitzOverrides,
    boxes: &[StateBox],
    sampling: &SamplingSettings,
    progress: &dyn AnalysisProgress,
) -> Result<LipschitzReport, BoundsError> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicU64, Ordering};
    let m = scenario.system().network().len();
    progress.begin(AnalysisStage::LipschitzEstimates, m as u64);
    let done = AtomicU64::new(0);
    let estimates: Vec<Result<SubsystemConstants, BoundsError>> = (0..m)
        .into_par_iter()
        .map(|i| {
            let estimate = subsystem_constants(scenario, overrides, boxes, sampling, i);
            progress.update(AnalysisStage::LipschitzEstimates, done.fetch_add(1, Ordering::Relaxed) + 1);
            estimate
        })
        .collect();
    let (mut alpha, mut beta, mut pi, mut omega) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for estimate in estimates {
        let [a, b, p, o] = estimate?;
        for (list, value) in [(&mut alpha, a), (&mut beta, b), (&mut pi, p), (&mut omega, o)] {
            list.extend(value);
        }
    }
    Ok(LipschitzReport {
        alpha: combine(overrides.alpha, alpha),
        beta: combine(overrides.beta, beta),
        pi: combine(overrides.pi, pi),
        omega: combine(overrides.omega, omega),
    })
}

/// The estimates of subsystem `i` (see [`estimate_constants`]).
fn subsystem_constants(
    scenario: &Scenario,
    overrides: &LipschitzOverrides,
    boxes: &[StateBox],
    sampling: &SamplingSettings,
    i: usize,
) -> Result<SubsystemConstants, BoundsError> {
    let network = scenario.system().network();
    let controllers = scenario.system().controllers();
    let (mut alpha, mut beta, mut pi, mut omega) = (None, None, None, None);
    let dynamics = network.subsystem(i);
    let n = network.order(i);
    let mut probe = vec![0.0; n];
    if overrides.alpha.is_none() {
        // L_α_i = sup ‖∇α_i‖_∞ over the subsystem's box (Assumption 1).
        let region = boxes[i].clone();
        let exact = dynamics.nominal_gradient(&vec![0.0; n], &mut probe);
        let maximum = if exact {
            lipschitz_sum_norm(&region, sampling, |x, g| {
                dynamics.nominal_gradient(x, g);
            })
        } else {
            lipschitz_sum_norm(&region, sampling, |x, g| central_gradient(|y| dynamics.nominal_dynamics(y), x, g))
        }
        .map_err(non_finite("L_alpha", i))?;
        alpha = Some(subsystem_estimate(maximum, method(exact), region));
    }
    if overrides.beta.is_none() {
        // L_β_i = sup ‖∇β_i‖_∞ over the product of the neighbours' boxes: the paper's ℓ1 form over x̄_i (eq. 35)
        // sums the differences of all neighbour states, so for β_i = Σ_j χ_ij(x_j) the constant is the largest
        // partial of any χ_ij, not the sum of the χ_ij's own constants.
        let neighbours = network.neighbours(i);
        let region = StateBox::product(neighbours.iter().map(|&j| &boxes[j as usize]));
        if neighbours.is_empty() {
            beta = Some(constant_estimate(region));
        } else {
            // The box's point is x̄_i itself, the neighbours' states one after the other: read it through a view
            // with the neighbours' own offsets, without a network-wide buffer.
            let offsets = network.state_offsets();
            let mut local_offsets = vec![0];
            for &j in neighbours {
                let n_j = offsets[j as usize + 1] - offsets[j as usize];
                local_offsets.push(local_offsets.last().copied().unwrap_or(0) + n_j);
            }
            let local: Vec<u32> = (0..neighbours.len() as u32).collect();
            fn view<'v>(x: &'v [f64], offsets: &'v [usize], local: &'v [u32]) -> NeighbourStates<'v> {
                NeighbourStates::new(x, offsets, local)
            }
            let mut probe = vec![0.0; region.dimension()];
            let exact = dynamics.interconnection_gradient(&view(region.lower(), &local_offsets, &local), &mut probe);
            let maximum = if exact {
                lipschitz_sum_norm(&region, sampling, |x, g| {
                    dynamics.interconnection_gradient(&view(x, &local_offsets, &local), g);
                })
            } else {
                lipschitz_sum_norm(&region, sampling, |x, g| {
                    central_gradient(|y| dynamics.interconnection(&view(y, &local_offsets, &local)), x, g)
                })
            }
            .map_err(non_finite("L_beta", i))?;
            beta = Some(subsystem_estimate(maximum, method(exact), region));
        }
    }
    let controller = &controllers[i];
    if overrides.pi.is_none() {
        // L_π_i = sup ‖∂π_i/∂x‖₂ (spectral norm) over the subsystem's box (Assumption 2).
        let basis = controller.basis();
        let p = basis.len();
        let region = boxes[i].clone();
        if p == 0 {
            pi = Some(constant_estimate(region));
        } else {
            let mut probe = vec![0.0; p * n];
            let exact = basis.jacobian(&vec![0.0; n], &mut probe);
            let maximum = if exact {
                lipschitz_euclidean(&region, sampling, p, |x, j| {
                    basis.jacobian(x, j);
                })
            } else {
                lipschitz_euclidean(&region, sampling, p, |x, j| {
                    central_jacobian(|y, out| basis.evaluate(y, out), p, x, j)
                })
            }
            .map_err(non_finite("L_pi", i))?;
            pi = Some(subsystem_estimate(maximum, method(exact), region));
        }
    }
    if overrides.omega.is_none() {
        // L_Ω_i = sup ‖∇Ω_i‖_∞ over the subsystem's box (Assumption 4).
        let bounding = controller.bounding_function();
        let region = boxes[i].clone();
        let exact = bounding.gradient(&vec![0.0; n], &mut probe);
        let maximum = if exact {
            lipschitz_sum_norm(&region, sampling, |x, g| {
                bounding.gradient(x, g);
            })
        } else {
            lipschitz_sum_norm(&region, sampling, |x, g| central_gradient(|y| bounding.evaluate(y), x, g))
        }
        .map_err(non_finite("L_Omega", i))?;
        omega = Some(subsystem_estimate(maximum, method(exact), region));
    }
    Ok([alpha, beta, pi, omega])
}
