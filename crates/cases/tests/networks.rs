//! Generated networks: the parallel right-hand side gives bit-identical results, and cost stays linear.

use resilient_cases::networks::NetworkSpec;
use resilient_simulation::{IntegratorChoice, SimulationResult, simulate};

fn run_in_pool(threads: usize, name: &str) -> SimulationResult {
    run_in_pool_until(threads, name, 2.6)
}

fn run_in_pool_until(threads: usize, name: &str, horizon: f64) -> SimulationResult {
    let scenario = NetworkSpec::parse(name).unwrap().scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.horizon = horizon;
            p.settings.integrator = IntegratorChoice::Rk4 { dt: 0.01 };
            p.settings.sample_interval = 0.1;
        })
        .expect("valid settings");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| simulate(&scenario).unwrap())
}

/// 600 subsystems (above the parallel threshold of 512) with replay windows active from t = 2 s: one thread (the
/// sequential path) and two threads (the parallel path) agree bit for bit.
#[test]
fn parallel_and_sequential_right_hand_sides_agree_bit_for_bit() {
    let name = "random:600:3:attacked=0.3:seed=5";
    let sequential = run_in_pool(1, name);
    let parallel = run_in_pool(2, name);
    assert_eq!(sequential.trajectory, parallel.trajectory);
    assert_eq!(sequential.metrics, parallel.metrics);
    assert!(sequential.metrics.divergence.is_none());
    assert!(sequential.trajectory.column("J").unwrap().contains(&1.0), "the windows are active in the run");
}

/// A ring of 600 subsystems (7800 state components, above the threshold for the step's whole-state passes in
/// parallel, in eight chunks) through its first replay window: one thread and two threads agree bit for bit.
#[test]
fn parallel_and_sequential_stage_combinations_agree_bit_for_bit() {
    let name = "ring:600:attacked=0.1";
    let components = 600 * (2 + 10 + 1);
    assert!(components >= resilient_simulation::PARALLEL_MIN_COMPONENTS);
    let sequential = run_in_pool_until(1, name, 2.2);
    let parallel = run_in_pool_until(2, name, 2.2);
    assert_eq!(sequential.trajectory, parallel.trajectory);
    assert_eq!(sequential.metrics, parallel.metrics);
    assert!(sequential.trajectory.column("J").unwrap().contains(&1.0), "the first window is active in the run");
}

/// The same ring with a divergence threshold its states cross before the run ends: one thread and two threads (where
/// each step end's whole-state check and the metrics' extension checks run in parallel chunks) stop at the same
/// divergence, with the same largest state on the way, and the same trajectory up to it.
#[test]
fn parallel_and_sequential_divergence_checks_agree_bit_for_bit() {
    let run = |threads| {
        let scenario = NetworkSpec::parse("ring:600:attacked=0.1").unwrap().scenario();
        let scenario = scenario
            .modified(|p| {
                p.settings.horizon = 2.2;
                p.settings.integrator = IntegratorChoice::Rk4 { dt: 0.01 };
                p.settings.sample_interval = 0.1;
                p.settings.divergence_threshold = DIVERGENCE_THRESHOLD;
            })
            .expect("valid settings");
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| simulate(&scenario).unwrap())
    };
    let (sequential, parallel) = (run(1), run(2));
    let divergence = sequential.metrics.divergence.as_ref().expect("the states cross the threshold");
    assert!(divergence.time > 0.1 && divergence.time < 2.2, "{divergence}");
    assert!(sequential.metrics.max_abs_state <= DIVERGENCE_THRESHOLD);
    assert_eq!(sequential.trajectory, parallel.trajectory);
    assert_eq!(sequential.metrics, parallel.metrics);
}

/// Crossed by the ring's states early in the run (x(0) = (3, 2) for the first pendulum; see the test above).
const DIVERGENCE_THRESHOLD: f64 = 3.5;

/// Every subsystem of a generated network gets its metrics; the trajectory holds only the recorded ones.
#[test]
fn generated_networks_record_a_few_subsystems_and_measure_all() {
    let result = run_in_pool(1, "grid:5x6:attacked=0.2");
    assert_eq!(result.metrics.mse.len(), 30);
    assert_eq!(result.trajectory.columns()[1..9], ["x1_1", "x1_2", "x2_1", "x2_2", "x3_1", "x3_2", "x4_1", "x4_2"]);
    assert!(result.trajectory.column("x5_1").is_none());
}

/// The default horizon is long enough for the verdict to mean something: without anomaly a ring and a grid
/// converge (docs/model.md §6 tolerance) by the end of their default run.
#[test]
fn unattacked_generated_networks_converge_within_their_default_horizon() {
    for name in ["ring:8:attacked=0", "grid:3x3:attacked=0"] {
        let scenario = NetworkSpec::parse(name).unwrap().scenario();
        assert_eq!(scenario.settings().horizon, resilient_cases::networks::NETWORK_HORIZON);
        let result = simulate(&scenario).unwrap();
        assert!(result.metrics.converged, "{name}: tail error {:?}", result.metrics.tail_error);
    }
}
