//! The readings of the paper's open choices (docs/model.md §3–4): what Section V leaves unsaid, and which value each run
//! takes for it.

use resilient_anomaly::ReplayMode;
use resilient_controller::{StandardBound, StandardRobustLaw};
use resilient_simulation::Overrides;
use serde::Serialize;

/// One reading of the choices the paper leaves open: the bounding function Ω_i and what a replay replays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reading {
    /// The defaults: Ω_i = ‖x_i‖₂, replayed measurements (the controllers' own θ̂_i, λ̂_i stay current).
    Defaults,
    /// Ω_i = 1 (`--omega one`).
    OmegaOne,
    /// Ω_i = ‖x_i‖₁ (`--omega norm1`).
    OmegaNorm1,
    /// Eq. 25 read literally: an attacked controller applies ū_i(t − τ) with its estimates of τ ago
    /// (`--replay controller`).
    ReplayController,
    /// The robust term with sgn(z_in), the standard design eq. 13 and 17 leave out (`--robust sign`).
    SignLaw,
}

impl Reading {
    /// All five, the defaults first.
    pub const ALL: [Reading; 5] =
        [Reading::Defaults, Reading::OmegaOne, Reading::OmegaNorm1, Reading::ReplayController, Reading::SignLaw];

    /// `default`, `one`, `norm1`, `controller`, `sign`: used in file names and on the command line.
    pub fn keyword(self) -> &'static str {
        match self {
            Reading::Defaults => "default",
            Reading::OmegaOne => "one",
            Reading::OmegaNorm1 => "norm1",
            Reading::ReplayController => "controller",
            Reading::SignLaw => "sign",
        }
    }

    /// Parses a [`keyword`](Self::keyword).
    pub fn from_keyword(keyword: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.keyword() == keyword)
    }

    /// A short label: `the defaults, Ω = ‖x‖₂`, `Ω = 1`.
    pub fn label(self) -> &'static str {
        match self {
            Reading::Defaults => "the defaults, Ω = ‖x‖₂",
            Reading::OmegaOne => "Ω = 1",
            Reading::OmegaNorm1 => "Ω = ‖x‖₁",
            Reading::ReplayController => "controller replay",
            Reading::SignLaw => "sign law",
        }
    }

    /// The reading on a figure: `Ω = ‖x‖₂, measurements replayed (the defaults)`; without anomaly windows only
    /// Ω matters: `Ω = ‖x‖₂ (the defaults)`.
    pub fn figure_text(self, anomalous: bool) -> &'static str {
        match (self, anomalous) {
            (Reading::Defaults, true) => "Ω = ‖x‖₂, measurements replayed (the defaults)",
            (Reading::Defaults, false) => "Ω = ‖x‖₂ (the defaults)",
            (Reading::OmegaOne, true) => "Ω = 1, measurements replayed",
            (Reading::OmegaOne, false) => "Ω = 1",
            (Reading::OmegaNorm1, true) => "Ω = ‖x‖₁, measurements replayed",
            (Reading::OmegaNorm1, false) => "Ω = ‖x‖₁",
            (Reading::ReplayController, true) => "Ω = ‖x‖₂, the whole controller replayed",
            (Reading::ReplayController, false) => "Ω = ‖x‖₂ (no window, so nothing is replayed)",
            (Reading::SignLaw, true) => "Ω = ‖x‖₂, measurements replayed, robust term × sgn(z_in)",
            (Reading::SignLaw, false) => "Ω = ‖x‖₂, robust term × sgn(z_in)",
        }
    }

    /// What the reading means, in a sentence.
    pub fn describe(self) -> &'static str {
        match self {
            Reading::Defaults => {
                "the defaults: bounding function Ω_i(x_i) = ‖x_i‖₂; a replay delivers the states of τ ago to every \
                 reader, the controllers' own estimates θ̂_i, λ̂_i stay current"
            }
            Reading::OmegaOne => "bounding function Ω_i = 1 (a constant robustifying term); replayed measurements",
            Reading::OmegaNorm1 => "bounding function Ω_i(x_i) = ‖x_i‖₁; replayed measurements",
            Reading::ReplayController => {
                "eq. 25 read literally: an attacked subsystem applies ū_i(t − τ), computed with the replayed states \
                 and its estimates θ̂_i, λ̂_i of τ ago; Ω_i = ‖x_i‖₂"
            }
            Reading::SignLaw => {
                "the robust term and λ̂_i's update with sgn(z_in), as the design the paper builds on has them: \
                 ū_i,3 = −λ̂_i Ω_i sgn(z_in), λ̂_i' = ζ_i |z_in| Ω_i (docs/model.md §3); the defaults otherwise"
            }
        }
    }

    /// The flags of `resilient simulate` that select the reading (none for the defaults).
    pub fn flags(self) -> &'static [&'static str] {
        match self {
            Reading::Defaults => &[],
            Reading::OmegaOne => &["--omega", "one"],
            Reading::OmegaNorm1 => &["--omega", "norm1"],
            Reading::ReplayController => &["--replay", "controller"],
            Reading::SignLaw => &["--robust", "sign"],
        }
    }

    /// The reading as changes to a scenario.
    pub fn overrides(self) -> Overrides {
        match self {
            Reading::Defaults => Overrides::default(),
            Reading::OmegaOne => Overrides { omega: Some(StandardBound::One), ..Overrides::default() },
            Reading::OmegaNorm1 => Overrides { omega: Some(StandardBound::ManhattanNorm), ..Overrides::default() },
            Reading::ReplayController => Overrides { replay: Some(ReplayMode::Controller), ..Overrides::default() },
            Reading::SignLaw => Overrides { robust: Some(StandardRobustLaw::Sign), ..Overrides::default() },
        }
    }
}

impl std::fmt::Display for Reading {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.keyword())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use resilient_cases::PaperScenario;

    #[test]
    fn readings_change_what_they_say() {
        for reading in Reading::ALL {
            assert_eq!(Reading::from_keyword(reading.keyword()), Some(reading));
            let scenario = reading.overrides().apply(&PaperScenario::BoundedDuration.scenario()).unwrap();
            let omega = scenario.system().controllers()[0].bounding_function().describe();
            let replay = scenario.schedule().replay_mode();
            let expected = match reading {
                Reading::Defaults => ("norm", ReplayMode::Measurements),
                Reading::OmegaOne => ("one", ReplayMode::Measurements),
                Reading::OmegaNorm1 => ("norm1", ReplayMode::Measurements),
                Reading::ReplayController => ("norm", ReplayMode::Controller),
                Reading::SignLaw => ("norm", ReplayMode::Measurements),
            };
            assert_eq!((omega.as_str(), replay), expected, "{reading}");
            let law = scenario.system().controllers()[0].robust_law().describe();
            assert_eq!(law, if reading == Reading::SignLaw { "sign" } else { "literal" }, "{reading}");
        }
    }
}
