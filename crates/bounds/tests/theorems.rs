//! Theorems 1 and 2 against hand-computed values, log space against direct evaluation, monotonicity.

use resilient_bounds::{Bound, BoundInputs, LipschitzConstants};

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A made-up input set chosen so that w2² + 8E/(M n_m) is a perfect square (E = c_m(λ̄L_Ω + θ̄L_π)):
/// M = 2, n = (1, 2), γ = 1.5, c_m = 2.5, b_m = 2.25, L_α = 2.45, L_β = 0.5, L_π = 2, L_Ω = 1, θ̄ = 2, λ̄ = 1,
/// ϑ = (2, 1), z_1(0) = (1), z_2(0) = (2, −2).
fn made_up() -> BoundInputs {
    BoundInputs {
        gain: 1.5,
        c_max: 2.5,
        b_max: 2.25,
        lipschitz: LipschitzConstants { alpha: 2.45, beta: 0.5, pi: 2.0, omega: 1.0 },
        theta_bar: 2.0,
        lambda_bar: 1.0,
        vartheta: vec![2.0, 1.0],
        initial_errors: vec![vec![1.0], vec![2.0, -2.0]],
        durations: vec![0.0, 0.1, 10.0],
    }
}

#[test]
fn theorem_1_by_hand() {
    // shared = c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + M L_β) = 2.5 (2.45 + 12 + 3 + 1) = 2.5 · 18.45 = 46.125
    // w1 = 46.125 + 3·1.5 + 4 + 2.25 = 56.875;  w2 = 46.125 + 1.5 + 2.25 = 49.875
    // E = c_m(λ̄L_Ω + θ̄L_π) = 2.5 (1 + 4) = 12.5;  8E/(M n_m) = 100/4 = 25
    // √(w2² + 25) = √(2487.515625 + 25) = √2512.515625 = 50.125
    // w3 = (50.125 − 49.875) / (4 · 12.5) = 0.25 / 50 = 0.005
    // t_d* = ln((w1 w3 + w1)/(w2 w3 + w1)) / (w1 − w2) = ln(57.159375 / 57.124375) / 7
    let inputs = made_up();
    assert_eq!(inputs.subsystem_count(), 2);
    assert_eq!(inputs.max_order(), 2);
    let bound = inputs.duration_bound().unwrap();
    assert_eq!(bound.w1, 56.875);
    assert_eq!(bound.w2, 49.875);
    assert!(relative(bound.w3, 0.005) < 1e-14, "{}", bound.w3);
    assert!(!bound.estimator_limit);
    let expected = (57.159375f64 / 57.124375).ln() / 7.0;
    let t_d = bound.t_d_bound.value().unwrap();
    assert!(relative(t_d, expected) < 1e-12, "{t_d} vs {expected}");
    assert!((expected - 8.7502e-5).abs() < 1e-9);
    assert_eq!(bound.holds(8.75e-5), Some(true));
    assert_eq!(bound.holds(8.76e-5), Some(false));
}

#[test]
fn w3_without_estimator_terms_is_the_limit() {
    // With L_π = L_Ω = 0 eq. 21 reads 0/0; w3 solves 2E w3² + w2 w3 = 1/(M n_m) with E = 0: w3 = 1/(M n_m w2).
    // shared = 2.5 (2.45 + 1) = 8.625, w2 = 8.625 + 1.5 + 2.25 = 12.375, w3 = 1/(4 · 12.375).
    let mut inputs = made_up();
    inputs.lipschitz.pi = 0.0;
    inputs.lipschitz.omega = 0.0;
    let bound = inputs.duration_bound().unwrap();
    assert!(bound.estimator_limit);
    assert!(relative(bound.w3, 1.0 / (4.0 * 12.375)) < 1e-15);
    // The rationalised form agrees with the printed one where the latter is well conditioned.
    for l_pi in [1e-3, 0.1, 2.0, 50.0] {
        let mut inputs = made_up();
        inputs.lipschitz.pi = l_pi;
        let bound = inputs.duration_bound().unwrap();
        let e = 2.5 * (1.0 + 2.0 * l_pi);
        let printed = ((bound.w2 * bound.w2 + 8.0 * e / 4.0).sqrt() - bound.w2) / (4.0 * e);
        assert!(relative(bound.w3, printed) < 1e-9, "L_π = {l_pi}: {} vs {printed}", bound.w3);
    }
}

