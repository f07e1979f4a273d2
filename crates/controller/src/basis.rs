//! The approximator's basis π_i (Assumption 2) and the default Gaussian radial basis (docs/model.md §3).

use std::fmt::Debug;

/// A basis vector π_i: ℝ^{n_i} → ℝ^{p_i} for the approximator θ̂ᵀπ(x) of the model uncertainty η_i.
///
/// Implementations must not allocate in [`evaluate`](Self::evaluate): it runs in the simulator's inner loop.
pub trait Basis: Send + Sync + Debug {
    /// Number of basis functions `p_i`.
    fn len(&self) -> usize;

    /// True when the basis is empty (`p_i = 0`: no approximator).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Dimension of the input (the subsystem's order `n_i`).
    fn input_dimension(&self) -> usize;

    /// Writes π(x) into `out` (length [`len`](Self::len)).
    fn evaluate(&self, x: &[f64], out: &mut [f64]);

    /// Writes the Jacobian ∂π_k/∂x_j into `out` (row-major, `p × n`) and returns `true`, or returns `false` when
    /// not provided.
    fn jacobian(&self, _x: &[f64], _out: &mut [f64]) -> bool {
        false
    }

    /// A short human-readable description.
    fn describe(&self) -> String;
}

/// Where the centres of a [`GaussianRbf`] sit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CentreLayout {
    /// `p` centres `c_k·(1, …, 1)` with `c_k` evenly spaced on the range (the default, docs/model.md §3).
    Diagonal,
    /// A full grid: `count` points per coordinate, `count^n` centres.
    Grid,
}

/// Gaussian radial basis functions `π_k(x) = exp(−‖x − c_k‖² / (2σ²))` (docs/model.md §3).
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianRbf {
    dimension: usize,
    centres: Vec<f64>,
    width: f64,
    inverse_two_width_squared: f64,
    /// For evenly spaced diagonal centres `c_k = c_0 + kΔ`, the constants of the recurrence of
    /// [`GaussianRbf::evaluate`].
    ladder: Option<Ladder>,
    /// For a full grid, the levels of one axis (the same on every axis), for the separable evaluation of
    /// [`GaussianRbf::evaluate`].
    grid_levels: Option<Vec<f64>>,
}

/// The largest `dimension × per_axis` whose one-axis factors [`GaussianRbf::evaluate`] keeps on the stack.
const GRID_FACTORS: usize = 64;

/// Precomputed constants of the diagonal-centre recurrence (divisions hoisted out of the inner loop).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ladder {
    /// c_0.
    first: f64,
    /// Δ.
    spacing: f64,
    /// exp(−nΔ²/σ²): the ratio of consecutive ratios.
    factor: f64,
    /// 1/(nΔ).
    inverse_dimension_spacing: f64,
    /// c_0/Δ − 1/2.
    offset: f64,
}

impl GaussianRbf {
    /// `count` centres `c_k·1` with `c_k` evenly spaced on `[low, high]` (both ends included; a single centre sits
    /// at the midpoint), for an input of dimension `dimension`, with width σ = `width`.
    pub fn diagonal(dimension: usize, count: usize, low: f64, high: f64, width: f64) -> Self {
        let levels = levels(count, low, high);
        let mut centres = Vec::with_capacity(count * dimension);
        for &c in &levels {
            centres.extend(std::iter::repeat_n(c, dimension));
        }
        let mut basis = Self::from_centres(dimension, centres, width);
        if count >= 2 {
            let delta = (high - low) / (count - 1) as f64;
            let ratio = (-(dimension as f64) * delta * delta / (width * width)).exp();
            if delta > 0.0 {
                basis.ladder = Some(Ladder {
                    first: low,
                    spacing: delta,
                    factor: ratio,
                    inverse_dimension_spacing: 1.0 / (dimension as f64 * delta),
                    offset: low / delta - 0.5,
                });
            }
        }
        basis
    }

    /// A full grid of `per_axis^dimension` centres over `[low, high]^dimension`.
    pub fn grid(dimension: usize, per_axis: usize, low: f64, high: f64, width: f64) -> Self {
        let levels = levels(per_axis, low, high);
        let total = per_axis.pow(dimension as u32);
        let mut centres = Vec::with_capacity(total * dimension);
        for index in 0..total {
            let mut rest = index;
            for _ in 0..dimension {
                centres.push(levels[rest % per_axis]);
                rest /= per_axis;
            }
        }
        let mut basis = Self::from_centres(dimension, centres, width);
        if per_axis >= 1 && dimension * per_axis <= GRID_FACTORS {
            basis.grid_levels = Some(levels);
        }
        basis
    }

    /// Explicit centres, row-major `p × dimension`.
    pub fn from_centres(dimension: usize, centres: Vec<f64>, width: f64) -> Self {
        assert!(dimension > 0 && centres.len().is_multiple_of(dimension), "centres must be p × dimension");
        Self {
            dimension,
            centres,
            width,
            inverse_two_width_squared: 1.0 / (2.0 * width * width),
            ladder: None,
            grid_levels: None,
        }
    }

