//! A threshold search as an interface asks for it (`resilient threshold --vary bias --window 2`, the Python
//! `resilient.threshold(…, vary="bias", window=2)`): what to vary by name — a parameter, or the magnitude of one
//! kind's windows —, which window, and the bound of Theorems 1–2 set beside the empirical threshold.

use resilient_bounds::{AnalysisOptions, BoundsReport, Theorem, TheoremBound, analyse};
use resilient_simulation::Scenario;

use crate::threshold::{SearchSettings, ThresholdError, ThresholdProblem, ThresholdReport};
use resilient_anomaly::{ScheduleParameter, Target};

/// The parameters a threshold search can vary.
const SEARCHABLE: [ScheduleParameter; 4] =
    [ScheduleParameter::Duration, ScheduleParameter::Resting, ScheduleParameter::Delay, ScheduleParameter::Magnitude];

/// Every word a search can be named by: the searchable parameters, then every registered kind with a magnitude
/// (`vary = "bias"` is the magnitude of the bias windows; [`resilient_anomaly::registry`]).
pub fn vary_words() -> Vec<&'static str> {
    let mut words: Vec<&'static str> = SEARCHABLE.iter().map(|p| p.keyword()).collect();
    words.extend(resilient_anomaly::registry::names_with_magnitude());
    words
}

/// Why a search cannot be made as named. Each interface names the two fields its own way ([`describe`]).
///
/// [`describe`]: RequestError::describe
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.describe(&|field| format!("`{field}`")))]
pub enum RequestError {
    /// `vary` is none of [`vary_words`].
    UnknownVary {
        /// The word given.
        given: String,
        /// The closest word, when one is close.
        suggestion: Option<&'static str>,
    },
    /// Windows are numbered from 1.
    WindowZero,
    /// A kind's magnitude was asked of a scenario without such a window (or of a window of another kind).
    NoKindWindow {
        /// The kind.
        kind: &'static str,
    },
    /// A kind's magnitude for every window, while windows of other kinds have a magnitude too.
    OtherKinds {
        /// The kind.
        kind: &'static str,
    },
}

impl RequestError {
    /// The error in an interface's words: `spell` names the fields `vary` and `window` (`--vary`, `vary=`).
    pub fn describe(&self, spell: &dyn Fn(&str) -> String) -> String {
        let (vary, window) = (spell("vary"), spell("window"));
        match self {
            RequestError::UnknownVary { given, suggestion } => format!(
                "{vary} must be {} or a kind's magnitude ({}), got `{given}`{}",
                SEARCHABLE.iter().map(|p| p.keyword()).collect::<Vec<_>>().join(", "),
                resilient_anomaly::registry::names_with_magnitude().join(", "),
                suggestion.map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default()
            ),
            RequestError::WindowZero => format!("{window}: windows are numbered from 1, got 0"),
            RequestError::NoKindWindow { kind } => {
                format!("{vary} {kind}: the scenario has no `{kind}` window to vary")
            }
            RequestError::OtherKinds { kind } => format!(
                "{vary} {kind}: the scenario also has windows of other kinds with a magnitude; name the window with \
                 {window} K (or use {vary} magnitude for all of them)"
            ),
        }
    }
}

/// What a search varies: a parameter, and for a kind's name the kind whose windows' magnitude it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Varied {
    /// The parameter.
    pub parameter: ScheduleParameter,
    /// The kind (`bias`, …) when the search was named by one: its windows alone are varied.
    pub kind: Option<&'static str>,
}

impl Varied {
    /// Reads one of [`vary_words`].
    pub fn parse(word: &str) -> Result<Self, RequestError> {
        if let Some(kind) = resilient_anomaly::registry::names_with_magnitude().into_iter().find(|k| *k == word) {
            return Ok(Varied { parameter: ScheduleParameter::Magnitude, kind: Some(kind) });
        }
        ScheduleParameter::from_keyword(word)
            .filter(|p| SEARCHABLE.contains(p))
            .map(|parameter| Varied { parameter, kind: None })
            .ok_or_else(|| RequestError::UnknownVary {
                given: word.to_string(),
                suggestion: resilient_text::suggest::closest(word, &vary_words()),
            })
    }

