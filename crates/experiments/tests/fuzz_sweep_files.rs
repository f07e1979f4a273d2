//! A fuzz test in the normal suite: mutations of the shipped sweep files (`scenarios/sweeps/*.toml`) and of the
//! sweep files of the bad-input corpus (`tests/bad-inputs/files/sweep-*.toml`) go through parsing, the design and
//! the plan (every run's schedule built and checked). Each is a plan or one non-empty error; never a panic. The
//! base scenario is the built-in one the file names, else `paper:bounded-duration` (files are not read here; the
//! CLI tests cover those).

use std::path::PathBuf;
use std::sync::LazyLock;

use proptest::prelude::*;
use resilient_experiments::sweep::{AxisValues, Design, Distribution, SweepFile, SweepPlan};

#[path = "../../scenario/tests/support/mutate.rs"]
mod mutate;

use mutate::{Mutation, apply, mutation};

/// Inputs of all the tests of this file together.
pub const TOTAL: u32 = 2 * CASES_PER_TEST;
const CASES_PER_TEST: u32 = 2500;

/// Plans of more runs × windows are not built here (each run's schedule is checked, which takes a while for 10⁶
/// runs); their limits are tested on their own.
const MAX_WORK: usize = 20_000;

static BASES: LazyLock<Vec<String>> = LazyLock::new(|| {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files: Vec<PathBuf> = Vec::new();
    for (dir, prefix) in [("scenarios/sweeps", ""), ("tests/bad-inputs/files", "sweep-")] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if name.starts_with(prefix) && name.ends_with(".toml") {
                files.push(path);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 10, "{} sweep files", files.len());
    files.iter().map(|f| std::fs::read_to_string(f).unwrap()).collect()
});

/// Runs times the most windows a run asks for (the work of checking the plan).
fn work(design: &Design) -> usize {
    match design {
        Design::Grid(axes) => {
            let runs = axes.iter().map(|a| a.values.len()).fold(1usize, |a, b| a.saturating_mul(b));
            let windows = axes
                .iter()
                .filter_map(|a| match &a.values {
                    AxisValues::Counts(v) => v.iter().copied().max(),
                    _ => None,
                })
                .max()
                .unwrap_or(1);
            runs.saturating_mul(windows)
        }
        Design::Random { runs, distributions, .. } => {
            let windows = distributions
                .iter()
                .filter_map(|(_, d)| match d {
                    Distribution::Integers(_, high) => Some(*high),
                    Distribution::CountChoice(v) => v.iter().copied().max(),
                    _ => None,
                })
                .max()
                .unwrap_or(1);
            runs.saturating_mul(windows)
        }
    }
}

fn check(base: usize, mutations: &[Mutation]) -> Result<(), TestCaseError> {
    let text = &BASES[base % BASES.len()];
    let bytes = mutations.iter().fold(text.clone().into_bytes(), apply);
    let text = String::from_utf8_lossy(&bytes);
    let file = match SweepFile::parse(&text) {
        Ok(file) => file,
        Err(message) => {
            prop_assert!(!message.message.trim().is_empty());
            prop_assert!(message.to_string().starts_with("sweep file"), "{message}");
            return Ok(());
        }
    };
    let scenario = match resilient_cases::builtin(&file.base) {
        Some(Ok(scenario)) if scenario.system().network().len() <= 16 => scenario,
        Some(Err(message)) => {
            prop_assert!(!message.is_empty());
            return Ok(());
        }
        _ => resilient_cases::builtin("paper:bounded-duration").unwrap().unwrap(),
    };
    let (design, targets) = match file.design() {
        Ok(design) => design,
        Err(error) => {
            prop_assert!(!error.to_string().trim().is_empty());
            return Ok(());
        }
    };
    if work(&design) > MAX_WORK {
        return Ok(());
    }
    match SweepPlan::new(scenario, design, targets) {
        Ok(plan) => {
            prop_assert!(!plan.is_empty());
            for run in [0, plan.len() / 2, plan.len() - 1] {
                prop_assert!(!plan.point(run).describe().is_empty() || plan.varied().is_empty());
                // Every run was checked when the plan was made: its scenario builds.
                prop_assert!(plan.scenario(run).is_ok(), "run {} of a valid plan fails", run);
            }
        }
        Err(error) => prop_assert!(!error.to_string().trim().is_empty()),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES_PER_TEST, ..ProptestConfig::default() })]

    #[test]
    fn mutated_sweep_files(base in any::<usize>(), mutations in prop::collection::vec(mutation(), 1..4)) {
        check(base, &mutations)?;
    }

    #[test]
    fn mutated_sweep_file_numbers(base in any::<usize>(), at in prop::collection::vec((any::<usize>(), 0..mutate::EXTREMES.len()), 1..3)) {
        let mutations: Vec<Mutation> = at.into_iter().map(|(k, e)| Mutation::ReplaceNumber(k, e)).collect();
        check(base, &mutations)?;
    }
}

/// Found by this test: `windows = { integers = [1, 1000000] }` built schedules of up to 10⁶ windows for every run
/// (27 s for 200 runs), and nothing bounded the count: 10¹⁸ windows exhausted memory.
#[test]
fn window_counts_beyond_the_limit_are_refused_before_any_schedule_is_built() {
    let base = || resilient_cases::builtin("paper:bounded-duration").unwrap().unwrap();
    for text in [
        "base = \"paper:bounded-duration\"\n[grid]\nwindows = [2, 1000000000000000000]\n",
        "base = \"paper:bounded-duration\"\n[random]\nruns = 3\nwindows = { integers = [1, 1000000000000000000] }\n",
        "base = \"paper:bounded-duration\"\n[random]\nruns = 3\nwindows = { choice = [1, 1000001] }\n",
    ] {
        let (design, targets) = SweepFile::parse(text).unwrap().design().unwrap();
        // The limit's own message: the count is checked before any window is made (making 10¹⁸ would not return).
        let error = SweepPlan::new(base(), design, targets).unwrap_err().to_string();
        assert!(error.contains("windows are more than a schedule may hold (1000000)"), "{error}");
    }
}
