//! The engine against its floors, interleaved: each round runs every case once, so the ratios are taken within
//! one round (on a loaded machine the load drifts between separately timed benches); medians over the rounds.
//!
//! * `engine / floor`: the engine on the paper's baseline without output samples (RK4, dt = 1e-3, 15 s) against
//!   the hand-written loop with the basis by the engine's recurrence (`tests/support/handwritten.rs`);
//! * `file / native`: the bounded-duration scenario from its TOML file against the native model (a whole run);
//! * the cost per right-hand-side evaluation on the bounded-duration scenario with Ω = 1: RK4 (time over
//!   evaluations at dt = 1e-3, and the slope between dt = 1e-3 and 2e-3) and DP5 (the slope of time over
//!   evaluations between rtol 1e-6 and 1e-10);
//! * the same two slopes on the baseline with Ω = 1 (no anomaly window, so both integrators' added evaluations
//!   are of one kind: on bounded-duration DP5's extra evaluations fall in the window more often than RK4's);
//! * DP5's fixed cost on the same scenario: the intercept of the straight line through rtol 1e-6 and 1e-10 (time
//!   against evaluations), for `simulate`'s run (1501 output samples, each with its four controls, and the MSE
//!   grid) and for a threshold search's run (no subsystem recorded, no MSE: what a probe computes);
//! * DP5 at rtol 1e-8 (each of those two runs) against the floor's time in the same round.
//!
//! Every time is the calling thread's CPU time (these runs are single-threaded), which the other processes of a
//! loaded machine do not inflate by taking the core away; medians and the fastest round are printed.
//!
//! Run with `cargo bench -p resilient --bench floor` (`ROUNDS=N` sets the number of rounds, default 20).

use std::path::PathBuf;

use resilient::cases::PaperScenario;
use resilient::controller::StandardBound;
use resilient::scenario::load_file;
use resilient::simulation::{IntegratorChoice, Overrides, Scenario, simulate};

#[path = "../tests/support/handwritten.rs"]
#[allow(dead_code)]
mod handwritten;

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 { values[n / 2] } else { 0.5 * (values[n / 2 - 1] + values[n / 2]) }
}

/// The CPU time of the calling thread, in seconds.
fn thread_time() -> f64 {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `now` is a valid, writable timespec; the clock id is a constant the kernel knows.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    now.tv_sec as f64 + 1e-9 * now.tv_nsec as f64
}

fn timed(run: impl FnOnce()) -> f64 {
    let start = thread_time();
    run();
    thread_time() - start
}

/// CPU time and RHS evaluations of one run.
fn inside(scenario: &Scenario) -> (f64, f64) {
    let start = thread_time();
    let result = simulate(scenario).expect("runs");
    (thread_time() - start, result.statistics.rhs_evaluations as f64)
}

fn with_integrator(scenario: &Scenario, integrator: IntegratorChoice) -> Scenario {
    scenario.modified(|p| p.settings.integrator = integrator).expect("valid settings")
}

