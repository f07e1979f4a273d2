//! A kind defined outside the anomaly crate, registered at run time, goes everywhere a built-in kind goes: a scenario
//! file names it and gives its parameter (checked against its descriptor, errors at their line and column), a
//! threshold search varies its magnitude from its harmless value, and figures shade its windows in its colour.
//!
//! The kind, `attenuate`, delivers a fraction `f` of each state: `x̂ = f x` (harmless at `f = 1`). On the made-up
//! system of `resilient-test-support` (`x' = a x + u`, `u = −(γ + a) x̂`) a window gives `x' = (a − (γ + a) f) x`,
//! so from `x_h` at its start the state grows as `x_h e^{(a − (γ + a) f) s}`; the run diverges (|x| > D) exactly when
//! `f < (a − ln(D / x_h) / t_d) / (γ + a)`, which the search must bracket.

use std::sync::Arc;

use resilient::anomaly::registry;
use resilient::anomaly::{
    AnomalyKind, AnomalySchedule, AnomalyWindow, ChannelSource, Colour, CorruptionContext, KindDescriptor,
    KindParameters, MagnitudeDescriptor, ParameterDescriptor, ParameterShape, ReplayMode, ScheduleParameter,
};
use resilient::experiments::{SearchMethod, SearchSettings, ThresholdOutcome, ThresholdProblem};
use resilient::output::RunSummary;
use resilient::plot::render_svg;
use resilient::report::figures::{AnomalyFlagFigure, RunPlot, StatesFigure, kind_colour, schedule_text};
use resilient::scenario::load_str;
use resilient::simulation::simulate;
use resilient_test_support::made_up;

/// `x̂ = f x`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Attenuate {
    fraction: f64,
}

static ATTENUATE: KindDescriptor = KindDescriptor {
    name: "attenuate",
    summary: "f x_jk: a fraction f of each state gets through",
    parameters: &[ParameterDescriptor {
        key: "fraction",
        meaning: "the fraction of each state that gets through",
        shape: ParameterShape::Probability,
        default: None,
    }],
    magnitude: Some(MagnitudeDescriptor {
        key: "fraction",
        noun: "fraction",
        harmless: 1.0,
        harmless_effect: "every state gets through whole",
        zero_effect: Some("nothing gets through"),
    }),
    colour: Colour::rgb(17, 119, 51),
    build,
};

fn build(parameters: &KindParameters) -> Arc<dyn AnomalyKind> {
    Arc::new(Attenuate { fraction: parameters.number("fraction") })
}

impl AnomalyKind for Attenuate {
    fn descriptor(&self) -> &'static KindDescriptor {
        &ATTENUATE
    }
    fn source(&self) -> ChannelSource {
        ChannelSource::Current
    }
    fn corrupt(&self, _context: &CorruptionContext, value: f64) -> f64 {
        self.fraction * value
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![("fraction".into(), self.fraction)]
    }
    fn magnitude(&self) -> Option<(&'static str, f64)> {
        Some(("fraction", self.fraction))
    }
    fn with_magnitude(&self, value: f64) -> Option<Arc<dyn AnomalyKind>> {
        Some(Arc::new(Attenuate { fraction: value }))
    }
}

fn register() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| registry::register(&ATTENUATE).expect("a new, consistent kind"));
}

/// Two first-order subsystems; `anomaly` is appended as the file's last lines (the `[[anomaly]]` header is line 19).
fn file(anomaly: &str) -> String {
    format!(
        r#"[defaults]
order = 1
gain = 2
nominal = "0.5*x1"

[simulation]
horizon = 4

[[subsystem]]
name = "a"
initial_state = [1]
interconnection = "0.3*b.x1"

[[subsystem]]
name = "b"
initial_state = [-0.5]
interconnection = "0.3*a.x1"

{anomaly}"#
    )
}

fn error_of(anomaly: &str) -> String {
    match load_str(&file(anomaly), "attenuated.toml") {
        Ok(_) => panic!("`{anomaly}` loads"),
        Err(error) => error.to_string(),
    }
}

