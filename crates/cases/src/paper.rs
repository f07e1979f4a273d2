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

/// The number M of subsystems of the paper's network.
pub const SUBSYSTEMS: usize = 4;
/// The paper's masses m_i.
pub const MASSES: [f64; SUBSYSTEMS] = [15.0, 10.0, 15.0, 10.0];
/// The paper's lengths l_i.
pub const LENGTHS: [f64; SUBSYSTEMS] = [0.5, 0.5, 0.8, 0.5];
/// The paper's gains γ_i.
pub const GAINS: [f64; SUBSYSTEMS] = [2.0, 1.5, 1.5, 2.0];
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
    pub fn paper_mse(self) -> Option<[f64; SUBSYSTEMS]> {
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

    /// What the paper reports of the run, in its words: `not stable`, `converges asymptotically`, `leaves the safety
    /// set`, `bounded`; none for the baseline (the paper shows no run without anomalies).
    pub fn paper_outcome(self) -> Option<&'static str> {
        match self {
            PaperScenario::Baseline => None,
            PaperScenario::LongDuration => Some("not stable"),
            PaperScenario::BoundedDuration => Some("converges asymptotically"),
            PaperScenario::InsufficientResting => Some("leaves the safety set"),
            PaperScenario::SufficientResting => Some("bounded"),
        }
    }

    /// The paper's table that reports the scenario's MSE; none for the baseline.
    pub fn table(self) -> Option<PaperTable> {
        PaperTable::ALL.into_iter().find(|t| t.scenarios().contains(&self))
    }

    /// The paper's figures of the scenario (its anomaly flag and its states); none for the baseline.
    pub fn figures(self) -> Option<PaperFigures> {
        let figure = |number, caption| PaperFigure { number, caption };
        match self {
            PaperScenario::Baseline => None,
            PaperScenario::LongDuration => Some(PaperFigures {
                anomaly_flag: figure(4, "Anomaly time intervals"),
                states: figure(5, "Trajectory of system states x_ij with long anomaly time"),
            }),
            PaperScenario::BoundedDuration => Some(PaperFigures {
                anomaly_flag: figure(6, "Bounded anomaly time intervals"),
                states: figure(7, "Trajectory of system states x_ij with bounded anomaly duration"),
            }),
            PaperScenario::InsufficientResting => Some(PaperFigures {
                anomaly_flag: figure(8, "Two anomalies with insufficient anomaly resting time"),
                states: figure(9, "Trajectory of system states x_ij with insufficient anomaly resting time"),
            }),
            PaperScenario::SufficientResting => Some(PaperFigures {
                anomaly_flag: figure(10, "Two anomalies with sufficient anomaly resting time"),
                states: figure(11, "Trajectory of system states x_ij with sufficient anomaly resting time"),
            }),
        }
    }

    /// The distinct durations t_d,h of the anomaly windows in seconds, in window order (`[0.63]`, `[1.2, 1.85]`).
    pub fn window_durations(self) -> Vec<f64> {
        let mut durations: Vec<f64> = Vec::new();
        for window in self.windows() {
            if !durations.contains(&window.duration) {
                durations.push(window.duration);
            }
        }
        durations
    }

    /// The channels some window attacks, 1-based and increasing (`[1, 2, 3]`).
    pub fn attacked_channels(self) -> Vec<usize> {
        let mut channels: Vec<usize> = self.windows().iter().flat_map(|w| w.channels.iter().map(|c| c + 1)).collect();
        channels.sort_unstable();
        channels.dedup();
        channels
    }

    /// The resting times t_r,h between consecutive windows in seconds (`[5.5]` for the insufficient resting time).
    pub fn resting_times(self) -> Vec<f64> {
        let schedule = AnomalySchedule::new(self.windows(), ReplayMode::Measurements, SUBSYSTEMS)
            .expect("the paper's schedules are valid");
        schedule.resting_times()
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
        let schedule = AnomalySchedule::new(self.windows(), ReplayMode::Measurements, SUBSYSTEMS)
            .expect("the paper's schedules are valid");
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

/// The paper's two tables of MSE values (Section V).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PaperTable {
    /// Table I, anomaly duration: the long and the bounded duration (Section V.A).
    Duration,
    /// Table II, resting time: the insufficient and the sufficient resting time (Section V.B).
    Resting,
}

impl PaperTable {
    /// Both, in the paper's order.
    pub const ALL: [PaperTable; 2] = [PaperTable::Duration, PaperTable::Resting];

    /// The table's number as the paper writes it: `I`, `II`.
    pub fn numeral(self) -> &'static str {
        match self {
            PaperTable::Duration => "I",
            PaperTable::Resting => "II",
        }
    }

    /// The scenarios of its two columns, in the paper's order: the failing one, then the one that holds.
    pub fn scenarios(self) -> [PaperScenario; 2] {
        match self {
            PaperTable::Duration => [PaperScenario::LongDuration, PaperScenario::BoundedDuration],
            PaperTable::Resting => [PaperScenario::InsufficientResting, PaperScenario::SufficientResting],
        }
    }

    /// What it varies: `anomaly duration`, `resting time`.
    pub fn subject(self) -> &'static str {
        match self {
            PaperTable::Duration => "anomaly duration",
            PaperTable::Resting => "resting time",
        }
    }

    /// The part of Section V that reports it: `Section V.A`, `Section V.B`.
    pub fn section(self) -> &'static str {
        match self {
            PaperTable::Duration => "Section V.A",
            PaperTable::Resting => "Section V.B",
        }
    }
}

