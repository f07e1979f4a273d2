//! A fuzz test in the normal suite: mutations of every shipped scenario file (`scenarios/**/*.toml`) and of the
//! bad-input corpus go through the whole validation. Each mutated text is either a valid scenario (whose `check`
//! report prints) or one error whose message names the file, with a non-empty description; never a panic.
//!
//! Mutations: byte flips, deletions and insertions, duplicated and deleted lines, numbers replaced by extremes
//! (0, −0, ±1e308, 1e-308, ±inf, nan, 2^63, 1e400, …), keys renamed (typos, other keys, case). Each case applies one
//! to four of them. The cases are split over several tests so that the test harness runs them in parallel;
//! together they feed [`TOTAL`] inputs.

use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use proptest::prelude::*;
use resilient_scenario::load_str;

#[path = "support/mutate.rs"]
mod mutate;

use mutate::{EXTREMES, KEYS, Mutation, apply, mutation};

/// Inputs of all the tests of this file together.
pub const TOTAL: u32 = CASES_PER_TEST * 4;
const CASES_PER_TEST: u32 = 3000;

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries {
        let path = entry.unwrap().path();
        if path.is_dir() {
            toml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

/// The shipped scenario files (not the sweep files), then the bad-input corpus.
static BASES: LazyLock<Vec<(String, String)>> = LazyLock::new(|| {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = shipped(&root);
    let mut corpus = Vec::new();
    toml_files(&root.join("crates/scenario/tests/bad-scenarios"), &mut corpus);
    corpus.sort();
    files.extend(corpus);
    let bases: Vec<(String, String)> = files
        .into_iter()
        .map(|f| (f.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&f).unwrap()))
        .collect();
    assert!(bases.len() >= 100, "{} base files", bases.len());
    bases
});

fn shipped(root: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    toml_files(&root.join("scenarios"), &mut files);
    files.retain(|f| !f.components().any(|c| c.as_os_str() == "sweeps"));
    files.sort();
    files
}

/// How many of [`BASES`] are shipped scenario files (they come first).
static SHIPPED: LazyLock<usize> = LazyLock::new(|| {
    let count = shipped(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")).len();
    assert!(count >= 14, "{count} shipped scenario files");
    count
});

/// The property: a valid scenario, or one error that names the file.
fn check(base: usize, mutations: &[Mutation]) -> Result<(), TestCaseError> {
    let (name, text) = &BASES[base % BASES.len()];
    let bytes = mutations.iter().fold(text.clone().into_bytes(), apply);
    // Files are read as UTF-8 (`load_file` refuses other bytes with its own message); mutate on the text.
    let text = String::from_utf8_lossy(&bytes);
    let file = format!("mutated-{name}");
    match load_str(&text, &file) {
        Ok(scenario) => {
            prop_assert!(!scenario.report().is_empty());
            run_briefly(scenario.scenario)?;
        }
        Err(error) => {
            let message = error.to_string();
            prop_assert!(message.starts_with(&file), "does not name the file: {message}");
            prop_assert!(!error.message.trim().is_empty(), "empty message: {message}");
            prop_assert!(!message.contains("internal error"), "{message}");
        }
    }
    Ok(())
}

/// Runs a valid mutant for 0.02 s (small ones only): every sample finite, or a divergence, or a refusal of its
/// settings with a message.
fn run_briefly(scenario: resilient_simulation::Scenario) -> Result<(), TestCaseError> {
    if scenario.system().network().len() > 12 || scenario.schedule().windows().len() > 32 {
        return Ok(());
    }
    if let resilient_simulation::IntegratorChoice::Rk4 { dt } = scenario.settings().integrator
        && dt < 1e-4
    {
        return Ok(());
    }
    let shortened = scenario.modified(|p| {
        let settings = &mut p.settings;
        settings.horizon = settings.horizon.min(0.02);
        settings.sample_interval = settings.sample_interval.max(1e-3);
        settings.metric_interval = settings.metric_interval.max(1e-3);
    });
    let scenario = match shortened {
        Ok(scenario) => scenario,
        Err(refusal) => {
            prop_assert!(!refusal.to_string().is_empty(), "a refusal says why");
            return Ok(());
        }
    };
    match resilient_simulation::simulate(&scenario) {
        Ok(result) => {
            for row in result.trajectory.rows() {
                prop_assert!(row.iter().all(|v| v.is_finite()), "a non-finite sample");
            }
        }
        Err(error) => prop_assert!(!error.to_string().is_empty()),
    }
    Ok(())
}

fn config() -> ProptestConfig {
    ProptestConfig { cases: CASES_PER_TEST, max_shrink_iters: 2000, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_scenarios_byte_level(base in any::<usize>(), mutations in prop::collection::vec(mutation(), 1..4)) {
        check(base, &mutations)?;
    }

    #[test]
    fn mutated_scenarios_numbers(base in any::<usize>(), at in prop::collection::vec((any::<usize>(), 0..EXTREMES.len()), 1..4)) {
        let mutations: Vec<Mutation> = at.into_iter().map(|(k, e)| Mutation::ReplaceNumber(k, e)).collect();
        check(base, &mutations)?;
    }

    #[test]
    fn mutated_scenarios_keys_and_lines(base in any::<usize>(), picks in prop::collection::vec((any::<usize>(), any::<usize>(), 0..KEYS.len(), 0u8..5), 1..4)) {
        let mutations: Vec<Mutation> = picks
            .into_iter()
            .map(|(a, b, key, which)| match which {
                0 => Mutation::RenameKey(a, key),
                1 => Mutation::TypoKey(a),
                2 => Mutation::DuplicateLine(a),
                3 => Mutation::DeleteLine(a),
                _ => Mutation::SwapLines(a, b),
            })
            .collect();
        check(base, &mutations)?;
    }

    /// Shipped files only (valid ones), so that most mutants get deep into the validation.
    #[test]
    fn mutated_shipped_scenarios(base in any::<usize>(), mutations in prop::collection::vec(mutation(), 1..3)) {
        check(base % *SHIPPED, &mutations)?;
    }
}

#[test]
fn the_mutators_find_numbers_and_keys() {
    let text = b"gain = 2\n  delay = 1e-3 # x\nnominal = \"-0.5*x1\"\n[a]\n";
    assert_eq!(mutate::numbers(text).len(), 3, "2, 1e-3 and -0.5; the 1 of x1 is not a number");
    let keys: Vec<&[u8]> = mutate::keys(text).iter().map(|&(b, e)| &text[b..e]).collect();
    assert_eq!(keys, vec![&b"gain"[..], b"delay", b"nominal"]);
    let replaced = apply(text.to_vec(), &Mutation::ReplaceNumber(1, 8));
    assert!(String::from_utf8(replaced).unwrap().contains("delay = inf"));
}
