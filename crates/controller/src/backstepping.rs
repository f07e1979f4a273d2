//! The backstepping design of eq. 3–19 as exact linear algebra.
//!
//! For a chain of integrators every virtual control α_i,j is linear in `x_i`, so the design reduces to
//! matrices computed once from the recursion of eq. 8:
//!
//! ```text
//! α_i,0 = 0,  α_i,1 = −γ z_i1,  α_i,j = −γ z_ij − z_i,j−1 + Σ_{k<j} (∂α_i,j−1/∂x_ik) x_i,k+1
//! z_ij  = x_ij − α_i,j−1                                                        (eq. 3)
//! ```

/// The constants of the backstepping design of one subsystem of order `n` with gain γ.
///
/// * `transform` `T` (unit lower-triangular, row-major): `z = T x` (eq. 3);
/// * `inverse` `C = T⁻¹`: `x_j = Σ_k c_j,k z_k` (eq. 19);
/// * `feedforward_state` `d`: `Σ_{k<n} (∂α_n−1/∂x_k) x_k+1 = d · x` (the last term of ū_i,1, eq. 13);
/// * `feedforward_error` `b = d C`: the same term as `b · z`, the `b_i,n,k` of eq. 19.
#[derive(Debug, Clone, PartialEq)]
pub struct BacksteppingDesign {
    order: usize,
    gain: f64,
    transform: Vec<f64>,
    inverse: Vec<f64>,
    feedforward_state: Vec<f64>,
    feedforward_error: Vec<f64>,
    /// `−γ T_n − T_n−1 + d`: the linear part of ū_i,1 as one row, so [`linear_control`](Self::linear_control) is
    /// one pass over the state (with the last row of `T` for `z_n`).
    control_row: Vec<f64>,
}

impl BacksteppingDesign {
    /// Computes the design for order `n ≥ 1` and gain γ.
    ///
    /// # Panics
    /// If `order == 0` (a subsystem has at least one state; [`ControllerSettings`](crate::ControllerSettings)
    /// validation reports it as an error before this point).
    pub fn new(order: usize, gain: f64) -> Self {
        assert!(order >= 1, "a subsystem has order at least 1");
        let n = order;
        let mut transform = vec![0.0; n * n];
        // `virtual_control[k]` holds the coefficients of α_j (in x) for the current j.
        let mut virtual_control = vec![0.0; n];
        transform[0] = 1.0; // z_1 = x_1 − α_0 = x_1
        for j in 1..n {
            // α_j = −γ z_j − z_{j−1} + Σ_{k<j} (∂α_{j−1}/∂x_k) x_{k+1}   (1-based j; row j−1 of T is z_j)
            let mut next = vec![0.0; n];
            for k in 0..n {
                next[k] = -gain * transform[(j - 1) * n + k];
                if j >= 2 {
                    next[k] -= transform[(j - 2) * n + k];
                }
            }
            for k in 0..j.saturating_sub(1) {
                // ∂α_{j−1}/∂x_k multiplies x_{k+1}
                next[k + 1] += virtual_control[k];
            }
            virtual_control = next;
            // z_{j+1} = x_{j+1} − α_j
            for k in 0..n {
                transform[j * n + k] = -virtual_control[k];
            }
            transform[j * n + j] += 1.0;
        }
        let mut feedforward_state = vec![0.0; n];
        if n >= 2 {
            // Σ_{k<n} (∂α_{n−1}/∂x_k) x_{k+1}
            feedforward_state[1..n].copy_from_slice(&virtual_control[..n - 1]);
        }
        let inverse = invert_unit_lower_triangular(&transform, n);
        let mut feedforward_error = vec![0.0; n];
        for k in 0..n {
            feedforward_error[k] = (0..n).map(|m| feedforward_state[m] * inverse[m * n + k]).sum();
        }
        let control_row = (0..n)
            .map(|k| {
                let previous = if n >= 2 { transform[(n - 2) * n + k] } else { 0.0 };
                -gain * transform[(n - 1) * n + k] - previous + feedforward_state[k]
            })
            .collect();
        Self { order, gain, transform, inverse, feedforward_state, feedforward_error, control_row }
    }

    /// The order `n`.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The control gain γ.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// `T` (row-major, `n × n`): `z = T x`.
    pub fn transform(&self) -> &[f64] {
        &self.transform
    }

    /// `C = T⁻¹` (row-major): `x_j = Σ_k c_j,k z_k` (eq. 19).
    pub fn inverse(&self) -> &[f64] {
        &self.inverse
    }

