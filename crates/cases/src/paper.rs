//! The case study of Section V: four coupled pendulums under replay (docs/model.md §8).
//!
//! ```text
//! β_1 = sin x_21                 η_1 = x_11 cos(x_12²)
//! β_2 = x_11 x_12 + cos(0.5 e^{x_31})   η_2 = 0.5 x_21 x_22
//! β_3 = x_21 x_22 + cos(0.5 e^{x_41})   η_3 = x_31 x_32
//! β_4 = sin x_31                 η_4 = x_41 x_42²
//! m = (15, 10, 15, 10), l = (0.5, 0.5, 0.8, 0.5), g = 10, G = 9.81, M_p = 2
//! x_i(0) = (3, 2), γ = (2, 1.5, 1.5, 2), τ = 0.18 s, T = 15 s
//! ```

use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode};
use resilient_controller::ControllerSettings;
use resilient_model::NetworkBuilder;
use resilient_simulation::{ClosedLoopSystem, Scenario, ScenarioParameters, SimulationSettings};

use crate::pendulum::{Coupling, Pendulum, PendulumUncertainty};

/// The paper's masses m_i.
pub const MASSES: [f64; 4] = [15.0, 10.0, 15.0, 10.0];
/// The paper's lengths l_i.
pub const LENGTHS: [f64; 4] = [0.5, 0.5, 0.8, 0.5];
/// The paper's gains γ_i.
pub const GAINS: [f64; 4] = [2.0, 1.5, 1.5, 2.0];
/// The paper's replay delay τ in seconds.
pub const DELAY: f64 = 0.18;
/// The paper's initial state of every subsystem.
pub const INITIAL_STATE: [f64; 2] = [3.0, 2.0];

/// The five scenarios of Section V.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PaperScenario {
    /// No anomaly.
    Baseline,
    /// Fig. 4–5, Table I left: channels {1, 2, 3}, t_d = 0.64 s, six windows.
    LongDuration,
    /// Fig. 6–7, Table I right: channels {1, 2, 3}, t_d = 0.63 s, six windows.
    BoundedDuration,
    /// Fig. 8–9, Table II left: all channels, (2.3 s, 1.2 s) and (9.0 s, 1.85 s): t_r = 5.5 s.
    InsufficientResting,
    /// Fig. 10–11, Table II right: all channels, (2.3 s, 1.2 s) and (9.3 s, 1.85 s): t_r = 5.8 s.
    SufficientResting,
}

/// The built-in scenario names, with one line each.
pub const BUILTIN_SCENARIOS: [(&str, &str); 5] = [
    ("paper:baseline", "four coupled pendulums, no anomaly"),
    ("paper:long-duration", "Fig. 4-5, Table I: 6 replay windows of 0.64 s on channels 1-3"),
    ("paper:bounded-duration", "Fig. 6-7, Table I: 6 replay windows of 0.63 s on channels 1-3"),
    ("paper:insufficient-resting", "Fig. 8-9, Table II: 2 windows on all channels, resting time 5.5 s"),
    ("paper:sufficient-resting", "Fig. 10-11, Table II: 2 windows on all channels, resting time 5.8 s"),
];

impl std::fmt::Display for PaperScenario {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.short_name())
    }
}

impl PaperScenario {
    /// All five, in the paper's order.
    pub const ALL: [PaperScenario; 5] = [
        PaperScenario::Baseline,
        PaperScenario::LongDuration,
        PaperScenario::BoundedDuration,
        PaperScenario::InsufficientResting,
        PaperScenario::SufficientResting,
    ];

