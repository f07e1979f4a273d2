//! Resilience maps: a grid over two schedule parameters (t_d × t_r, t_d × τ, …) run as a sweep, drawn as a heat
//! map (converged cells coloured by their MSE, diverged and bounded-but-not-converged cells in their own colours)
//! with the theorems' bounds as dashed lines where they fall inside the plotted range, and a note where they fall
//! outside.

use resilient_plot::{ColourBar, ColourScale, HeatMap, Marker, RGBColor};
use resilient_simulation::{IntegratorChoice, Scenario};

use crate::sweep::{Axis, AxisValues, Design, RunRecord, SweepError, SweepPlan, Targets};
use crate::threshold::{SearchSettings, ThresholdProblem};
use resilient_anomaly::{ScheduleParameter, Target};
use resilient_bounds::TheoremBound;

/// The colour of diverged cells.
pub const DIVERGED: RGBColor = RGBColor(165, 15, 21);
/// The colour of cells that stayed bounded but did not converge.
pub const NOT_CONVERGED: RGBColor = RGBColor(253, 174, 97);

/// One axis of a map: a parameter and its values (increasing).
#[derive(Debug, Clone, PartialEq)]
pub struct MapAxis {
    /// The parameter (start, duration, resting or delay).
    pub parameter: ScheduleParameter,
    /// Its values, increasing.
    pub values: Vec<f64>,
}

/// `count` evenly spaced values from `low` to `high`, ends included.
pub fn linspace(low: f64, high: f64, count: usize) -> Vec<f64> {
    match count {
        0 => vec![],
        1 => vec![low],
        n => (0..n).map(|k| if k + 1 == n { high } else { low + (high - low) * k as f64 / (n - 1) as f64 }).collect(),
    }
}

/// The default range of `parameter` on `base` (the threshold search's default range), for a map axis.
pub fn default_range(
    base: &Scenario,
    parameter: ScheduleParameter,
    target: Option<Target>,
) -> Result<(f64, f64), String> {
    let problem = ThresholdProblem::new(base, parameter, target).map_err(|e| e.to_string())?;
    let tolerance = match base.settings().integrator {
        IntegratorChoice::Rk4 { dt } => dt.max(1e-3),
        IntegratorChoice::Dp5 { .. } => 1e-3,
    };
    let range = problem
        .range(&SearchSettings { tolerance, ..SearchSettings::default() })
        .map_err(|e| format!("{}: {e}", parameter.keyword()))?;
    Ok((range.low, range.high))
}

/// The sweep plan of a map: the grid `y × x` (x fastest, so run `j · n_x + i` is cell `(i, j)`).
pub fn map_plan(base: Scenario, x: &MapAxis, y: &MapAxis, targets: Targets) -> Result<SweepPlan, SweepError> {
    for (name, axis) in [("x", x), ("y", y)] {
        if matches!(axis.parameter, ScheduleParameter::Windows | ScheduleParameter::Channels) {
            return Err(SweepError::Field {
                field: format!("map.{name}"),
                message: "a map axis is start, duration, resting, delay or magnitude".into(),
                within: Vec::new(),
            });
        }
        if axis.values.windows(2).any(|p| p[1] <= p[0]) {
            return Err(SweepError::Field {
                field: format!("map.{name}_values"),
                message: "values must increase".into(),
                within: Vec::new(),
            });
        }
    }
    if x.parameter == y.parameter {
        return Err(SweepError::Field {
            field: "map".into(),
            message: format!("both axes vary `{}`; choose two different parameters", x.parameter.keyword()),
            within: Vec::new(),
        });
    }
    let axis = |a: &MapAxis| Axis { parameter: a.parameter, values: AxisValues::Seconds(a.values.clone()) };
    SweepPlan::new(base, Design::Grid(vec![axis(y), axis(x)]), targets)
}

/// A finished map: the axes and one record per cell.
#[derive(Debug, Clone)]
pub struct ResilienceMap {
    /// The scenario name.
    pub scenario: String,
    /// One line on how the runs were made (integrator, horizon).
    pub settings: String,
    /// The x axis.
    pub x: MapAxis,
    /// The y axis.
    pub y: MapAxis,
    /// What each axis changes, in words.
    pub descriptions: (String, String),
    /// Records in run order (`j · n_x + i`).
    pub records: Vec<RunRecord>,
}

/// Where a bound falls relative to a plotted range.
fn placement(value: f64, low: f64, high: f64, horizontal: bool) -> Option<&'static str> {
    if value < low {
        Some(if horizontal { "left of the plotted range" } else { "below the plotted range" })
    } else if value > high {
        Some(if horizontal { "right of the plotted range" } else { "above the plotted range" })
    } else {
        None
    }
}

fn max_mse(record: &RunRecord) -> f64 {
    record.mse.iter().copied().fold(0.0, f64::max)
}

