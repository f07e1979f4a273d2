//! `resilient.bounds` and `resilient.threshold`: the reports of `resilient bounds --json` and
//! `resilient threshold --json`, computed without the GIL.

use pyo3::prelude::*;

use resilient_bounds::{AnalysisOptions, BoxChoice, LipschitzOverrides, SamplingSettings, StateBox, analyse};
use resilient_experiments::threshold_request::{self, Varied};
use resilient_experiments::{BRACKETING_RTOL, SearchMethod, SearchSettings};
use resilient_simulation::{OverrideWords, Scenario};

use crate::errors::{self, Failure, guarded, input, keyword, warn};
use crate::keywords::RunKeywords;
use crate::run::InProgress;
use crate::scenario::ScenarioArgument;
use crate::workers::pool;

/// `vartheta=`: one value for every subsystem, or one per subsystem.
#[derive(FromPyObject)]
pub enum Vartheta {
    /// One value.
    One(f64),
    /// One per subsystem.
    Each(Vec<f64>),
}

/// `box=`: a half-width `H` (every coordinate in [−H, H]), `(low, high)` ranges one per state coordinate x_ik (the
/// same for every subsystem), or a list of such ranges per subsystem.
pub enum BoxSpec {
    /// `2.0`.
    HalfWidth(f64),
    /// `[(-1, 3), (-9, 3)]`.
    Ranges(Vec<(f64, f64)>),
    /// `[[(-1, 3), (-9, 3)], [(-2, 2), (-5, 5)], …]`.
    Groups(Vec<Vec<(f64, f64)>>),
}

/// The message of a `box=` of the wrong shape.
fn box_shape() -> Failure {
    input(format!(
        "{} must be a half-width H, a list of (low, high) ranges (one per state coordinate), or one such list per \
         subsystem",
        keyword("box")
    ))
}

impl BoxSpec {
    /// Reads a `box=` value.
    fn read(value: &Bound<'_, PyAny>) -> Result<Self, Failure> {
        if let Ok(half_width) = value.extract::<f64>() {
            return Ok(BoxSpec::HalfWidth(half_width));
        }
        let range = |item: &Bound<'_, PyAny>| -> Option<(f64, f64)> {
            let pair: Vec<f64> = item.extract().ok()?;
            (pair.len() == 2).then(|| (pair[0], pair[1]))
        };
        let items: Vec<Bound<'_, PyAny>> = value.extract().map_err(|_| box_shape())?;
        if items.first().is_some_and(|item| range(item).is_some()) {
            return items
                .iter()
                .map(|item| range(item).ok_or_else(box_shape))
                .collect::<Result<_, _>>()
                .map(BoxSpec::Ranges);
        }
        let group = |item: &Bound<'_, PyAny>| -> Result<Vec<(f64, f64)>, Failure> {
            let ranges: Vec<Bound<'_, PyAny>> = item.extract().map_err(|_| box_shape())?;
            ranges.iter().map(|r| range(r).ok_or_else(box_shape)).collect()
        };
        items.iter().map(group).collect::<Result<_, _>>().map(BoxSpec::Groups)
    }

    /// One box per subsystem of `scenario` (the analysis checks their number and dimensions).
    fn boxes(&self, scenario: &Scenario) -> Result<Vec<StateBox>, Failure> {
        let network = scenario.system().network();
        let orders: Vec<usize> = (0..network.len()).map(|i| network.order(i)).collect();
        let make = |i: usize, ranges: &[(f64, f64)]| {
            StateBox::new(ranges.iter().map(|r| r.0).collect(), ranges.iter().map(|r| r.1).collect())
                .map_err(|e| input(format!("{}: subsystem {}: {e}", keyword("box"), i + 1)))
        };
        match self {
            BoxSpec::HalfWidth(h) => orders
                .iter()
                .map(|&order| StateBox::symmetric(order, *h).map_err(|e| input(format!("{}: {e}", keyword("box")))))
                .collect(),
            BoxSpec::Ranges(ranges) => {
                let n_m = orders.iter().copied().max().unwrap_or(0);
                if ranges.len() != n_m {
                    return Err(input(format!(
                        "{} has {} ranges; give one per state coordinate ({n_m})",
                        keyword("box"),
                        ranges.len()
                    )));
                }
                orders.iter().enumerate().map(|(i, &order)| make(i, &ranges[..order])).collect()
            }
            BoxSpec::Groups(groups) => groups.iter().enumerate().map(|(i, ranges)| make(i, ranges)).collect(),
        }
    }
}

