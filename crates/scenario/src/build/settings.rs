//! The `[simulation]` and `[output]` tables, and a scenario that does not check, at the key it names.

use resilient_simulation::{IntegratorChoice, ScenarioError, Setting, SimulationSettings};
use toml::Spanned;

use super::{Builder, Result, span};
use crate::error::ScenarioFileError;
use crate::raw::{Number, RawOutput, RawSimulation};

impl Builder<'_> {
    /// A scenario that does not check, at the key of `[simulation]` it names (the whole file when the setting is a
    /// default), spelled as the file's keys.
    pub(super) fn scenario_error(
        &self,
        error: ScenarioError,
        simulation: Option<&Spanned<RawSimulation>>,
    ) -> ScenarioFileError {
        let ScenarioError::Setting(setting) = &error else {
            return ScenarioFileError::whole_file(self.source.file, error.to_string());
        };
        let Some(raw) = simulation else {
            return ScenarioFileError::whole_file(self.source.file, error.to_string());
        };
        let values = raw.get_ref();
        let value = match setting.setting() {
            Setting::Dt => values.dt.as_ref(),
            Setting::Rtol => values.rtol.as_ref(),
            Setting::Atol => values.atol.as_ref(),
            Setting::Horizon => values.horizon.as_ref(),
            Setting::Sample => values.sample.as_ref(),
            Setting::MetricInterval => values.metric_interval.as_ref(),
            Setting::DivergenceThreshold => values.divergence_threshold.as_ref(),
            Setting::ConvergenceTolerance => values.convergence_tolerance.as_ref(),
            Setting::ConvergenceWindow => values.convergence_window.as_ref(),
            _ => None,
        };
        let key = |s: Setting| format!("`{}`", s.key());
        let at = value.map_or(span(raw), span);
        self.error(at, format!("[simulation], `{}`", setting.setting().key()), setting.describe(&key))
    }

    pub(super) fn simulation(
        &self,
        raw: Option<&Spanned<RawSimulation>>,
        output: Option<&Spanned<RawOutput>>,
    ) -> Result<SimulationSettings> {
        let mut settings = SimulationSettings::default();
        if let Some(weights) = output.and_then(|o| o.get_ref().weights.as_ref()) {
            settings.record_weights = *weights.get_ref();
        }
        let Some(raw) = raw else {
            return Ok(settings);
        };
        let table = "[simulation]";
        let simulation = raw.get_ref();
        let here = |key: &str| format!("{table}, `{key}`");
        let integrator = match &simulation.integrator {
            None => "rk4",
            Some(value) => self.keyword(value, &here("integrator"), &["rk4", "dp5"])?,
        };
        let wrong = |value: &Option<Number>, key: &str, belongs: &str| -> Result<()> {
            match value {
                Some(v) => Err(self.error(
                    span(v),
                    here(key),
                    format!("`{key}` applies to the {belongs} integrator, but `integrator` is {integrator}"),
                )),
                None => Ok(()),
            }
        };
        settings.integrator = if integrator == "rk4" {
            wrong(&simulation.rtol, "rtol", "dp5")?;
            wrong(&simulation.atol, "atol", "dp5")?;
            let dt = match &simulation.dt {
                Some(v) => self.positive(v, &here("dt"))?,
                None => IntegratorChoice::DEFAULT_DT,
            };
            IntegratorChoice::Rk4 { dt }
        } else {
            wrong(&simulation.dt, "dt", "rk4")?;
            let rtol = simulation.rtol.as_ref().map(|v| self.positive(v, &here("rtol"))).transpose()?;
            let atol = simulation.atol.as_ref().map(|v| self.positive(v, &here("atol"))).transpose()?;
            IntegratorChoice::Dp5 {
                rtol: rtol.unwrap_or(IntegratorChoice::DEFAULT_RTOL),
                atol: atol.unwrap_or(IntegratorChoice::DEFAULT_ATOL),
            }
        };
        let fields: [(&str, &Option<Number>, &mut f64); 6] = [
            ("horizon", &simulation.horizon, &mut settings.horizon),
            ("sample", &simulation.sample, &mut settings.sample_interval),
            ("metric_interval", &simulation.metric_interval, &mut settings.metric_interval),
            ("divergence_threshold", &simulation.divergence_threshold, &mut settings.divergence_threshold),
            ("convergence_tolerance", &simulation.convergence_tolerance, &mut settings.convergence_tolerance),
            ("convergence_window", &simulation.convergence_window, &mut settings.convergence_window),
        ];
        for (key, value, target) in fields {
            if let Some(v) = value {
                *target = self.positive(v, &here(key))?;
            }
        }
        Ok(settings)
    }
}
