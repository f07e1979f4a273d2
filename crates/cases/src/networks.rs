//! Generated networks of the paper's pendulum type, for scale: rings, 2-D grids and random sparse graphs with any
//! number of subsystems, anomalies on a chosen fraction of the channels.
//!
//! Subsystem `i` is the paper's pendulum `i mod 4` (mass, length, uncertainty η, gain γ), coupled to each neighbour
//! `j` by `sin x_j1` (known to its controller, as in β_1 and β_4 of Section V); couplings are symmetric. Every
//! subsystem starts at `x(0) = (3, 2)`; the horizon is [`NETWORK_HORIZON`] (15 s, the paper's). The attacked channels (exactly
//! `round(fraction · N)`, drawn with a seeded generator) are replayed with τ = 0.18 s during three windows
//! `[2, 2.5)`, `[5, 5.5)`, `[8, 8.5)` s.
//!
//! Built-in names: `network:ring:N`, `network:grid:RxC`, `network:random:N:DEGREE`, each optionally followed by
//! `:attacked=F` (default 0.1) and `:seed=S` (default 1), e.g. `network:random:10000:4:attacked=0.25:seed=7`.

use std::collections::HashSet;
use std::sync::Arc;

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode, splitmix64};
use resilient_controller::ControllerSettings;
use resilient_model::{NetworkBuilder, SubsystemDynamics};
use resilient_simulation::{ClosedLoopSystem, Scenario, ScenarioParameters, SimulationSettings};
use resilient_text::suggest::closest;

use crate::paper::{DELAY, GAINS, INITIAL_STATE, LENGTHS, MASSES, UNCERTAINTIES};
use crate::pendulum::{Coupling, Pendulum};

/// The horizon of a generated network, 15 s as in the paper: with 10 s an unattacked ring of eight is still just
/// above the convergence tolerance at the end (max Σ|z_ik| over the last second 0.059 > 0.05).
pub const NETWORK_HORIZON: f64 = 15.0;

/// The largest generated network.
pub const MAX_SUBSYSTEMS: usize = 2_000_000;

/// The neighbour graph of a generated network.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Topology {
    /// Subsystem `i` reads `i − 1` and `i + 1` (mod N).
    Ring,
    /// A `rows × columns` grid, each subsystem reading its 4 (or fewer, at the border) grid neighbours.
    Grid {
        /// Rows.
        rows: usize,
        /// Columns.
        columns: usize,
    },
    /// A random undirected graph with `round(N · mean_degree / 2)` distinct edges drawn uniformly.
    Random {
        /// Mean number of neighbours.
        mean_degree: f64,
    },
}

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkSpec {
    /// The graph.
    pub topology: Topology,
    /// Number of subsystems (ignored for [`Topology::Grid`], which has `rows · columns`).
    pub subsystems: usize,
    /// Fraction of channels attacked, in [0, 1].
    pub attacked_fraction: f64,
    /// Seed of the random choices (attacked channels, random edges).
    pub seed: u64,
}

struct Draws {
    seed: u64,
    counter: u64,
}