#[test]
fn theorem_2_by_hand() {
    // s_1 = max(½·1², 2) = 2 (ϑ wins), s_2 = max(½(4 + 4), 1) = 4 (z wins); Σ s = 6
    // Σ √(2 n_i s_i) = √(2·1·2) + √(2·2·4) = 2 + 4 = 6
    // ρ1 = c_m(L_α + 4θ̄L_π + 4λ̄L_Ω + M L_β) + 3γ + b_m + 2 = 2.5 (2.45 + 16 + 4 + 1) + 4.5 + 2.25 + 2 = 67.375
    // ρ2 = c_m·6·(L_α + 3θ̄L_π + 3λ̄L_Ω) + 6(γ + b_m + M L_β c_m) = 15 · 17.45 + 6 · 6.25 = 261.75 + 37.5 = 299.25
    // κ = 6 + 299.25/67.375
    // t_r*(t_d) = (½(κ e^{ρ1 t_d} − ρ2/ρ1)² − 6) / (2 · 1.5 · 3)
    let bound = made_up().resting_bound().unwrap();
    assert_eq!(bound.s, vec![2.0, 4.0]);
    assert_eq!(bound.s_sum, 6.0);
    assert_eq!(bound.root_sum, 6.0);
    assert!(relative(bound.rho1, 67.375) < 1e-15);
    assert!(relative(bound.rho2, 299.25) < 1e-15);
    let kappa = 6.0 + 299.25 / 67.375;
    assert!(relative(bound.kappa, kappa) < 1e-15);
    // t_d = 0: κ − ρ2/ρ1 = 6, ½·36 − 6 = 12, 12/9 = 4/3.
    let t_r0 = bound.required[0].value().unwrap();
    assert!(relative(t_r0, 4.0 / 3.0) < 1e-12, "{t_r0}");
    // t_d = 0.1.
    let x: f64 = kappa * (67.375f64 * 0.1).exp() - 299.25 / 67.375;
    let expected = (0.5 * x * x - 6.0) / 9.0;
    assert!(relative(bound.required[1].value().unwrap(), expected) < 1e-12);
    assert!(relative(bound.required_resting_time_direct(0.1).unwrap(), expected) < 1e-14);
    // t_d = 10: e^{673.75} squared overflows f64; the subtractions are below f64's resolution there, so
    // log10 t_r* = (2 (ln κ + 673.75) − ln 2 − ln 9) / ln 10 (≈ 586.0).
    assert_eq!(bound.required_resting_time_direct(10.0), None);
    let expected_log10 = (2.0 * (kappa.ln() + 673.75) - 2f64.ln() - 9f64.ln()) / 10f64.ln();
    let log10 = bound.required[2].log10().unwrap();
    assert!((log10 - expected_log10).abs() < 1e-12, "{log10} vs {expected_log10}");
    assert!((585.0..587.0).contains(&log10));
    assert_eq!(bound.required[2].value(), None);
    assert!(bound.required[2].to_string().contains("× 10^58"), "{}", bound.required[2]);
    // Resting times against the bound.
    assert_eq!(bound.holds(0.0, 1.4), Some(true));
    assert_eq!(bound.holds(0.0, 1.3), Some(false));
    assert_eq!(bound.holds(10.0, 1e300), Some(false));
}

#[test]
fn log_space_agrees_with_direct_evaluation_where_both_are_finite() {
    let mut compared = 0;
    for (scale, gain, vartheta) in [(0.1, 1.2, 0.5), (1.0, 1.5, 1.0), (3.0, 4.0, 20.0), (0.0, 1.01, 1e-3)] {
        let mut inputs = made_up();
        inputs.gain = gain;
        inputs.vartheta = vec![vartheta, 2.0 * vartheta];
        inputs.lipschitz = LipschitzConstants { alpha: 2.0 * scale, beta: scale, pi: 0.5 * scale, omega: scale };
        let bound = inputs.resting_bound().unwrap();
        for k in 0..60 {
            let t_d = 0.05 * k as f64;
            let Some(direct) = bound.required_resting_time_direct(t_d) else { continue };
            match bound.required_resting_time(t_d) {
                Bound::Positive(m) => {
                    assert!(direct > 0.0);
                    // Absolute 1e-12 in log10 is a relative 2.3e-12 in the value.
                    assert!((m.log10() - direct.log10()).abs() < 1e-12, "t_d = {t_d}: {} vs {direct}", m.log10());
                    compared += 1;
                }
                other => assert!(direct <= 0.0, "t_d = {t_d}: {other} but direct {direct}"),
            }
        }
    }
    assert!(compared > 100, "{compared}");
}

