//! What `resilient paper` runs: the readings, a shortened horizon or another step, the threshold searches.

use resilient_experiments::{SearchSettings, ThresholdError};
use resilient_text::number;

use crate::ReportError;
use crate::reading::Reading;

/// What `resilient paper` runs.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSettings {
    /// The readings of the open choices (default: all five, the defaults first).
    pub readings: Vec<Reading>,
    /// A horizon instead of the paper's 15 s (for quick checks; the report says so).
    pub horizon: Option<f64>,
    /// An RK4 step instead of 1e-3 s.
    pub dt: Option<f64>,
    /// The threshold searches' settings; `None` skips them.
    pub thresholds: Option<SearchSettings>,
    /// The command line, for the manifest and the report.
    pub command: String,
    /// Also search the whole reading space (`--explore`: 288 readings × 5 scenarios, `resilient readings`).
    pub explore: bool,
}

impl Default for ReportSettings {
    fn default() -> Self {
        Self {
            readings: Reading::ALL.to_vec(),
            horizon: None,
            dt: None,
            thresholds: Some(SearchSettings::default()),
            command: "resilient paper".into(),
            explore: false,
        }
    }
}

impl ReportSettings {
    /// Checks the settings (the readings include the defaults, the horizon and step are positive numbers).
    pub fn validate(&self) -> Result<(), ReportError> {
        if self.readings.first() != Some(&Reading::Defaults) {
            return Err(ReportError::Settings("the readings must start with the defaults (`default`)".into()));
        }
        for (k, r) in self.readings.iter().enumerate() {
            if self.readings[..k].contains(r) {
                return Err(ReportError::Settings(format!("the reading `{r}` is given twice")));
            }
        }
        for (name, value) in [("horizon", self.horizon), ("dt", self.dt)] {
            if let Some(v) = value
                && !(v.is_finite() && v > 0.0)
            {
                return Err(ReportError::Settings(format!("--{name} must be a finite number > 0, got {v}")));
            }
        }
        if let Some(search) = &self.thresholds {
            // The same checks the searches make, before anything runs (a bad value would fail every search).
            search.validate().map_err(|error| match error {
                ThresholdError::Setting { field, message } => {
                    ReportError::Settings(SearchSettings::flagged(field, &message))
                }
                other => ReportError::Settings(other.to_string()),
            })?;
        }
        Ok(())
    }

    /// The flags that repeat these settings on `resilient simulate` (`--horizon 3 --dt 0.005`).
    pub fn simulate_flags(&self) -> Vec<String> {
        let mut flags = Vec::new();
        if let Some(h) = self.horizon {
            flags.extend(["--horizon".to_string(), number::exact(h)]);
        }
        if let Some(dt) = self.dt {
            flags.extend(["--dt".to_string(), number::exact(dt)]);
        }
        flags
    }

    /// True when the run differs from the paper's setting (a shorter horizon, another step).
    pub fn is_shortened(&self) -> bool {
        self.horizon.is_some() || self.dt.is_some()
    }
}