    /// `d`: `Σ_{k<n} (∂α_n−1/∂x_k) x_k+1 = d · x`.
    pub fn feedforward_state(&self) -> &[f64] {
        &self.feedforward_state
    }

    /// `b_i,n,k` (eq. 19): the feedforward term as `b · z`.
    pub fn feedforward_error(&self) -> &[f64] {
        &self.feedforward_error
    }

    /// `z_j+1 = (row j of T) · x` (0-based `j`; `T` is lower-triangular, so only `x_1 … x_j+1` enter). The order
    /// is taken from `x` (of length `n`), so a caller whose state has a length known at compile time gets loops of
    /// a constant count.
    #[inline]
    fn error(&self, j: usize, x: &[f64]) -> f64 {
        let n = x.len();
        debug_assert_eq!(n, self.order);
        self.transform[j * n..=j * n + j].iter().zip(x).map(|(a, b)| a * b).sum()
    }

    /// The error coordinates `z = T x` (eq. 3); `x` holds the subsystem's n_i states.
    pub fn error_coordinates(&self, x: &[f64], z: &mut [f64]) {
        for (j, z) in z.iter_mut().enumerate().take(self.order) {
            *z = self.error(j, x);
        }
    }

    /// `z_n` alone (row `n` of `T`); `x` holds the subsystem's n_i states.
    #[inline]
    pub fn last_error(&self, x: &[f64]) -> f64 {
        self.error(self.order - 1, x)
    }

    /// `Σ_k |z_k|` from the state `x` (the `z_i` of eq. 32), of length `n_i`.
    #[inline]
    pub fn error_norm1(&self, x: &[f64]) -> f64 {
        (0..x.len()).map(|j| self.error(j, x).abs()).sum()
    }

    /// `c̄_i,k = Σ_j |c_i,j,k|`, the column sums of `|C|` (eq. 24).
    pub fn column_sums(&self) -> Vec<f64> {
        let n = self.order;
        (0..n).map(|k| (0..n).map(|j| self.inverse[j * n + k].abs()).sum()).collect()
    }

    /// `c_i,m = max_k c̄_i,k` (eq. 24).
    pub fn c_max(&self) -> f64 {
        self.column_sums().into_iter().fold(0.0, f64::max)
    }

    /// `b_i,m = max_k |b_i,n,k|` (eq. 23).
    pub fn b_max(&self) -> f64 {
        self.feedforward_error.iter().fold(0.0, |m, b| m.max(b.abs()))
    }

    /// The linear part of ū_i,1 (eq. 13) without α and β, `−γ z_n − z_n−1 + d · x`, and `z_n`. The order is taken
    /// from `x` (of length `n`), so a caller whose state has a length known at compile time gets a loop of a
    /// constant count.
    #[inline(always)]
    pub fn linear_control(&self, x: &[f64]) -> (f64, f64) {
        let n = x.len();
        debug_assert_eq!(n, self.order);
        let last_row = &self.transform[(n - 1) * n..n * n];
        let row = &self.control_row[..n];
        let (mut linear, mut z_last) = (0.0, 0.0);
        for k in 0..n {
            linear += row[k] * x[k];
            z_last += last_row[k] * x[k];
        }
        (linear, z_last)
    }
}

