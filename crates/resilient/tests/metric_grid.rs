//! The metric grid (docs/model.md §6) against the trajectory: sampled at the grid's own interval δ, the trajectory
//! holds x_i(t_k) at every grid point, interpolated by another code path (the output sampler), so the MSE of x_i1
//! and the tail error max_{t_k ∈ [T − 1, T]} Σ_j |z_ij| recomputed from it must match the metrics. Steps longer than
//! δ (RK4 at dt = 0.01 and DP5) put many grid points inside each step, in and out of the convergence window and
//! across its start; orders 1, 2, 3 and 4 (each order alone, and 3 beside 2), native and file-defined, one subsystem
//! to a ring of 4 100 (which takes the parallel path of the grid on two threads).

use std::path::PathBuf;

use resilient::cases::PaperScenario;
use resilient::cases::networks::NetworkSpec;
use resilient::simulation::{IntegratorChoice, Scenario, simulate};

fn file(name: &str) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name);
    resilient::scenario::named(path.to_str().unwrap()).unwrap().scenario
}

/// Two coupled chains of order `order` ≥ 3 (a third-order arm with a motor lag, and for order 4 a fourth integrator
/// in each chain), one replay window: every subsystem has that order, so the grid takes its monomorphised path.
fn chains(order: usize) -> Scenario {
    let zeros = |n: usize| vec!["0"; n].join(", ");
    let extra = if order > 3 { " - x4" } else { "" };
    let toml = format!(
        r#"
description = "two chains of order {order}, one replayed once"

[[subsystem]]
name = "left"
order = {order}
initial_state = [0.8, {left}]
gain = 2
nominal = "-2.5*sin(x1) - 0.6*x2 - 4*x3{extra}"
uncertainty = "0.2*x1*x2"
interconnection = "0.3*sin(right.x1)"

[[subsystem]]
name = "right"
order = {order}
initial_state = [-0.5, 0.2, {right}]
gain = 2
nominal = "-2*sin(x1) - 0.5*x2 - 3*x3{extra}"
uncertainty = "0.1*x1*cos(t)"
interconnection = "0.2*left.x1*left.x2"

[[anomaly]]
start = 1
duration = 0.3
delay = 0.1
channels = ["left"]

[simulation]
horizon = 3
"#,
        left = zeros(order - 1),
        right = zeros(order - 2),
    );
    resilient::scenario::load_str(&toml, &format!("order-{order}.toml")).unwrap().scenario
}

/// Runs `scenario` over `horizon` with `integrator`, the trajectory sampled at the metric interval, and checks the
/// metrics of the subsystems it records (the first, the last and the two either side of the middle of a large
/// network, whose halves the parallel grid evaluates on different threads; all of a small one) against it.
fn check(name: &str, scenario: &Scenario, horizon: f64, integrator: IntegratorChoice) {
    let m = scenario.system().network().len();
    let recorded: Vec<usize> = if m > 8 { vec![0, m / 2 - 1, m / 2, m - 1] } else { (0..m).collect() };
    let scenario = scenario
        .modified(|p| {
            p.settings.horizon = horizon;
            p.settings.integrator = integrator;
            p.settings.sample_interval = p.settings.metric_interval;
            p.settings.recorded_subsystems = Some(recorded.clone());
        })
        .unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let result = pool.install(|| simulate(&scenario).unwrap());
    assert!(result.metrics.divergence.is_none(), "{name}: the check needs a run that does not diverge");
    let settings = scenario.settings();
    let times = result.trajectory.column("t").unwrap();
    assert_eq!(times.len(), result.metrics.metric_points, "{name}: one sample per grid point");
    let window_start = settings.horizon - settings.convergence_window;
    let network = scenario.system().network();
    let mut largest_mse_error: f64 = 0.0;
    let mut largest_tail_error: f64 = 0.0;
    for &i in &recorded {
        let controller = &scenario.system().controllers()[i];
        let columns: Vec<Vec<f64>> =
            (1..=network.order(i)).map(|k| result.trajectory.column(&format!("x{}_{k}", i + 1)).unwrap()).collect();
        let mse = columns[0].iter().map(|x| x * x).sum::<f64>() / times.len() as f64;
        let relative = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
        largest_mse_error = largest_mse_error.max(relative(result.metrics.mse[i], mse));
        let tail = (0..times.len())
            .filter(|&k| times[k] >= window_start - 1e-9 * settings.metric_interval)
            .map(|k| controller.design().error_norm1(&columns.iter().map(|c| c[k]).collect::<Vec<_>>()))
            .fold(0.0, f64::max);
        let grid_tail = result.metrics.tail_error.as_ref().expect("the run reached the window")[i];
        largest_tail_error = largest_tail_error.max(relative(grid_tail, tail));
    }
    assert!(largest_mse_error < 1e-12, "{name}: MSE off by {largest_mse_error:e} relative");
    assert!(largest_tail_error < 1e-12, "{name}: tail error off by {largest_tail_error:e} relative");
}

