//! Engine benchmarks: each paper scenario at dt = 1e-3 (RK4), and one right-hand-side evaluation.
//!
//! Run with `cargo bench -p resilient --bench engine`.

use resilient::cases::PaperScenario;
use resilient::simulation::{ClosedLoop, DelaySystem, History, simulate};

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

/// One evaluation of the closed-loop right-hand side of the paper's system (4 pendulums, 10 RBFs each), outside and
/// inside a replay window.
#[divan::bench(args = [false, true])]
fn rhs_evaluation(bencher: divan::Bencher, inside_window: bool) {
    let scenario = PaperScenario::BoundedDuration.scenario();
    let mut closed_loop = ClosedLoop::new(&scenario.system, &scenario.schedule, 15.0);
    let y = closed_loop.initial_state();
    let recorded: Vec<f64> = closed_loop.recorded_components().iter().map(|&c| y[c]).collect();
    let history = History::new(0.0, recorded, 4, 0.18, 16);
    let t = if inside_window { 1.0 } else { 0.3 };
    let segment = closed_loop.plan().segment_at(t);
    closed_loop.begin_segment(segment);
    let mut scratch = closed_loop.scratch();
    let mut dydt = vec![0.0; closed_loop.dimension()];
    bencher.bench_local(|| {
        closed_loop.rhs(t, divan::black_box(&y), &history, &mut scratch, &mut dydt);
        divan::black_box(&dydt);
    });
}
