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
//! With `COUNT=instructions` the same cases are counted in instructions instead, each in a child process of this
//! bench under `valgrind --tool=callgrind`, collecting only inside the measured call (`--toggle-collect`): one
//! round, as the counts do not vary between runs in the same environment (the size of the environment moves the
//! floor's by about 0.1 %, through the stack's alignment). A shared virtual machine moves times by ±10 % between runs
//! of the same binary; the counts are the stable reading of a small change (they weigh every instruction alike, so a
//! change's effect on time can still differ).
//!
//! Run with `cargo bench -p resilient --bench floor` (`ROUNDS=N` sets the number of rounds, default 20), or
//! `COUNT=instructions cargo bench -p resilient --bench floor` (needs `valgrind` on the `PATH`).

use std::path::PathBuf;
use std::process::Command;

use resilient::cases::PaperScenario;
use resilient::controller::StandardBound;
use resilient::scenario::load_file;
use resilient::simulation::{IntegratorChoice, Overrides, Scenario, simulate};

#[path = "../tests/support/handwritten.rs"]
#[allow(dead_code)]
mod handwritten;

/// The argument, followed by a case's index, that makes this bench a child that runs that one case and prints its
/// right-hand-side evaluations (what `COUNT=instructions` runs under callgrind).
const CHILD_CASE: &str = "--floor-bench-child-case";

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

/// What a case returns: its right-hand-side evaluations, and what it made, dropped after the measurement.
struct Outcome {
    evaluations: f64,
    _made: Option<resilient::simulation::SimulationResult>,
}

/// Runs a case: the one call that is timed, or, in a child, the one function callgrind collects inside.
#[inline(never)]
fn measured(run: &dyn Fn() -> Outcome) -> Outcome {
    run()
}

/// What a case costs: the calling thread's CPU time in seconds, or instructions.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Counter {
    Time,
    Instructions,
}

impl Counter {
    /// A whole run's cost, in milliseconds or millions of instructions.
    fn run(self, cost: f64) -> String {
        match self {
            Counter::Time => format!("{:8.2} ms", cost * 1e3),
            Counter::Instructions => format!("{:8.2} M", cost * 1e-6),
        }
    }

    /// A small whole-run cost (a fixed cost), in milliseconds to three decimals or millions of instructions.
    fn small_run(self, cost: f64) -> String {
        match self {
            Counter::Time => format!("{:8.3} ms", cost * 1e3),
            Counter::Instructions => format!("{:8.2} M", cost * 1e-6),
        }
    }

    /// A cost per evaluation, in microseconds or instructions.
    fn each(self, cost: f64) -> String {
        match self {
            Counter::Time => format!("{:8.3} µs", cost * 1e6),
            Counter::Instructions => format!("{cost:8.0}"),
        }
    }
}

/// One case of a round: its name and what it runs (its right-hand-side evaluations are 0 for the floor).
struct Case<'a> {
    name: &'static str,
    run: Box<dyn Fn() -> Outcome + 'a>,
}

/// A case that simulates `scenario`.
fn simulating<'a>(name: &'static str, scenario: &'a Scenario) -> Case<'a> {
    let run = move || {
        let result = simulate(std::hint::black_box(scenario)).expect("runs");
        Outcome { evaluations: result.statistics.rhs_evaluations as f64, _made: Some(result) }
    };
    Case { name, run: Box::new(run) }
}

fn with_integrator(scenario: &Scenario, integrator: IntegratorChoice) -> Scenario {
    scenario.modified(|p| p.settings.integrator = integrator).expect("valid settings")
}

/// The scenarios the cases run, built before any is measured.
struct Scenarios {
    engine: Scenario,
    native: Scenario,
    file: Scenario,
    /// Bounded-duration with Ω = 1: RK4 at dt = 1e-3 and 2e-3, DP5 at rtol 1e-6, 1e-10 and 1e-8.
    rk4: [Scenario; 2],
    dp5: [Scenario; 3],
    /// The same DP5 runs as a threshold search makes them (no subsystem recorded, no MSE).
    probe: [Scenario; 3],
    /// The baseline with Ω = 1: RK4 at dt = 1e-3 and 2e-3, DP5 at rtol 1e-6 and 1e-10.
    baseline_rk4: [Scenario; 2],
    baseline_dp5: [Scenario; 2],
}