#[test]
fn no_resting_time_is_needed_when_the_bound_is_not_positive() {
    // M = 1, n = 1, z(0) = 0, ϑ = 1, t_d = 0: s = 1, √(2 s) = √2, X = √2, ½X² − s = 0: eq. 91 asks t_r ≥ 0.
    let inputs = BoundInputs {
        gain: 2.0,
        c_max: 1.0,
        b_max: 0.0,
        lipschitz: LipschitzConstants { alpha: 1.0, beta: 0.0, pi: 0.0, omega: 0.0 },
        theta_bar: 1.0,
        lambda_bar: 1.0,
        vartheta: vec![1.0],
        initial_errors: vec![vec![0.0]],
        durations: vec![0.0],
    };
    let bound = inputs.resting_bound().unwrap();
    match &bound.required[0] {
        Bound::NotPositive { reason } => {
            assert!(reason.contains("any resting time"));
            assert_eq!(bound.holds(0.0, 0.0), Some(true));
            assert_eq!(bound.holds(0.0, -1.0), None);
        }
        // Rounding of √2² may leave a value of order 1e-16 instead of 0.
        Bound::Positive(m) => assert!(m.log10() < -14.0, "{m}"),
        other => panic!("{other}"),
    }
}

#[test]
fn the_duration_bound_decreases_as_any_lipschitz_constant_grows() {
    let base = made_up();
    let setters: [fn(&mut LipschitzConstants, f64); 4] =
        [|l, v| l.alpha = v, |l, v| l.beta = v, |l, v| l.pi = v, |l, v| l.omega = v];
    for (index, set) in setters.iter().enumerate() {
        let mut previous = f64::INFINITY;
        for value in [0.0, 0.01, 0.1, 1.0, 3.0, 10.0, 100.0, 1e4] {
            let mut inputs = base.clone();
            set(&mut inputs.lipschitz, value);
            let t_d = inputs.duration_bound().unwrap().t_d_bound.value().unwrap();
            assert!(t_d < previous, "constant {index}: t_d*({value}) = {t_d} is not below {previous}");
            previous = t_d;
        }
    }
}

#[test]
fn bad_inputs_name_the_field() {
    type Change = fn(&mut BoundInputs);
    let cases: Vec<(Change, &str)> = vec![
        (|i| i.gain = 0.0, "`gamma`"),
        (|i| i.gain = f64::NAN, "`gamma`"),
        (|i| i.lipschitz.beta = -1.0, "`L_beta`"),
        (|i| i.lipschitz.pi = f64::INFINITY, "`L_pi`"),
        (|i| i.theta_bar = -0.5, "`theta_bar`"),
        (|i| i.vartheta = vec![1.0], "`vartheta`"),
        (|i| i.vartheta = vec![1.0, 0.0], "`vartheta`"),
        (|i| i.initial_errors = vec![], "`z0`"),
        (|i| i.initial_errors[1] = vec![], "`z0`"),
        (|i| i.durations = vec![-1.0], "`t_d`"),
        (|i| i.c_max = f64::NAN, "`c_m`"),
    ];
    for (change, field) in cases {
        let mut inputs = made_up();
        change(&mut inputs);
        let message = inputs.duration_bound().unwrap_err().to_string();
        assert!(message.contains(field), "{message} should name {field}");
        assert!(inputs.resting_bound().is_err());
    }
    let mut inputs = made_up();
    inputs.lipschitz.alpha = 1e308;
    let message = inputs.duration_bound().unwrap_err().to_string();
    assert!(message.contains("w1") && message.contains("too large"), "{message}");
}
