//! Lipschitz constants in the paper's sense, estimated over a box from gradients (Assumptions 1, 2, 4; docs/model.md §7).
//!
//! On a convex set the best constant `L` with `|f(x) − f(y)| ≤ L Σ_k |x_k − y_k|` is `sup ‖∇f‖_∞`, the largest
//! absolute partial derivative (the dual norm of ‖·‖₁): the mean value theorem gives `≤`, and moving along the
//! coordinate of the largest partial shows nothing smaller works. With ‖·‖₂ on both sides (π, Assumption 2) it is
//! the supremum of the spectral norm of the Jacobian. Both suprema are estimated by [`maximise`]: a deterministic
//! low-discrepancy sample of the box plus compass-search refinement from the best samples, never leaving the box.
//! Every value it reports is the norm at a point of the box, so **a sampled estimate is a lower estimate of the
//! supremum** (with exact gradients; central differences add their truncation error of about 1e-10 relative).

use std::fmt;

use crate::error::{BoundsError, input};

/// An axis-aligned box `[lower_1, upper_1] × … × [lower_n, upper_n]` of a state space.
#[derive(Debug, Clone, PartialEq)]
pub struct StateBox {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl StateBox {
    /// The box with these corners; every coordinate must be finite with `lower ≤ upper`.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, BoundsError> {
        if lower.is_empty() || lower.len() != upper.len() {
            return Err(input(
                "box",
                format!(
                    "needs the same positive number of lower and upper ends, got {} and {}",
                    lower.len(),
                    upper.len()
                ),
            ));
        }
        for (k, (&low, &high)) in lower.iter().zip(&upper).enumerate() {
            if !low.is_finite() || !high.is_finite() {
                return Err(input("box", format!("coordinate {}: [{low}, {high}] is not finite", k + 1)));
            }
            if low > high {
                return Err(input("box", format!("coordinate {}: lower end {low} is above upper end {high}", k + 1)));
            }
        }
        Ok(Self { lower, upper })
    }

    /// `[−h, h]^n`, `h > 0` (a box of one point has no Lipschitz constants to estimate).
    pub fn symmetric(dimension: usize, half_width: f64) -> Result<Self, BoundsError> {
        if !(half_width.is_finite() && half_width > 0.0) {
            return Err(input("box", format!("the half-width must be a finite number > 0, got {half_width}")));
        }
        Self::new(vec![-half_width; dimension], vec![half_width; dimension])
    }

    /// The lower ends.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// The upper ends.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The number of coordinates.
    pub fn dimension(&self) -> usize {
        self.lower.len()
    }

    /// True when `x` lies in the box (ends included).
    pub fn contains(&self, x: &[f64]) -> bool {
        x.iter().zip(self.lower.iter().zip(&self.upper)).all(|(v, (low, high))| low <= v && v <= high)
    }

    /// The box grown on every side by `relative` times its width plus `absolute`.
    pub fn enlarged(&self, relative: f64, absolute: f64) -> Self {
        let (lower, upper) = self
            .lower
            .iter()
            .zip(&self.upper)
            .map(|(&low, &high)| {
                let margin = relative * (high - low) + absolute;
                (low - margin, high + margin)
            })
            .unzip();
        Self { lower, upper }
    }

    /// The Cartesian product of boxes, in order (the box of a neighbour vector x̄_i).
    pub fn product<'a>(boxes: impl IntoIterator<Item = &'a StateBox>) -> Self {
        let mut lower = Vec::new();
        let mut upper = Vec::new();
        for b in boxes {
            lower.extend_from_slice(&b.lower);
            upper.extend_from_slice(&b.upper);
        }
        Self { lower, upper }
    }

    fn point(&self, unit: &[f64], out: &mut [f64]) {
        for k in 0..out.len() {
            out[k] = self.lower[k] + unit[k] * (self.upper[k] - self.lower[k]);
        }
    }
}

