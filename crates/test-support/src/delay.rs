//! Closed-form solutions of delay equations, the independent truth for the integrators.

/// x(t) for x'(t) = −x(t − τ), x = x0 on t ≤ 0: x0 Σ_{k=0}^{⌊t/τ⌋+1} (−1)^k (t − (k − 1)τ)^k / k!.
pub fn delay_solution_from_constant(x0: f64, tau: f64, t: f64) -> f64 {
    let terms = (t / tau).floor() as i32 + 1;
    let mut sum = 0.0;
    let mut factorial = 1.0;
    for k in 0..=terms {
        if k > 0 {
            factorial *= k as f64;
        }
        let base = t - (k - 1) as f64 * tau;
        if base > 0.0 || k == 0 {
            sum += (-1f64).powi(k) * base.powi(k) / factorial;
        }
    }
    x0 * sum
}
