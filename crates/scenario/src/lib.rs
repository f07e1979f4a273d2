//! Scenario files: any interconnected system (eq. 1–2) and anomaly schedule (Section II.B) in TOML, with
//! expressions, validated into the engine's [`Scenario`].
//!
//! ```toml
//! [parameters]
//! g = 10
//! G = 9.81
//!
//! [[subsystem]]
//! name = "arm"
//! order = 2
//! initial_state = [1, 0]
//! gain = 2                                   # γ_i
//! nominal = "-(g/G)*sin(x1) - 0.2*x2"       # α_i(x_i), known to the controller
//! uncertainty = "0.3*x1*cos(t)"             # η_i(x_i, t), the plant's truth only
//! interconnection = "0.5*sin(cart.x1)"      # β_i: one expression in the neighbours' states
//!
//! [[subsystem]]
//! name = "cart"
//! order = 1
//! initial_state = [0.5]
//! gain = 1.5
//! nominal = "0"
//! interconnection = { arm = "arm.x1*arm.x2" }   # or one term χ_ij per neighbour
//!
//! [[anomaly]]
//! starts = [1.0, 4.0]                       # or `start`, or `first_start` + `count` + `resting_time`
//! duration = 0.5
//! delay = 0.1                               # τ
//! channels = ["arm", 2]                     # names or 1-based numbers, or "all"
//! ```
//!
//! Names in expressions: `x1 … xn` for the subsystem's own state, `<neighbour>.x1` for a neighbour's (only in
//! `interconnection`), `t` for time (only in `uncertainty`), the `[parameters]` (and a subsystem's own
//! `parameters`, which shadow them), and `pi`. Operators `+ - * / ^` with the usual precedence (`-x^2 = -(x^2)`),
//! applied left to right exactly as written. The functions are listed in [`expression::FUNCTIONS`] and
//! [`expression::FUNCTIONS2`]. The repository README documents every key.
//!
//! Files are validated completely before anything runs: [`load_file`] either returns a [`ScenarioFile`] whose
//! scenario the engine runs as it is, or one [`ScenarioFileError`] naming the file, line and column, the field and the
//! problem (for expressions: the position and the bad token or unknown name).
//!
//! Expression-defined subsystems ([`ExpressionSubsystem`]) and bounding functions ([`ExpressionBound`]) implement the
//! same traits as native models and go through the same engine. Their expressions are parsed once and compiled into
//! flat programs that evaluate without allocation (see [`expression`]).

pub mod dynamics;
pub mod error;
pub mod expression;
pub mod report;
mod source;

mod build;
mod raw;
pub(crate) use resilient_text::suggest;

use std::path::Path;
use std::sync::Arc;

use resilient_simulation::Scenario;
use resilient_text::listing::Listing;

pub use build::{MAX_GENERATED_WINDOWS, MAX_ORDER, MAX_SUBSYSTEMS, MAX_WINDOW_CHANNELS};
pub use dynamics::{ExpressionBound, ExpressionSubsystem};
pub use error::{Location, ScenarioFileError};
pub use report::{report, warning_lines, warnings};
pub use source::{NameError, NamedScenario, is_file, named, named_builtin, named_file, named_text};

/// A validated scenario file: the scenario the engine runs, and the expressions it was built from.
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    /// The scenario; its name is the file name as given.
    pub scenario: Scenario,
    /// Per subsystem (network order), its expressions.
    pub expressions: Vec<SubsystemExpressions>,
}

/// The expressions of one subsystem of a file.
#[derive(Debug, Clone)]
pub struct SubsystemExpressions {
    /// The dynamics (also held by the scenario's network).
    pub dynamics: Arc<ExpressionSubsystem>,
    /// Ω_i when given as an expression.
    pub bound: Option<Arc<ExpressionBound>>,
    /// True when the interconnection was given as one term per neighbour.
    pub per_neighbour: bool,
}

impl ScenarioFile {
    /// What `resilient check` prints, with the listings of a large network shortened ([`Listing::Shortened`]).
    pub fn report(&self) -> String {
        self.report_with(Listing::default())
    }

    /// What `resilient check` prints, with the per-subsystem listings as `listing` says.
    pub fn report_with(&self, listing: Listing) -> String {
        report(&self.scenario, Some(&self.expressions), listing)
    }

    /// The warnings (valid, but outside what Theorems 1–2 cover, or cut short by the horizon).
    pub fn warnings(&self) -> Vec<String> {
        warnings(&self.scenario)
    }
}

/// Reads and validates a scenario file.
pub fn load_file(path: impl AsRef<Path>) -> Result<ScenarioFile, ScenarioFileError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| {
        let reason = match e.kind() {
            std::io::ErrorKind::NotFound => "no such file".to_string(),
            _ if path.is_dir() => "it is a directory".to_string(),
            _ => e.to_string(),
        };
        ScenarioFileError::whole_file(&file, format!("cannot read the scenario file: {reason}"))
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        ScenarioFileError::whole_file(&file, format!("the file is not UTF-8 text (invalid byte at offset {at})"))
    })?;
    load_str(&text, &file)
}

/// Validates the text of a scenario file; `file` names it in messages and becomes the scenario's name.
pub fn load_str(text: &str, file: &str) -> Result<ScenarioFile, ScenarioFileError> {
    build::build(file, text)
}