impl fmt::Display for StateBox {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, (low, high)) in self.lower.iter().zip(&self.upper).enumerate() {
            if k > 0 {
                write!(f, " × ")?;
            }
            write!(f, "[{}, {}]", compact(*low), compact(*high))?;
        }
        Ok(())
    }
}

fn compact(value: f64) -> String {
    let rounded = format!("{value:.3}");
    let trimmed = rounded.trim_end_matches('0').trim_end_matches('.');
    if trimmed == "-0" { "0".into() } else { trimmed.into() }
}

/// How hard [`maximise`] looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplingSettings {
    /// Points of the low-discrepancy sample (besides the centre and, up to 10 dimensions, the corners).
    pub samples: usize,
    /// How many of the best samples start a local refinement.
    pub refinement_starts: usize,
    /// The refinement stops when its step is below this fraction of every side of the box.
    pub refinement_tolerance: f64,
}

impl SamplingSettings {
    /// The most samples an analysis may ask for: each is evaluated for every constant and subsystem, and 10⁸
    /// already take hours.
    pub const MAX_SAMPLES: usize = 100_000_000;
}

impl Default for SamplingSettings {
    /// 4096 samples, 8 refinements, tolerance 1e-10.
    fn default() -> Self {
        Self { samples: 4096, refinement_starts: 8, refinement_tolerance: 1e-10 }
    }
}

/// The largest value [`maximise`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Maximum {
    /// The value: the objective at [`point`](Self::point), hence at most its supremum over the box.
    pub value: f64,
    /// Where it was found (inside the box).
    pub point: Vec<f64>,
    /// Number of sampled points (low-discrepancy sample, centre, corners).
    pub samples: usize,
    /// Total evaluations of the objective, refinement included.
    pub evaluations: usize,
}

/// The objective was not finite at a point of the box.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFinite {
    /// Where.
    pub point: Vec<f64>,
}

/// The largest value of `objective` over `state_box`: the box's centre, its corners (up to 10 dimensions), a
/// Roberts R_d low-discrepancy sample (`x_k = frac(½ + k·(φ_d^−1, φ_d^−2, …))` with `φ_d` the root of
/// `φ^{d+1} = φ + 1`; deterministic, and evenly spread along every coordinate), then a compass search from each
/// of the best samples: try `± step` along each coordinate (clamped to the box), keep any improvement, halve the
/// step when none, stop below the tolerance.
pub fn maximise(
    state_box: &StateBox,
    settings: &SamplingSettings,
    mut objective: impl FnMut(&[f64]) -> f64,
) -> Result<Maximum, NonFinite> {
    let d = state_box.dimension();
    let mut evaluations = 0usize;
    let mut evaluate = |x: &[f64]| -> Result<f64, NonFinite> {
        evaluations += 1;
        let value = objective(x);
        if value.is_finite() { Ok(value) } else { Err(NonFinite { point: x.to_vec() }) }
    };
    let starts = settings.refinement_starts.max(1);
    // The best `starts` samples, best first.
    let mut best: Vec<(f64, Vec<f64>)> = Vec::with_capacity(starts + 1);
    let consider = |value: f64, x: &[f64], best: &mut Vec<(f64, Vec<f64>)>| {
        if best.len() < starts || value > best[best.len() - 1].0 {
            let at = best.partition_point(|(v, _)| *v >= value);
            best.insert(at, (value, x.to_vec()));
            best.truncate(starts);
        }
    };
    let mut x = vec![0.0; d];
    let mut unit = vec![0.5; d];
    state_box.point(&unit, &mut x);
    let value = evaluate(&x)?;
    consider(value, &x, &mut best);
    let mut samples = 1;
    if d <= 10 {
        for corner in 0..1usize << d {
            for k in 0..d {
                unit[k] = if corner >> k & 1 == 1 { 1.0 } else { 0.0 };
            }
            state_box.point(&unit, &mut x);
            let value = evaluate(&x)?;
            consider(value, &x, &mut best);
            samples += 1;
        }
    }
    let steps = roberts_steps(d);
    for k in 1..=settings.samples {
        for j in 0..d {
            unit[j] = (0.5 + k as f64 * steps[j]).fract();
        }
        state_box.point(&unit, &mut x);
        let value = evaluate(&x)?;
        consider(value, &x, &mut best);
        samples += 1;
    }
    let widths: Vec<f64> = (0..d).map(|k| state_box.upper[k] - state_box.lower[k]).collect();
    let mut result = best[0].clone();
    for (start_value, start) in best {
        let (value, point) =
            compass_search(state_box, &widths, settings.refinement_tolerance, start_value, start, &mut evaluate)?;
        if value > result.0 {
            result = (value, point);
        }
    }
    Ok(Maximum { value: result.0, point: result.1, samples, evaluations })
}