    /// The width σ.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The centres, row-major `p × n`.
    pub fn centres(&self) -> &[f64] {
        &self.centres
    }
}

fn levels(count: usize, low: f64, high: f64) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![0.5 * (low + high)],
        _ => (0..count).map(|k| low + (high - low) * k as f64 / (count - 1) as f64).collect(),
    }
}

impl Basis for GaussianRbf {
    fn len(&self) -> usize {
        self.centres.len() / self.dimension
    }

    fn input_dimension(&self) -> usize {
        self.dimension
    }

    /// π(x). For evenly spaced diagonal centres the ten exponentials become three: with `S = Σ x_j`, the ratio of
    /// neighbouring functions is `π_k+1/π_k = exp(Δ(S − n c_k − nΔ/2)/σ²)` and consecutive ratios differ by the
    /// constant factor `exp(−nΔ²/σ²)`. The recurrence starts at the centre nearest the peak `S/n` and walks
    /// outwards, where the values only decrease, so nothing overflows and an underflow to 0 is exact to the last
    /// bit that matters (tested against the direct formula to 1e-14 relative per unit of exponent).
    ///
    /// The dimension is taken from `x` (of length `n`), so a caller whose state has a length known at compile time
    /// gets loops over it of a constant count.
    #[inline(always)]
    fn evaluate(&self, x: &[f64], out: &mut [f64]) {
        let n = x.len();
        debug_assert_eq!(n, self.dimension);
        if let Some(ladder) = self.ladder {
            let (c0, delta, factor) = (ladder.first, ladder.spacing, ladder.factor);
            let p = out.len();
            let sum: f64 = x.iter().sum();
            let nf = n as f64;
            // Nearest centre to the peak S/n: the cast truncates (no libm `round` call), saturating, with NaN to 0;
            // the clamp then keeps it on a centre. Through i64, whose conversions are one instruction each way.
            let position = (sum * ladder.inverse_dimension_spacing - ladder.offset) as i64;
            let peak = position.clamp(0, p as i64 - 1) as usize;
            let centre = c0 + peak as i64 as f64 * delta;
            let squared: f64 = x.iter().map(|v| (v - centre) * (v - centre)).sum();
            let value = (-squared * self.inverse_two_width_squared).exp();
            out[peak] = value;
            let inverse_width_squared = 2.0 * self.inverse_two_width_squared;
            let exponent = delta * (sum - nf * centre - 0.5 * nf * delta) * inverse_width_squared;
            // up = π_{k+1}/π_k and down = π_{k−1}/π_k at k = peak; down = exp(−exponent)·factor.
            let mut up = exponent.exp();
            let mut down = factor / up;
            let mut current = value;
            for k in peak + 1..p {
                current *= up;
                out[k] = current;
                up *= factor;
            }
            current = value;
            for k in (0..peak).rev() {
                current *= down;
                out[k] = current;
                down *= factor;
            }
            return;
        }
        if let Some(levels) = &self.grid_levels {
            // A grid Gaussian is a product over the axes, exp(−‖x − c‖²/2σ²) = Π_j exp(−(x_j − c_j)²/2σ²): n·q
            // exponentials instead of q^n. Centre `index` has level (index / q^j) mod q on axis j, so the products
            // are built axis by axis, each block of the next axis from the first block.
            let q = levels.len();
            let mut factors = [0.0; GRID_FACTORS];
            for j in 0..n {
                for (a, level) in levels.iter().enumerate() {
                    let d = x[j] - level;
                    factors[j * q + a] = (-d * d * self.inverse_two_width_squared).exp();
                }
            }
            out[..q].copy_from_slice(&factors[..q]);
            let mut block = q;
            for j in 1..n {
                for b in (0..q).rev() {
                    let factor = factors[j * q + b];
                    for a in 0..block {
                        out[b * block + a] = out[a] * factor;
                    }
                }
                block *= q;
            }
            return;
        }
        for (value, centre) in out.iter_mut().zip(self.centres.chunks_exact(n)) {
            let mut squared = 0.0;
            for j in 0..n {
                let d = x[j] - centre[j];
                squared += d * d;
            }
            *value = (-squared * self.inverse_two_width_squared).exp();
        }
    }

    fn jacobian(&self, x: &[f64], out: &mut [f64]) -> bool {
        let n = self.dimension;
        let inverse_width_squared = 2.0 * self.inverse_two_width_squared;
        for (row, centre) in out.chunks_exact_mut(n).zip(self.centres.chunks_exact(n)) {
            let squared: f64 = (0..n).map(|j| (x[j] - centre[j]).powi(2)).sum();
            let value = (-squared * self.inverse_two_width_squared).exp();
            for j in 0..n {
                row[j] = -value * (x[j] - centre[j]) * inverse_width_squared;
            }
        }
        true
    }

