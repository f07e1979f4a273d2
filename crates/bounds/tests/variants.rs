//! The variants of the bounds (docs/bounds.md): hand-derived constants on a 3-node path and on the paper's case,
//! the tightened variants never looser than the printed one (proptest over random graphs), the attacked variant
//! never looser than the topology variant, and how t_d* scales with M on rings.

use proptest::prelude::*;
use resilient_bounds::{
    AnalysisOptions, BoundInputs, Coupling, Interconnection, LipschitzConstants, LipschitzOverrides, Variant,
    VariantWindowInput, analyse, variant_bounds,
};
use resilient_cases::PaperScenario;

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The path 1 — 2 — 3 (N_1 = {2}, N_2 = {1, 3}, N_3 = {2}), L_β = (1, 2, 0.5), n = (1, 1, 2), γ_i = (1.5, 2, 1.5),
/// c_m = 2.5, b_m = 2.25, L_α = 2.45, L_π = 2, L_Ω = 1, θ̄ = 2, λ̄ = 1, ϑ_i = 1, z(0) = (1), (2), (2, −2).
fn path() -> (BoundInputs, Vec<f64>, Interconnection) {
    let inputs = BoundInputs {
        gain: 1.5,
        c_max: 2.5,
        b_max: 2.25,
        lipschitz: LipschitzConstants { alpha: 2.45, beta: 2.0, pi: 2.0, omega: 1.0 },
        theta_bar: 2.0,
        lambda_bar: 1.0,
        vartheta: vec![1.0; 3],
        initial_errors: vec![vec![1.0], vec![2.0], vec![2.0, -2.0]],
        durations: vec![0.01],
    };
    let graph = Interconnection::new(&[vec![1], vec![0, 2], vec![1]], Some(vec![1.0, 2.0, 0.5]), 2.0).unwrap();
    (inputs, vec![1.5, 2.0, 1.5], graph)
}

#[test]
fn d_beta_on_a_path_by_hand() {
    let (_, _, graph) = path();
    // Channel 1 is read by 2 (L_β2 = 2), channel 2 by 1 and 3 (1 + 0.5), channel 3 by 2 (2).
    assert_eq!([graph.channel_weight(0), graph.channel_weight(1), graph.channel_weight(2)], [2.0, 1.5, 2.0]);
    assert_eq!(graph.propagation(None), 2.0);
    assert_eq!(graph.propagation(Some(&[1])), 1.5);
    assert_eq!(graph.propagation(Some(&[])), 0.0);
    // Eq. 88: the largest L_βi over the readers of an attacked channel.
    assert_eq!(graph.lyapunov(None), 2.0);
    assert_eq!(graph.lyapunov(Some(&[1])), 1.0);
    assert_eq!(graph.lyapunov(Some(&[0])), 2.0);
    // Without per-reader constants: d_out(j) L_β.
    let given = Interconnection::new(&[vec![1], vec![0, 2], vec![1]], None, 2.0).unwrap();
    assert_eq!(given.propagation(None), 4.0);
    assert_eq!(given.propagation(Some(&[0])), 2.0);
    assert_eq!(given.lyapunov(Some(&[1])), 2.0);
}