#[test]
fn the_metric_grid_matches_the_trajectory_at_its_own_points() {
    let dp5 = IntegratorChoice::Dp5 { rtol: 1e-8, atol: 1e-10 };
    let coarse = IntegratorChoice::Rk4 { dt: 0.01 };
    let cases = [
        ("paper baseline", PaperScenario::Baseline.scenario(), 4.0),
        ("paper bounded-duration (replay)", PaperScenario::BoundedDuration.scenario(), 2.5),
        ("file: first-order chain", file("examples/first-order-chain.toml"), 3.0),
        ("file: third-order arm", file("examples/third-order-arm.toml"), 3.0),
        ("two chains, order 3", chains(3), 3.0),
        ("two chains, order 4", chains(4), 3.0),
        ("ring of 4100 (parallel grid)", NetworkSpec::parse("ring:4100:attacked=0.1").unwrap().scenario(), 2.3),
    ];
    for (name, scenario, horizon) in &cases {
        check(&format!("{name}, RK4 dt = 0.01"), scenario, *horizon, coarse);
        check(&format!("{name}, DP5"), scenario, *horizon, dp5);
    }
}

/// A run that computes no MSE (`mean_square_error = false`, the runs of a threshold search) starts its grid at the
/// convergence window: the same convergence, tail errors, final errors, divergence and integration as the full run,
/// an empty MSE, and only the window's points: (T − (T − 1 s))/δ + 1 = 1001 of them with δ = 1e-3 s for a run that
/// reaches T, none for one that diverges before T − 1. Paper scenarios, files of orders 1 and 3 (and 2), a generated
/// ring; RK4 and DP5.
#[test]
fn a_run_without_mse_has_the_same_convergence_and_only_the_windows_points() {
    let dp5 = IntegratorChoice::Dp5 { rtol: 1e-8, atol: 1e-10 };
    let rk4 = IntegratorChoice::Rk4 { dt: 1e-3 };
    let cases = [
        ("paper baseline", PaperScenario::Baseline.scenario()),
        ("paper sufficient-resting", PaperScenario::SufficientResting.scenario()),
        ("paper bounded-duration (diverges at 2.9 s)", PaperScenario::BoundedDuration.scenario()),
        ("file: first-order chain", file("examples/first-order-chain.toml")),
        ("file: third-order arm", file("examples/third-order-arm.toml")),
        ("ring of 8", NetworkSpec::parse("ring:8:attacked=0.25").unwrap().scenario()),
    ];
    let mut diverged_early = 0;
    for (name, scenario) in &cases {
        for integrator in [rk4, dp5] {
            let with = scenario.modified(|p| p.settings.integrator = integrator).unwrap();
            let without = with.modified(|p| p.settings.mean_square_error = false).unwrap();
            let (full, short) = (simulate(&with).unwrap(), simulate(&without).unwrap());
            let (a, b) = (&full.metrics, &short.metrics);
            assert_eq!(a.mse.len(), scenario.system().network().len(), "{name}");
            assert!(b.mse.is_empty(), "{name}");
            assert_eq!((a.converged, &a.tail_error, &a.final_error), (b.converged, &b.tail_error, &b.final_error));
            assert_eq!((&a.divergence, a.max_abs_state), (&b.divergence, b.max_abs_state), "{name}");
            assert_eq!(full.statistics, short.statistics, "{name}");
            assert_eq!(full.trajectory.rows().count(), short.trajectory.rows().count(), "{name}");
            let horizon = with.settings().horizon;
            let expected = match &a.divergence {
                None => 1001,
                Some(divergence) if divergence.time < horizon - 1.0 => {
                    diverged_early += 1;
                    0
                }
                Some(divergence) => panic!("{name}: diverged inside the window at {}", divergence.time),
            };
            assert_eq!(b.metric_points, expected, "{name} with {integrator:?}");
            assert!(b.metric_points < a.metric_points, "{name}");
        }
    }
    assert_eq!(diverged_early, 2, "bounded-duration diverges before the window with both integrators");
}