/// The bounds of Theorems 1–2 (see the Python `resilient.bounds`), as the JSON of `resilient bounds --json`.
#[pyfunction]
#[pyo3(signature = (
    scenario, *, theta_bar = None, lambda_bar = None, vartheta = None, lipschitz_alpha = None, lipschitz_beta = None,
    lipschitz_pi = None, lipschitz_omega = None, r#box = None, samples = None,
    omega = None, replay = None, integrator = None, dt = None, rtol = None, atol = None, horizon = None,
    sample = None, sigma = None, max_memory = None, robust = None
))]
pub fn bounds(
    py: Python<'_>,
    scenario: ScenarioArgument,
    theta_bar: Option<f64>,
    lambda_bar: Option<f64>,
    vartheta: Option<Vartheta>,
    lipschitz_alpha: Option<f64>,
    lipschitz_beta: Option<f64>,
    lipschitz_pi: Option<f64>,
    lipschitz_omega: Option<f64>,
    r#box: Option<Bound<'_, PyAny>>,
    samples: Option<usize>,
    omega: Option<String>,
    replay: Option<String>,
    integrator: Option<String>,
    dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    horizon: Option<f64>,
    sample: Option<f64>,
    sigma: Option<f64>,
    max_memory: Option<u64>,
    robust: Option<String>,
) -> PyResult<String> {
    let keywords = RunKeywords(OverrideWords {
        omega,
        sigma,
        integrator,
        dt,
        rtol,
        atol,
        horizon,
        sample,
        replay,
        max_memory,
        robust,
    });
    let state_box = guarded(|| r#box.as_ref().map(BoxSpec::read).transpose())?;
    let (json, warnings) = guarded(|| {
        py.detach(|| {
            let (_, scenario, warnings) = keywords.prepare(&scenario)?;
            let defaults = AnalysisOptions::default();
            let mut options = AnalysisOptions {
                theta_bar: theta_bar.unwrap_or(defaults.theta_bar),
                lambda_bar: lambda_bar.unwrap_or(defaults.lambda_bar),
                lipschitz: LipschitzOverrides {
                    alpha: lipschitz_alpha,
                    beta: lipschitz_beta,
                    pi: lipschitz_pi,
                    omega: lipschitz_omega,
                },
                ..defaults
            };
            match vartheta {
                Some(Vartheta::One(value)) => options.vartheta = vec![value],
                Some(Vartheta::Each(values)) => options.vartheta = values,
                None => {}
            }
            if let Some(samples) = samples {
                options.sampling = SamplingSettings { samples, ..options.sampling };
            }
            if let Some(spec) = &state_box {
                options.state_box = BoxChoice::Given(spec.boxes(&scenario)?);
            }
            let _running = InProgress::start();
            let report = analyse(&scenario, &options).map_err(errors::bounds)?;
            Ok((report.to_json().to_string(), warnings))
        })
    })?;
    warn(py, &warnings)?;
    Ok(json)
}

/// The empirical threshold (see the Python `resilient.threshold`), as the JSON of `resilient threshold --json`.
#[pyfunction]
#[pyo3(signature = (
    scenario, vary = "duration".to_string(), *, window = None, tol = None, points = None, min = None, max = None,
    bracket = None, bracket_rtol = None, threads = None,
    omega = None, replay = None, integrator = None, dt = None, rtol = None, atol = None, horizon = None,
    sample = None, sigma = None, max_memory = None, robust = None
))]
pub fn threshold(
    py: Python<'_>,
    scenario: ScenarioArgument,
    vary: String,
    window: Option<usize>,
    tol: Option<f64>,
    points: Option<usize>,
    min: Option<f64>,
    max: Option<f64>,
    bracket: Option<String>,
    bracket_rtol: Option<f64>,
    threads: Option<i64>,
    omega: Option<String>,
    replay: Option<String>,
    integrator: Option<String>,
    dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    horizon: Option<f64>,
    sample: Option<f64>,
    sigma: Option<f64>,
    max_memory: Option<u64>,
    robust: Option<String>,
) -> PyResult<String> {
    let keywords = RunKeywords(OverrideWords {
        omega,
        sigma,
        integrator,
        dt,
        rtol,
        atol,
        horizon,
        sample,
        replay,
        max_memory,
        robust,
    });
    let (json, warnings) = guarded(|| {
        py.detach(|| {
            let varied = Varied::parse(&vary).map_err(errors::request)?;
            let target = threshold_request::target(window).map_err(errors::request)?;
            let (_, scenario, warnings) = keywords.prepare(&scenario)?;
            let problem = varied.problem(&scenario, target).map_err(errors::varied)?;
            let defaults = SearchSettings::default();
            let rtol = bracket_rtol.unwrap_or(BRACKETING_RTOL);
            let method = SearchMethod::from_keyword(bracket.as_deref().unwrap_or(defaults.method.keyword()), rtol)
                .map_err(errors::threshold)?;
            let settings = SearchSettings {
                tolerance: tol.unwrap_or(defaults.tolerance),
                points: points.unwrap_or(defaults.points),
                minimum: min,
                maximum: max,
                method,
            };
            problem.range(&settings).map_err(errors::threshold)?;
            let pool = pool(threads)?;
            let _running = InProgress::start();
            let report = pool
                .install(|| threshold_request::search_beside_theorem(&problem, &settings))
                .map_err(errors::threshold)?;
            Ok((report.to_json(), warnings))
        })
    })?;
    warn(py, &warnings)?;
    Ok(json)
}
