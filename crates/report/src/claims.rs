//! The claims of Section V, one by one, checked against the evidence under every reading: the claims are built
//! from the paper's facts ([`crate::section_v`]) and checked by `checks`.

mod checks;

use resilient_cases::{PaperScenario, PaperTable};
use resilient_experiments::ScheduleParameter;
use resilient_text::number;
use serde::Serialize;

use crate::evidence::Evidence;
use crate::reading::Reading;
use crate::run::Outcome;
use crate::section_v::{
    all_channel, duration, first_states, resting_time, schedule_words, source, table_figures, window_words,
};
pub use checks::search_words;
use checks::{
    check, duration_contrast, order_check, outcome_evidence, resting_contrast, theorem1_check, theorem2_check,
    threshold_evidence, values_check,
};

/// Whether a claim of the paper holds in our runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// It holds.
    Reproduces,
    /// Part of it holds.
    Partly,
    /// It does not hold.
    DoesNotReproduce,
    /// It was not checked (e.g. the threshold searches were skipped).
    NotTested,
}

impl Verdict {
    /// `reproduces`, `partly`, `does not reproduce`, `not tested`.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduces => "reproduces",
            Verdict::Partly => "partly",
            Verdict::DoesNotReproduce => "does not reproduce",
            Verdict::NotTested => "not tested",
        }
    }
}

/// A claim checked under one reading.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimCheck {
    /// The reading.
    pub reading: Reading,
    /// The verdict.
    pub verdict: Verdict,
    /// The evidence: numbers and figure references.
    pub evidence: String,
}

/// A claim of the paper and its checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// A short identifier (`fig7-bounded-stable`).
    pub id: &'static str,
    /// A label of a few words for a figure's row (`Fig. 7: 0.63 s windows converge`).
    pub label: String,
    /// Where the paper makes it.
    pub source: String,
    /// The claim, in the paper's terms.
    pub statement: String,
    /// What the paper reports for it.
    pub paper: String,
    /// One check per reading, the defaults first.
    pub checks: Vec<ClaimCheck>,
}

impl Claim {
    /// The check under `reading`.
    pub fn check(&self, reading: Reading) -> Option<&ClaimCheck> {
        self.checks.iter().find(|c| c.reading == reading)
    }

    /// The check under the defaults.
    pub fn defaults(&self) -> &ClaimCheck {
        self.check(Reading::Defaults).expect("every claim is checked under the defaults")
    }

    /// Under which readings it reproduces, in words: `none of the 4 readings`, `all 4 readings`, `one, norm1`.
    pub fn across_readings(&self) -> String {
        let tested: Vec<&ClaimCheck> = self.checks.iter().filter(|c| c.verdict != Verdict::NotTested).collect();
        if tested.is_empty() {
            return "not tested".into();
        }
        let holding: Vec<&str> =
            tested.iter().filter(|c| c.verdict == Verdict::Reproduces).map(|c| c.reading.keyword()).collect();
        let partly: Vec<&str> =
            tested.iter().filter(|c| c.verdict == Verdict::Partly).map(|c| c.reading.keyword()).collect();
        let n = tested.len();
        let quoted = |list: &[&str]| list.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
        let failing: Vec<&str> =
            tested.iter().filter(|c| c.verdict == Verdict::DoesNotReproduce).map(|c| c.reading.keyword()).collect();
        let mut text = match holding.len() {
            0 if n == 1 => "not under the one reading run".to_string(),
            0 => format!("under none of the {n} readings"),
            k if k == n && n == 1 => "under the one reading run".to_string(),
            k if k == n => format!("under all {n} readings"),
            _ if failing.is_empty() => format!("under {}", quoted(&holding)),
            _ => format!("under {}; not under {}", quoted(&holding), quoted(&failing)),
        };
        if !partly.is_empty() {
            text.push_str(&format!("; partly under {}", quoted(&partly)));
        }
        text
    }
}

/// `Fig. 7 (ours)` for the defaults, `Fig. 7 (ours, `one`)` for another reading, `Fig. B` for the baseline.
pub fn figure_reference(paper: PaperScenario, reading: Reading) -> String {
    let which = match paper.figures() {
        Some(figures) => format!("Fig. {}", figures.states.number),
        None => "Fig. B".to_string(),
    };
    if reading == Reading::Defaults { format!("{which} (ours)") } else { format!("{which} (ours, `{reading}`)") }
}

/// `Fig. 7: ` for a scenario with a states figure in the paper, nothing otherwise.
fn figure_prefix(paper: PaperScenario) -> String {
    paper.figures().map_or(String::new(), |f| format!("Fig. {}: ", f.states.number))
}

