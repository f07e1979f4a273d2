//! The facts of the case study (Section V) in the report's words, each derived from [`resilient_cases::paper`]:
//! the schedules (`six replay windows of t_d = 0.63 s on channels 1–3`), their durations and resting times, the
//! setting (`x_i(0) = (3, 2), γ = (2, 1.5, 1.5, 2), τ = 0.18 s`), where the paper reports a scenario
//! (`Section V.A, Fig. 7`). No number of Section V is typed in the report.

use resilient_anomaly::AnomalyWindow;
use resilient_cases::paper::{DELAY, GAINS, INITIAL_STATE, SUBSYSTEMS};
use resilient_cases::{PaperScenario, PaperTable};
use resilient_text::{list, number};

/// The duration of a scenario's windows (the first window's, which all share in the duration scenarios), in
/// seconds; 0 for the baseline.
pub fn duration(paper: PaperScenario) -> f64 {
    paper.window_durations().first().copied().unwrap_or(0.0)
}

/// The resting time after a scenario's first window in seconds; 0 when it has fewer than two windows.
pub fn resting_time(paper: PaperScenario) -> f64 {
    paper.resting_times().first().copied().unwrap_or(0.0)
}

/// `x_11 … x_41` (with `separator` ` … `), the first states of the paper's subsystems.
pub fn first_states(separator: &str) -> String {
    format!("x_11{separator}x_{SUBSYSTEMS}1")
}

/// A schedule in words: `six replay windows of t_d = 0.64 s on channels 1–3`.
pub fn schedule_words(paper: PaperScenario) -> String {
    let windows = paper.windows();
    let kind = windows.first().map_or("anomaly", |w| w.kind.name());
    format!(
        "{} {kind} windows of t_d = {} s on channels {}",
        list::cardinal(windows.len()),
        number::short(duration(paper)),
        list::list(&paper.attacked_channels())
    )
}

/// A window as the paper gives it, start and duration: `(9.0 s, 1.85 s)`.
pub fn window_words(window: &AnomalyWindow) -> String {
    format!("({} s, {} s)", number::decimal(window.start), number::decimal(window.duration))
}

/// Whether every channel of the paper's network is attacked: `all-channel` then, or nothing.
pub fn all_channel(paper: PaperScenario) -> bool {
    paper.attacked_channels().len() == SUBSYSTEMS
}

/// `(3, 2)`, `(2, 1.5, 1.5, 2)`: numbers as the paper lists a vector.
fn vector(values: &[f64]) -> String {
    format!("({})", values.iter().map(|v| number::short(*v)).collect::<Vec<_>>().join(", "))
}

/// The setting of every run: `the four coupled pendulums of Section V (docs/model.md §8), x_i(0) = (3, 2),
/// γ = (2, 1.5, 1.5, 2), τ = 0.18 s`.
pub fn setting() -> String {
    format!(
        "the {} coupled pendulums of Section V (docs/model.md §8), x_i(0) = {}, γ = {}, τ = {} s",
        list::cardinal(SUBSYSTEMS),
        vector(&INITIAL_STATE),
        vector(&GAINS),
        number::short(DELAY)
    )
}

/// Where the paper reports a scenario's run: `Section V.A, Fig. 7`, with `, Table II` when `table` is set.
pub fn source(paper: PaperScenario, table: bool) -> String {
    let section = paper.table().map_or("Section V", PaperTable::section);
    let mut text = match paper.figures() {
        Some(figures) => format!("{section}, Fig. {}", figures.states.number),
        None => section.to_string(),
    };
    if table && let Some(t) = paper.table() {
        text.push_str(&format!(", Table {}", t.numeral()));
    }
    text
}

/// The figures of a table's two scenarios: `Figs. 5 and 7`.
pub fn table_figures(table: PaperTable) -> String {
    let numbers: Vec<String> =
        table.scenarios().iter().filter_map(|p| p.figures()).map(|f| f.states.number.to_string()).collect();
    format!("Figs. {}", numbers.join(" and "))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The words are those of Section V, which states each fact in the text.
    #[test]
    fn the_facts_read_as_section_v_gives_them() {
        assert_eq!(schedule_words(PaperScenario::LongDuration), "six replay windows of t_d = 0.64 s on channels 1–3");
        let windows = PaperScenario::InsufficientResting.windows();
        assert_eq!(window_words(&windows[0]), "(2.3 s, 1.2 s)");
        assert_eq!(window_words(&windows[1]), "(9.0 s, 1.85 s)");
        assert_eq!(number::short(resting_time(PaperScenario::SufficientResting)), "5.8");
        assert_eq!(duration(PaperScenario::BoundedDuration), 0.63);
        assert_eq!(
            setting(),
            "the four coupled pendulums of Section V (docs/model.md §8), x_i(0) = (3, 2), γ = (2, 1.5, 1.5, 2), \
             τ = 0.18 s"
        );
        assert_eq!(source(PaperScenario::InsufficientResting, true), "Section V.B, Fig. 9, Table II");
        assert_eq!(source(PaperScenario::BoundedDuration, false), "Section V.A, Fig. 7");
        assert_eq!(table_figures(PaperTable::Duration), "Figs. 5 and 7");
        assert_eq!(first_states(" … "), "x_11 … x_41");
        assert!(all_channel(PaperScenario::SufficientResting) && !all_channel(PaperScenario::BoundedDuration));
    }
}
