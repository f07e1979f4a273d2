//! The run manifest written beside every output (`manifest.json`): what produced it and how to repeat it.

use std::path::Path;

use resilient_simulation::{IntegratorChoice, Scenario};
use serde::{Deserialize, Serialize};
use serde_json::json;
use sha2::{Digest, Sha256};

/// Where the scenario came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioSource {
    /// The name as given (`paper:bounded-duration`, a file path).
    pub name: String,
    /// The file, when the scenario was read from one.
    pub file: Option<String>,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: Option<String>,
}

impl ScenarioSource {
    /// A built-in scenario.
    pub fn builtin(name: &str) -> Self {
        Self { name: name.to_string(), file: None, sha256: None }
    }

    /// A scenario read from `path` with contents `bytes`.
    pub fn file(name: &str, path: &Path, bytes: &[u8]) -> Self {
        Self { name: name.to_string(), file: Some(path.display().to_string()), sha256: Some(sha256_hex(bytes)) }
    }
}

/// SHA-256 of `bytes`, as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Version, commit, command, scenario source, every setting and seed of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// `resilient` version.
    pub version: String,
    /// Git commit of the build (`-dirty` when built from modified files), or `unknown`.
    pub git_commit: String,
    /// The command line.
    pub command: String,
    /// What was run.
    pub scenarios: Vec<ScenarioSource>,
    /// Every setting, as the command resolved them.
    pub settings: serde_json::Value,
    /// Seeds of random draws (sweeps, noisy or lossy channels), if any.
    pub seeds: Vec<u64>,
    /// The files written beside the manifest.
    pub outputs: Vec<String>,
}

/// Removes what an earlier run wrote into `dir`: the outputs its `manifest.json` lists (relative paths inside `dir`
/// only), the directories that leaves empty, and the manifest itself, so no stale file of that run survives a new
/// one (e.g. a `results.parquet` the new run does not write). Returns the earlier manifest, or `None` when `dir`
/// holds no readable one (then nothing is removed).
pub fn remove_previous_outputs(dir: &Path) -> Result<Option<Manifest>, crate::OutputError> {
    let manifest_path = dir.join(MANIFEST_JSON);
    let Some(manifest) =
        std::fs::read_to_string(&manifest_path).ok().and_then(|text| serde_json::from_str::<Manifest>(&text).ok())
    else {
        return Ok(None);
    };
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| crate::OutputError::Io { path, source }
    };
    let mut parents = std::collections::BTreeSet::new();
    for output in &manifest.outputs {
        let relative = Path::new(output);
        if !relative.components().all(|c| matches!(c, std::path::Component::Normal(_))) {
            continue;
        }
        let path = dir.join(relative);
        if path.is_file() {
            std::fs::remove_file(&path).map_err(io(&path))?;
        }
        let mut parent = relative.parent();
        while let Some(p) = parent.filter(|p| !p.as_os_str().is_empty()) {
            parents.insert(p.to_path_buf());
            parent = p.parent();
        }
    }
    // (A manifest may list itself among the outputs: then it is gone already.)
    if manifest_path.is_file() {
        std::fs::remove_file(&manifest_path).map_err(io(&manifest_path))?;
    }
    // Its directories, deepest first; one that still holds other files stays.
    let mut parents: Vec<_> = parents.into_iter().collect();
    parents.sort_by_key(|p| std::cmp::Reverse(p.components().count()));
    for p in parents {
        let _ = std::fs::remove_dir(dir.join(p));
    }
    Ok(Some(manifest))
}

impl Manifest {
    /// A manifest for this build.
    pub fn new(command: String, scenarios: Vec<ScenarioSource>, settings: serde_json::Value) -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: env!("RESILIENT_GIT_COMMIT").to_string(),
            command,
            scenarios,
            settings,
            seeds: Vec::new(),
            outputs: Vec::new(),
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a manifest serializes") + "\n"
    }
}

/// The name of the manifest file.
pub const MANIFEST_JSON: &str = "manifest.json";

/// Every setting of a scenario that decides its runs, as JSON: integrator, horizon, sampling, metric and
/// convergence settings, replay mode, the controllers (γ, Ω, basis) and the schedule with its kinds' parameters and
/// resting times. For manifests of commands that run many variants of one scenario (sweeps, maps).
pub fn scenario_settings(scenario: &Scenario) -> serde_json::Value {
    let settings = &scenario.settings();
    let integrator = match settings.integrator {
        IntegratorChoice::Rk4 { dt } => json!({ "kind": "rk4", "dt": dt }),
        IntegratorChoice::Dp5 { rtol, atol } => json!({ "kind": "dp5", "rtol": rtol, "atol": atol }),
    };
    let controllers = scenario.system().controllers();
    let windows: Vec<serde_json::Value> = scenario
        .schedule()
        .windows()
        .iter()
        .map(|w| {
            let parameters: std::collections::BTreeMap<String, f64> = w.kind.parameters().into_iter().collect();
            json!({
                "start": w.start,
                "duration": w.duration,
                "kind": w.kind.name(),
                "parameters": parameters,
                "channels": w.channels.iter().map(|c| c + 1).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "scenario": scenario.name(),
        "description": scenario.description(),
        "subsystems": scenario.system().network().len(),
        "integrator": integrator,
        "horizon": settings.horizon,
        "sample": settings.sample_interval,
        "metric_interval": settings.metric_interval,
        "divergence_threshold": settings.divergence_threshold,
        "convergence_tolerance": settings.convergence_tolerance,
        "convergence_window": settings.convergence_window,
        "record_weights": settings.record_weights,
        "recorded_subsystems": settings.recorded_subsystems.as_ref().map(|r| r.iter().map(|i| i + 1).collect::<Vec<_>>()),
        "max_memory_bytes": settings.max_memory_bytes,
        "replay": scenario.schedule().replay_mode().keyword(),
        "gains": controllers.iter().map(|c| c.design().gain()).collect::<Vec<_>>(),
        "omega": controllers.iter().map(|c| c.bounding_function().describe()).collect::<Vec<_>>(),
        "robust": controllers.iter().map(|c| c.robust_law().describe()).collect::<Vec<_>>(),
        "basis": controllers.iter().map(|c| c.basis().describe()).collect::<Vec<_>>(),
        "schedule": windows,
        "resting_times": scenario.schedule().resting_times(),
    })
}

/// The seeds of a scenario's random anomaly kinds (packet drop, noise), in window order, without repeats.
pub fn schedule_seeds(scenario: &Scenario) -> Vec<u64> {
    let mut seeds = Vec::new();
    for window in scenario.schedule().windows() {
        for (name, value) in window.kind.parameters() {
            let seed = value as u64;
            if name == "seed" && !seeds.contains(&seed) {
                seeds.push(seed);
            }
        }
    }
    seeds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_of_known_strings() {
        assert_eq!(sha256_hex(b""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
        assert_eq!(sha256_hex(b"abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    }
}