fn main() {
    let rounds: usize = std::env::var("ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(20);
    let engine = PaperScenario::Baseline.scenario().modified(|p| p.settings.sample_interval = 15.0).expect("valid");
    let native = PaperScenario::BoundedDuration.scenario();
    let file_path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper/bounded-duration.toml");
    let file = load_file(&file_path).expect("the paper file is valid").scenario;
    let omega_one = Overrides { omega: Some(StandardBound::One), ..Default::default() }.apply(&native).expect("valid");
    let rk4_on = |scenario: &Scenario, dt| with_integrator(scenario, IntegratorChoice::Rk4 { dt });
    let dp5_on =
        |scenario: &Scenario, rtol: f64| with_integrator(scenario, IntegratorChoice::Dp5 { rtol, atol: rtol * 1e-3 });
    let rk4 = |dt| rk4_on(&omega_one, dt);
    let dp5 = |rtol| dp5_on(&omega_one, rtol);
    let (rk4_fine, rk4_coarse, dp5_loose, dp5_tight) = (rk4(1e-3), rk4(2e-3), dp5(1e-6), dp5(1e-10));
    let baseline_one = Overrides { omega: Some(StandardBound::One), ..Default::default() }
        .apply(&PaperScenario::Baseline.scenario())
        .expect("valid");
    let baseline_runs = [
        rk4_on(&baseline_one, 1e-3),
        rk4_on(&baseline_one, 2e-3),
        dp5_on(&baseline_one, 1e-6),
        dp5_on(&baseline_one, 1e-10),
    ];
    let probe = |scenario: &Scenario| {
        let change = |p: &mut resilient::simulation::ScenarioParameters| {
            p.settings.recorded_subsystems = Some(Vec::new());
            p.settings.mean_square_error = false;
        };
        scenario.modified(change).expect("valid settings")
    };
    let (probe_loose, probe_tight) = (probe(&dp5_loose), probe(&dp5_tight));
    let (dp5_default, probe_default) = (dp5(1e-8), probe(&dp5(1e-8)));

    let mut columns: [Vec<f64>; 17] = Default::default();
    for _ in 0..rounds {
        let engine_time = timed(|| drop(std::hint::black_box(simulate(std::hint::black_box(&engine)))));
        let floor_time = timed(|| {
            std::hint::black_box(handwritten::run_recurrence(std::hint::black_box(1e-3), 15.0));
        });
        let native_time = timed(|| drop(std::hint::black_box(simulate(&native))));
        let file_time = timed(|| drop(std::hint::black_box(simulate(&file))));
        let (fine, fine_evaluations) = inside(&rk4_fine);
        let (coarse, coarse_evaluations) = inside(&rk4_coarse);
        let (loose, loose_evaluations) = inside(&dp5_loose);
        let (tight, tight_evaluations) = inside(&dp5_tight);
        let rk4_each = fine / fine_evaluations;
        let rk4_slope = (fine - coarse) / (fine_evaluations - coarse_evaluations);
        let dp5_slope = (tight - loose) / (tight_evaluations - loose_evaluations);
        let dp5_fixed = loose - dp5_slope * loose_evaluations;
        let (probe_loose_time, probe_loose_evaluations) = inside(&probe_loose);
        let (probe_tight_time, probe_tight_evaluations) = inside(&probe_tight);
        let probe_slope = (probe_tight_time - probe_loose_time) / (probe_tight_evaluations - probe_loose_evaluations);
        let probe_fixed = probe_loose_time - probe_slope * probe_loose_evaluations;
        let [(b_fine, b_fine_n), (b_coarse, b_coarse_n), (b_loose, b_loose_n), (b_tight, b_tight_n)] =
            baseline_runs.each_ref().map(inside);
        let baseline_rk4 = (b_fine - b_coarse) / (b_fine_n - b_coarse_n);
        let baseline_dp5 = (b_tight - b_loose) / (b_tight_n - b_loose_n);
        let (default_time, _) = inside(&dp5_default);
        let (probe_default_time, _) = inside(&probe_default);
        let row = [
            engine_time,
            floor_time,
            engine_time / floor_time,
            native_time,
            file_time,
            file_time / native_time,
            rk4_each,
            rk4_slope,
            dp5_slope,
            dp5_slope / rk4_each,
            dp5_fixed,
            probe_fixed,
            default_time / floor_time,
            probe_default_time / floor_time,
            baseline_rk4,
            baseline_dp5,
            baseline_dp5 / baseline_rk4,
        ];
        for (column, value) in columns.iter_mut().zip(row) {
            column.push(value);
        }
    }
    let fastest = columns.clone().map(|c| c.into_iter().fold(f64::INFINITY, f64::min));
    let [
        engine,
        floor,
        ratio,
        native,
        file,
        file_ratio,
        rk4_each,
        rk4_slope,
        dp5_slope,
        dp5_ratio,
        fixed,
        probe_fixed,
        default_ratio,
        probe_default_ratio,
        baseline_rk4,
        baseline_dp5,
        baseline_ratio,
    ] = columns.map(|mut c| median(&mut c));
    println!(
        "fastest rounds: engine {:.2} ms, floor {:.2} ms, native {:.2} ms, file {:.2} ms, RK4 {:.3} µs, DP5 {:.3} µs",
        fastest[0] * 1e3,
        fastest[1] * 1e3,
        fastest[3] * 1e3,
        fastest[4] * 1e3,
        fastest[6] * 1e6,
        fastest[8] * 1e6
    );
    println!("medians of {rounds} interleaved rounds (each ratio: the median of the rounds' own ratios)");
    println!("engine (baseline, metrics only)  {:8.2} ms", engine * 1e3);
    println!("floor (hand-written, recurrence) {:8.2} ms", floor * 1e3);
    println!("engine / floor                   {ratio:8.3}");
    println!("native bounded-duration          {:8.2} ms", native * 1e3);
    println!("file bounded-duration            {:8.2} ms", file * 1e3);
    println!("file / native                    {file_ratio:8.3}");
    println!("RK4 per evaluation (Ω = 1)       {:8.3} µs (slope {:.3} µs)", rk4_each * 1e6, rk4_slope * 1e6);
    println!("DP5 per evaluation (slope)       {:8.3} µs", dp5_slope * 1e6);
    println!("DP5 slope / RK4 per evaluation   {dp5_ratio:8.3}");
    println!(
        "baseline (Ω = 1, no window): RK4 slope {:.3} µs, DP5 slope {:.3} µs, DP5 / RK4 in each round {baseline_ratio:.3}",
        baseline_rk4 * 1e6,
        baseline_dp5 * 1e6
    );
    println!("DP5 fixed cost, simulate         {:8.3} ms", fixed * 1e3);
    println!("DP5 fixed cost, a search's run   {:8.3} ms", probe_fixed * 1e3);
    println!("DP5 rtol 1e-8 / floor, simulate  {default_ratio:8.3}");
    println!("DP5 rtol 1e-8 / floor, search    {probe_default_ratio:8.3}");
}
