//! The integrators' arithmetic over the whole state between right-hand-side evaluations: RK4's stage combinations
//! and DP5's stages, scaled errors and continuous extension.
//!
//! On x86-64 each pass is compiled twice: for the baseline x86-64 (two `f64` per vector instruction, SSE2) and
//! with AVX (four), and [`StageArithmetic::detect`] picks one once per integrator from what the processor offers;
//! elsewhere there is the one compilation. The results are bit-identical: both compilations do the same IEEE
//! operations in the same order for each component (Rust never fuses a multiply and an add on its own, and AVX has
//! no other rounding), only more components per instruction. Written by hand rather than through a crate because
//! the passes are seven loops of a few lines and the dispatch is one flag; `std::arch::is_x86_feature_detected!`
//! does the detection.

/// Which compilation of the passes runs (see the module's documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct StageArithmetic {
    /// Whether the AVX compilation runs (read only on x86-64).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    wide: bool,
}

/// Defines `$name` as a pass whose body runs in its AVX compilation where [`StageArithmetic`] says so, and in the
/// baseline one otherwise. The body is written once, in an `#[inline(always)]` function that both wrappers inline.
macro_rules! pass {
    (
        $(#[$attribute:meta])*
        fn $name:ident $(<const $k:ident: usize>)? ($($argument:ident: $type:ty),* $(,)?) $body:block
    ) => {
        $(#[$attribute])*
        #[inline]
        pub(crate) fn $name $(<const $k: usize>)? (self, $($argument: $type),*) {
            #[inline(always)]
            fn body $(<const $k: usize>)? ($($argument: $type),*) $body
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx")]
            fn wide $(<const $k: usize>)? ($($argument: $type),*) {
                body $(::<$k>)? ($($argument),*)
            }
            #[cfg(target_arch = "x86_64")]
            if self.wide {
                // SAFETY: `wide` is true only where the processor has AVX (`StageArithmetic::detect`).
                return unsafe { wide $(::<$k>)? ($($argument),*) };
            }
            body $(::<$k>)? ($($argument),*)
        }
    };
}

impl StageArithmetic {
    /// The widest compilation this processor runs.
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        let wide = std::arch::is_x86_feature_detected!("avx");
        #[cfg(not(target_arch = "x86_64"))]
        let wide = false;
        Self { wide }
    }

    /// The baseline compilation, whatever the processor (for tests that compare the two).
    #[cfg(test)]
    fn baseline() -> Self {
        Self { wide: false }
    }

    pass! {
        /// `out_i = y_i + a k_i`.
        fn scaled_sum(out: &mut [f64], y: &[f64], a: f64, k: &[f64]) {
            let n = out.len();
            let (y, k) = (&y[..n], &k[..n]);
            for i in 0..n {
                out[i] = y[i] + a * k[i];
            }
        }
    }

    pass! {
        /// `out_i = y_i + h (c_1 k_1,i + c_2 k_2,i + … + c_K k_K,i)`, the sum taken left to right.
        fn stage<const K: usize>(out: &mut [f64], y: &[f64], h: f64, coefficients: &[f64; K], ks: [&[f64]; K]) {
            let n = out.len();
            let y = &y[..n];
            let ks = ks.map(|k| &k[..n]);
            for i in 0..n {
                out[i] = y[i] + h * combination(coefficients, &ks, i);
            }
        }
    }

    pass! {
        /// DP5's scaled errors: `out_i = h (Σ_j e_j k_j,i) / (atol + rtol max(|y_i|, |y_new,i|))`.
        fn scaled_errors(
            out: &mut [f64],
            y: &[f64],
            y_new: &[f64],
            h: f64,
            coefficients: &[f64; 6],
            ks: [&[f64]; 6],
            atol: f64,
            rtol: f64,
        ) {
            let n = out.len();
            let (y, y_new) = (&y[..n], &y_new[..n]);
            let ks = ks.map(|k| &k[..n]);
            for i in 0..n {
                let error = h * combination(coefficients, &ks, i);
                let scale = atol + rtol * y[i].abs().max(y_new[i].abs());
                out[i] = error / scale;
            }
        }
    }

    pass! {
        /// DP5's continuous extension in power form, `y(θ) = c_0 + c_1 θ + c_2 θ² + c_3 θ³ + c_4 θ⁴`, from the step
        /// `y → y_new` of length `h`, its first and last stages `k_1`, `k_7`, and `r5 = h Σ_j d_j k_j` over the
        /// stages `ks` = (k_1, k_3, …, k_7) (Hairer, Nørsett & Wanner's `DOPRI5`). `rows` holds the five
        /// coefficients' rows, each as long as `y`.
        fn continuous_extension(
            rows: [&mut [f64]; 5],
            y: &[f64],
            y_new: &[f64],
            h: f64,
            coefficients: &[f64; 6],
            ks: [&[f64]; 6],
        ) {
            let n = y.len();
            let y_new = &y_new[..n];
            let ks = ks.map(|k| &k[..n]);
            let [c0, c1, c2, c3, c4] = rows.map(|row| &mut row[..n]);
            for i in 0..n {
                let difference = y_new[i] - y[i];
                let spline = h * ks[0][i] - difference;
                let r4 = difference - h * ks[5][i] - spline;
                let r5 = h * combination(coefficients, &ks, i);
                c0[i] = y[i];
                c1[i] = difference + spline;
                c2[i] = -spline + r4 + r5;
                c3[i] = -r4 - 2.0 * r5;
                c4[i] = r5;
            }
        }
    }

    pass! {
        /// RK4's first combination: `stage_i = y0_i + a k_i` and `y_i = y0_i + b k_i`.
        fn two_sums(stage: &mut [f64], y: &mut [f64], y0: &[f64], k: &[f64], a: f64, b: f64) {
            let n = stage.len();
            let (y, y0, k) = (&mut y[..n], &y0[..n], &k[..n]);
            for i in 0..n {
                stage[i] = y0[i] + a * k[i];
                y[i] = y0[i] + b * k[i];
            }
        }
    }

    pass! {
        /// RK4's middle combinations: `y_i += b k_i` and `stage_i = y0_i + a k_i`.
        fn accumulate_and_stage(stage: &mut [f64], y: &mut [f64], y0: &[f64], k: &[f64], a: f64, b: f64) {
            let n = stage.len();
            let (y, y0, k) = (&mut y[..n], &y0[..n], &k[..n]);
            for i in 0..n {
                y[i] += b * k[i];
                stage[i] = y0[i] + a * k[i];
            }
        }
    }

    pass! {
        /// RK4's last combination: `y_i += b k_i`.
        fn accumulate(y: &mut [f64], k: &[f64], b: f64) {
            let n = y.len();
            let k = &k[..n];
            for i in 0..n {
                y[i] += b * k[i];
            }
        }
    }
}

/// `Σ_j c_j k_j,i`, left to right from `c_1 k_1,i` (each slice of `ks` at least `i + 1` long).
#[inline(always)]
fn combination<const K: usize>(coefficients: &[f64; K], ks: &[&[f64]; K], i: usize) -> f64 {
    let mut sum = coefficients[0] * ks[0][i];
    for j in 1..K {
        sum += coefficients[j] * ks[j][i];
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values that exercise rounding: irrational-looking, of mixed sign and magnitude, with a length that leaves a
    /// remainder after every vector width.
    fn values(seed: u64, n: usize) -> Vec<f64> {
        let mut state = seed;
        (0..n)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
                (unit - 0.4) * 10f64.powi((state % 7) as i32 - 3)
            })
            .collect()
    }

    /// Both compilations give the same bits as the expressions written out per component, on every pass (on a
    /// processor without AVX, `detect` is the baseline and the comparison is of the baseline alone; the call sites
    /// in RK4 and DP5 are checked by the golden outputs).
    #[test]
    fn every_compilation_matches_the_written_out_arithmetic() {
        let n = 53;
        let [y, y_new, k1, k2, k3, k4, k5, k6] = std::array::from_fn(|s| values(s as u64 + 1, n));
        let (h, a, b) = (0.013_7, 0.4_1, -1.7_3);
        let c = [0.3, -1.1, 2.7, 0.05, -0.9, 1.3];
        let ks = [&k1[..], &k2, &k3, &k4, &k5, &k6];
        for arithmetic in [StageArithmetic::baseline(), StageArithmetic::detect()] {
            let mut out = vec![0.0; n];
            arithmetic.scaled_sum(&mut out, &y, a, &k1);
            for i in 0..n {
                assert_eq!(out[i].to_bits(), (y[i] + a * k1[i]).to_bits());
            }
            arithmetic.stage::<2>(&mut out, &y, h, &[c[0], c[1]], [&k1, &k2]);
            for i in 0..n {
                assert_eq!(out[i].to_bits(), (y[i] + h * (c[0] * k1[i] + c[1] * k2[i])).to_bits());
            }
            arithmetic.stage::<4>(&mut out, &y, h, &[c[0], c[1], c[2], c[3]], [&k1, &k2, &k3, &k4]);
            for i in 0..n {
                let expected = y[i] + h * (c[0] * k1[i] + c[1] * k2[i] + c[2] * k3[i] + c[3] * k4[i]);
                assert_eq!(out[i].to_bits(), expected.to_bits());
            }
            arithmetic.stage::<5>(&mut out, &y, h, &[c[0], c[1], c[2], c[3], c[4]], [&k1, &k2, &k3, &k4, &k5]);
            for i in 0..n {
                let sum = c[0] * k1[i] + c[1] * k2[i] + c[2] * k3[i] + c[3] * k4[i] + c[4] * k5[i];
                assert_eq!(out[i].to_bits(), (y[i] + h * sum).to_bits());
            }
            arithmetic.scaled_errors(&mut out, &y, &y_new, h, &c, ks, 1e-9, 1e-6);
            for i in 0..n {
                let error =
                    h * (c[0] * k1[i] + c[1] * k2[i] + c[2] * k3[i] + c[3] * k4[i] + c[4] * k5[i] + c[5] * k6[i]);
                let expected = error / (1e-9 + 1e-6 * y[i].abs().max(y_new[i].abs()));
                assert_eq!(out[i].to_bits(), expected.to_bits());
            }
            let mut dense = vec![0.0; 5 * n];
            let (r0, rest) = dense.split_at_mut(n);
            let (r1, rest) = rest.split_at_mut(n);
            let (r2, rest) = rest.split_at_mut(n);
            let (r3, r4) = rest.split_at_mut(n);
            arithmetic.continuous_extension([r0, r1, r2, r3, r4], &y, &y_new, h, &c, ks);
            for i in 0..n {
                let difference = y_new[i] - y[i];
                let spline = h * k1[i] - difference;
                let r4 = difference - h * k6[i] - spline;
                let r5 = h * (c[0] * k1[i] + c[1] * k2[i] + c[2] * k3[i] + c[3] * k4[i] + c[4] * k5[i] + c[5] * k6[i]);
                let expected = [y[i], difference + spline, -spline + r4 + r5, -r4 - 2.0 * r5, r5];
                for (j, value) in expected.iter().enumerate() {
                    assert_eq!(dense[j * n + i].to_bits(), value.to_bits());
                }
            }
            let (mut stage, mut sum) = (vec![0.0; n], y_new.clone());
            arithmetic.two_sums(&mut stage, &mut sum, &y, &k1, a, b);
            for i in 0..n {
                assert_eq!(stage[i].to_bits(), (y[i] + a * k1[i]).to_bits());
                assert_eq!(sum[i].to_bits(), (y[i] + b * k1[i]).to_bits());
            }
            let before = sum.clone();
            arithmetic.accumulate_and_stage(&mut stage, &mut sum, &y, &k2, a, b);
            for i in 0..n {
                assert_eq!(sum[i].to_bits(), (before[i] + b * k2[i]).to_bits());
                assert_eq!(stage[i].to_bits(), (y[i] + a * k2[i]).to_bits());
            }
            let before = sum.clone();
            arithmetic.accumulate(&mut sum, &k3, b);
            for i in 0..n {
                assert_eq!(sum[i].to_bits(), (before[i] + b * k3[i]).to_bits());
            }
        }
    }
}
