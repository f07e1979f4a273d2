//! Lipschitz estimates against constants known in closed form.

use resilient_bounds::lipschitz::{central_gradient, central_jacobian, lipschitz_euclidean, lipschitz_sum_norm};
use resilient_bounds::{SamplingSettings, StateBox};
use resilient_controller::{Basis, GaussianRbf};
use resilient_test_support::suprema::sup_u_abs_sin_u;

/// The estimate is within 1e-6 relative of the true constant and never above it. The estimate is the norm of an
/// exactly computed gradient at a point of the box, so only the rounding of that evaluation (a few ulps) could
/// put it above the supremum.
fn assert_estimates(estimate: f64, truth: f64, what: &str) {
    assert!((estimate - truth).abs() <= 1e-6 * truth, "{what}: estimate {estimate}, true {truth}");
    assert!(estimate <= truth * (1.0 + 4.0 * f64::EPSILON), "{what}: estimate {estimate} above the true {truth}");
}

fn interval(low: f64, high: f64) -> StateBox {
    StateBox::new(vec![low], vec![high]).unwrap()
}

#[test]
fn linear_maps() {
    let settings = SamplingSettings::default();
    // f(x) = a·x: ∇f = a everywhere, L = ‖a‖_∞ = 3.25.
    let a = [0.5, -3.25, 2.0];
    let region = StateBox::new(vec![-1.0, 0.0, 5.0], vec![2.0, 0.5, 9.0]).unwrap();
    let exact = lipschitz_sum_norm(&region, &settings, |_, g| g.copy_from_slice(&a)).unwrap();
    assert_eq!(exact.value, 3.25);
    assert!(region.contains(&exact.point));
    let f = |x: &[f64]| a.iter().zip(x).map(|(a, x)| a * x).sum::<f64>();
    let differences = lipschitz_sum_norm(&region, &settings, |x, g| central_gradient(f, x, g)).unwrap();
    assert!((differences.value - 3.25).abs() < 1e-6 * 3.25, "{}", differences.value);
    // f(x) = A x with A = [[3, 0], [4, 5]]: AᵀA = [[25, 20], [20, 25]], eigenvalues 45 and 5, L = √45.
    let matrix = [3.0, 0.0, 4.0, 5.0];
    let plane = StateBox::symmetric(2, 10.0).unwrap();
    let spectral = lipschitz_euclidean(&plane, &settings, 2, |_, j| j.copy_from_slice(&matrix)).unwrap();
    assert!((spectral.value - 45f64.sqrt()).abs() < 1e-14);
    let map = |x: &[f64], out: &mut [f64]| {
        out[0] = 3.0 * x[0];
        out[1] = 4.0 * x[0] + 5.0 * x[1];
    };
    let differences = lipschitz_euclidean(&plane, &settings, 2, |x, j| central_jacobian(map, 2, x, j)).unwrap();
    assert!((differences.value - 45f64.sqrt()).abs() < 1e-6 * 45f64.sqrt());
    // A 3 × 2 map B = [[1, 2], [2, 4], [0, 0]] = (1, 2, 0)ᵀ(1, 2): rank one, ‖B‖₂ = √5 · √5 = 5.
    let tall = [1.0, 2.0, 2.0, 4.0, 0.0, 0.0];
    let rank_one = lipschitz_euclidean(&plane, &settings, 3, |_, j| j.copy_from_slice(&tall)).unwrap();
    assert!((rank_one.value - 5.0).abs() < 1e-14);
}

#[test]
fn sine() {
    let settings = SamplingSettings::default();
    let derivative = |x: &[f64], g: &mut [f64]| g[0] = x[0].cos();
    // sup |cos x| over an interval: 1 when it holds a multiple of π, otherwise the end nearer one.
    for (low, high, truth) in [
        (-1.0, 2.0, 1.0),
        (0.5, 2.0, 0.5f64.cos()),
        (1.0, 1.4, 1f64.cos()),
        (2.0, 4.0, 1.0),
        (1.7, 2.1, -(2.1f64.cos())),
    ] {
        let estimate = lipschitz_sum_norm(&interval(low, high), &settings, derivative).unwrap();
        assert_estimates(estimate.value, truth, &format!("sin on [{low}, {high}]"));
        let differences =
            lipschitz_sum_norm(&interval(low, high), &settings, |x, g| central_gradient(|y| y[0].sin(), x, g)).unwrap();
        assert!((differences.value - truth).abs() < 1e-6 * truth);
    }
    // f(x) = sin x1 + 0.5 x2 on [1.2, 1.5] × [−1, 1]: ‖∇f‖_∞ = max(|cos x1|, 0.5) = max(cos 1.2, 0.5) = 0.5.
    let region = StateBox::new(vec![1.2, -1.0], vec![1.5, 1.0]).unwrap();
    let estimate = lipschitz_sum_norm(&region, &settings, |x, g| {
        g[0] = x[0].cos();
        g[1] = 0.5;
    })
    .unwrap();
    assert_eq!(estimate.value, 0.5);
}