impl Draws {
    fn next(&mut self) -> u64 {
        self.counter += 1;
        splitmix64(self.seed ^ splitmix64(self.counter))
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The options a network name may end with (`:attacked=F`, `:seed=S`).
const OPTIONS: [&str; 2] = ["attacked", "seed"];

impl NetworkSpec {
    /// Parses `ring:N`, `grid:RxC`, `random:N:DEGREE` with optional `:attacked=F`, `:seed=S`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut parts = text.split(':');
        let kind = parts.next().unwrap_or_default();
        let mut positional = Vec::new();
        let (mut attacked_fraction, mut seed) = (0.1, 1u64);
        for part in parts {
            match part.split_once('=') {
                Some(("attacked", value)) => {
                    attacked_fraction = value.parse().map_err(|_| format!("`attacked={value}` is not a number"))?;
                }
                Some(("seed", value)) => {
                    seed = value.parse().map_err(|_| format!("`seed={value}` is not a non-negative integer"))?;
                }
                Some(("", value)) => {
                    return Err(format!(
                        "`={value}` names no option; the options are :attacked=F (the fraction of channels attacked) \
                         and :seed=S"
                    ));
                }
                Some((option, _)) => {
                    let hint = closest(option, &OPTIONS).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
                    return Err(format!(
                        "unknown option `{option}`{hint}; the options are :attacked=F (the fraction of channels \
                         attacked) and :seed=S"
                    ));
                }
                None => positional.push(part),
            }
        }
        let count = |text: &str, what: &str| -> Result<usize, String> {
            if text.is_empty() {
                return Err(format!("{what} is missing"));
            }
            text.parse::<usize>().map_err(|_| format!("{what} `{text}` is not a positive integer"))
        };
        let (topology, subsystems) = match (kind, positional.as_slice()) {
            ("ring", [n]) => (Topology::Ring, count(n, "the number of subsystems")?),
            ("grid", [size]) => {
                let (rows, columns) =
                    size.split_once('x').ok_or_else(|| format!("grid size `{size}` must look like 30x40"))?;
                let size = |text: &str, what: &str| {
                    count(text, what)
                        .map_err(|e| format!("{e} in the grid size `{size}` (write ROWSxCOLUMNS, e.g. 30x40)"))
                };
                let (rows, columns) = (size(rows, "the number of rows")?, size(columns, "the number of columns")?);
                (Topology::Grid { rows, columns }, rows.saturating_mul(columns))
            }
            ("random", [n, degree]) => {
                let mean_degree: f64 =
                    degree.parse().map_err(|_| format!("the mean degree `{degree}` is not a number"))?;
                (Topology::Random { mean_degree }, count(n, "the number of subsystems")?)
            }
            _ => {
                return Err("expected network:ring:N, network:grid:RxC or network:random:N:DEGREE (optionally \
                            followed by :attacked=F and :seed=S)"
                    .to_string());
            }
        };
        let spec = Self { topology, subsystems, attacked_fraction, seed };
        spec.validate()?;
        Ok(spec)
    }

    fn validate(&self) -> Result<(), String> {
        if self.subsystems < 1 || self.subsystems > MAX_SUBSYSTEMS {
            return Err(format!("a generated network has 1 to {MAX_SUBSYSTEMS} subsystems, got {}", self.subsystems));
        }
        if !(0.0..=1.0).contains(&self.attacked_fraction) {
            return Err(format!("the attacked fraction must be in [0, 1], got {}", self.attacked_fraction));
        }
        if let Topology::Random { mean_degree } = self.topology {
            if self.subsystems < 2 {
                return Err("a random network needs at least 2 subsystems (one has no one to connect to)".into());
            }
            let n = self.subsystems as f64;
            if !mean_degree.is_finite() || mean_degree <= 0.0 || mean_degree > (n - 1.0).min(64.0) {
                return Err(format!("the mean degree must be in (0, {}], got {mean_degree}", (n - 1.0).min(64.0)));
            }
        }
        Ok(())
    }

    /// The neighbour lists.
    pub fn neighbour_lists(&self) -> Vec<Vec<usize>> {
        let n = self.subsystems;
        match self.topology {
            Topology::Ring if n == 1 => vec![Vec::new()],
            Topology::Ring if n == 2 => vec![vec![1], vec![0]],
            Topology::Ring => (0..n).map(|i| vec![(i + n - 1) % n, (i + 1) % n]).collect(),
            Topology::Grid { rows, columns } => (0..rows * columns)
                .map(|i| {
                    let (r, c) = (i / columns, i % columns);
                    let mut list = Vec::with_capacity(4);
                    if r > 0 {
                        list.push(i - columns);
                    }
                    if c > 0 {
                        list.push(i - 1);
                    }
                    if c + 1 < columns {
                        list.push(i + 1);
                    }
                    if r + 1 < rows {
                        list.push(i + columns);
                    }
                    list
                })
                .collect(),
            Topology::Random { mean_degree } => {
                let edges = ((n as f64 * mean_degree) / 2.0).round() as usize;
                let mut draws = Draws { seed: self.seed ^ 0x05EE_D0FE_D6E5, counter: 0 };
                let mut seen = HashSet::with_capacity(edges);
                let mut lists = vec![Vec::new(); n];
                while seen.len() < edges {
                    let (a, b) = (draws.below(n), draws.below(n));
                    if a == b {
                        continue;
                    }
                    let key = (a.min(b), a.max(b));
                    if seen.insert(key) {
                        lists[key.0].push(key.1);
                        lists[key.1].push(key.0);
                    }
                }
                lists.iter_mut().for_each(|l| l.sort_unstable());
                lists
            }
        }
    }

    /// The attacked channels: exactly `round(fraction · N)`, by a partial Fisher–Yates shuffle, sorted.
    pub fn attacked_channels(&self) -> Vec<usize> {
        let n = self.subsystems;
        let count = (self.attacked_fraction * n as f64).round() as usize;
        let mut draws = Draws { seed: self.seed, counter: 0 };
        let mut order: Vec<usize> = (0..n).collect();
        for k in 0..count {
            let j = k + draws.below(n - k);
            order.swap(k, j);
        }
        let mut chosen = order[..count].to_vec();
        chosen.sort_unstable();
        chosen
    }

    /// The scenario.
    pub fn scenario(&self) -> Scenario {
        let lists = self.neighbour_lists();
        let n = lists.len();
        let mut builder = NetworkBuilder::new();
        // Subsystems of the same kind and degree share one model.
        let mut shared: std::collections::HashMap<(usize, usize), Arc<dyn SubsystemDynamics>> = Default::default();
        for (i, neighbours) in lists.into_iter().enumerate() {
            let kind = i % 4;
            let model = shared
                .entry((kind, neighbours.len()))
                .or_insert_with(|| {
                    Arc::new(Pendulum::paper(
                        MASSES[kind],
                        LENGTHS[kind],
                        UNCERTAINTIES[kind],
                        vec![Coupling::Sine; neighbours.len()],
                    ))
                })
                .clone();
            builder.add_subsystem(format!("p{}", i + 1), model, neighbours);
        }
        let network = builder.build().expect("generated graphs are valid");
        let controllers = (0..n).map(|i| ControllerSettings::paper(GAINS[i % 4])).collect();
        let initial = INITIAL_STATE.iter().copied().cycle().take(2 * n).collect();
        let system = ClosedLoopSystem::new(network, controllers, initial).expect("valid controllers");
        let attacked = self.attacked_channels();
        let windows = if attacked.is_empty() {
            Vec::new()
        } else {
            [2.0, 5.0, 8.0].iter().map(|&start| AnomalyWindow::replay(start, 0.5, DELAY, attacked.clone())).collect()
        };
        let schedule = AnomalySchedule::new(windows, ReplayMode::Measurements, n).expect("valid schedule");
        let name = match self.topology {
            Topology::Ring => format!("network:ring:{n}"),
            Topology::Grid { rows, columns } => format!("network:grid:{rows}x{columns}"),
            Topology::Random { mean_degree } => format!("network:random:{n}:{mean_degree}"),
        };
        let settings = SimulationSettings {
            horizon: NETWORK_HORIZON,
            recorded_subsystems: Some((0..n.min(4)).collect()),
            ..SimulationSettings::default()
        };
        ScenarioParameters {
            name: format!("{name}:attacked={}:seed={}", self.attacked_fraction, self.seed),
            description: format!(
                "{n} pendulums, {} edges, {} attacked channel{} replayed (τ = 0.18 s) in [2, 2.5), [5, 5.5), [8, 8.5) s",
                system.network().edge_count(),
                attacked.len(),
                if attacked.len() == 1 { "" } else { "s" }
            ),
            system,
            schedule,
            settings,
        }
        .check()
        .expect("generated networks are valid")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graphs_have_the_stated_shape() {
        let ring = NetworkSpec::parse("ring:10").unwrap();
        let lists = ring.neighbour_lists();
        assert_eq!(lists[0], vec![9, 1]);
        assert!(lists.iter().all(|l| l.len() == 2));
        let grid = NetworkSpec::parse("grid:3x4").unwrap();
        let lists = grid.neighbour_lists();
        assert_eq!(lists.len(), 12);
        assert_eq!(lists[0], vec![1, 4]);
        assert_eq!(lists[5], vec![1, 4, 6, 9]);
        assert_eq!(lists.iter().map(Vec::len).sum::<usize>(), 2 * (3 * 3 + 2 * 4));
        let random = NetworkSpec::parse("random:1000:4:seed=3").unwrap();
        let lists = random.neighbour_lists();
        assert_eq!(lists.iter().map(Vec::len).sum::<usize>(), 4000);
        for (i, list) in lists.iter().enumerate() {
            assert!(!list.contains(&i));
            for &j in list {
                assert!(lists[j].contains(&i), "symmetric");
            }
        }
        assert_eq!(random.neighbour_lists(), lists, "deterministic");
    }

    #[test]
    fn attacked_channels_are_an_exact_seeded_fraction() {
        let spec = NetworkSpec::parse("ring:1000:attacked=0.25:seed=9").unwrap();
        let attacked = spec.attacked_channels();
        assert_eq!(attacked.len(), 250);
        assert!(attacked.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(spec.attacked_channels(), attacked);
        assert_ne!(NetworkSpec::parse("ring:1000:attacked=0.25:seed=10").unwrap().attacked_channels(), attacked);
    }

    #[test]
    fn bad_names_are_explained() {
        for (text, fragment) in [
            ("ring:0", "1 to"),
            ("grid:0x3", "1 to"),
            ("random:1:1", "at least 2"),
            ("ring:x", "not a positive integer"),
            ("grid:30", "30x40"),
            ("random:100:0", "mean degree"),
            ("ring:10:attacked=2", "[0, 1]"),
            ("star:10", "expected"),
        ] {
            let error = NetworkSpec::parse(text).unwrap_err();
            assert!(error.contains(fragment), "{text}: {error}");
        }
        for (text, message) in [
            (
                "ring:20:atacked=0.5",
                "unknown option `atacked` (did you mean `attacked`?); the options are :attacked=F (the fraction of \
                 channels attacked) and :seed=S",
            ),
            ("ring:20:sede=3", "unknown option `sede` (did you mean `seed`?); the options are"),
            ("ring:20:=3", "`=3` names no option; the options are :attacked=F"),
            ("grid:3x", "the number of columns is missing in the grid size `3x` (write ROWSxCOLUMNS, e.g. 30x40)"),
            ("grid:x3", "the number of rows is missing in the grid size `x3`"),
            ("grid:3xa", "the number of columns `a` is not a positive integer in the grid size `3xa`"),
            ("star:10", "expected network:ring:N,"),
        ] {
            let error = NetworkSpec::parse(text).unwrap_err();
            assert!(error.starts_with(message), "{text}: {error}");
            assert!(!error.contains(text), "the name is not repeated (the caller gives it): {error}");
        }
    }
}
