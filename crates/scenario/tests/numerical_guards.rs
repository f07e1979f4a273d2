//! Numerical guards, each with its defined behaviour:
//!
//! * division by zero in an expression: a constant `1/0` is refused when the file is read (with the position);
//!   `1/x1` reaching `x1 = 0` during a run makes a value non-finite, and the run is reported as diverged there,
//!   naming the state; nothing non-finite is written;
//! * overflow of `exp`: a constant `exp(1000)` is refused when read; `exp(1000*x1)` overflowing during a run is a
//!   divergence like the above;
//! * τ smaller than the step: RK4 refuses with a message; DP5 never steps longer than τ;
//! * windows shorter than a step: RK4 steps onto both edges, so inside the window the received value is the
//!   replayed one and J(t) = 1;
//! * a huge τ (1e308): the replay history is sized by the horizon, not by τ (this overflowed an integer before);
//!   a τ whose history would not fit the memory limit is refused before the run.

use resilient_scenario::load_str;
use resilient_simulation::{SimulationResult, simulate};

/// One first-order subsystem `x' = nominal + u + uncertainty` with the given pieces.
fn file(uncertainty: &str, x0: f64, rest: &str) -> String {
    format!(
        "[[subsystem]]\nname = \"a\"\norder = 1\ninitial_state = [{x0}]\ngain = 2\nnominal = \"-x1\"\n\
         uncertainty = \"{uncertainty}\"\n{rest}"
    )
}

fn run(text: &str) -> SimulationResult {
    let file = load_str(text, "guard.toml").unwrap_or_else(|e| panic!("{e}"));
    simulate(&file.scenario).expect("the run starts")
}

fn assert_all_finite(result: &SimulationResult) {
    for row in result.trajectory.rows() {
        assert!(row.iter().all(|v| v.is_finite()), "a non-finite sample was written: {row:?}");
    }
    assert!(result.metrics.mse.iter().all(|v| v.is_finite()));
}

#[test]
fn a_constant_division_by_zero_is_refused_when_read() {
    let error = load_str(&file("(1/0)*x1", 1.0, ""), "guard.toml").unwrap_err().to_string();
    assert!(error.starts_with("guard.toml:7:"), "{error}");
    assert!(error.contains("the constant `1/0` evaluates to inf"), "{error}");
    let error = load_str(&file("x1 + 0/0", 1.0, ""), "guard.toml").unwrap_err().to_string();
    assert!(error.contains("evaluates to NaN"), "{error}");
}

#[test]
fn division_by_a_state_that_is_zero_is_a_divergence_at_that_time() {
    // x1(0) = 0 exactly: the uncertainty 1/x1 is infinite at once.
    let result = run(&file("1/x1", 0.0, "[simulation]\nhorizon = 1\n"));
    let divergence = result.metrics.divergence.as_ref().expect("reported as diverged");
    assert!(divergence.time <= 1e-3 + 1e-12, "within the first step: {divergence}");
    assert_eq!(divergence.state, "x1_1", "{divergence}");
    assert_eq!(divergence.value, None, "a non-finite value, not a threshold crossing");
    assert!(!result.metrics.converged);
    assert_all_finite(&result);
}

#[test]
fn a_division_by_zero_during_the_run_is_a_divergence_there() {
    // 1/(t − 0.5) is evaluated at t = 0.5 exactly (a step boundary): infinite there.
    let result = run(&file("x1/(t - 0.5)", 1.0, "[simulation]\nhorizon = 1\n"));
    let divergence = result.metrics.divergence.as_ref().expect("reported as diverged");
    assert!(divergence.time > 0.49 && divergence.time <= 0.501, "{divergence}");
    assert_eq!(divergence.state, "x1_1", "{divergence}");
    assert_eq!(result.end_time, divergence.time);
    assert_all_finite(&result);
    let last = result.trajectory.row(result.trajectory.len() - 1)[0];
    assert!(last <= divergence.time, "no sample after the divergence");
}

#[test]
fn a_division_by_a_state_near_zero_writes_no_non_finite_value() {
    // −0.01/x1 drives x1 towards 0, where the term is singular: whatever the steps make of it, every written value
    // is finite, or the run is reported as diverged.
    let result = run(&file("-0.01/x1 + 2*x1", 1.0, "[simulation]\nhorizon = 5\n"));
    assert_all_finite(&result);
    assert!(result.metrics.divergence.is_some() || result.metrics.max_abs_state < 1e6);
}

#[test]
fn exp_overflow_is_refused_as_a_constant_and_a_divergence_at_run_time() {
    let error = load_str(&file("exp(1000)*x1", 1.0, ""), "guard.toml").unwrap_err().to_string();
    assert!(error.contains("evaluates to inf"), "{error}");
    // exp(1000·x1) overflows f64 at x1(0) = 3: infinite at once.
    let result = run(&file("exp(1000*x1)", 3.0, "[simulation]\nhorizon = 1\n"));
    let divergence = result.metrics.divergence.as_ref().expect("reported as diverged");
    assert!(divergence.time <= 1e-3 + 1e-12, "within the first step: {divergence}");
    assert_eq!(divergence.state, "x1_1");
    assert_all_finite(&result);
    // exp(x1) with x1 growing blows up in finite time, between two samples: a divergence, nothing non-finite written.
    let result = run(&file("exp(x1)", 3.0, "[simulation]\nhorizon = 5\n"));
    let divergence = result.metrics.divergence.as_ref().expect("reported as diverged");
    assert!(divergence.time > 0.01 && divergence.time < 1.0, "{divergence}");
    assert_all_finite(&result);
}

