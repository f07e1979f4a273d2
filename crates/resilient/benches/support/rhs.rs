//! One closed-loop right-hand-side evaluation of a paper scenario, at t = 0.3 s (outside its first window) or 1.0 s
//! (inside), for the benches that time it.

use resilient::simulation::{ClosedLoop, DelaySystem, History, Scenario};

/// Times `ClosedLoop::rhs` of `scenario` at its initial state, outside or inside a replay window.
pub fn bench(bencher: divan::Bencher, scenario: &Scenario, inside_window: bool) {
    let mut closed_loop = ClosedLoop::new(scenario.system(), scenario.schedule(), 15.0);
    let y = closed_loop.initial_state();
    let recorded: Vec<f64> = closed_loop.recorded_components().iter().map(|&c| y[c]).collect();
    let history = History::new(0.0, recorded, 4, 0.18, 16);
    let t = if inside_window { 1.0 } else { 0.3 };
    let segment = closed_loop.plan().segment_at(t);
    closed_loop.begin_segment(segment, &y);
    let mut scratch = closed_loop.scratch();
    let mut dydt = vec![0.0; closed_loop.dimension()];
    bencher.bench_local(|| {
        closed_loop.rhs(t, divan::black_box(&y), &history, &mut scratch, &mut dydt);
        divan::black_box(&dydt);
    });
}
