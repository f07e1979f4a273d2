//! How long an anomaly does the paper's system really survive? The empirical duration threshold of the
//! bounded-duration schedule (all six windows' durations varied, starts kept) found by bracketing and bisection,
//! beside Theorem 1's bound t_d*.
//!
//! Run: `cargo run --release -p resilient --example threshold`

use resilient::bounds::{AnalysisOptions, analyse};
use resilient::cases::PaperScenario;
use resilient::experiments::{ScheduleParameter, SearchSettings, Theorem, TheoremBound, ThresholdProblem};

fn main() {
    let scenario = PaperScenario::BoundedDuration.scenario();
    let report = analyse(&scenario, &AnalysisOptions::default()).expect("the bounds of the paper's case");
    let bound = report.duration.t_d_bound.value().map(|seconds| TheoremBound::seconds(Theorem::Duration, seconds));
    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Duration, None).expect("a searchable schedule");
    let settings = SearchSettings { tolerance: 1e-3, points: 32, ..SearchSettings::default() };
    let threshold = problem.run(&settings, bound).expect("the runs can be carried out");
    print!("{}", threshold.to_text());
}