const REPLAY: &str = "[[anomaly]]\nstart = 0.01\nduration = 0.03\ndelay = 0.0001\nchannels = [1]\n";

#[test]
fn rk4_refuses_a_step_longer_than_the_delay() {
    let text = file("0", 1.0, &format!("{REPLAY}[simulation]\ndt = 0.001\nhorizon = 0.05\n"));
    let file = load_str(&text, "guard.toml");
    let error = match file {
        Err(error) => error.to_string(),
        Ok(file) => simulate(&file.scenario).unwrap_err().to_string(),
    };
    assert!(error.contains("dt") && error.contains("smallest replay delay"), "{error}");
}

#[test]
fn dp5_never_steps_longer_than_the_delay() {
    let text = file("0", 1.0, &format!("{REPLAY}[simulation]\nintegrator = \"dp5\"\nhorizon = 0.05\n"));
    let result = run(&text);
    assert!(result.metrics.divergence.is_none());
    // The window [0.01, 0.04) is 300 delays long: at least 300 steps inside it.
    assert!(result.statistics.steps >= 300, "{} steps", result.statistics.steps);
    // Without a window the same system takes a handful of steps.
    let calm = run(&file("0", 1.0, "[simulation]\nintegrator = \"dp5\"\nhorizon = 0.05\n"));
    assert!(calm.statistics.steps < 50, "{} steps", calm.statistics.steps);
}

#[test]
fn a_window_shorter_than_a_step_is_stepped_onto_and_replays() {
    // dt = 1 ms, the window [0.5003, 0.5007) lies inside one step; τ = 0.1 s; samples every 0.1 ms.
    let anomaly = "[[anomaly]]\nstart = 0.5003\nduration = 0.0004\ndelay = 0.1\nchannels = [1]\n";
    let text =
        file("0.5*sin(3*t)", 1.0, &format!("{anomaly}[simulation]\ndt = 0.001\nhorizon = 0.6\nsample = 0.0001\n"));
    let result = run(&text);
    let trajectory = &result.trajectory;
    let [t, x, r, j] = ["t", "x1_1", "r1_1", "J"].map(|c| trajectory.column_index(c).expect("column"));
    let at = |time: f64| {
        let k = (time / 1e-4).round() as usize;
        let row = trajectory.row(k);
        assert!((row[t] - time).abs() < 1e-9);
        row
    };
    for time in [0.5003, 0.5004, 0.5005, 0.5006] {
        let row = at(time);
        assert_eq!(row[j], 1.0, "J(t) = 1 at t = {time}");
        let replayed = at(time - 0.1)[x];
        assert!((row[r] - replayed).abs() < 1e-9, "r({time}) = {} but x({}) = {replayed}", row[r], time - 0.1);
        assert!((row[r] - row[x]).abs() > 1e-6, "the replayed value differs from the current one");
    }
    for time in [0.5002, 0.5007, 0.5008] {
        let row = at(time);
        assert_eq!(row[j], 0.0, "J(t) = 0 at t = {time}");
        assert_eq!(row[r], row[x], "outside the window the received value is the current one");
    }
    // Both edges are steps: 600 grid steps plus the two edges split one step into three.
    assert_eq!(result.statistics.steps, 602);
}

#[test]
fn a_huge_delay_sizes_the_history_by_the_horizon() {
    let anomaly = "[[anomaly]]\nstart = 0.01\nduration = 0.02\ndelay = 1e308\nchannels = [1]\n";
    let result = run(&file("0", 1.0, &format!("{anomaly}[simulation]\nhorizon = 0.05\n")));
    assert!(result.metrics.divergence.is_none());
    // Replaying from before t = 0 gives x(0): the received value is the initial state inside the window.
    let trajectory = &result.trajectory;
    let (r, j) = (trajectory.column_index("r1_1").unwrap(), trajectory.column_index("J").unwrap());
    assert!(trajectory.rows().filter(|row| row[j] == 1.0).all(|row| row[r] == 1.0));
}

#[test]
fn a_history_that_would_not_fit_in_memory_is_refused_before_the_run() {
    let anomaly = "[[anomaly]]\nstart = 1\nduration = 1\ndelay = 1e6\nchannels = [1]\n";
    let text = file("0", 1.0, &format!("{anomaly}[simulation]\nhorizon = 1e6\nsample = 100\nmetric_interval = 100\n"));
    let file = load_str(&text, "guard.toml").unwrap();
    // The pre-run memory check's message (a run of 10⁶ s at this step would not return).
    let error = simulate(&file.scenario).unwrap_err().to_string();
    assert!(error.contains("replay history") && error.contains("above the limit of 4.3 GB"), "{error}");
    assert!(error.contains("raise the limit (`max_memory`)"), "the engine names its own setting: {error}");
}

#[test]
fn a_trajectory_that_would_not_fit_in_memory_is_refused_before_the_run() {
    let text = file("0", 1.0, "[simulation]\nhorizon = 1000\nsample = 0.00005\n");
    let scenario = load_str(&text, "guard.toml").unwrap().scenario;
    // 2·10⁷ + 1 samples × 7 columns × 8 bytes = 1.1 GB: within 4 GiB (the file loads). Lower the limit to see the
    // refusal, which comes before any run.
    assert_eq!(scenario.trajectory_shape(), (20_000_001, 7));
    let error = scenario.modified(|p| p.settings.max_memory_bytes = 1 << 30).unwrap_err().to_string();
    assert!(error.contains("20000001 samples × 7 columns = 1.1 GB in memory, above the limit of 1.1 GB"), "{error}");
}