impl ResilienceMap {
    /// Gathers a map from its plan's records.
    pub fn new(plan: &SweepPlan, x: MapAxis, y: MapAxis, records: Vec<RunRecord>) -> Self {
        let base = plan.base();
        let integrator = match base.settings().integrator {
            IntegratorChoice::Rk4 { dt } => format!("RK4 dt = {dt} s"),
            IntegratorChoice::Dp5 { rtol, atol } => format!("DP5 rtol = {rtol}, atol = {atol}"),
        };
        let target = |p: ScheduleParameter| match p {
            ScheduleParameter::Duration => plan.targets().duration,
            ScheduleParameter::Resting => plan.targets().resting,
            ScheduleParameter::Delay => plan.targets().delay,
            ScheduleParameter::Magnitude => plan.targets().magnitude,
            _ => Target::All,
        };
        Self {
            scenario: base.name().to_string(),
            settings: format!("{integrator}, T = {} s", base.settings().horizon),
            descriptions: (x.parameter.describe(target(x.parameter)), y.parameter.describe(target(y.parameter))),
            x,
            y,
            records,
        }
    }

    /// `(converged, diverged, bounded but not converged)` cell counts.
    pub fn counts(&self) -> (usize, usize, usize) {
        let converged = self.records.iter().filter(|r| r.converged).count();
        let diverged = self.records.iter().filter(|r| r.diverged_at.is_some()).count();
        (converged, diverged, self.records.len() - converged - diverged)
    }