impl Scenarios {
    fn new() -> Self {
        let engine = PaperScenario::Baseline.scenario().modified(|p| p.settings.sample_interval = 15.0).expect("valid");
        let native = PaperScenario::BoundedDuration.scenario();
        let file_path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper/bounded-duration.toml");
        let file = load_file(&file_path).expect("the paper file is valid").scenario;
        let omega_one = |scenario: &Scenario| {
            Overrides { omega: Some(StandardBound::One), ..Default::default() }.apply(scenario).expect("valid")
        };
        let rk4 = |scenario: &Scenario, dt| with_integrator(scenario, IntegratorChoice::Rk4 { dt });
        let dp5 = |scenario: &Scenario, rtol: f64| {
            with_integrator(scenario, IntegratorChoice::Dp5 { rtol, atol: rtol * 1e-3 })
        };
        let probe = |scenario: &Scenario| {
            let change = |p: &mut resilient::simulation::ScenarioParameters| {
                p.settings.recorded_subsystems = Some(Vec::new());
                p.settings.mean_square_error = false;
            };
            scenario.modified(change).expect("valid settings")
        };
        let bounded = omega_one(&native);
        let baseline = omega_one(&PaperScenario::Baseline.scenario());
        let dp5_runs = [1e-6, 1e-10, 1e-8].map(|rtol| dp5(&bounded, rtol));
        Self {
            engine,
            file,
            rk4: [1e-3, 2e-3].map(|dt| rk4(&bounded, dt)),
            probe: dp5_runs.each_ref().map(probe),
            dp5: dp5_runs,
            baseline_rk4: [1e-3, 2e-3].map(|dt| rk4(&baseline, dt)),
            baseline_dp5: [1e-6, 1e-10].map(|rtol| dp5(&baseline, rtol)),
            native,
        }
    }

    /// Every case of a round, in the order a round runs them.
    fn cases(&self) -> Vec<Case<'_>> {
        let floor = || {
            std::hint::black_box(handwritten::run_recurrence(std::hint::black_box(1e-3), 15.0));
            Outcome { evaluations: 0.0, _made: None }
        };
        vec![
            simulating("engine", &self.engine),
            Case { name: "floor", run: Box::new(floor) },
            simulating("native", &self.native),
            simulating("file", &self.file),
            simulating("rk4 fine", &self.rk4[0]),
            simulating("rk4 coarse", &self.rk4[1]),
            simulating("dp5 loose", &self.dp5[0]),
            simulating("dp5 tight", &self.dp5[1]),
            simulating("dp5 default", &self.dp5[2]),
            simulating("probe loose", &self.probe[0]),
            simulating("probe tight", &self.probe[1]),
            simulating("probe default", &self.probe[2]),
            simulating("baseline rk4 fine", &self.baseline_rk4[0]),
            simulating("baseline rk4 coarse", &self.baseline_rk4[1]),
            simulating("baseline dp5 loose", &self.baseline_dp5[0]),
            simulating("baseline dp5 tight", &self.baseline_dp5[1]),
        ]
    }
}

