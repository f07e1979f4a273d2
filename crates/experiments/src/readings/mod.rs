//! The reading space of Section V, searched: every combination of the choices the paper leaves open (docs/model.md
//! §3–§4, §8), each run on the five paper scenarios and judged against the paper's qualitative claims.
//!
//! A [`Reading`] is one value of each open choice: the bounding function Ω, the replay mode, the robust law, the
//! basis width σ, the centre layout, and projection. [`Reading::all`] lists the 3 × 2 × 3 × 4 × 2 × 2 = 288 of them;
//! [`explore`] (or [`search`], which also counts the runs) runs each on the five scenarios of
//! [`resilient_cases::paper::PaperScenario`] in parallel, and
//! [`claims`] judges claims (a)–(i) of Section V on the outcomes.

pub mod claims;
mod explore;
pub mod output;

use resilient_anomaly::ReplayMode;
use resilient_controller::{BasisChoice, CentreLayout, Projection, StandardBound, StandardRobustLaw};
use resilient_simulation::{OverrideError, Overrides, Scenario, ScenarioError};

pub use claims::{Claim, ClaimResults};
pub use explore::{ExploreOptions, ReadingResult, ScenarioOutcome, Search, explore, search};

/// How far projection's bounds lie beyond the initial estimates when a reading turns it on: θ̄ = 4 ‖θ̂_i(0)‖₂ and
/// λ̄ = 4 |λ̂_i(0)|, wide enough to hold the initial estimates (the paper's simulation gives no bounds).
pub const PROJECTION_MARGIN: f64 = 4.0;

/// The values of each open choice, in the order [`Reading::all`] enumerates them.
pub const OMEGA_CHOICES: [StandardBound; 3] =
    [StandardBound::EuclideanNorm, StandardBound::One, StandardBound::ManhattanNorm];
/// The replay modes (docs/model.md §4).
pub const REPLAY_CHOICES: [ReplayMode; 2] = [ReplayMode::Measurements, ReplayMode::Controller];
/// The robust laws (eq. 13, 17; docs/model.md §3), the smooth one with its default ε.
pub const ROBUST_CHOICES: [StandardRobustLaw; 3] = [
    StandardRobustLaw::Literal,
    StandardRobustLaw::Sign,
    StandardRobustLaw::Smooth { epsilon: StandardRobustLaw::DEFAULT_EPSILON },
];
/// The basis widths σ.
pub const SIGMA_CHOICES: [f64; 4] = [0.25, 0.5, 1.0, 2.0];
/// The centre layouts.
pub const CENTRE_CHOICES: [CentreLayout; 2] = [CentreLayout::Diagonal, CentreLayout::Grid];

/// One value of each open choice of Section V.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// The bounding function Ω_i.
    pub omega: StandardBound,
    /// The replay mode.
    pub replay: ReplayMode,
    /// The robust law.
    pub robust: StandardRobustLaw,
    /// The basis width σ.
    pub sigma: f64,
    /// The centre layout of the Gaussian basis.
    pub centres: CentreLayout,
    /// Projection on, with bounds [`PROJECTION_MARGIN`] times the initial estimates.
    pub projection: bool,
}

impl Reading {
    /// The reading of the main job's `default`: Ω = ‖x‖₂, measurements, literal, σ = 0.5, diagonal, no projection.
    pub fn default_reading() -> Self {
        Reading {
            omega: StandardBound::EuclideanNorm,
            replay: ReplayMode::Measurements,
            robust: StandardRobustLaw::Literal,
            sigma: 0.5,
            centres: CentreLayout::Diagonal,
            projection: false,
        }
    }

    /// All 288 readings; the last choice varies fastest (Ω, replay, robust law, σ, centres, projection).
    pub fn all() -> Vec<Reading> {
        let mut all = Vec::with_capacity(288);
        for omega in OMEGA_CHOICES {
            for replay in REPLAY_CHOICES {
                for robust in ROBUST_CHOICES {
                    for sigma in SIGMA_CHOICES {
                        for centres in CENTRE_CHOICES {
                            for projection in [false, true] {
                                all.push(Reading { omega, replay, robust, sigma, centres, projection });
                            }
                        }
                    }
                }
            }
        }
        all
    }