#[test]
fn gaussian_radial_basis_vectors() {
    let settings = SamplingSettings::default();
    // One Gaussian π(x) = exp(−r²/(2σ²)), r = ‖x − c‖: ∇π = −π (x − c)/σ², ‖∇π‖₂ = (r/σ²) e^{−r²/(2σ²)}, whose
    // derivative in r vanishes at r = σ: L = e^{−1/2}/σ, whatever the dimension, once the box reaches r = σ.
    let sigma = 0.5;
    let single = GaussianRbf::from_centres(2, vec![0.3, -0.2], sigma);
    let plane = StateBox::symmetric(2, 2.0).unwrap();
    let truth = (-0.5f64).exp() / sigma;
    let estimate = lipschitz_euclidean(&plane, &settings, 1, |x, j| {
        single.jacobian(x, j);
    })
    .unwrap();
    assert_estimates(estimate.value, truth, "one Gaussian in 2D");
    // Three copies of one centre: J = (g, g, g)ᵀ has rank one, ‖J‖₂ = √3 ‖g‖: L = √3 e^{−1/2}/σ.
    let sigma = 0.7;
    let copies = GaussianRbf::from_centres(2, vec![0.1, 0.1, 0.1, 0.1, 0.1, 0.1], sigma);
    let estimate = lipschitz_euclidean(&plane, &settings, 3, |x, j| {
        copies.jacobian(x, j);
    })
    .unwrap();
    assert_estimates(estimate.value, 3f64.sqrt() * (-0.5f64).exp() / sigma, "three equal centres");
    // Three centres 20σ apart in 1D: ‖J‖₂² = Σ_k π_k'(x)². Near a maximiser (distance σ from one centre) the other
    // two are at least 19σ away, so their share of ‖J‖₂² is below (38 e^{−180.5}/σ)², about 10^−154 of the
    // leading term: the vector's constant is e^{−1/2}/σ to every digit f64 has.
    let sigma = 0.5;
    let spaced = GaussianRbf::from_centres(1, vec![0.0, 10.0, 20.0], sigma);
    let line = interval(-1.0, 21.0);
    let estimate = lipschitz_euclidean(&line, &settings, 3, |x, j| {
        spaced.jacobian(x, j);
    })
    .unwrap();
    assert_estimates(estimate.value, (-0.5f64).exp() / sigma, "three spaced centres");
    // Central differences of the basis itself reach the same constant.
    let differences =
        lipschitz_euclidean(&line, &settings, 3, |x, j| central_jacobian(|y, out| spaced.evaluate(y, out), 3, x, j))
            .unwrap();
    assert!((differences.value - (-0.5f64).exp() / sigma).abs() < 1e-6 * (-0.5f64).exp() / sigma);
}

#[test]
fn the_constant_of_cos_half_exp_grows_with_the_box() {
    // f(x) = cos(0.5 e^x): f'(x) = −0.5 e^x sin(0.5 e^x), so with u = 0.5 e^x (increasing in x) the constant over
    // [−b, b] is sup u |sin u| over u ∈ [0.5 e^{−b}, 0.5 e^b].
    let settings = SamplingSettings::default();
    let derivative = |x: &[f64], g: &mut [f64]| {
        let u = 0.5 * x[0].exp();
        g[0] = -u * u.sin();
    };
    let mut previous = 0.0;
    for b in [0.5f64, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5] {
        let truth = sup_u_abs_sin_u(0.5 * (-b).exp(), 0.5 * b.exp());
        let estimate = lipschitz_sum_norm(&interval(-b, b), &settings, derivative).unwrap();
        assert_estimates(estimate.value, truth, &format!("cos(0.5 e^x) on [−{b}, {b}]"));
        assert!(estimate.value > previous, "b = {b}: {} does not grow past {previous}", estimate.value);
        previous = estimate.value;
    }
    // b = 1: u ≤ e/2 ≈ 1.359 lies before the first critical point (≈ 2.029), so the constant sits at the right
    // end: (e/2) sin(e/2) ≈ 1.3288.
    let half_e = 0.5 * std::f64::consts::E;
    let estimate = lipschitz_sum_norm(&interval(-1.0, 1.0), &settings, derivative).unwrap();
    assert_estimates(estimate.value, half_e * half_e.sin(), "b = 1");
    assert!((estimate.value - 1.3288).abs() < 1e-4);
    // b = 3: u reaches e³/2 ≈ 10.04, past the third critical point (≈ 7.979), where g ≈ 7.917 beats the end.
    let truth = sup_u_abs_sin_u(0.5 * (-3f64).exp(), 0.5 * 3f64.exp());
    assert!((truth - 7.917).abs() < 1e-3 && truth > 0.5 * 3f64.exp() * (0.5 * 3f64.exp()).sin().abs());
}