    fn describe(&self) -> String {
        format!("{} Gaussian RBFs, σ = {}", self.len(), self.width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn diagonal_centres_and_values() {
        let basis = GaussianRbf::diagonal(2, 10, -1.0, 1.0, 0.5);
        assert_eq!(basis.len(), 10);
        assert_abs_diff_eq!(basis.centres()[0], -1.0);
        assert_abs_diff_eq!(basis.centres()[2], -1.0 + 2.0 / 9.0);
        assert_abs_diff_eq!(basis.centres()[19], 1.0);
        let mut out = [0.0; 10];
        basis.evaluate(&[1.0, 1.0], &mut out);
        assert_abs_diff_eq!(out[9], 1.0);
        // ‖(1,1) − (−1,−1)‖² = 8, 2σ² = 0.5 → exp(−16)
        assert_abs_diff_eq!(out[0], (-16.0f64).exp(), epsilon = 1e-18);
    }

    #[test]
    fn recurrence_matches_the_direct_formula() {
        for (n, p, sigma) in [(1, 10, 0.5), (2, 10, 0.5), (3, 7, 0.3), (2, 2, 2.0)] {
            let ladder = GaussianRbf::diagonal(n, p, -1.0, 1.0, sigma);
            let direct = GaussianRbf::from_centres(n, ladder.centres().to_vec(), sigma);
            assert!(ladder.ladder.is_some() && direct.ladder.is_none());
            let (mut a, mut b) = (vec![0.0; p], vec![0.0; p]);
            for k in 0..2000 {
                let x: Vec<f64> = (0..n).map(|j| 6.0 * ((k * 7 + j * 13) as f64 * 0.618).sin()).collect();
                ladder.evaluate(&x, &mut a);
                direct.evaluate(&x, &mut b);
                for m in 0..p {
                    // Both formulas carry a relative error of a few ulps times the exponent's magnitude.
                    let tolerance = 1e-14 * b[m] * (1.0 - b[m].max(1e-300).ln());
                    assert!((a[m] - b[m]).abs() <= tolerance.max(1e-300), "{x:?} {m}: {} vs {}", a[m], b[m]);
                }
            }
        }
    }

    /// The separable grid evaluation against the direct formula on the same centres, for grids of 1–3 axes.
    #[test]
    fn separable_grid_matches_the_direct_formula() {
        for (n, q, sigma) in [(1, 10, 0.5), (2, 10, 0.25), (2, 10, 2.0), (3, 4, 0.7), (2, 1, 1.0)] {
            let grid = GaussianRbf::grid(n, q, -1.0, 1.0, sigma);
            let direct = GaussianRbf::from_centres(n, grid.centres().to_vec(), sigma);
            assert!(grid.grid_levels.is_some() && direct.grid_levels.is_none());
            let p = grid.len();
            let (mut a, mut b) = (vec![0.0; p], vec![0.0; p]);
            for k in 0..2000 {
                let x: Vec<f64> = (0..n).map(|j| 4.0 * ((k * 7 + j * 13) as f64 * 0.618).sin()).collect();
                grid.evaluate(&x, &mut a);
                direct.evaluate(&x, &mut b);
                for m in 0..p {
                    let tolerance = 1e-14 * b[m] * (1.0 - b[m].max(1e-300).ln());
                    assert!((a[m] - b[m]).abs() <= tolerance.max(1e-300), "{x:?} {m}: {} vs {}", a[m], b[m]);
                }
            }
        }
        // Too many factors for the stack: the direct formula.
        assert!(GaussianRbf::grid(5, 13, -1.0, 1.0, 1.0).grid_levels.is_none());
    }

    #[test]
    fn grid_has_every_combination() {
        let basis = GaussianRbf::grid(2, 3, -1.0, 1.0, 1.0);
        assert_eq!(basis.len(), 9);
        let rows: Vec<&[f64]> = basis.centres().chunks(2).collect();
        assert!(rows.contains(&&[-1.0, 1.0][..]));
        assert!(rows.contains(&&[0.0, 0.0][..]));
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let basis = GaussianRbf::diagonal(3, 4, -1.0, 1.0, 0.7);
        let x = [0.2, -0.4, 0.9];
        let mut jac = vec![0.0; 12];
        assert!(basis.jacobian(&x, &mut jac));
        let h = 1e-6;
        for j in 0..3 {
            let mut plus = x;
            let mut minus = x;
            plus[j] += h;
            minus[j] -= h;
            let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
            basis.evaluate(&plus, &mut a);
            basis.evaluate(&minus, &mut b);
            for k in 0..4 {
                assert_abs_diff_eq!(jac[k * 3 + j], (a[k] - b[k]) / (2.0 * h), epsilon = 1e-8);
            }
        }
    }
}
