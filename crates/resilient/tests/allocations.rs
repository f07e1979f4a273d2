//! The step loop allocates nothing: a counting global allocator watches RK4 and DP5 stepping the closed loop of
//! native (the paper's pendulums, a generated ring that takes the parallel path) and file-defined subsystems
//! (the paper's case as a scenario file) through every segment of a run with replay windows, and a whole
//! `simulate` allocates as much for a horizon twice as long with as many output samples.
//!
//! Its own test binary with one test: the allocator counts every thread of the process (rayon's workers too), so
//! the cases run one after the other and nothing else allocates meanwhile.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use resilient::cases::PaperScenario;
use resilient::cases::networks::NetworkSpec;
use resilient::simulation::{
    ClosedLoop, DelaySystem, Dp5, History, Integrator, IntegratorChoice, PARALLEL_MIN_SUBSYSTEMS, Rk4, Scenario,
    StepOutcome, simulate,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

fn allocations() -> usize {
    ALLOCATIONS.load(Ordering::SeqCst)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, pointer: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(pointer, layout) }
    }

    unsafe fn realloc(&self, pointer: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(pointer, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Steps `scenario`'s closed loop with `integrator` through every segment of `[0, horizon]` twice, as the driver
/// does (begin the segment, restart, step to its end; a large network on a worker of rayon's pool), and returns
/// the allocations of the second pass (the first grows the buffers that grow once: the history, the channel
/// layer's lists, rayon's per-thread scratch) and the steps it took.
fn second_pass<I: Integrator>(scenario: &Scenario, integrator: impl FnOnce(&[usize]) -> I + Send) -> (usize, u64) {
    if scenario.system().network().len() >= PARALLEL_MIN_SUBSYSTEMS {
        rayon::scope(|_| step_twice(scenario, integrator))
    } else {
        step_twice(scenario, integrator)
    }
}

fn step_twice<I: Integrator>(scenario: &Scenario, integrator: impl FnOnce(&[usize]) -> I) -> (usize, u64) {
    let horizon = scenario.settings().horizon;
    let mut closed_loop = ClosedLoop::new(scenario.system(), scenario.schedule(), horizon);
    let mut integrator = integrator(closed_loop.recorded_components());
    let y0 = closed_loop.initial_state();
    let recorded: Vec<f64> = closed_loop.recorded_components().iter().map(|&c| y0[c]).collect();
    let keep = scenario.schedule().max_delay();
    let mut history = History::new(0.0, recorded.clone(), integrator.history_coefficients(), keep, 4);
    let mut scratch = closed_loop.scratch();
    let mut counted = (0, 0);
    for pass in 0..2 {
        integrator.reset(0.0, y0.clone());
        history.reset(0.0, &recorded);
        let before = allocations();
        for k in 0..closed_loop.plan().len() {
            closed_loop.begin_segment(k, integrator.state());
            integrator.restart(&closed_loop, &history, &mut scratch);
            integrator.set_stop_time(closed_loop.plan().end(k));
            while integrator.step(&closed_loop, &mut history, &mut scratch).expect("steps") != StepOutcome::StopReached
            {
            }
        }
        if pass == 1 {
            counted = (allocations() - before, integrator.statistics().steps);
        }
    }
    assert!(integrator.state().iter().all(|v| v.is_finite()), "the run stays finite");
    counted
}

fn with(scenario: &Scenario, horizon: f64, sample_interval: f64, integrator: IntegratorChoice) -> Scenario {
    scenario
        .modified(|p| {
            p.settings.horizon = horizon;
            p.settings.sample_interval = sample_interval;
            p.settings.integrator = integrator;
        })
        .expect("valid settings")
}

#[test]
fn nothing_allocates_per_step() {
    the_step_loop_allocates_nothing();
    a_run_allocates_the_same_whatever_its_length();
}

fn the_step_loop_allocates_nothing() {
    // The counter sees allocations (so a zero below means something).
    let probe = allocations();
    std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > probe);

    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper/bounded-duration.toml");
    let file = resilient::scenario::named(file.to_str().unwrap()).unwrap().scenario;
    let ring = NetworkSpec::parse("ring:1024:attacked=0.1").unwrap().scenario();
    // The bounded-duration schedule replays from 1 s on; it diverges at 2.92 s, so the runs stop before.
    let cases = [
        ("native paper", PaperScenario::BoundedDuration.scenario(), 2.5),
        ("file-defined paper", file, 2.5),
        ("native ring of 1024 (parallel)", ring, 2.6),
    ];
    let dp5 = IntegratorChoice::Dp5 { rtol: 1e-8, atol: 1e-11 };
    for (name, scenario, horizon) in &cases {
        let rk4 = with(scenario, *horizon, 0.01, IntegratorChoice::Rk4 { dt: 1e-3 });
        let (count, steps) = second_pass(&rk4, |recorded| Rk4::new(1e-3, recorded));
        assert!(steps >= 2500, "{name}: {steps} RK4 steps");
        assert_eq!(count, 0, "{name}: {count} allocations in {steps} RK4 steps");
        let adaptive = with(scenario, *horizon, 0.01, dp5);
        let (count, steps) = second_pass(&adaptive, |recorded| Dp5::new(1e-8, 1e-11, 1e-9 * horizon, recorded));
        assert!(steps >= 50, "{name}: {steps} DP5 steps");
        assert_eq!(count, 0, "{name}: {count} allocations in {steps} DP5 steps");
    }
}

fn a_run_allocates_the_same_whatever_its_length() {
    // Twice the horizon, the same number of output samples: every allocation of `simulate` is set-up or output,
    // none is per step (nor per segment: the schedule's windows all lie in the shorter horizon).
    let paper = PaperScenario::SufficientResting.scenario();
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper/sufficient-resting.toml");
    let file = resilient::scenario::named(file.to_str().unwrap()).unwrap().scenario;
    let integrators = [IntegratorChoice::Rk4 { dt: 1e-3 }, IntegratorChoice::Dp5 { rtol: 1e-8, atol: 1e-11 }];
    for scenario in [&paper, &file] {
        let last_window_end = scenario.schedule().windows().iter().map(|w| w.end()).fold(0.0, f64::max);
        let short = (last_window_end + 1.0).ceil();
        for integrator in integrators {
            let count = |horizon: f64| {
                let scenario = with(scenario, horizon, horizon / 20.0, integrator);
                let before = allocations();
                let result = simulate(&scenario).unwrap();
                let count = allocations() - before;
                assert!(result.metrics.divergence.is_none());
                assert_eq!(result.trajectory.rows().count(), 21);
                count
            };
            let (once, twice) = (count(short), count(2.0 * short));
            assert_eq!(
                once,
                twice,
                "{integrator:?}: {once} allocations over {short} s, {twice} over {} s",
                2.0 * short
            );
        }
    }
}