    /// The problem on `base` for `target` (see [`target`]): for a kind, `base` must have a window of that kind to
    /// vary, and without a target no window of another kind with a magnitude.
    pub fn problem<'a>(self, base: &'a Scenario, target: Option<Target>) -> Result<ThresholdProblem<'a>, VariedError> {
        if let Some(kind) = self.kind {
            let windows = base.schedule().windows();
            let matching = match target {
                Some(Target::Window(k)) => windows.get(k.wrapping_sub(1)).is_some_and(|w| w.kind.name() == kind),
                _ => windows.iter().any(|w| w.kind.name() == kind),
            };
            if !matching {
                return Err(RequestError::NoKindWindow { kind }.into());
            }
            if target.is_none() && windows.iter().any(|w| w.kind.magnitude().is_some() && w.kind.name() != kind) {
                return Err(RequestError::OtherKinds { kind }.into());
            }
        }
        Ok(ThresholdProblem::new(base, self.parameter, target)?)
    }
}

/// Why [`Varied::problem`] gives no problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VariedError {
    /// As named, the search does not fit the scenario.
    #[error(transparent)]
    Request(#[from] RequestError),
    /// The search cannot be made on the scenario.
    #[error(transparent)]
    Threshold(#[from] ThresholdError),
}

/// The target of a 1-based window number (`None`: the parameter's default, see
/// [`ScheduleParameter::default_target`]).
pub fn target(window: Option<usize>) -> Result<Option<Target>, RequestError> {
    match window {
        Some(0) => Err(RequestError::WindowZero),
        Some(k) => Ok(Some(Target::Window(k))),
        None => Ok(None),
    }
}

/// The bounds of Theorems 1–2 that experiments compare with (threshold searches, resilience maps): the default
/// options of `resilient bounds` (θ̄ = λ̄ = ϑ_i = 1, Lipschitz constants estimated over the default box). They do not
/// depend on the scenario's own run, so it is not checked. The error reads `the bounds: …`.
pub fn comparison_bounds(scenario: &Scenario) -> Result<BoundsReport, String> {
    let options = AnalysisOptions { check_run: false, ..Default::default() };
    analyse(scenario, &options).map_err(|e| format!("the bounds: {e}"))
}

/// The theorem's bound on what `problem` varies ([`BoundsReport::bound_for`] of [`comparison_bounds`]), or why there
/// is none; the bounds are computed only for the parameters a theorem bounds.
pub fn theorem_bound(problem: &ThresholdProblem<'_>) -> Result<TheoremBound, String> {
    Theorem::bounding(problem.parameter())?;
    comparison_bounds(problem.base())?.bound_for(problem.parameter(), problem.target())
}

/// Searches the threshold of `problem` (on the current rayon pool) beside the theorem's bound, or with the reason
/// why there is none in [`ThresholdReport::bound_note`].
pub fn search_beside_theorem(
    problem: &ThresholdProblem<'_>,
    settings: &SearchSettings,
) -> Result<ThresholdReport, ThresholdError> {
    let bound = theorem_bound(problem);
    let mut report = problem.run(settings, bound.clone().ok())?;
    report.bound_note = bound.err();
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn searches_are_named_by_a_parameter_or_a_kind() {
        assert_eq!(Varied::parse("resting"), Ok(Varied { parameter: ScheduleParameter::Resting, kind: None }));
        assert_eq!(Varied::parse("scale"), Ok(Varied { parameter: ScheduleParameter::Magnitude, kind: Some("scale") }));
        // A parameter a sweep varies but a search cannot.
        assert!(matches!(Varied::parse("windows"), Err(RequestError::UnknownVary { .. })));
        let typo = Varied::parse("delya").unwrap_err();
        assert_eq!(typo, RequestError::UnknownVary { given: "delya".into(), suggestion: Some("delay") });
        assert!(typo.describe(&|field| format!("--{field}")).starts_with("--vary must be duration, "));
        assert!(typo.to_string().ends_with("got `delya` (did you mean `delay`?)"));
    }

    #[test]
    fn windows_are_numbered_from_one() {
        assert_eq!(target(None), Ok(None));
        assert_eq!(target(Some(3)), Ok(Some(Target::Window(3))));
        assert_eq!(
            target(Some(0)).unwrap_err().describe(&|field| format!("{field}=")),
            "window=: windows are numbered from 1, got 0"
        );
    }

    #[test]
    fn a_kind_needs_its_windows() {
        let scenario = resilient_cases::builtin("paper:bounded-duration").unwrap().unwrap();
        let bias = Varied::parse("bias").unwrap();
        assert_eq!(bias.problem(&scenario, None).unwrap_err(), RequestError::NoKindWindow { kind: "bias" }.into());
        let duration = Varied::parse("duration").unwrap().problem(&scenario, None).unwrap();
        assert_eq!(duration.target(), Target::All);
        assert_eq!(duration.base().name(), "paper:bounded-duration");
    }
}