#[test]
fn a_scenario_file_names_the_kind_and_gives_its_parameter() {
    register();
    let window = |fraction: &str| {
        format!(
            "[[anomaly]]\nkind = \"attenuate\"\nstart = 1\nduration = 1.5\nchannels = [\"a\"]\nfraction = {fraction}\n"
        )
    };
    let loaded = load_str(&file(&window("0.25")), "attenuated.toml").expect("the file loads");
    let windows = loaded.scenario.schedule().windows();
    assert_eq!(windows.len(), 1);
    assert_eq!(windows[0].kind.name(), "attenuate");
    assert_eq!(windows[0].kind.parameters(), vec![("fraction".to_string(), 0.25)]);
    assert_eq!(windows[0].channels, vec![0]);

    // At its harmless fraction 1 the kind delivers every state bit for bit: the run is the run without a window.
    let whole = simulate(&load_str(&file(&window("1")), "whole.toml").unwrap().scenario).unwrap();
    let none = simulate(&load_str(&file(""), "none.toml").unwrap().scenario).unwrap();
    let column = |result: &resilient::simulation::SimulationResult| result.trajectory.column("x1_1").unwrap().to_vec();
    assert_eq!(column(&whole), column(&none));
    let quarter = simulate(&loaded.scenario).unwrap();
    assert_ne!(column(&quarter), column(&none), "a quarter of the state changes the run");

    // The descriptor's shape and meaning decide the errors, at the value's line and column.
    let out_of_range = error_of(&window("1.5"));
    assert!(out_of_range.contains(":24:12:") && out_of_range.contains("must be in [0, 1], got 1.5"), "{out_of_range}");
    let missing = error_of("[[anomaly]]\nkind = \"attenuate\"\nstart = 1\nduration = 1\nchannels = \"all\"\n");
    assert!(
        missing.contains("missing key `fraction` (the fraction of each state that gets through) for kind `attenuate`"),
        "{missing}"
    );
    let replay_with_fraction =
        error_of("[[anomaly]]\nstart = 1\nduration = 1\ndelay = 0.1\nchannels = \"all\"\nfraction = 0.5\n");
    assert!(replay_with_fraction.contains("`fraction` does not apply to this window: kind `replay` takes `delay`"));
    let typo =
        error_of("[[anomaly]]\nkind = \"attenuate\"\nstart = 1\nduration = 1\nchannels = \"all\"\nfractoin = 1\n");
    assert!(typo.contains("did you mean `fraction`?") && typo.contains("fraction (attenuate)"), "{typo}");
    let unknown_kind = error_of("[[anomaly]]\nkind = \"atenuate\"\nstart = 1\nduration = 1\nchannels = \"all\"\n");
    assert!(unknown_kind.contains("`attenuate`"), "the registered kind is among the values offered: {unknown_kind}");
}

#[test]
fn a_threshold_search_varies_the_magnitude_from_its_harmless_value() {
    register();
    let (start, duration) = (0.5, 5.0);
    let base = made_up::scenario(&[(start, duration)], 6.0, 15.0);
    let window = AnomalyWindow { start, duration, channels: vec![0], kind: Arc::new(Attenuate { fraction: 0.5 }) };
    let schedule = AnomalySchedule::new(vec![window], ReplayMode::Measurements, 1).unwrap();
    let scenario = base.with_schedule(schedule).unwrap();

    let (a, gamma) = (made_up::GROWTH, made_up::GAIN);
    let entry = made_up::INITIAL * (-gamma * start).exp();
    let exact = (a - (made_up::DIVERGENCE / entry).ln() / duration) / (gamma + a);
    assert!((exact - 0.11316).abs() < 1e-5, "{exact}");

    let problem = ThresholdProblem::new(&scenario, ScheduleParameter::Magnitude, None).unwrap();
    assert!(!problem.larger_is_worse(), "below the harmless fraction 1, smaller fractions corrupt more");
    let settings =
        SearchSettings { tolerance: 1e-3, points: 11, minimum: None, maximum: None, method: SearchMethod::Direct };
    let report = problem.run(&settings, None).unwrap();
    // From nothing getting through (0) up to the harmless fraction 1, which is also the probability's limit.
    assert_eq!((report.range.low, report.range.high), (0.0, 1.0));
    let ThresholdOutcome::Found { converges, fails } = report.search.outcome else { panic!("{report:?}") };
    assert!(fails < exact + 1e-9 && exact - 1e-9 <= converges, "[{fails}, {converges}] misses {exact}");
    assert!(converges - fails <= 1e-3);
    let text = report.to_text();
    assert!(text.contains("fraction 1: every state gets through whole"), "{text}");
    assert!(text.contains("fraction 0: nothing gets through"), "{text}");
}

#[test]
fn figures_shade_the_windows_in_the_kind_colour() {
    register();
    let colour = kind_colour("attenuate");
    assert_eq!((colour.0, colour.1, colour.2), (17, 119, 51));
    let anomaly =
        "[[anomaly]]\nkind = \"attenuate\"\nstarts = [1, 2.5]\nduration = 0.5\nchannels = \"all\"\nfraction = 0.5\n";
    let scenario = load_str(&file(anomaly), "attenuated.toml").unwrap().scenario;
    let result = simulate(&scenario).unwrap();
    let summary = RunSummary::new(&scenario, &result, String::new());
    let plot = RunPlot::new(&summary, &result.trajectory).unwrap();
    let hex = "#117733";
    let states = StatesFigure {
        run: &plot,
        panels: (0..plot.subsystems.len()).collect(),
        title: "states".into(),
        subtitle: vec![schedule_text(&plot.windows)],
        units: Vec::new(),
    };
    let flag = AnomalyFlagFigure { windows: &plot.windows, horizon: plot.horizon, title: "J".into(), subtitle: vec![] };
    for svg in [render_svg(&states).unwrap(), render_svg(&flag).unwrap()] {
        assert!(svg.contains("attenuate window"), "the legend names the kind");
        let shaded = svg.matches(hex).count();
        // The legend's swatch and both windows (in every panel of the states figure).
        assert!(shaded >= 3, "{hex} appears {shaded} times");
    }
}