fn invert_unit_lower_triangular(t: &[f64], n: usize) -> Vec<f64> {
    // Forward substitution column by column: T C = I with T unit lower-triangular.
    let mut c = vec![0.0; n * n];
    for col in 0..n {
        for row in 0..n {
            let mut value = if row == col { 1.0 } else { 0.0 };
            for k in 0..row {
                value -= t[row * n + k] * c[k * n + col];
            }
            c[row * n + col] = value;
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn first_order_by_hand() {
        // z1 = x1; ū_1 = −γ z1 − α − β; no feedforward.
        let design = BacksteppingDesign::new(1, 2.5);
        assert_eq!(design.transform(), &[1.0]);
        assert_eq!(design.inverse(), &[1.0]);
        assert_eq!(design.feedforward_error(), &[0.0]);
        assert_eq!(design.c_max(), 1.0);
        assert_eq!(design.b_max(), 0.0);
        let (linear, z) = design.linear_control(&[0.4]);
        assert_abs_diff_eq!(linear, -2.5 * 0.4);
        assert_abs_diff_eq!(z, 0.4);
    }

    #[test]
    fn second_order_by_hand() {
        // z1 = x1, z2 = x2 + γ x1;  x2 = z2 − γ z1, so c̄ = (1 + γ, 1), c_m = 1 + γ.
        // (∂α_1/∂x_1) x_2 = −γ x2 = γ² z1 − γ z2, so b = (γ², −γ), b_m = γ².
        for gamma in [1.5, 2.0, 3.7] {
            let design = BacksteppingDesign::new(2, gamma);
            assert_eq!(design.transform(), &[1.0, 0.0, gamma, 1.0]);
            assert_abs_diff_eq!(design.inverse()[2], -gamma);
            assert_eq!(design.column_sums(), vec![1.0 + gamma, 1.0]);
            assert_abs_diff_eq!(design.feedforward_state()[1], -gamma);
            assert_abs_diff_eq!(design.feedforward_error()[0], gamma * gamma, epsilon = 1e-14);
            assert_abs_diff_eq!(design.feedforward_error()[1], -gamma, epsilon = 1e-14);
            assert_abs_diff_eq!(design.c_max(), 1.0 + gamma);
            assert_abs_diff_eq!(design.b_max(), gamma * gamma, epsilon = 1e-14);
        }
        // The paper's case study: γ ∈ {1.5, 2} gives c_m = 3, b_m = 4.
        assert_eq!(BacksteppingDesign::new(2, 2.0).c_max(), 3.0);
        assert_eq!(BacksteppingDesign::new(2, 2.0).b_max(), 4.0);
    }

    #[test]
    fn third_order_by_hand() {
        // α_1 = −γ x1;  z2 = x2 + γ x1
        // α_2 = −γ z2 − z1 + (∂α_1/∂x_1) x2 = −(γ² + 1) x1 − 2γ x2;  z3 = x3 + 2γ x2 + (γ² + 1) x1
        // x3 = z3 − 2γ z2 + (γ² − 1) z1
        // d · x = −(γ² + 1) x2 − 2γ x3 = (3γ − γ³) z1 + (3γ² − 1) z2 − 2γ z3
        let g: f64 = 1.7;
        let design = BacksteppingDesign::new(3, g);
        let t = [1.0, 0.0, 0.0, g, 1.0, 0.0, g * g + 1.0, 2.0 * g, 1.0];
        let c = [1.0, 0.0, 0.0, -g, 1.0, 0.0, g * g - 1.0, -2.0 * g, 1.0];
        for k in 0..9 {
            assert_abs_diff_eq!(design.transform()[k], t[k], epsilon = 1e-14);
            assert_abs_diff_eq!(design.inverse()[k], c[k], epsilon = 1e-13);
        }
        let b = [3.0 * g - g * g * g, 3.0 * g * g - 1.0, -2.0 * g];
        for k in 0..3 {
            assert_abs_diff_eq!(design.feedforward_error()[k], b[k], epsilon = 1e-13);
        }
        let sums = design.column_sums();
        assert_abs_diff_eq!(sums[0], 1.0 + g + (g * g - 1.0).abs(), epsilon = 1e-13);
        assert_abs_diff_eq!(sums[1], 1.0 + 2.0 * g, epsilon = 1e-13);
        assert_abs_diff_eq!(sums[2], 1.0, epsilon = 1e-13);
        assert_abs_diff_eq!(design.b_max(), 3.0 * g * g - 1.0, epsilon = 1e-13);
    }

    #[test]
    fn closed_loop_error_dynamics_are_eq_18() {
        // For x' = shift(x) + v with v = ū_1 + α + β (the nominal parts cancel), the error coordinates must obey
        // eq. 10/18: z1' = −γ z1 + z2, z_j' = −γ z_j − z_{j−1} + z_{j+1}, z_n' = −γ z_n − z_{n−1}.
        for n in 1..=5 {
            let g = 1.3;
            let design = BacksteppingDesign::new(n, g);
            let x: Vec<f64> = (0..n).map(|k| 0.3 + 0.7 * k as f64 - 0.1 * (k * k) as f64).collect();
            let (u, _) = design.linear_control(&x);
            let xdot: Vec<f64> = (0..n).map(|k| if k + 1 < n { x[k + 1] } else { u }).collect();
            let mut z = vec![0.0; n];
            let mut zdot = vec![0.0; n];
            design.error_coordinates(&x, &mut z);
            design.error_coordinates(&xdot, &mut zdot);
            for j in 0..n {
                let below = if j > 0 { z[j - 1] } else { 0.0 };
                let above = if j + 1 < n { z[j + 1] } else { 0.0 };
                assert_abs_diff_eq!(zdot[j], -g * z[j] - below + above, epsilon = 1e-11);
            }
        }
    }
}
