//! Every error that reaches Python, mapped in one place: bad input is a [`ScenarioError`] (a `ValueError`, the
//! command line's exit code 2, with the same `file:line:col` message), an argument of the wrong type a `TypeError`
//! naming it and what it got ([`ArgumentError`]; a negative count is bad input), a run that cannot be carried out a
//! [`SimulationError`] (exit code 1), an output directory that is not empty a `FileExistsError`, another I/O failure
//! an `OSError`, and a panic an [`InternalError`]: no panic crosses into Python. The interfaces' own words for
//! fields are Python's keywords (`dt=`), where the command line says `--dt`.

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::exceptions::{
    PyFileExistsError, PyNotADirectoryError, PyOSError, PyRuntimeError, PyTypeError, PyUserWarning, PyValueError,
};
use pyo3::prelude::*;

use resilient_bounds::BoundsError;
use resilient_experiments::ThresholdError;
use resilient_experiments::threshold_request::{RequestError, VariedError};
use resilient_output::OutputError;
use resilient_simulation::{Override, OverrideError, ScenarioError as EngineScenarioError, Setting, SettingError};

use crate::arguments::ArgumentError;

pyo3::create_exception!(
    resilient,
    ScenarioError,
    PyValueError,
    "Bad input: a scenario or sweep file with a mistake (its message names the file, line and column, as the \
     command line's), a keyword value out of range. Nothing ran. A value of the wrong type is a TypeError."
);
pyo3::create_exception!(
    resilient,
    SimulationError,
    PyRuntimeError,
    "A run that could not be carried out (a diverging run is a result, not an error)."
);
pyo3::create_exception!(
    resilient,
    InternalError,
    PyRuntimeError,
    "A bug in resilient: the library panicked. Please report it with the call and its input files."
);

pyo3::create_exception!(
    resilient,
    ScenarioWarning,
    PyUserWarning,
    "A scenario that is valid but outside what Theorems 1–2 cover, or a horizon that cuts its schedule short (what \
     the command line prints as `warning: …`)."
);

/// Issues each warning as a [`ScenarioWarning`] attributed to the caller of the package's function (the package's
/// own Python function is the first frame, its caller the second).
pub fn warn(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    let category = py.get_type::<ScenarioWarning>();
    for warning in warnings {
        let message = std::ffi::CString::new(warning.replace('\0', " ")).expect("no NUL is left");
        PyErr::warn(py, &category, &message, 2)?;
    }
    Ok(())
}

/// Why a call failed, and which exception it raises.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: [`ScenarioError`].
    Input(String),
    /// An argument that cannot be read: a `TypeError`, or a [`ScenarioError`] for an integer out of range.
    Argument(ArgumentError),
    /// A run failed: [`SimulationError`].
    Run(String),
    /// An output directory exists and is not empty: `FileExistsError`.
    Exists(String),
    /// A path that must be a directory is not: `NotADirectoryError`.
    NotADirectory(String),
    /// Reading or writing a file failed: `OSError`.
    Io(String),
    /// Python raised: raised as it is.
    Python(PyErr),
    /// A signal handler raised while a run checked for signals (`KeyboardInterrupt` for Ctrl-C): raised as it is,
    /// with a note saying where the run stopped (Python 3.11 and later show notes).
    Interrupted {
        /// What the handler raised.
        error: PyErr,
        /// `resilient: the run was stopped at t = 2.31 s of 15 s`.
        note: String,
    },
    /// A panic: [`InternalError`].
    Internal(String),
}

impl From<Failure> for PyErr {
    fn from(failure: Failure) -> Self {
        match failure {
            Failure::Input(message) => ScenarioError::new_err(message),
            Failure::Argument(error) => {
                let message = argument_message(&error);
                match error {
                    ArgumentError::WrongType { .. } | ArgumentError::Scenario { .. } => PyTypeError::new_err(message),
                    ArgumentError::Negative { .. }
                    | ArgumentError::TooLarge { .. }
                    | ArgumentError::TooSmall { .. } => ScenarioError::new_err(message),
                }
            }
            Failure::Run(message) => SimulationError::new_err(message),
            Failure::Exists(message) => PyFileExistsError::new_err(message),
            Failure::NotADirectory(message) => PyNotADirectoryError::new_err(message),
            Failure::Io(message) => PyOSError::new_err(message),
            Failure::Python(error) => error,
            Failure::Interrupted { error, note } => {
                Python::attach(|py| {
                    let value = error.value(py);
                    if value.hasattr("add_note").unwrap_or(false) {
                        // A note that cannot be added leaves the exception as it is.
                        let _ = value.call_method1("add_note", (note,));
                    }
                });
                error
            }
            Failure::Internal(message) => InternalError::new_err(message),
        }
    }
}

impl From<ArgumentError> for Failure {
    fn from(error: ArgumentError) -> Self {
        Failure::Argument(error)
    }
}

impl From<ArgumentError> for PyErr {
    fn from(error: ArgumentError) -> Self {
        Failure::Argument(error).into()
    }
}

/// An argument that cannot be read, in Python's words: `dt= must be a number, got True (bool)`.
fn argument_message(error: &ArgumentError) -> String {
    match error {
        ArgumentError::WrongType { name, expected, got } => {
            format!("{} must be {expected}, got {} ({})", keyword(name), got.repr, got.type_name)
        }
        ArgumentError::Scenario { got } => format!(
            "scenario must be a built-in name such as \"paper:baseline\", the path of a scenario file, or a \
             resilient.Scenario, got {} ({})",
            got.repr, got.type_name
        ),
        ArgumentError::Negative { name, value } => format!("{} must be ≥ 0, got {value}", keyword(name)),
        ArgumentError::TooLarge { name, value, max } => format!("{} must be at most {max}, got {value}", keyword(name)),
        ArgumentError::TooSmall { name, value, min } => {
            format!("{} must be at least {min}, got {value}", keyword(name))
        }
    }
}

