//! Bounds benchmarks: the two theorems from their inputs, the Lipschitz estimates of the paper's case over a given
//! box, and the whole analysis (baseline run for the box, estimates, anomalous run for the checks).
//!
//! Run with `cargo bench -p resilient-bounds --bench bounds`.

use resilient_bounds::{AnalysisOptions, BoxChoice, StateBox, analyse};
use resilient_cases::PaperScenario;

fn main() {
    divan::main();
}

/// Theorems 1 and 2 for the paper's constants and two windows (the log-space path of eq. 91 included).
#[divan::bench]
fn theorems(bencher: divan::Bencher) {
    let options = AnalysisOptions::default();
    let report = analyse(&PaperScenario::SufficientResting.scenario(), &options).unwrap();
    let inputs = report.inputs;
    bencher.bench(|| {
        let inputs = divan::black_box(&inputs);
        (inputs.duration_bound().unwrap(), inputs.resting_bound().unwrap())
    });
}

/// The four Lipschitz constants of the paper's four subsystems over [−4, 4]² (16 maximisations of 4096 samples
/// plus refinement), without any run.
#[divan::bench(sample_count = 20)]
fn lipschitz_estimates_given_box(bencher: divan::Bencher) {
    let scenario = PaperScenario::SufficientResting.scenario();
    let options = AnalysisOptions {
        state_box: BoxChoice::Given(vec![StateBox::symmetric(2, 4.0).unwrap(); 4]),
        check_run: false,
        ..AnalysisOptions::default()
    };
    bencher.bench(|| analyse(divan::black_box(&scenario), &options).unwrap());
}

/// Everything `resilient bounds paper:sufficient-resting` computes: two 15 s runs and the estimates.
#[divan::bench(sample_count = 10)]
fn analyse_paper_case(bencher: divan::Bencher) {
    let scenario = PaperScenario::SufficientResting.scenario();
    let options = AnalysisOptions::default();
    bencher.bench(|| analyse(divan::black_box(&scenario), &options).unwrap());
}
