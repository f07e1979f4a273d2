//! What produced the report: the build's commit, and how long each stage took on how many threads.

use resilient_output::Manifest;
use resilient_text::duration;

use crate::evidence::Timing;

/// The commit of the build, as the manifests record it.
pub fn git_commit() -> String {
    Manifest::new(String::new(), vec![], serde_json::Value::Null).git_commit
}

/// `Produced in 14.5 s of wall time on 2 worker threads (a release build): simulations 1.2 s, …`.
pub fn timings_text(timings: &[Timing], total: f64, threads: usize) -> String {
    let parts: Vec<String> = timings.iter().map(|t| format!("{} {}", t.stage, duration::elapsed(t.seconds))).collect();
    let build = if cfg!(debug_assertions) { "a debug build" } else { "a release build" };
    format!(
        "Produced in {} of wall time on {threads} worker thread{} ({build}): {}.",
        duration::elapsed(total),
        if threads == 1 { "" } else { "s" },
        parts.join(", ")
    )
}