/// Shorthand for bad input.
pub fn input(message: impl std::fmt::Display) -> Failure {
    Failure::Input(message.to_string())
}

/// Runs `call`, turning a panic into [`Failure::Internal`] (the default panic hook has printed where it happened).
pub fn guarded<T>(call: impl FnOnce() -> Result<T, Failure>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(call)) {
        Ok(result) => result.map_err(PyErr::from),
        Err(payload) => Err(Failure::Internal(panic_message(payload.as_ref())).into()),
    }
}

/// The message of an [`InternalError`] for a panic's payload.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string());
    format!(
        "internal error: resilient panicked: {message}; this is a bug in resilient {}, please report it with the call \
         and its input files",
        env!("CARGO_PKG_VERSION")
    )
}

/// A keyword as messages name it: `dt=`.
pub fn keyword(name: &str) -> String {
    format!("{name}=")
}

/// Python's spelling of a simulation setting: its keyword, or the scenario-file key of the settings that have none.
fn setting_keyword(setting: Setting) -> String {
    match setting {
        Setting::Horizon
        | Setting::Sample
        | Setting::Dt
        | Setting::Rtol
        | Setting::Atol
        | Setting::Record
        | Setting::MaxMemory => keyword(setting.key()),
        Setting::Delay => "the replay delay".into(),
        other => format!("`{}`", other.key()),
    }
}

/// A setting out of range, in Python's words: `dt=: 0.5 s is longer than … (use a smaller dt=)`.
fn setting_message(error: &SettingError) -> String {
    format!("{}: {}", setting_keyword(error.setting()), error.describe(&setting_keyword))
}

/// A scenario that does not check.
pub fn scenario(error: EngineScenarioError) -> Failure {
    match &error {
        EngineScenarioError::Setting(setting) => input(setting_message(setting)),
        _ => input(error),
    }
}

/// A run that cannot be carried out: a refused setting (the replay history above the memory limit) is bad input,
/// like the scenario's own.
pub fn simulation(error: resilient_simulation::SimulationError) -> Failure {
    match error {
        resilient_simulation::SimulationError::Scenario(error) => scenario(error),
        other => Failure::Run(other.to_string()),
    }
}

/// Keywords that cannot be applied.
pub fn overrides(error: OverrideError) -> Failure {
    match error {
        OverrideError::Scenario(error) => scenario(error),
        other => input(other.describe(&|field: Override| keyword(field.key()))),
    }
}

/// An output that could not be written.
pub fn output(error: OutputError) -> Failure {
    match &error {
        OutputError::Exists(dir) => Failure::Exists(format!(
            "output directory {} already exists and is not empty; pass force=True to overwrite it",
            dir.display()
        )),
        OutputError::NotADirectory(_) => Failure::NotADirectory(error.to_string()),
        OutputError::NotWritable { .. } | OutputError::Io { .. } => Failure::Io(error.to_string()),
    }
}

/// The bounds could not be computed: a failed run is a [`SimulationError`], anything else bad input.
pub fn bounds(error: BoundsError) -> Failure {
    match error {
        BoundsError::Simulation { .. } => Failure::Run(error.to_string()),
        // An input the analysis names by its report field is the keyword that sets it.
        BoundsError::Input { field, message } => match bounds_keyword(&field) {
            Some(name) => input(format!("{} {message}", keyword(name))),
            None => input(format!("`{field}` {message}")),
        },
        other => input(other),
    }
}

/// The keyword of `bounds` that sets the input the analysis reports as `field` (`L_alpha` → `lipschitz_alpha`).
fn bounds_keyword(field: &str) -> Option<&'static str> {
    Some(match field {
        "theta_bar" => "theta_bar",
        "lambda_bar" => "lambda_bar",
        "vartheta" => "vartheta",
        "L_alpha" => "lipschitz_alpha",
        "L_beta" => "lipschitz_beta",
        "L_pi" => "lipschitz_pi",
        "L_Omega" => "lipschitz_omega",
        "box" => "box",
        "samples" => "samples",
        _ => return None,
    })
}

/// A search named wrongly.
pub fn request(error: RequestError) -> Failure {
    input(error.describe(&keyword))
}

/// A search that cannot be made or carried out.
pub fn threshold(error: ThresholdError) -> Failure {
    match error {
        ThresholdError::Setting { field, message } => {
            // `tol= must be …` as `threads= must be …`; `the searched range is empty: …`.
            let name = match field {
                "tolerance" => keyword("tol"),
                "points" => keyword("points"),
                "minimum" => keyword("min"),
                "maximum" => keyword("max"),
                "bracket" => keyword("bracket"),
                "bracket_rtol" => keyword("bracket_rtol"),
                _ => "the searched range".to_string(),
            };
            input(format!("{name} {message}"))
        }
        ThresholdError::Simulation { .. } => Failure::Run(error.to_string()),
        other => input(other),
    }
}

/// [`request`] or [`threshold`].
pub fn varied(error: VariedError) -> Failure {
    match error {
        VariedError::Request(error) => request(error),
        VariedError::Threshold(error) => threshold(error),
    }
}
