//! Finding a scenario by name.

use resilient_cases::{BUILTIN_SCENARIOS, builtin};
use resilient_simulation::Scenario;

use crate::failure::{Failure, input};

/// Loads a built-in scenario by name.
pub fn load(spec: &str) -> Result<Scenario, Failure> {
    match builtin(spec) {
        Some(Ok(scenario)) => return Ok(scenario),
        Some(Err(message)) => return Err(input(format!("scenario `{spec}`: {message}"))),
        None => {}
    }
    let names: Vec<&str> = BUILTIN_SCENARIOS.iter().map(|(name, _)| *name).collect();
    let suggestion = closest(spec, &names).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
    Err(input(format!("unknown scenario `{spec}`{suggestion}; the built-in scenarios are: {}", names.join(", "))))
}

/// The candidate closest to `word` by edit distance, if it is close enough to be a plausible typo.
pub fn closest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    if let Some(prefixed) = candidates.iter().find(|c| c.starts_with(word) && !word.is_empty()) {
        return Some(prefixed);
    }
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|(d, c)| *d <= (c.len() / 3).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut current = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            current[j + 1] = (previous[j] + usize::from(ca != cb)).min(previous[j + 1] + 1).min(current[j] + 1);
        }
        previous = current;
    }
    previous[b.len()]
}