/// One figure of the paper: its number and its caption.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperFigure {
    /// The figure's number (`7` for Fig. 7).
    pub number: u8,
    /// The caption as the paper prints it (without its trailing period).
    pub caption: &'static str,
}

/// The paper's two figures of an anomaly scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperFigures {
    /// The anomaly flag J(t) of its schedule (Figs. 4, 6, 8, 10).
    pub anomaly_flag: PaperFigure,
    /// The state trajectories (Figs. 5, 7, 9, 11).
    pub states: PaperFigure,
}

/// The uncertainty η_i of subsystem `i` (1-based) of the paper's network; none beyond the fourth.
pub fn uncertainty(subsystem: usize) -> Option<PendulumUncertainty> {
    subsystem.checked_sub(1).and_then(|k| UNCERTAINTIES.get(k)).copied()
}

/// The paper's couplings: neighbour lists (0-based) and the χ_ij for each neighbour.
pub fn paper_graph() -> [(Vec<usize>, Vec<Coupling>); SUBSYSTEMS] {
    [
        (vec![1], vec![Coupling::Sine]),
        (vec![0, 2], vec![Coupling::Product, Coupling::CosineOfExponential]),
        (vec![1, 3], vec![Coupling::Product, Coupling::CosineOfExponential]),
        (vec![2], vec![Coupling::Sine]),
    ]
}

/// The paper's uncertainties η_i.
pub const UNCERTAINTIES: [PendulumUncertainty; SUBSYSTEMS] = [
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
    let initial = INITIAL_STATE.iter().copied().cycle().take(INITIAL_STATE.len() * SUBSYSTEMS).collect();
    ClosedLoopSystem::new(network, controllers, initial).expect("the paper's controllers are valid")
}

#[cfg(test)]
mod tests {
    use approx::assert_abs_diff_eq;

    use super::*;

    #[test]
    fn every_anomaly_scenario_has_its_table_and_figures() {
        for paper in PaperScenario::ALL {
            let table = paper.table();
            assert_eq!(table.is_some(), paper.paper_mse().is_some(), "{paper}: a table exactly when MSE values");
            assert_eq!(paper.figures().is_some(), paper != PaperScenario::Baseline, "{paper}");
            assert_eq!(paper.paper_outcome().is_some(), paper != PaperScenario::Baseline, "{paper}");
            if let Some(figures) = paper.figures() {
                assert_eq!(figures.states.number, figures.anomaly_flag.number + 1, "{paper}: flag, then states");
            }
        }
        let numbers: Vec<u8> = PaperScenario::ALL.iter().filter_map(|p| p.figures()).map(|f| f.states.number).collect();
        assert_eq!(numbers, [5, 7, 9, 11]);
        assert_eq!(PaperTable::Duration.numeral(), "I");
        assert_eq!(PaperScenario::SufficientResting.table(), Some(PaperTable::Resting));
        // The paper's stable scenario of each table is its second column.
        for table in PaperTable::ALL {
            let [failing, holding] = table.scenarios();
            assert!(!failing.paper_says_stable() && holding.paper_says_stable(), "{table:?}");
        }
    }

    #[test]
    fn the_schedules_read_as_section_v_states_them() {
        assert_eq!(PaperScenario::BoundedDuration.window_durations(), [0.63]);
        assert_eq!(PaperScenario::LongDuration.window_durations(), [0.64]);
        assert_eq!(PaperScenario::SufficientResting.window_durations(), [1.2, 1.85]);
        assert_eq!(PaperScenario::BoundedDuration.attacked_channels(), [1, 2, 3]);
        assert_eq!(PaperScenario::InsufficientResting.attacked_channels(), [1, 2, 3, 4]);
        assert!(PaperScenario::Baseline.attacked_channels().is_empty());
        // 9.0 s − (2.3 s + 1.2 s) and 9.3 s − (2.3 s + 1.2 s).
        let [insufficient] = PaperScenario::InsufficientResting.resting_times()[..] else { panic!("one rest") };
        let [sufficient] = PaperScenario::SufficientResting.resting_times()[..] else { panic!("one rest") };
        assert_abs_diff_eq!(insufficient, 5.5, epsilon = 1e-12);
        assert_abs_diff_eq!(sufficient, 5.8, epsilon = 1e-12);
        assert_eq!(PaperScenario::BoundedDuration.resting_times().len(), 5);
    }

    #[test]
    fn uncertainties_are_written_as_the_paper_writes_them() {
        let eta3 = uncertainty(3).unwrap();
        assert_eq!(eta3, PendulumUncertainty::Product);
        assert_eq!((eta3.formula(3), eta3.polynomial_degree()), ("x_31 x_32".to_string(), Some(2)));
        assert_eq!(uncertainty(4).unwrap().formula(4), "x_41 x_42²");
        assert_eq!(uncertainty(4).unwrap().polynomial_degree(), Some(3));
        assert_eq!(uncertainty(1).unwrap().polynomial_degree(), None);
        assert_eq!(uncertainty(0), None);
        assert_eq!(uncertainty(5), None);
    }
}
