//! The bounds of Theorems 1–2 for the commands that compare with them (`threshold`, `map`).

use resilient_bounds::{AnalysisOptions, Bound, analyse};
use resilient_experiments::{ScheduleParameter, Target, TheoremBound};
use resilient_simulation::Scenario;

/// The bound of Theorem 1 (t_d*) and of Theorem 2 (t_r* after each window), or why there are none.
pub struct TheoremBounds {
    /// t_d* (eq. 20).
    pub duration: Result<TheoremBound, String>,
    /// t_r* after window h (eq. 91), one per window in start order.
    pub resting: Vec<Result<TheoremBound, String>>,
}

fn theorem_bound(label: &str, symbol: &str, bound: &Bound) -> Result<TheoremBound, String> {
    match (bound.value(), bound.log10()) {
        (Some(value), _) if value.is_finite() => Ok(TheoremBound::seconds(label, symbol, value)),
        (_, Some(log10)) => Ok(TheoremBound::log10_seconds(label, symbol, log10)),
        _ => Err(format!("{label} gives no positive {symbol}: {bound}")),
    }
}

/// The bounds for `scenario` with the default options of `resilient bounds` (θ̄ = λ̄ = ϑ_i = 1, Lipschitz constants
/// estimated over the default box). The bounds do not depend on the scenario's own run, so it is not checked.
pub fn bounds(scenario: &Scenario) -> Result<TheoremBounds, String> {
    let options = AnalysisOptions { check_run: false, ..AnalysisOptions::default() };
    let report = analyse(scenario, &options).map_err(|e| format!("the bounds: {e}"))?;
    if let Some(reason) = &report.not_applicable {
        return Err(reason.clone());
    }
    Ok(TheoremBounds {
        duration: theorem_bound("Theorem 1", "t_d*", &report.duration.t_d_bound),
        resting: report.resting.required.iter().map(|b| theorem_bound("Theorem 2", "t_r*", b)).collect(),
    })
}

impl TheoremBounds {
    /// No bounds: for the parameters the theorems do not bound, whose answer does not depend on them.
    pub fn none() -> Self {
        Self { duration: Err("not computed".into()), resting: Vec::new() }
    }

    /// The bound to compare a search of `parameter` on `target` with, or why there is none.
    pub fn for_parameter(&self, parameter: ScheduleParameter, target: Target) -> Result<TheoremBound, String> {
        match parameter {
            ScheduleParameter::Duration => self.duration.clone(),
            ScheduleParameter::Resting => match target {
                Target::Window(k) => {
                    self.resting.get(k.wrapping_sub(1)).cloned().unwrap_or_else(|| Err(format!("no window {k}")))
                }
                // Every resting time at once: the largest requirement.
                Target::All => self
                    .resting
                    .iter()
                    .filter_map(|b| b.as_ref().ok())
                    .max_by(|a, b| a.value.log10().total_cmp(&b.value.log10()))
                    .cloned()
                    .ok_or_else(|| "Theorem 2 gives no positive t_r* for these windows".to_string()),
            },
            ScheduleParameter::Delay => {
                Err("Theorems 1–2 do not depend on the delay τ, so they give no bound on it".to_string())
            }
            ScheduleParameter::Magnitude => {
                Err("Theorems 1–2 apply to replay anomalies only, not to the magnitude of other kinds".to_string())
            }
            other => Err(format!("Theorems 1–2 give no bound on the {}", other.keyword())),
        }
    }
}