    /// The heat map, with `bounds` drawn where they fall inside the range (or noted where they do not).
    pub fn heat_map(&self, bounds: &[(ScheduleParameter, TheoremBound)]) -> HeatMap {
        let scale = ColourScale::viridis();
        let logs: Vec<f64> =
            self.records.iter().filter(|r| r.converged).map(|r| max_mse(r).max(1e-300).log10()).collect();
        let (mut low, mut high) =
            logs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        if logs.is_empty() {
            (low, high) = (0.0, 1.0);
        } else if high - low < 1.0 {
            // At least one decade: a narrow spread of MSEs keeps a narrow spread of colours rather than being
            // stretched over the whole scale.
            let middle = 0.5 * (low + high);
            (low, high) = (middle - 0.5, middle + 0.5);
        }
        let cells = self
            .records
            .iter()
            .map(|r| {
                if r.converged {
                    scale.at((max_mse(r).max(1e-300).log10() - low) / (high - low))
                } else if r.diverged_at.is_some() {
                    DIVERGED
                } else {
                    NOT_CONVERGED
                }
            })
            .collect();
        let (converged, diverged, bounded) = self.counts();
        let mut notes = vec![
            format!("x: {}; y: {}.", self.descriptions.0, self.descriptions.1),
            format!(
                "{} ({}): {converged} converged, {diverged} diverged, {bounded} bounded but not converged.",
                resilient_text::list::count(self.records.len(), "run", "runs"),
                self.settings
            ),
        ];
        let mut vertical = Vec::new();
        let mut horizontal = Vec::new();
        let span = |values: &[f64]| {
            let edge = if values.len() > 1 { 0.5 * (values[1] - values[0]) } else { 0.0 };
            (values[0] - edge, values[values.len() - 1] + edge.max(0.0))
        };
        let (x_low, x_high) = span(&self.x.values);
        let (y_low, y_high) = span(&self.y.values);
        if bounds.is_empty() {
            notes.push("Theorem bounds: not computed.".into());
        }
        for (parameter, bound) in bounds {
            let seconds = bound.seconds.value();
            let on_axis = if *parameter == self.x.parameter {
                Some((true, x_low, x_high))
            } else if *parameter == self.y.parameter {
                Some((false, y_low, y_high))
            } else {
                None
            };
            match on_axis {
                None => notes.push(format!(
                    "{}: {} bounds the {}, which is on neither axis.",
                    bound.theorem.label(),
                    bound.equation(),
                    match parameter {
                        ScheduleParameter::Duration => "anomaly duration",
                        ScheduleParameter::Resting => "resting time",
                        ScheduleParameter::Delay => "replay delay",
                        ScheduleParameter::Magnitude => "anomaly magnitude",
                        _ => parameter.keyword(),
                    }
                )),
                Some((along_x, lo, hi)) => {
                    let value = seconds.unwrap_or(if bound.log10() > 0.0 { f64::INFINITY } else { 0.0 });
                    match placement(value, lo, hi, along_x) {
                        Some(where_) => {
                            notes.push(format!("{}: {}, {where_}.", bound.theorem.label(), bound.equation()))
                        }
                        None => {
                            let marker = Marker { value, label: bound.to_string() };
                            if along_x { vertical.push(marker) } else { horizontal.push(marker) }
                        }
                    }
                }
            }
        }
        let height = 660 + 22 * notes.len() as u32;
        HeatMap {
            size: (1000, height),
            title: format!("Resilience map: {}", resilient_text::title::scenario(&self.scenario)),
            notes,
            x_label: self.x.parameter.label(),
            y_label: self.y.parameter.label(),
            x: self.x.values.clone(),
            y: self.y.values.clone(),
            cells,
            legend: vec![("diverged".into(), DIVERGED), ("bounded, not converged".into(), NOT_CONVERGED)],
            colour_bar: (converged > 0).then(|| ColourBar {
                label: "converged: largest MSE_i".into(),
                scale,
                low,
                high,
                log10: true,
            }),
            vertical_markers: vertical,
            horizontal_markers: horizontal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::RunPoint;
    use resilient_bounds::{Magnitude, Theorem};

    fn record(run: usize, converged: bool, diverged: bool, mse: f64) -> RunRecord {
        RunRecord {
            run,
            point: RunPoint::default(),
            converged,
            diverged_at: diverged.then_some(2.0),
            diverged_state: diverged.then(|| "x1_1".to_string()),
            end_time: 3.0,
            max_abs_state: 1.0,
            tail_error: None,
            mse: vec![mse, mse / 2.0],
            steps: 10,
        }
    }

    fn map() -> ResilienceMap {
        ResilienceMap {
            scenario: "s".into(),
            settings: "RK4".into(),
            x: MapAxis { parameter: ScheduleParameter::Duration, values: vec![0.1, 0.2] },
            y: MapAxis { parameter: ScheduleParameter::Resting, values: vec![1.0, 2.0] },
            descriptions: ("d".into(), "r".into()),
            records: vec![
                record(0, true, false, 0.01),
                record(1, false, true, 5.0),
                record(2, true, false, 1.0),
                record(3, false, false, 1.0),
            ],
        }
    }

    #[test]
    fn cells_are_coloured_by_outcome_and_mse() {
        let heat = map().heat_map(&[]);
        let scale = ColourScale::viridis();
        // Converged MSEs 0.01 and 1: log10 −2 … 0, the bar's ends.
        assert_eq!(heat.cells, vec![scale.at(0.0), DIVERGED, scale.at(1.0), NOT_CONVERGED]);
        assert_eq!(heat.colour_bar.as_ref().unwrap().label, "converged: largest MSE_i");
        let bar = heat.colour_bar.unwrap();
        assert_eq!((bar.low, bar.high), (-2.0, 0.0));
        assert!(heat.notes.iter().any(|n| n == "Theorem bounds: not computed."));
        assert!(heat.notes.iter().any(|n| n.contains("2 converged, 1 diverged, 1 bounded but not converged")));
    }

    #[test]
    fn a_narrow_spread_of_mse_keeps_a_decade_of_colour_scale() {
        let mut narrow = map();
        narrow.records = vec![record(0, true, false, 0.39), record(1, true, false, 0.396)];
        narrow.x.values = vec![0.1, 0.2];
        narrow.y.values = vec![1.0];
        let bar = narrow.heat_map(&[]).colour_bar.unwrap();
        let middle = 0.5 * (0.39f64.log10() + 0.396f64.log10());
        assert!((bar.low - (middle - 0.5)).abs() < 1e-12 && (bar.high - (middle + 0.5)).abs() < 1e-12);
    }

    #[test]
    fn bounds_are_drawn_in_range_and_noted_outside() {
        let bounds = [
            (
                ScheduleParameter::Duration,
                TheoremBound { theorem: Theorem::Duration, seconds: Magnitude::from_value(3.2e-4) },
            ),
            (
                ScheduleParameter::Resting,
                TheoremBound { theorem: Theorem::Resting, seconds: Magnitude::from_log10(411.0) },
            ),
        ];
        let heat = map().heat_map(&bounds);
        assert!(heat.vertical_markers.is_empty() && heat.horizontal_markers.is_empty());
        assert!(
            heat.notes.contains(&"Theorem 1: t_d* ≈ 3.20 × 10^-4 s, left of the plotted range.".to_string()),
            "{:?}",
            heat.notes
        );
        assert!(
            heat.notes.contains(&"Theorem 2: t_r* ≈ 1.00 × 10^411 s, above the plotted range.".to_string()),
            "{:?}",
            heat.notes
        );
        let inside = [(
            ScheduleParameter::Resting,
            TheoremBound { theorem: Theorem::Resting, seconds: Magnitude::from_value(1.5) },
        )];
        let heat = map().heat_map(&inside);
        assert_eq!(heat.horizontal_markers, vec![Marker { value: 1.5, label: "t_r* = 1.500 s (Theorem 2)".into() }]);
        let elsewhere = [(
            ScheduleParameter::Delay,
            TheoremBound { theorem: Theorem::Duration, seconds: Magnitude::from_value(0.1) },
        )];
        assert!(
            map()
                .heat_map(&elsewhere)
                .notes
                .iter()
                .any(|n| n.contains("bounds the replay delay, which is on neither axis"))
        );
    }
}
