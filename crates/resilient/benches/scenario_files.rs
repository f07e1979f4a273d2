//! Scenario files against native models: each paper scenario from its TOML file (`scenarios/paper/`) and as the
//! built-in native scenario, same settings (RK4, dt = 1e-3, 15 s); one right-hand-side evaluation of each; and the
//! time to read and validate a file.
//!
//! Run with `cargo bench -p resilient --bench scenario_files`. Target: the file at most 3× the native time.

use std::path::PathBuf;

use resilient::cases::PaperScenario;
use resilient::scenario::load_file;
use resilient::simulation::{Scenario, simulate};

#[path = "support/rhs.rs"]
mod rhs;

fn main() {
    divan::main();
}

const SCENARIOS: [PaperScenario; 5] = PaperScenario::ALL;

fn paper_file(scenario: PaperScenario) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper")
        .join(format!("{}.toml", scenario.short_name()))
}

fn from_file(scenario: PaperScenario) -> Scenario {
    load_file(paper_file(scenario)).expect("the paper files are valid").scenario
}

/// A whole run of the built-in native scenario.
#[divan::bench(args = SCENARIOS, sample_count = 10)]
fn run_native(bencher: divan::Bencher, scenario: PaperScenario) {
    let scenario = scenario.scenario();
    bencher.bench(|| simulate(divan::black_box(&scenario)).unwrap());
}

/// The same run from the scenario file.
#[divan::bench(args = SCENARIOS, sample_count = 10)]
fn run_file(bencher: divan::Bencher, scenario: PaperScenario) {
    let scenario = from_file(scenario);
    bencher.bench(|| simulate(divan::black_box(&scenario)).unwrap());
}

/// One right-hand-side evaluation of the native paper system, outside and inside a replay window.
#[divan::bench(args = [false, true])]
fn rhs_native(bencher: divan::Bencher, inside_window: bool) {
    rhs::bench(bencher, &PaperScenario::BoundedDuration.scenario(), inside_window);
}

/// The same evaluation with the file's expression-defined pendulums.
#[divan::bench(args = [false, true])]
fn rhs_file(bencher: divan::Bencher, inside_window: bool) {
    rhs::bench(bencher, &from_file(PaperScenario::BoundedDuration), inside_window);
}

/// Reading, parsing and validating one paper file (TOML, expressions, network, controllers, schedule).
#[divan::bench]
fn load_paper_file(bencher: divan::Bencher) {
    let path = paper_file(PaperScenario::BoundedDuration);
    bencher.bench(|| load_file(divan::black_box(&path)).unwrap());
}