/// The cost and the evaluations of case `index`, run here (CPU time) or in a child under callgrind.
fn measure(counter: Counter, index: usize, case: &Case<'_>) -> (f64, f64) {
    match counter {
        Counter::Time => {
            let start = thread_time();
            let outcome = measured(&*case.run);
            let cost = thread_time() - start;
            (cost, outcome.evaluations)
        }
        Counter::Instructions => {
            let bench = std::env::current_exe().expect("the bench knows its path");
            let output = Command::new("valgrind")
                .args(["--tool=callgrind", "--callgrind-out-file=/dev/null", "--toggle-collect=floor::measured"])
                .arg(&bench)
                .args([CHILD_CASE, &index.to_string()])
                .output()
                .expect("COUNT=instructions runs `valgrind`, which must be on the PATH");
            let (stdout, stderr) = (String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
            assert!(output.status.success(), "case `{}` under valgrind failed:\n{stderr}", case.name);
            let collected = stderr
                .lines()
                .find_map(|line| line.split_once("Collected :").map(|(_, count)| count.trim().to_string()))
                .and_then(|count| count.parse::<f64>().ok())
                .unwrap_or_else(|| panic!("no `Collected :` count from callgrind for `{}`:\n{stderr}", case.name));
            let evaluations = stdout.trim().parse().expect("the child prints its evaluations");
            (collected, evaluations)
        }
    }
}

/// What a round gives: the cases' costs and evaluations by name.
struct Round(Vec<(&'static str, f64, f64)>);

impl Round {
    fn cost(&self, name: &str) -> f64 {
        self.of(name).0
    }

    fn of(&self, name: &str) -> (f64, f64) {
        let &(_, cost, evaluations) = self.0.iter().find(|(n, ..)| *n == name).expect("a case of the round");
        (cost, evaluations)
    }

    /// The cost per evaluation between two runs of one scenario: the slope of cost against evaluations.
    fn slope(&self, fewer: &str, more: &str) -> f64 {
        let ((a, n), (b, m)) = (self.of(fewer), self.of(more));
        (b - a) / (m - n)
    }

    /// The cost the straight line through `fewer` and `more` gives at no evaluation (the fixed cost).
    fn intercept(&self, fewer: &str, more: &str) -> f64 {
        let (a, n) = self.of(fewer);
        a - self.slope(fewer, more) * n
    }
}

fn main() {
    let arguments: Vec<String> = std::env::args().collect();
    if let Some(at) = arguments.iter().position(|a| a == CHILD_CASE) {
        let index: usize = arguments.get(at + 1).and_then(|i| i.parse().ok()).expect("a case index");
        let scenarios = Scenarios::new();
        let cases = scenarios.cases();
        let outcome = measured(&*cases[index].run);
        println!("{}", outcome.evaluations);
        return;
    }
    let counter = match std::env::var("COUNT").as_deref() {
        Ok("instructions") => Counter::Instructions,
        Ok("time") | Err(_) => Counter::Time,
        Ok(other) => panic!("COUNT must be `time` or `instructions`, got `{other}`"),
    };
    let rounds = match counter {
        Counter::Time => std::env::var("ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(20),
        Counter::Instructions => 1,
    };
    let scenarios = Scenarios::new();
    let cases = scenarios.cases();
    let mut columns: [Vec<f64>; 17] = Default::default();
    for _ in 0..rounds {
        let round = Round(
            cases
                .iter()
                .enumerate()
                .map(|(i, case)| {
                    let (cost, evaluations) = measure(counter, i, case);
                    (case.name, cost, evaluations)
                })
                .collect(),
        );
        let rk4_each = {
            let (cost, evaluations) = round.of("rk4 fine");
            cost / evaluations
        };
        let dp5_slope = round.slope("dp5 loose", "dp5 tight");
        let baseline_rk4 = round.slope("baseline rk4 coarse", "baseline rk4 fine");
        let baseline_dp5 = round.slope("baseline dp5 loose", "baseline dp5 tight");
        let row = [
            round.cost("engine"),
            round.cost("floor"),
            round.cost("engine") / round.cost("floor"),
            round.cost("native"),
            round.cost("file"),
            round.cost("file") / round.cost("native"),
            rk4_each,
            round.slope("rk4 coarse", "rk4 fine"),
            dp5_slope,
            dp5_slope / rk4_each,
            round.intercept("dp5 loose", "dp5 tight"),
            round.intercept("probe loose", "probe tight"),
            round.cost("dp5 default") / round.cost("floor"),
            round.cost("probe default") / round.cost("floor"),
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
    let (run, each) = (|cost| counter.run(cost), |cost| counter.each(cost));
    match counter {
        Counter::Time => {
            println!(
                "fastest rounds: engine {}, floor {}, native {}, file {}, RK4 {}, DP5 {}",
                run(fastest[0]).trim(),
                run(fastest[1]).trim(),
                run(fastest[3]).trim(),
                run(fastest[4]).trim(),
                each(fastest[6]).trim(),
                each(fastest[8]).trim()
            );
            println!("medians of {rounds} interleaved rounds (each ratio: the median of the rounds' own ratios)");
        }
        Counter::Instructions => println!("instructions counted by callgrind inside each measured call"),
    }
    println!("engine (baseline, metrics only)  {}", run(engine));
    println!("floor (hand-written, recurrence) {}", run(floor));
    println!("engine / floor                   {ratio:8.3}");
    println!("native bounded-duration          {}", run(native));
    println!("file bounded-duration            {}", run(file));
    println!("file / native                    {file_ratio:8.3}");
    println!("RK4 per evaluation (Ω = 1)       {} (slope {})", each(rk4_each), each(rk4_slope).trim());
    println!("DP5 per evaluation (slope)       {}", each(dp5_slope));
    println!("DP5 slope / RK4 per evaluation   {dp5_ratio:8.3}");
    println!(
        "baseline (Ω = 1, no window): RK4 slope {}, DP5 slope {}, DP5 / RK4 {baseline_ratio:.3}",
        each(baseline_rk4).trim(),
        each(baseline_dp5).trim()
    );
    println!("DP5 fixed cost, simulate         {}", counter.small_run(fixed));
    println!("DP5 fixed cost, a search's run   {}", counter.small_run(probe_fixed));
    println!("DP5 rtol 1e-8 / floor, simulate  {default_ratio:8.3}");
    println!("DP5 rtol 1e-8 / floor, search    {probe_default_ratio:8.3}");
}
