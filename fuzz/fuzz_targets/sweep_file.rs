//! Sweep files: any text either becomes a validated sweep plan or one error message. The base scenario is a
//! built-in one when the file names one, else a small fixed scenario (files are not read).
#![no_main]

use libfuzzer_sys::fuzz_target;
use resilient_experiments::sweep::{SweepFile, SweepPlan};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let file = match SweepFile::parse(text) {
        Ok(file) => file,
        Err(message) => {
            assert!(!message.is_empty());
            return;
        }
    };
    let base = match resilient_cases::builtin(&file.base) {
        Some(Ok(scenario)) if scenario.system.network().len() <= 64 => scenario,
        Some(Err(message)) => {
            assert!(!message.is_empty());
            return;
        }
        _ => resilient_cases::builtin("paper:bounded-duration").expect("built-in").expect("valid"),
    };
    let (design, targets) = match file.design() {
        Ok(design) => design,
        Err(error) => {
            assert!(!error.to_string().is_empty());
            return;
        }
    };
    // Plans of many runs are checked run by run before anything runs; keep the fuzzer's inputs fast.
    let runs: usize = match &design {
        resilient_experiments::sweep::Design::Grid(axes) => {
            axes.iter().map(|a| a.values.len()).fold(1usize, |a, b| a.saturating_mul(b))
        }
        resilient_experiments::sweep::Design::Random { runs, .. } => *runs,
    };
    if runs > 20_000 {
        return;
    }
    match SweepPlan::new(base, design, targets) {
        Ok(plan) => {
            assert!(!plan.is_empty());
            let last = plan.len() - 1;
            for run in [0, last / 2, last] {
                let _ = plan.point(run).describe();
                let _ = plan.scenario(run);
            }
        }
        Err(error) => assert!(!error.to_string().is_empty()),
    }
});