#[test]
fn attacked_constants_on_a_path_by_hand() {
    let (inputs, gains, graph) = path();
    let windows = [VariantWindowInput { channels: vec![1], duration: 0.01, resting_time: None }];
    let attacked = variant_bounds(Variant::Attacked, &inputs, &gains, &graph, &windows, None).unwrap();
    let w = &attacked.windows[0];
    // B_h = {channel 2}: D_β = 1.5, eq. 88 multiplier max(L_β1, L_β3) = 1; γ⁺ = 2, γ⁻ = 1.5.
    assert_eq!(
        w.coupling,
        Coupling { gain_growth: 2.0, gain_decay: 1.5, propagation: 1.5, lyapunov: 1.0, mended_rho1: true }
    );
    // c_m(L_α + 3θ̄L_π + 3λ̄L_Ω) = 2.5 (2.45 + 12 + 3) = 43.625; + c_m D_β = 3.75 → 47.375.
    // w1 = 47.375 + 3·2 + 4 + 2.25 = 59.625, w2 = 47.375 + 2 + 2.25 = 51.625, w2 (eq. 89) = 43.625 + 2.5 + 4.25.
    assert_eq!(w.duration.w1, 59.625);
    assert_eq!(w.duration.w2, 51.625);
    assert_eq!(w.duration.w2_eq89, 50.375);
    // w3: the positive root of 2E w3² + 50.375 w3 = 1/(M n_m) = 1/6, E = c_m(λ̄L_Ω + θ̄L_π) = 12.5.
    let w3: f64 = ((50.375f64 * 50.375 + 8.0 * 12.5 / 6.0).sqrt() - 50.375) / (4.0 * 12.5);
    assert!(relative(w.duration.w3, w3) < 1e-10, "{} vs {w3}", w.duration.w3);
    assert!((2.0 * 12.5 * w3 * w3 + 50.375 * w3 - 1.0 / 6.0).abs() < 1e-15);
    let t_d = ((59.625 * w3 + 59.625) / (51.625 * w3 + 59.625)).ln() / 8.0;
    assert!(relative(w.duration.t_d_bound.value().unwrap(), t_d) < 1e-9);
    // ρ1 (mended) = c_m(L_α + 5θ̄L_π + 5λ̄L_Ω + D_β) + 3γ⁺ + b_m + 2 = 2.5 · 28.95 + 10.25 = 82.625.
    assert!(relative(w.resting.rho1, 82.625) < 1e-15);
    // s = (1, 2, 4), Σ√(2 n_i s_i) = √2 + 2 + 4; ρ2 = that × (43.625 + 2 + 2.25 + 1.5 · 2.5) = × 51.625.
    let root_sum = 2f64.sqrt() + 6.0;
    assert!(relative(w.resting.rho2, root_sum * 51.625) < 1e-15);
    let kappa = root_sum + root_sum * 51.625 / 82.625;
    assert!(relative(w.resting.kappa, kappa) < 1e-15);
    // Eq. 91 with γ⁻ = 1.5 and Σ ϑ_i = 3, Σ s_i = 7.
    let x = kappa * (82.625f64 * 0.01).exp() - root_sum * 51.625 / 82.625;
    let t_r = (0.5 * x * x - 7.0) / (2.0 * 1.5 * 3.0);
    let got = w.required_resting_time.value().unwrap();
    assert!(relative(got, t_r) < 1e-12, "{got} vs {t_r}");
    // The printed theorems on the same inputs: M L_β = 6, γ = 1.5 everywhere, ρ1 with 4θ̄L_π + 4λ̄L_Ω.
    let paper = variant_bounds(Variant::Paper, &inputs, &gains, &graph, &windows, None).unwrap();
    assert_eq!(paper.duration.w1, 43.625 + 15.0 + 4.5 + 4.0 + 2.25);
    assert_eq!(paper.duration.w2, 43.625 + 15.0 + 1.5 + 2.25);
    assert_eq!(paper.duration.w2_eq89, paper.duration.w2);
    assert!(relative(paper.resting.rho1, 2.5 * (2.45 + 16.0 + 4.0 + 6.0) + 4.5 + 2.25 + 2.0) < 1e-15);
    assert_eq!(paper.duration, inputs.duration_bound().unwrap());
    assert!(w.duration.t_d_bound.value().unwrap() > paper.duration.t_d_bound.value().unwrap());
}