    /// The built-in name, `paper:…`.
    pub fn name(self) -> &'static str {
        BUILTIN_SCENARIOS[self.index()].0
    }

    /// The short name without the `paper:` prefix.
    pub fn short_name(self) -> &'static str {
        &self.name()["paper:".len()..]
    }

    /// The one-line description.
    pub fn description(self) -> &'static str {
        BUILTIN_SCENARIOS[self.index()].1
    }

    fn index(self) -> usize {
        Self::ALL.iter().position(|s| *s == self).expect("listed")
    }

    /// Parses a built-in name (`paper:bounded-duration`).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The MSE of x_11 … x_41 the paper reports (Tables I–II); none for the baseline.
    pub fn paper_mse(self) -> Option<[f64; 4]> {
        match self {
            PaperScenario::Baseline => None,
            PaperScenario::LongDuration => Some([1.61, 4.36, 2.07e2, 0.93]),
            PaperScenario::BoundedDuration => Some([0.92, 1.77, 1.13, 0.54]),
            PaperScenario::InsufficientResting => Some([0.76, 0.85, 0.67, 7.31e164]),
            PaperScenario::SufficientResting => Some([0.52, 0.58, 0.46, 0.85]),
        }
    }

    /// What the paper says of the scenario: `true` when it calls the run stable (bounded or convergent).
    pub fn paper_says_stable(self) -> bool {
        !matches!(self, PaperScenario::LongDuration | PaperScenario::InsufficientResting)
    }

    /// The anomaly windows: `(starts, duration)` per group, with the attacked channels (0-based).
    pub fn windows(self) -> Vec<AnomalyWindow> {
        let three = vec![0, 1, 2];
        let four = vec![0, 1, 2, 3];
        let replay = |start: f64, duration: f64, channels: &Vec<usize>| {
            AnomalyWindow::replay(start, duration, DELAY, channels.clone())
        };
        match self {
            PaperScenario::Baseline => vec![],
            PaperScenario::LongDuration => {
                [0.72, 2.56, 4.01, 5.68, 7.62, 9.08].iter().map(|&s| replay(s, 0.64, &three)).collect()
            }
            PaperScenario::BoundedDuration => {
                [0.72, 2.55, 3.99, 5.65, 7.58, 9.03].iter().map(|&s| replay(s, 0.63, &three)).collect()
            }
            PaperScenario::InsufficientResting => vec![replay(2.3, 1.2, &four), replay(9.0, 1.85, &four)],
            PaperScenario::SufficientResting => vec![replay(2.3, 1.2, &four), replay(9.3, 1.85, &four)],
        }
    }

    /// The scenario with the defaults of docs/model.md §3–6.
    pub fn scenario(self) -> Scenario {
        let schedule =
            AnomalySchedule::new(self.windows(), ReplayMode::Measurements, 4).expect("the paper's schedules are valid");
        ScenarioParameters {
            name: self.name().to_string(),
            description: self.description().to_string(),
            system: paper_system(),
            schedule,
            settings: SimulationSettings::default(),
        }
        .check()
        .expect("the paper's scenarios are valid")
    }
}

/// The paper's couplings: neighbour lists (0-based) and the χ_ij for each neighbour.
pub fn paper_graph() -> [(Vec<usize>, Vec<Coupling>); 4] {
    [
        (vec![1], vec![Coupling::Sine]),
        (vec![0, 2], vec![Coupling::Product, Coupling::CosineOfExponential]),
        (vec![1, 3], vec![Coupling::Product, Coupling::CosineOfExponential]),
        (vec![2], vec![Coupling::Sine]),
    ]
}

/// The paper's uncertainties η_i.
pub const UNCERTAINTIES: [PendulumUncertainty; 4] = [
    PendulumUncertainty::FirstTimesCosineOfSecondSquared,
    PendulumUncertainty::HalfProduct,
    PendulumUncertainty::Product,
    PendulumUncertainty::FirstTimesSecondSquared,
];

/// The four coupled pendulums with the paper's controllers (Section V, docs/model.md §3 defaults).
pub fn paper_system() -> ClosedLoopSystem {
    let mut builder = NetworkBuilder::new();
    for (i, (neighbours, couplings)) in paper_graph().into_iter().enumerate() {
        let pendulum = Pendulum::paper(MASSES[i], LENGTHS[i], UNCERTAINTIES[i], couplings);
        builder.add_subsystem(format!("pendulum{}", i + 1), Arc::new(pendulum), neighbours);
    }
    let network = builder.build().expect("the paper's graph is valid");
    let controllers = GAINS.iter().map(|&gain| ControllerSettings::paper(gain)).collect();
    let initial = INITIAL_STATE.iter().copied().cycle().take(8).collect();
    ClosedLoopSystem::new(network, controllers, initial).expect("the paper's controllers are valid")
}