/// True when ours is within 10% of the paper's number.
pub fn agrees(ours: f64, paper: f64) -> bool {
    (ours - paper).abs() <= 0.1 * paper.abs()
}

/// The paper's MSE values of a scenario in its style: `1.61, 4.36, 207, 0.93`.
fn paper_mse(paper: PaperScenario) -> String {
    number::paper_list(&paper.paper_mse().expect("a scenario of the paper's tables"))
}

/// `Table I MSE 1.61, 4.36, 207, 0.93`.
fn table_mse(paper: PaperScenario) -> String {
    let table = paper.table().expect("a scenario of the paper's tables");
    format!("Table {} MSE {}", table.numeral(), paper_mse(paper))
}

/// `Section V.A, Table I`.
fn table_source(table: PaperTable) -> String {
    format!("{}, Table {}", table.section(), table.numeral())
}

/// Checks every claim of Section V under every reading of the evidence.
pub fn claims(evidence: &Evidence) -> Vec<Claim> {
    use PaperScenario::*;
    let readings = &evidence.settings.readings;
    let per_reading = |f: &dyn Fn(Reading) -> ClaimCheck| readings.iter().map(|&r| f(r)).collect::<Vec<_>>();
    let outcome_claim = |paper: PaperScenario, holds: &dyn Fn(&Outcome) -> bool, extra: &dyn Fn(Reading) -> String| {
        per_reading(&|r| match evidence.run(paper, r) {
            Some(run) => {
                let mut text = format!("{} ({})", outcome_evidence(run), figure_reference(paper, r));
                let more = extra(r);
                if !more.is_empty() {
                    text.push_str("; ");
                    text.push_str(&more);
                }
                check(r, holds(&run.outcome()), text)
            }
            None => ClaimCheck { reading: r, verdict: Verdict::NotTested, evidence: "not run".into() },
        })
    };
    let none = |_: Reading| String::new();
    let duration_threshold = |r: Reading| threshold_evidence(evidence, BoundedDuration, ScheduleParameter::Duration, r);
    let resting_threshold = |r: Reading| threshold_evidence(evidence, SufficientResting, ScheduleParameter::Resting, r);
    let s = |seconds: f64| number::short(seconds);
    let (stable_duration, unstable_duration) = (s(duration(BoundedDuration)), s(duration(LongDuration)));
    let (insufficient_rest, sufficient_rest) =
        (s(resting_time(InsufficientResting)), s(resting_time(SufficientResting)));
    let insufficient_windows: Vec<String> = InsufficientResting.windows().iter().map(window_words).collect();
    let sufficient_second = SufficientResting.windows().get(1).map_or(0.0, |w| w.start);
    let states = first_states(" … ");
    let mut list = vec![
        Claim {
            id: "baseline-converges",
            label: "Baseline converges".into(),
            source: "Section V (the premise of the case study)".into(),
            statement: "Without anomalies the distributed adaptive controller drives every state to zero.".into(),
            paper: "implied (no figure, no table)".into(),
            checks: outcome_claim(Baseline, &|o| *o == Outcome::Converged, &none),
        },
        Claim {
            id: "fig5-long-unstable",
            label: format!("{}{unstable_duration} s windows not stable", figure_prefix(LongDuration)),
            source: source(LongDuration, false),
            statement: format!("With {} the states cannot be kept stable.", schedule_words(LongDuration)),
            paper: format!("not stable; {}", table_mse(LongDuration)),
            checks: outcome_claim(LongDuration, &|o| *o != Outcome::Converged, &none),
        },
        Claim {
            id: "fig7-bounded-stable",
            label: format!("{}{stable_duration} s windows converge", figure_prefix(BoundedDuration)),
            source: source(BoundedDuration, false),
            statement: format!("With {} the states converge asymptotically to zero.", schedule_words(BoundedDuration)),
            paper: format!("converges; {}", table_mse(BoundedDuration)),
            checks: outcome_claim(BoundedDuration, &|o| *o == Outcome::Converged, &duration_threshold),
        },
        Claim {
            id: "table1-order",
            label: format!("Table {}: bounded < long MSE", PaperTable::Duration.numeral()),
            source: table_source(PaperTable::Duration),
            statement: "The MSE with bounded anomaly duration is smaller than with long anomaly duration.".into(),
            paper: "every x_i1: bounded < long".into(),
            checks: per_reading(&|r| order_check(evidence, r, BoundedDuration, LongDuration)),
        },
        Claim {
            id: "table1-values",
            label: format!("Table {}: MSE within 10%", PaperTable::Duration.numeral()),
            source: table_source(PaperTable::Duration),
            statement: format!(
                "The MSE of {states} under long and bounded duration (our numbers within 10% of the paper's)."
            ),
            paper: format!("long {}; bounded {}", paper_mse(LongDuration), paper_mse(BoundedDuration)),
            checks: per_reading(&|r| values_check(evidence, r, PaperTable::Duration.scenarios())),
        },
        Claim {
            id: "duration-contrast",
            label: format!("{stable_duration}/{unstable_duration} s contrast"),
            source: format!("{}, {}", PaperTable::Duration.section(), table_figures(PaperTable::Duration)),
            statement: format!(
                "The admissible anomaly duration of these schedules lies between {stable_duration} s and \
                 {unstable_duration} s: the {stable_duration} s schedule is stable, the {unstable_duration} s one is \
                 not."
            ),
            paper: format!("stable at {stable_duration} s, unstable at {unstable_duration} s"),
            checks: per_reading(&|r| duration_contrast(evidence, r)),
        },
        Claim {
            id: "fig9-insufficient-unbounded",
            label: format!("{}{insufficient_rest} s rest leaves the set", figure_prefix(InsufficientResting)),
            source: source(InsufficientResting, true),
            statement: format!(
                "With a resting time of {insufficient_rest} s between the {}windows {} the states are not kept \
                 within the safety set.",
                if all_channel(InsufficientResting) { "all-channel " } else { "" },
                insufficient_windows.join(" and ")
            ),
            paper: format!("unbounded; {}", table_mse(InsufficientResting)),
            checks: outcome_claim(InsufficientResting, &|o| !o.is_bounded(), &resting_threshold),
        },
        Claim {
            id: "fig11-sufficient-bounded",
            label: format!("{}{sufficient_rest} s rest stays bounded", figure_prefix(SufficientResting)),
            source: source(SufficientResting, false),
            statement: format!(
                "With a resting time of {sufficient_rest} s (second window at {} s) all signals remain bounded.",
                s(sufficient_second)
            ),
            paper: format!("bounded; {}", table_mse(SufficientResting)),
            checks: outcome_claim(SufficientResting, &|o| o.is_bounded(), &none),
        },
        Claim {
            id: "table2-order",
            label: format!("Table {}: sufficient < insufficient MSE", PaperTable::Resting.numeral()),
            source: table_source(PaperTable::Resting),
            statement: "The MSE with sufficient resting time is smaller than with insufficient resting time.".into(),
            paper: "every x_i1: sufficient < insufficient".into(),
            checks: per_reading(&|r| order_check(evidence, r, SufficientResting, InsufficientResting)),
        },
        Claim {
            id: "table2-values",
            label: format!("Table {}: MSE within 10%", PaperTable::Resting.numeral()),
            source: table_source(PaperTable::Resting),
            statement: format!(
                "The MSE of {states} under insufficient and sufficient resting time (our numbers within 10% of the \
                 paper's)."
            ),
            paper: format!(
                "insufficient {}; sufficient {}",
                paper_mse(InsufficientResting),
                paper_mse(SufficientResting)
            ),
            checks: per_reading(&|r| values_check(evidence, r, PaperTable::Resting.scenarios())),
        },
        Claim {
            id: "resting-contrast",
            label: format!("{insufficient_rest}/{sufficient_rest} s contrast"),
            source: format!("{}, {}", PaperTable::Resting.section(), table_figures(PaperTable::Resting)),
            statement: format!(
                "The required resting time lies between {insufficient_rest} s and {sufficient_rest} s: \
                 {insufficient_rest} s is insufficient, {sufficient_rest} s sufficient."
            ),
            paper: format!("insufficient at {insufficient_rest} s, sufficient at {sufficient_rest} s"),
            checks: per_reading(&|r| resting_contrast(evidence, r)),
        },
        Claim {
            id: "theorem1-covers-simulation",
            label: format!("Theorem 1 admits {stable_duration} s"),
            source: "Sections I and V (\"simulation results … demonstrate the effectiveness of the theoretical \
                     analysis\"), Theorem 1"
                .into(),
            statement: format!(
                "The stable duration scenario illustrates Theorem 1: its windows ({stable_duration} s) are \
                 admissible durations, t_d,h ≤ t_d* (eq. 20)."
            ),
            paper: "no value of t_d* is given".into(),
            checks: per_reading(&|r| theorem1_check(evidence, r)),
        },
        Claim {
            id: "theorem2-covers-simulation",
            label: format!("Theorem 2 admits {sufficient_rest} s rest"),
            source: "Sections I and V, Theorem 2".into(),
            statement: format!(
                "The sufficient resting time ({sufficient_rest} s) illustrates Theorem 2: it meets t_r,h ≥ t_r* \
                 (eq. 91)."
            ),
            paper: "no value of t_r* is given".into(),
            checks: per_reading(&|r| theorem2_check(evidence, r)),
        },
    ];
    list.retain(|c| !c.checks.is_empty());
    list
}