#[test]
fn the_initial_ratio_mends_eq_85() {
    // Eq. 84 from r0 > 0: t_d*(r0) = ln[(1 + w3)(w1 + w2 r0)/((w1 + w2 w3)(1 + r0))] / (w1 − w2).
    let (inputs, _, _) = path();
    let bound = inputs.duration_bound().unwrap();
    let (w1, w2, w3) = (bound.w1, bound.w2, bound.w3);
    assert_eq!(bound.t_d_bound_from_ratio(0.0), bound.t_d_bound);
    let r0 = w3 / 2.0;
    let expected = ((1.0 + w3) * (w1 + w2 * r0) / ((w1 + w2 * w3) * (1.0 + r0))).ln() / (w1 - w2);
    assert!(relative(bound.t_d_bound_from_ratio(r0).value().unwrap(), expected) < 1e-9);
    // The solution of ṙ = (1 + r)(w1 + w2 r) from r0 reaches w3 at that time (RK4, 10⁴ steps).
    let steps = 10_000;
    let h = expected / steps as f64;
    let f = |r: f64| (1.0 + r) * (w1 + w2 * r);
    let mut r = r0;
    for _ in 0..steps {
        let (k1, k2) = (f(r), f(r + 0.5 * h * f(r)));
        let k3 = f(r + 0.5 * h * k2);
        let k4 = f(r + h * k3);
        r += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    assert!(relative(r, w3) < 1e-8, "{r} vs {w3}");
    assert!(bound.t_d_bound_from_ratio(w3).value().is_none());
    assert!(bound.t_d_bound_from_ratio(2.0 * w3).value().is_none());
}

#[test]
fn the_paper_case_under_each_variant() {
    let scenario = PaperScenario::BoundedDuration.scenario();
    let options = AnalysisOptions { check_run: false, ..AnalysisOptions::default() };
    let report = analyse(&scenario, &options).unwrap();
    let network = scenario.system().network();
    // The four pendulums form the path 1 — 2 — 3 — 4.
    let neighbours: Vec<Vec<u32>> = (0..4).map(|i| network.neighbours(i).to_vec()).collect();
    assert_eq!(neighbours, vec![vec![1], vec![0, 2], vec![1, 3], vec![2]]);
    let l: Vec<f64> = report.lipschitz.beta.subsystems.iter().map(|s| s.value).collect();
    let names: Vec<Variant> = report.variants.iter().map(|v| v.variant).collect();
    assert_eq!(names, Variant::ALL);
    let [paper, topology, attacked] = [&report.variants[0], &report.variants[1], &report.variants[2]];
    // The printed variant is the report's own constants.
    assert_eq!(paper.duration, report.duration);
    assert_eq!(paper.resting.rho1, report.resting.rho1);
    assert_eq!(paper.coupling.propagation, 4.0 * report.lipschitz.beta.value);
    // Channel 2 is read by 1 and 3, channel 3 by 2 and 4: D_β = max(L_β1 + L_β3, L_β2 + L_β4) (issue: 18.3 against
    // M L_β = 69.2); eq. 88: max_i L_βi = L_β.
    let d_beta = (l[0] + l[2]).max(l[1] + l[3]).max(l[1]).max(l[2]);
    assert_eq!(topology.coupling.propagation, d_beta);
    assert!((d_beta - 18.31).abs() < 0.01 && (paper.coupling.propagation - 69.23).abs() < 0.01);
    assert_eq!(topology.coupling.lyapunov, report.lipschitz.beta.value);
    assert_eq!((topology.coupling.gain_growth, topology.coupling.gain_decay), (2.0, 1.5));
    // w1 = c_m(L_α + 3θ̄L_π + 3λ̄L_Ω + D_β) + 3γ⁺ + 4 + b_m with c_m = 3, b_m = 4, θ̄ = λ̄ = 1.
    let lip = &report.inputs.lipschitz;
    let shared = 3.0 * (lip.alpha + 3.0 * lip.pi + 3.0 * lip.omega + d_beta);
    assert!(relative(topology.duration.w1, shared + 6.0 + 4.0 + 4.0) < 1e-14);
    assert!(relative(topology.duration.w2, shared + 2.0 + 4.0) < 1e-14);
    // The windows attack channels 1–3, whose readers include every reader of the largest channel.
    assert_eq!(attacked.coupling.propagation, d_beta);
    assert!(topology.duration.t_d_bound.log10().unwrap() > paper.duration.t_d_bound.log10().unwrap() + 0.5);
    for w in &attacked.windows {
        assert_eq!(w.duration.t_d_bound, topology.duration.t_d_bound);
    }
}

#[test]
fn attacking_one_end_of_the_paper_path_reads_one_reader() {
    let scenario = PaperScenario::BoundedDuration.scenario();
    let options = AnalysisOptions {
        check_run: false,
        lipschitz: LipschitzOverrides { alpha: Some(10.0), beta: Some(2.0), pi: Some(1.0), omega: Some(1.0) },
        ..AnalysisOptions::default()
    };
    let report = analyse(&scenario, &options).unwrap();
    // L_β given: no per-reader constants, so D_β = d_out,max L_β = 2 · 2 (topology).
    assert_eq!(report.variants[1].coupling.propagation, 4.0);
    let (inputs, gains) = (&report.inputs, &report.gains);
    let graph = Interconnection::new(&[vec![1], vec![0, 2], vec![1, 3], vec![2]], None, 2.0).unwrap();
    let windows = [VariantWindowInput { channels: vec![0], duration: 0.1, resting_time: Some(1.0) }];
    let attacked = variant_bounds(Variant::Attacked, inputs, gains, &graph, &windows, None).unwrap();
    // Channel 1 is read by subsystem 2 alone: D_β = L_β.
    assert_eq!(attacked.windows[0].coupling.propagation, 2.0);
    assert_eq!(attacked.windows[0].coupling.lyapunov, 2.0);
}

/// log10 t_d* of `variant` on a ring of `m` second-order subsystems, every L_βi = 1.
fn ring_t_d_log10(m: usize, variant: Variant) -> f64 {
    let inputs = BoundInputs {
        gain: 2.0,
        c_max: 3.0,
        b_max: 4.0,
        lipschitz: LipschitzConstants { alpha: 5.0, beta: 1.0, pi: 2.0, omega: 1.0 },
        theta_bar: 1.0,
        lambda_bar: 1.0,
        vartheta: vec![1.0; m],
        initial_errors: vec![vec![1.0, 1.0]; m],
        durations: Vec::new(),
    };
    let neighbours: Vec<Vec<usize>> = (0..m).map(|i| vec![(i + m - 1) % m, (i + 1) % m]).collect();
    let graph = Interconnection::new(&neighbours, Some(vec![1.0; m]), 1.0).unwrap();
    let bounds = variant_bounds(variant, &inputs, &vec![2.0; m], &graph, &[], None).unwrap();
    bounds.duration.t_d_bound.log10().unwrap()
}

#[test]
fn t_d_scales_like_m_to_the_minus_3_printed_and_minus_1_topology_on_rings() {
    // Paper: w1, w2 = c_m M L_β + w_0 (w_0 = c_m(L_α + 3θ̄L_π + 3λ̄L_Ω) + γ + b_m = 48 here) and
    // w3 ≈ 1/(M n_m w2), so t_d* ≈ w3/w2 ≈ 1/(M n_m w2²): the exponent is −1 − 2 M c_m L_β/(c_m M L_β + w_0), −3 up
    // to 2 w_0/(c_m M L_β) ≈ 3·10⁻³ at M = 10⁴ (and below it). Topology: D_β = 2 L_β whatever M, so w1, w2 are
    // constant and t_d* ∝ w3 ∝ 1/M (the Cauchy–Schwarz step of eq. 90).
    let slope = |variant| ring_t_d_log10(100_000, variant) - ring_t_d_log10(10_000, variant);
    let paper = slope(Variant::Paper);
    let topology = slope(Variant::Topology);
    assert!(paper < -2.996 && paper > -3.0, "paper exponent {paper}");
    assert!((topology + 1.0).abs() < 1e-4, "topology exponent {topology}");
}

/// A random graph: M subsystems, each reading a random set of the others, random L_βi (L_β their maximum).
fn graph_strategy() -> impl Strategy<Value = (Vec<Vec<usize>>, Vec<f64>)> {
    (1usize..10).prop_flat_map(|m| {
        (
            proptest::collection::vec(proptest::collection::vec(any::<bool>(), m), m),
            proptest::collection::vec(0.0f64..20.0, m),
        )
            .prop_map(move |(adjacency, constants)| {
                let neighbours = (0..m).map(|i| (0..m).filter(|&j| j != i && adjacency[i][j]).collect()).collect();
                (neighbours, constants)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn tightened_variants_are_never_looser(
        (neighbours, constants) in graph_strategy(),
        gains in proptest::collection::vec(1.01f64..5.0, 10),
        common in any::<bool>(),
        alpha in 0.0f64..30.0,
        pi in 0.0f64..5.0,
        omega in 0.0f64..5.0,
        c_max in 1.0f64..5.0,
        b_max in 0.0f64..10.0,
        channels in proptest::collection::vec(proptest::collection::vec(0usize..10, 0..4), 1..4),
        duration in 0.0f64..0.05,
    ) {
        let m = neighbours.len();
        let gains: Vec<f64> = if common { vec![gains[0]; m] } else { gains[..m].to_vec() };
        let beta = constants.iter().copied().fold(0.0, f64::max);
        let inputs = BoundInputs {
            gain: gains.iter().copied().fold(f64::INFINITY, f64::min),
            c_max,
            b_max,
            lipschitz: LipschitzConstants { alpha, beta, pi, omega },
            theta_bar: 1.0,
            lambda_bar: 1.0,
            vartheta: vec![1.0; m],
            initial_errors: vec![vec![1.0, -2.0]; m],
            durations: vec![duration; channels.len()],
        };
        let windows: Vec<VariantWindowInput> = channels
            .iter()
            .map(|c| VariantWindowInput {
                channels: c.iter().map(|j| j % m).collect(),
                duration,
                resting_time: Some(1.0),
            })
            .collect();
        let graph = Interconnection::new(&neighbours, Some(constants.clone()), beta).unwrap();
        let given = Interconnection::new(&neighbours, None, beta).unwrap();
        let d_out = (0..m).map(|j| given.out_degree(j)).max().unwrap_or(0) as f64;
        prop_assert!(graph.propagation(None) <= d_out * beta);
        prop_assert!(given.propagation(None) == d_out * beta);
        prop_assert!(d_out * beta <= m as f64 * beta);
        let paper = variant_bounds(Variant::Paper, &inputs, &gains, &graph, &windows, None).unwrap();
        let topology = variant_bounds(Variant::Topology, &inputs, &gains, &graph, &windows, None).unwrap();
        let attacked = variant_bounds(Variant::Attacked, &inputs, &gains, &graph, &windows, None).unwrap();
        let t_d = |b: &resilient_bounds::Bound| b.log10().unwrap();
        // Against the printed coupling with the same (conservative) gains: D_β ≤ M L_β in eq. 83 and 88.
        let conservative_paper = Coupling {
            gain_growth: topology.coupling.gain_growth,
            ..inputs.paper_coupling()
        };
        let reference = inputs.duration_bound_with(&conservative_paper).unwrap();
        prop_assert!(t_d(&topology.duration.t_d_bound) >= t_d(&reference.t_d_bound));
        if common {
            prop_assert!(t_d(&topology.duration.t_d_bound) >= t_d(&paper.duration.t_d_bound));
        }
        for (a, t) in attacked.windows.iter().zip(&topology.windows) {
            prop_assert!(a.coupling.propagation <= t.coupling.propagation);
            prop_assert!(a.coupling.lyapunov <= t.coupling.lyapunov);
            prop_assert!(t_d(&a.duration.t_d_bound) >= t_d(&t.duration.t_d_bound));
            prop_assert!(a.resting.rho1 <= t.resting.rho1 && a.resting.rho2 <= t.resting.rho2);
            match (a.required_resting_time.log10(), t.required_resting_time.log10()) {
                (Some(a), Some(t)) => prop_assert!(a <= t),
                (Some(_), None) => prop_assert!(false, "attacked needs a resting time where topology needs none"),
                _ => {}
            }
        }
        prop_assert!(t_d(&attacked.duration.t_d_bound) >= t_d(&topology.duration.t_d_bound));
    }
}

#[test]
fn the_variants_json_parses_back_with_every_number_finite() {
    let scenario = PaperScenario::SufficientResting.scenario();
    let options = AnalysisOptions { check_run: false, ..AnalysisOptions::default() };
    let json = analyse(&scenario, &options).unwrap().to_json();
    // Parsed back, the same fields (serde_json parses floats to within an ulp, not always exactly).
    let text = serde_json::to_string(&json).unwrap();
    let parsed: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(parsed["variants"]["topology"]["D_beta"].as_f64(), json["variants"]["topology"]["D_beta"].as_f64());
    let variants = json["variants"].as_object().unwrap();
    assert_eq!(variants.keys().collect::<Vec<_>>(), ["attacked", "paper", "topology"]);
    for (name, v) in variants {
        for key in ["D_beta", "D_beta_eq88", "w1", "w2", "w3", "t_d_bound", "t_d_bound_log10", "rho1", "rho2", "kappa"]
        {
            assert!(v[key].as_f64().is_some_and(f64::is_finite), "{name}.{key} = {}", v[key]);
        }
        let windows = v["windows"].as_array().unwrap();
        assert_eq!(windows.len(), 2);
        for w in windows {
            // A t_r* beyond f64 is null beside its log10; one within f64 is both.
            let log10 = w["t_r_bound_log10"].as_f64().unwrap();
            match w["t_r_bound"].as_f64() {
                Some(value) => assert!((value.log10() - log10).abs() < 1e-12, "{name}: {value} vs 10^{log10}"),
                None => assert!(w["t_r_bound"].is_null() && log10 > 308.0, "{name}: {}", w["t_r_bound"]),
            }
        }
    }
    assert_eq!(variants["paper"]["w1"], json["w1"]);
    assert_eq!(variants["paper"]["windows"][1]["t_r_bound_log10"], json["windows"][1]["t_r_bound_log10"]);
}
