//! `resilient._native`, the extension module under the Python package `resilient`: the library crates' scenarios,
//! runs, bounds, threshold searches and sweeps, called from Python. It converts types, runs the work without the
//! GIL (two Python threads run two simulations in parallel), stops runs and sweeps on Ctrl-C, and maps every error
//! to an exception in one place ([`errors`]), every argument read in one place ([`arguments`]); the pure-Python package on top adds dicts, numpy, pandas and plots.

mod analysis;
mod arguments;
mod errors;
mod keywords;
mod run;
mod scenario;
mod sweep;
mod workers;

use pyo3::prelude::*;

/// Test hook: panics inside the same guard as every entry point, to show that a panic becomes an
/// `InternalError` and never crosses into Python.
#[pyfunction]
#[pyo3(name = "_panic")]
fn panic_for_tests(message: String) -> PyResult<()> {
    errors::guarded(|| -> Result<(), errors::Failure> { panic!("{message}") })
}

/// The extension module.
#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    module.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    module.add("InternalError", py.get_type::<errors::InternalError>())?;
    module.add("ScenarioWarning", py.get_type::<errors::ScenarioWarning>())?;
    module.add_class::<scenario::Scenario>()?;
    module.add_class::<run::NativeRun>()?;
    module.add_function(wrap_pyfunction!(run::simulate, module)?)?;
    module.add_function(wrap_pyfunction!(run::runs_in_progress, module)?)?;
    module.add_function(wrap_pyfunction!(analysis::bounds, module)?)?;
    module.add_function(wrap_pyfunction!(analysis::threshold, module)?)?;
    module.add_function(wrap_pyfunction!(sweep::sweep, module)?)?;
    module.add_function(wrap_pyfunction!(sweep::merge, module)?)?;
    module.add_function(wrap_pyfunction!(sweep::table, module)?)?;
    module.add_function(wrap_pyfunction!(panic_for_tests, module)?)?;
    Ok(())
}
