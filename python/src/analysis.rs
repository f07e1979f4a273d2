//! `resilient.bounds` and `resilient.threshold`: the reports of `resilient bounds --json` and
//! `resilient threshold --json`, computed without the GIL.

use pyo3::prelude::*;

use resilient_bounds::{
    AnalysisOptions, BoundsError, BoxChoice, LipschitzOverrides, SamplingSettings, StateBox, analyse,
};
use resilient_experiments::threshold_request::{self, Varied};
use resilient_experiments::{BRACKETING_RTOL, SearchMethod, SearchSettings};
use resilient_simulation::Scenario;

use crate::arguments::{ArgumentError, FromArgument, items, list_from, list_of, optional};
use crate::errors::{self, Failure, guarded, input, keyword, warn};
use crate::keywords::RunArguments;
use crate::run::InProgress;
use crate::scenario::ScenarioArgument;
use crate::workers::pool;

/// `vartheta=`: one value for every subsystem, or one per subsystem.
pub enum Vartheta {
    /// One value.
    One(f64),
    /// One per subsystem.
    Each(Vec<f64>),
}

impl Vartheta {
    /// Reads a `vartheta=` value: a number, or a list of numbers.
    fn read(value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        const EXPECTED: &str = "a number or a list of numbers (one per subsystem)";
        if let Some(entries) = items(value) {
            return list_from("vartheta", EXPECTED, value, &entries).map(Vartheta::Each);
        }
        f64::read("vartheta", value)
            .map(Vartheta::One)
            .map_err(|_| ArgumentError::wrong_type("vartheta", EXPECTED, value))
    }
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

/// What `box=` must be.
const BOX: &str = "a half-width H, a list of (low, high) ranges (one per state coordinate), or one such list per \
                   subsystem";

impl BoxSpec {
    /// Reads a `box=` value; one of another shape, or with a value that is not a number, is named whole.
    fn read(value: &Bound<'_, PyAny>) -> Result<Self, ArgumentError> {
        let shape = || ArgumentError::wrong_type("box", BOX, value);
        let Some(entries) = items(value) else {
            return f64::read("box", value).map(BoxSpec::HalfWidth).map_err(|_| shape());
        };
        let range = |item: &Bound<'_, PyAny>| -> Option<(f64, f64)> {
            let pair = list_of::<f64>("box", BOX, item).ok()?;
            (pair.len() == 2).then(|| (pair[0], pair[1]))
        };
        if entries.first().is_some_and(|item| range(item).is_some()) {
            return entries
                .iter()
                .map(|item| range(item).ok_or_else(shape))
                .collect::<Result<_, _>>()
                .map(BoxSpec::Ranges);
        }
        let group = |item: &Bound<'_, PyAny>| -> Result<Vec<(f64, f64)>, ArgumentError> {
            let ranges = items(item).ok_or_else(shape)?;
            ranges.iter().map(|r| range(r).ok_or_else(shape)).collect()
        };
        entries.iter().map(group).collect::<Result<_, _>>().map(BoxSpec::Groups)
    }

    /// One box per subsystem of `scenario` (the analysis checks their number and dimensions).
    fn boxes(&self, scenario: &Scenario) -> Result<Vec<StateBox>, Failure> {
        let network = scenario.system().network();
        let orders: Vec<usize> = (0..network.len()).map(|i| network.order(i)).collect();
        // The box's own message, without the analysis' name for the field (the keyword names it here).
        let reason = |error: BoundsError| match error {
            BoundsError::Input { message, .. } => message,
            other => other.to_string(),
        };
        let make = |i: usize, ranges: &[(f64, f64)]| {
            StateBox::new(ranges.iter().map(|r| r.0).collect(), ranges.iter().map(|r| r.1).collect())
                .map_err(|e| input(format!("{} subsystem {}: {}", keyword("box"), i + 1, reason(e))))
        };
        match self {
            BoxSpec::HalfWidth(h) => orders
                .iter()
                .map(|&order| {
                    StateBox::symmetric(order, *h).map_err(|e| input(format!("{} {}", keyword("box"), reason(e))))
                })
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
pub fn bounds<'py>(
    py: Python<'py>,
    scenario: Bound<'py, PyAny>,
    theta_bar: Option<Bound<'py, PyAny>>,
    lambda_bar: Option<Bound<'py, PyAny>>,
    vartheta: Option<Bound<'py, PyAny>>,
    lipschitz_alpha: Option<Bound<'py, PyAny>>,
    lipschitz_beta: Option<Bound<'py, PyAny>>,
    lipschitz_pi: Option<Bound<'py, PyAny>>,
    lipschitz_omega: Option<Bound<'py, PyAny>>,
    r#box: Option<Bound<'py, PyAny>>,
    samples: Option<Bound<'py, PyAny>>,
    omega: Option<Bound<'py, PyAny>>,
    replay: Option<Bound<'py, PyAny>>,
    integrator: Option<Bound<'py, PyAny>>,
    dt: Option<Bound<'py, PyAny>>,
    rtol: Option<Bound<'py, PyAny>>,
    atol: Option<Bound<'py, PyAny>>,
    horizon: Option<Bound<'py, PyAny>>,
    sample: Option<Bound<'py, PyAny>>,
    sigma: Option<Bound<'py, PyAny>>,
    max_memory: Option<Bound<'py, PyAny>>,
    robust: Option<Bound<'py, PyAny>>,
) -> PyResult<String> {
    let scenario = ScenarioArgument::read(&scenario)?;
    let keywords =
        RunArguments { omega, replay, integrator, dt, rtol, atol, horizon, sample, sigma, max_memory, robust }
            .read()?;
    let theta_bar: Option<f64> = optional("theta_bar", &theta_bar)?;
    let lambda_bar: Option<f64> = optional("lambda_bar", &lambda_bar)?;
    let vartheta = vartheta.as_ref().map(Vartheta::read).transpose()?;
    let lipschitz_alpha = optional("lipschitz_alpha", &lipschitz_alpha)?;
    let lipschitz_beta = optional("lipschitz_beta", &lipschitz_beta)?;
    let lipschitz_pi = optional("lipschitz_pi", &lipschitz_pi)?;
    let lipschitz_omega = optional("lipschitz_omega", &lipschitz_omega)?;
    let state_box = r#box.as_ref().map(BoxSpec::read).transpose()?;
    let samples: Option<usize> = optional("samples", &samples)?;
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
    scenario, vary = None, *, window = None, tol = None, points = None, min = None, max = None,
    bracket = None, bracket_rtol = None, threads = None,
    omega = None, replay = None, integrator = None, dt = None, rtol = None, atol = None, horizon = None,
    sample = None, sigma = None, max_memory = None, robust = None
))]
pub fn threshold<'py>(
    py: Python<'py>,
    scenario: Bound<'py, PyAny>,
    vary: Option<Bound<'py, PyAny>>,
    window: Option<Bound<'py, PyAny>>,
    tol: Option<Bound<'py, PyAny>>,
    points: Option<Bound<'py, PyAny>>,
    min: Option<Bound<'py, PyAny>>,
    max: Option<Bound<'py, PyAny>>,
    bracket: Option<Bound<'py, PyAny>>,
    bracket_rtol: Option<Bound<'py, PyAny>>,
    threads: Option<Bound<'py, PyAny>>,
    omega: Option<Bound<'py, PyAny>>,
    replay: Option<Bound<'py, PyAny>>,
    integrator: Option<Bound<'py, PyAny>>,
    dt: Option<Bound<'py, PyAny>>,
    rtol: Option<Bound<'py, PyAny>>,
    atol: Option<Bound<'py, PyAny>>,
    horizon: Option<Bound<'py, PyAny>>,
    sample: Option<Bound<'py, PyAny>>,
    sigma: Option<Bound<'py, PyAny>>,
    max_memory: Option<Bound<'py, PyAny>>,
    robust: Option<Bound<'py, PyAny>>,
) -> PyResult<String> {
    let scenario = ScenarioArgument::read(&scenario)?;
    let keywords =
        RunArguments { omega, replay, integrator, dt, rtol, atol, horizon, sample, sigma, max_memory, robust }
            .read()?;
    let vary = optional("vary", &vary)?.unwrap_or_else(|| "duration".to_string());
    let window: Option<usize> = optional("window", &window)?;
    let tol: Option<f64> = optional("tol", &tol)?;
    let points: Option<usize> = optional("points", &points)?;
    let min: Option<f64> = optional("min", &min)?;
    let max: Option<f64> = optional("max", &max)?;
    let bracket: Option<String> = optional("bracket", &bracket)?;
    let bracket_rtol: Option<f64> = optional("bracket_rtol", &bracket_rtol)?;
    let threads: Option<i64> = optional("threads", &threads)?;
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
