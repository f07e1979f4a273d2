//! Engine benchmarks: each paper scenario at dt = 1e-3 (RK4), and one right-hand-side evaluation.
//!
//! Run with `cargo bench -p resilient --bench engine`.

use resilient::cases::PaperScenario;
use resilient::simulation::{IntegratorChoice, simulate};

#[path = "../tests/support/handwritten.rs"]
#[allow(dead_code)]
mod handwritten;

#[path = "support/rhs.rs"]
mod rhs;

fn main() {
    divan::main();
}

const SCENARIOS: [PaperScenario; 5] = PaperScenario::ALL;

/// A whole 15 s run of each paper scenario (RK4, dt = 1e-3; the diverging ones stop at their divergence time).
#[divan::bench(args = SCENARIOS, sample_count = 20)]
fn paper_scenario_rk4(bencher: divan::Bencher, scenario: PaperScenario) {
    let scenario = scenario.scenario();
    bencher.bench(|| simulate(divan::black_box(&scenario)).unwrap());
}

/// Each paper scenario with DP5 at two tolerances (see `resilient bench precision` for the errors they reach).
#[divan::bench(args = [1e-8, 1e-10], consts = [0usize, 1, 2, 3, 4], sample_count = 20)]
fn paper_scenario_dp5<const SCENARIO: usize>(bencher: divan::Bencher, rtol: f64) {
    let scenario = SCENARIOS[SCENARIO].scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.integrator = IntegratorChoice::Dp5 { rtol, atol: rtol * 1e-3 };
        })
        .expect("valid settings");
    bencher.bench(|| simulate(divan::black_box(&scenario)).unwrap());
}

/// The floor: a minimal hand-written RK4 loop over the same baseline equations (fixed arrays, no outputs but the
/// MSE), to compare with `engine_rk4_baseline_metrics_only`. `recurrence = false` evaluates the basis by its
/// formula (ten exponentials per subsystem); `true` by the engine's own recurrence (two): the same-algorithm floor.
#[divan::bench(args = [false, true], sample_count = 20)]
fn handwritten_rk4_baseline(recurrence: bool) -> [f64; 4] {
    if recurrence {
        handwritten::run_recurrence(divan::black_box(1e-3), 15.0).0
    } else {
        handwritten::run(divan::black_box(1e-3), 15.0).0
    }
}

/// The engine on the baseline without output samples (one sample at the end), the fair comparison with the
/// hand-written loop.
#[divan::bench(sample_count = 20)]
fn engine_rk4_baseline_metrics_only(bencher: divan::Bencher) {
    let scenario = PaperScenario::Baseline.scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.sample_interval = 15.0;
        })
        .expect("valid settings");
    bencher.bench(|| simulate(divan::black_box(&scenario)).unwrap());
}

/// One evaluation of the closed-loop right-hand side of the paper's system (4 pendulums, 10 RBFs each), outside and
/// inside a replay window.
#[divan::bench(args = [false, true])]
fn rhs_evaluation(bencher: divan::Bencher, inside_window: bool) {
    rhs::bench(bencher, &PaperScenario::BoundedDuration.scenario(), inside_window);
}