    /// The choices as `(name, value)` pairs, in the columns' order: `omega norm`, `replay measurements`, …
    pub fn choices(&self) -> [(&'static str, String); 6] {
        [
            ("omega", self.omega.keyword().to_string()),
            ("replay", self.replay.keyword().to_string()),
            ("robust", resilient_controller::RobustLaw::describe(&self.robust)),
            ("sigma", resilient_text::number::exact(self.sigma)),
            ("centres", centre_keyword(self.centres).to_string()),
            ("projection", if self.projection { "on" } else { "off" }.to_string()),
        ]
    }

    /// One line: `omega=norm replay=measurements robust=literal sigma=0.5 centres=diagonal projection=off`.
    pub fn label(&self) -> String {
        self.choices().iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ")
    }

    /// `scenario` under this reading.
    pub fn apply(&self, scenario: &Scenario) -> Result<Scenario, ReadingError> {
        let overrides = Overrides {
            omega: Some(self.omega),
            sigma: Some(self.sigma),
            replay: Some(self.replay),
            robust: Some(self.robust),
            ..Overrides::default()
        };
        let scenario = overrides.apply(scenario)?;
        let (centres, projection) = (self.centres, self.projection);
        let mut refused = None;
        let changed = scenario.modified(|parameters| {
            let result = parameters.system.modify_controllers(|settings| {
                if let BasisChoice::Gaussian(gaussian) = &mut settings.basis {
                    gaussian.layout = centres;
                }
                settings.projection = None;
            });
            if let Err(error) = result {
                refused = Some(error);
                return;
            }
            if projection {
                // θ̂_i(0) is expanded to the basis size when the controller is built; its norm is read from there.
                let bounds: Vec<(f64, f64)> = parameters
                    .system
                    .controllers()
                    .iter()
                    .map(|c| {
                        let weights = c.initial_weights().iter().map(|w| w * w).sum::<f64>().sqrt();
                        let bound = c.initial_bounding_parameter().abs();
                        (PROJECTION_MARGIN * weights.max(f64::MIN_POSITIVE), PROJECTION_MARGIN * bound.max(1.0))
                    })
                    .collect();
                let mut k = 0;
                if let Err(error) = parameters.system.modify_controllers(|settings| {
                    let (weight_bound, bounding_parameter_bound) = bounds[k];
                    settings.projection = Some(Projection { weight_bound, bounding_parameter_bound });
                    k += 1;
                }) {
                    refused = Some(error);
                }
            }
        });
        match refused {
            Some(error) => Err(ReadingError::Scenario(error)),
            None => Ok(changed?),
        }
    }
}

/// `diagonal` or `grid`.
pub fn centre_keyword(layout: CentreLayout) -> &'static str {
    match layout {
        CentreLayout::Diagonal => "diagonal",
        CentreLayout::Grid => "grid",
    }
}

/// Why a reading cannot be applied to a scenario.
#[derive(Debug, thiserror::Error)]
pub enum ReadingError {
    /// An override does not apply.
    #[error(transparent)]
    Override(#[from] OverrideError),
    /// The changed scenario does not check.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_are_288_distinct_readings_and_the_default_is_one_of_them() {
        let all = Reading::all();
        assert_eq!(all.len(), 288);
        let labels: std::collections::BTreeSet<String> = all.iter().map(Reading::label).collect();
        assert_eq!(labels.len(), 288);
        assert!(all.contains(&Reading::default_reading()));
        assert_eq!(
            Reading::default_reading().label(),
            "omega=norm replay=measurements robust=literal sigma=0.5 centres=diagonal projection=off"
        );
    }

    #[test]
    fn a_reading_sets_every_choice_on_every_controller() {
        let base = resilient_cases::paper::PaperScenario::BoundedDuration.scenario();
        let reading = Reading {
            omega: StandardBound::One,
            replay: ReplayMode::Controller,
            robust: StandardRobustLaw::Sign,
            sigma: 2.0,
            centres: CentreLayout::Grid,
            projection: true,
        };
        let scenario = reading.apply(&base).unwrap();
        assert_eq!(scenario.schedule().replay_mode(), ReplayMode::Controller);
        for c in scenario.system().controllers() {
            assert_eq!(c.bounding_function().describe(), "one");
            assert_eq!(c.robust_law().describe(), "sign");
            // A 10 × 10 grid over the two states, all-ones initial weights: ‖θ̂(0)‖ = 10, so θ̄ = 40 and λ̄ = 4.
            assert_eq!(c.weight_count(), 100);
            let projection = c.projection().unwrap();
            assert!((projection.weight_bound - 40.0).abs() < 1e-12);
            assert!((projection.bounding_parameter_bound - 4.0).abs() < 1e-12);
        }
        let plain = Reading::default_reading().apply(&base).unwrap();
        assert!(plain.system().controllers().iter().all(|c| c.projection().is_none() && c.weight_count() == 10));
    }
}