/// The increments `φ_d^{−1}, …, φ_d^{−d}` of the Roberts R_d sequence.
fn roberts_steps(d: usize) -> Vec<f64> {
    let mut phi = 2.0f64;
    for _ in 0..100 {
        phi = (1.0 + phi).powf(1.0 / (d as f64 + 1.0));
    }
    (1..=d).map(|j| phi.powi(-(j as i32)).fract()).collect()
}

fn compass_search(
    state_box: &StateBox,
    widths: &[f64],
    tolerance: f64,
    mut value: f64,
    mut point: Vec<f64>,
    evaluate: &mut impl FnMut(&[f64]) -> Result<f64, NonFinite>,
) -> Result<(f64, Vec<f64>), NonFinite> {
    let d = point.len();
    let mut fraction = 0.25;
    let mut trial = point.clone();
    // Each halving divides the step by 2; 4·64 rounds bound the work even if improvements keep coming.
    for _ in 0..256 {
        if fraction < tolerance {
            break;
        }
        let mut improved = false;
        for j in 0..d {
            if widths[j] == 0.0 {
                continue;
            }
            for sign in [1.0, -1.0] {
                trial.copy_from_slice(&point);
                trial[j] = (point[j] + sign * fraction * widths[j]).clamp(state_box.lower[j], state_box.upper[j]);
                if trial[j] == point[j] {
                    continue;
                }
                let candidate = evaluate(&trial)?;
                if candidate > value {
                    value = candidate;
                    point.copy_from_slice(&trial);
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            fraction *= 0.5;
        }
    }
    Ok((value, point))
}

/// The estimate of `sup ‖∇f‖_∞` over the box: the constant with `|f(x) − f(y)| ≤ L Σ_k |x_k − y_k|`
/// (Assumptions 1, 4). `gradient(x, g)` writes ∇f(x) into `g` (length `state_box.dimension()`).
pub fn lipschitz_sum_norm(
    state_box: &StateBox,
    settings: &SamplingSettings,
    mut gradient: impl FnMut(&[f64], &mut [f64]),
) -> Result<Maximum, NonFinite> {
    let mut g = vec![0.0; state_box.dimension()];
    maximise(state_box, settings, |x| {
        gradient(x, &mut g);
        g.iter().fold(0.0f64, |m, v| if v.is_nan() { f64::NAN } else { m.max(v.abs()) })
    })
}

/// The estimate of `sup ‖J_f‖₂` (the largest singular value of the Jacobian) over the box: the constant with
/// `‖f(x) − f(y)‖₂ ≤ L ‖x − y‖₂` (Assumption 2). `jacobian(x, j)` writes the `outputs × n` Jacobian row-major.
pub fn lipschitz_euclidean(
    state_box: &StateBox,
    settings: &SamplingSettings,
    outputs: usize,
    mut jacobian: impl FnMut(&[f64], &mut [f64]),
) -> Result<Maximum, NonFinite> {
    let n = state_box.dimension();
    let mut j = vec![0.0; outputs * n];
    maximise(state_box, settings, |x| {
        jacobian(x, &mut j);
        spectral_norm(&j, outputs, n)
    })
}

/// The spectral norm (largest singular value) of a `rows × columns` matrix, row-major: the square root of the
/// largest eigenvalue of `AᵀA` (closed form up to 2 columns, cyclic Jacobi rotations beyond).
pub fn spectral_norm(matrix: &[f64], rows: usize, columns: usize) -> f64 {
    let n = columns;
    let mut gram = vec![0.0; n * n];
    for a in 0..n {
        for b in a..n {
            let value: f64 = (0..rows).map(|r| matrix[r * n + a] * matrix[r * n + b]).sum();
            gram[a * n + b] = value;
            gram[b * n + a] = value;
        }
    }
    largest_symmetric_eigenvalue(&mut gram, n).max(0.0).sqrt()
}

fn largest_symmetric_eigenvalue(a: &mut [f64], n: usize) -> f64 {
    match n {
        0 => 0.0,
        1 => a[0],
        2 => 0.5 * (a[0] + a[3]) + (0.5 * (a[0] - a[3])).hypot(a[1]),
        _ => {
            for _ in 0..64 {
                let off: f64 = (0..n)
                    .flat_map(|p| (0..n).filter(move |&q| q != p).map(move |q| (p, q)))
                    .map(|(p, q)| a[p * n + q].powi(2))
                    .sum();
                let diagonal: f64 = (0..n).map(|p| a[p * n + p].powi(2)).sum();
                if off <= 1e-32 * diagonal || off == 0.0 {
                    break;
                }
                for p in 0..n - 1 {
                    for q in p + 1..n {
                        let apq = a[p * n + q];
                        if apq == 0.0 {
                            continue;
                        }
                        // The rotation that zeroes a_pq (Golub & Van Loan, Algorithm 8.4.1).
                        let tau = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                        let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
                        let t = if tau == 0.0 { 1.0 } else { t };
                        let c = 1.0 / (1.0 + t * t).sqrt();
                        let s = t * c;
                        for k in 0..n {
                            let akp = a[k * n + p];
                            let akq = a[k * n + q];
                            a[k * n + p] = c * akp - s * akq;
                            a[k * n + q] = s * akp + c * akq;
                        }
                        for k in 0..n {
                            let apk = a[p * n + k];
                            let aqk = a[q * n + k];
                            a[p * n + k] = c * apk - s * aqk;
                            a[q * n + k] = s * apk + c * aqk;
                        }
                    }
                }
            }
            (0..n).map(|p| a[p * n + p]).fold(f64::NEG_INFINITY, f64::max)
        }
    }
}

/// The central-difference step for a coordinate of magnitude `x`: `ε^{1/3} max(1, |x|)`, which balances the
/// truncation error (∝ h²) against rounding (∝ ε/h).
fn step(x: f64) -> f64 {
    f64::EPSILON.cbrt() * x.abs().max(1.0)
}

/// ∇f(x) by central differences, for functions that do not provide their gradient.
pub fn central_gradient(mut f: impl FnMut(&[f64]) -> f64, x: &[f64], gradient: &mut [f64]) {
    let mut shifted = x.to_vec();
    for k in 0..x.len() {
        let h = step(x[k]);
        shifted[k] = x[k] + h;
        let plus = f(&shifted);
        shifted[k] = x[k] - h;
        let minus = f(&shifted);
        shifted[k] = x[k];
        gradient[k] = (plus - minus) / (2.0 * h);
    }
}

/// The `outputs × n` Jacobian of `f` (writing `outputs` values) by central differences, row-major.
pub fn central_jacobian(mut f: impl FnMut(&[f64], &mut [f64]), outputs: usize, x: &[f64], jacobian: &mut [f64]) {
    let n = x.len();
    let mut shifted = x.to_vec();
    let mut plus = vec![0.0; outputs];
    let mut minus = vec![0.0; outputs];
    for k in 0..n {
        let h = step(x[k]);
        shifted[k] = x[k] + h;
        f(&shifted, &mut plus);
        shifted[k] = x[k] - h;
        f(&shifted, &mut minus);
        shifted[k] = x[k];
        for r in 0..outputs {
            jacobian[r * n + k] = (plus[r] - minus[r]) / (2.0 * h);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectral_norm_of_known_matrices() {
        // AᵀA = [[25, 20], [20, 25]] has eigenvalues 45 and 5: ‖A‖₂ = √45 = 3√5.
        assert!((spectral_norm(&[3.0, 0.0, 4.0, 5.0], 2, 2) - 45f64.sqrt()).abs() < 1e-14);
        // A diagonal 3 × 3 matrix: the largest |entry|, through the Jacobi branch.
        assert!((spectral_norm(&[1.0, 0.0, 0.0, 0.0, -7.0, 0.0, 0.0, 0.0, 2.0], 3, 3) - 7.0).abs() < 1e-14);
        // A rank-one matrix u vᵀ has ‖A‖₂ = ‖u‖ ‖v‖: u = (1, 2), v = (2, −1, 2): √5 · 3.
        let (u, v) = ([1.0, 2.0], [2.0, -1.0, 2.0]);
        let a: Vec<f64> = u.iter().flat_map(|ui| v.iter().map(move |vj| ui * vj)).collect();
        assert!((spectral_norm(&a, 2, 3) - 3.0 * 5f64.sqrt()).abs() < 1e-13);
        // A 4 × 4 symmetric matrix with eigenvalues 1, 2, 3, 10 (Q diag Qᵀ with a Householder Q = I − 2wwᵀ).
        let w = [0.5, 0.5, 0.5, 0.5];
        let eigen = [1.0, 2.0, 3.0, 10.0];
        let q = |r: usize, c: usize| if r == c { 1.0 } else { 0.0 } - 2.0 * w[r] * w[c];
        let m: Vec<f64> = (0..16).map(|k| (0..4).map(|l| q(k / 4, l) * eigen[l] * q(k % 4, l)).sum()).collect();
        assert!((spectral_norm(&m, 4, 4) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn box_checks_and_display() {
        assert!(StateBox::new(vec![1.0], vec![0.0]).unwrap_err().to_string().contains("above"));
        assert!(StateBox::new(vec![f64::NAN], vec![0.0]).unwrap_err().to_string().contains("`box`"));
        assert!(StateBox::symmetric(2, -1.0).is_err() && StateBox::symmetric(2, 0.0).is_err());
        let b = StateBox::new(vec![-1.0, 0.0], vec![2.5, 0.125]).unwrap();
        assert_eq!(b.to_string(), "[-1, 2.5] × [0, 0.125]");
        let grown = b.enlarged(0.1, 0.1);
        assert!((grown.lower()[0] - (-1.0 - 0.35 - 0.1)).abs() < 1e-15);
        assert!((grown.upper()[1] - (0.125 + 0.0125 + 0.1)).abs() < 1e-15);
        assert!(b.contains(&[2.5, 0.0]) && !b.contains(&[2.6, 0.0]));
    }

    #[test]
    fn the_sample_is_deterministic_and_spread() {
        let steps = roberts_steps(1);
        // d = 1: φ_1 is the golden ratio.
        assert!((steps[0] - (5f64.sqrt() - 1.0) / 2.0).abs() < 1e-15);
        let b = StateBox::new(vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
        let settings = SamplingSettings { samples: 1000, refinement_starts: 1, refinement_tolerance: 1e-3 };
        let mut seen = Vec::new();
        maximise(&b, &settings, |x| {
            seen.push(x.to_vec());
            0.0
        })
        .unwrap();
        // Every tenth of the first coordinate holds about a tenth of the sample.
        for decile in 0..10 {
            let count = seen[5..1005].iter().filter(|x| (x[0] * 10.0).floor() as usize == decile).count();
            assert!((90..=110).contains(&count), "decile {decile}: {count}");
        }
    }

    #[test]
    fn a_non_finite_objective_is_reported_with_its_point() {
        let b = StateBox::new(vec![-1.0], vec![1.0]).unwrap();
        let err = maximise(&b, &SamplingSettings::default(), |x| if x[0] > 0.9 { f64::NAN } else { x[0] }).unwrap_err();
        assert!(err.point[0] > 0.9);
    }
}
