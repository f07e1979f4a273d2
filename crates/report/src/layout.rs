//! Where the report's files go, and which figures it draws: the paper's Figs. 4–11 from our runs under the
//! defaults (`figures/fig07-bounded-duration-states`), the state figures of the other readings in
//! `figures/<reading>/`, the tables in `tables/`, each analysis in `bounds/`, each search in `thresholds/`.

use resilient_cases::{PaperScenario, PaperTable};

use crate::figures::{AnomalyFlagFigure, RunPlot, StatesFigure, pendulum_units, schedule_text};
use crate::paper::PaperReport;
use crate::prose::{integrator_text, outcome_sentence, reading_suffix, scenario_words};
use crate::reading::Reading;
use crate::run_figures::RunFigure;
use crate::settings::ReportSettings;
use crate::thresholds::ThresholdSpec;

/// The figures' folder.
pub const FIGURES: &str = "figures";
/// The tables' folder.
pub const TABLES: &str = "tables";
/// The folder of the bounds analyses.
pub const BOUNDS: &str = "bounds";
/// The folder of the threshold searches.
pub const THRESHOLDS: &str = "thresholds";
/// The folder of the reading-space search (`--explore`): readings.csv, readings.json, readings.svg/png.
pub const READINGS: &str = "readings";
/// The stem of the readings × claims figure.
pub const READINGS_STEM: &str = "readings/readings";
/// The stem of the claims × readings figure that opens the verdict at a glance.
pub const VERDICTS_STEM: &str = "figures/verdicts";
/// Every table in Markdown.
pub const TABLES_MD: &str = "tables/tables.md";
/// The bounds as CSV, one row per reading, scenario and window.
pub const BOUNDS_CSV: &str = "tables/bounds.csv";
/// The threshold searches as CSV.
pub const THRESHOLDS_CSV: &str = "tables/thresholds.csv";
/// The report in Markdown.
pub const REPORT_MD: &str = "report.md";
/// The report as one self-contained HTML page.
pub const REPORT_HTML: &str = "report.html";
/// Everything in one JSON file.
pub const REPORT_JSON: &str = "report.json";

/// The CSV of one of the paper's tables: `tables/table1.csv` for Table I.
pub fn table_csv(table: PaperTable) -> String {
    let number = PaperTable::ALL.iter().position(|t| *t == table).expect("listed") + 1;
    format!("{TABLES}/table{number}.csv")
}

/// The analysis of a scenario under a reading: `bounds/default-bounded-duration.json`.
pub fn bounds_json(reading: Reading, paper: PaperScenario) -> String {
    format!("{BOUNDS}/{}-{}.json", reading.keyword(), paper.short_name())
}

/// A search under a reading: `thresholds/default-bounded-duration-duration.json`.
pub fn threshold_json(reading: Reading, spec: &ThresholdSpec) -> String {
    format!("{THRESHOLDS}/{}-{}.json", reading.keyword(), spec.stem())
}

/// The finer scan around a search's threshold: `thresholds/default-bounded-duration-duration-probe.json`.
pub fn probe_json(reading: Reading, spec: &ThresholdSpec) -> String {
    format!("{THRESHOLDS}/{}-{}-probe.json", reading.keyword(), spec.stem())
}

/// The folders of the report's own files (the runs' directories are made as each run is written).
pub fn folders(settings: &ReportSettings) -> Vec<String> {
    let mut folders = vec![FIGURES.to_string(), TABLES.into(), BOUNDS.into()];
    if settings.thresholds.is_some() {
        folders.push(THRESHOLDS.into());
    }
    if settings.explore {
        folders.push(READINGS.into());
    }
    for r in settings.readings.iter().skip(1) {
        folders.push(format!("{FIGURES}/{}", r.keyword()));
    }
    folders
}

/// The relative stem of a scenario's state figure under a reading (`figures/fig07-bounded-duration-states`).
pub fn states_stem(paper: PaperScenario, reading: Reading) -> String {
    let name = match paper.figures() {
        Some(figures) => format!("fig{:02}-{}-states", figures.states.number, paper.short_name()),
        None => "baseline-states".to_string(),
    };
    match reading {
        Reading::Defaults => format!("{FIGURES}/{name}"),
        other => format!("{FIGURES}/{}/{name}", other.keyword()),
    }
}

/// The relative stem of a scenario's anomaly-flag figure (`figures/fig06-bounded-duration-anomaly-flag`).
pub fn flag_stem(paper: PaperScenario) -> Option<String> {
    let figures = paper.figures()?;
    Some(format!("{FIGURES}/fig{:02}-{}-anomaly-flag", figures.anomaly_flag.number, paper.short_name()))
}

/// A figure to draw: where, what, and its caption.
pub struct FigureJob<'a> {
    /// The relative stem of its files (`.svg`, `.png`).
    pub stem: String,
    /// The figure.
    pub figure: RunFigure<'a>,
    /// Its caption in the report.
    pub caption: String,
}

impl FigureJob<'_> {
    /// The figure's title, as its alt text.
    pub fn alt(&self) -> String {
        match &self.figure {
            RunFigure::Flag(f) => f.title.clone(),
            RunFigure::States(f) => f.title.clone(),
        }
    }
}

/// The report's figures, from the runs' plots (`plots[k]` of `report.evidence.runs[k]`): under the defaults the
/// anomaly flag and the states of each scenario, under every other reading the states.
pub fn figure_jobs<'a>(report: &PaperReport, plots: &'a [RunPlot]) -> Vec<FigureJob<'a>> {
    let mut jobs = Vec::new();
    for (run, plot) in report.evidence.runs.iter().zip(plots) {
        let figures = run.paper.figures();
        let words = scenario_words(run.paper);
        if run.reading == Reading::Defaults
            && let (Some(figures), Some(stem)) = (figures, flag_stem(run.paper))
        {
            let flag = figures.anomaly_flag;
            jobs.push(FigureJob {
                stem,
                figure: RunFigure::Flag(AnomalyFlagFigure {
                    windows: &plot.windows,
                    horizon: plot.horizon,
                    title: format!("Fig. {} (ours): anomaly flag J(t), {words}", flag.number),
                    subtitle: vec![schedule_text(&plot.windows)],
                }),
                caption: format!(
                    "**Fig. {} (ours).** The paper's caption: \"{}\". The anomaly flag J(t) of the {words} schedule: \
                     {}.",
                    flag.number,
                    flag.caption,
                    schedule_text(&plot.windows)
                ),
            });
        }
        let title = match figures {
            Some(f) => format!("Fig. {} (ours): states, {words}", f.states.number),
            None => "Baseline (ours): states, no anomaly".to_string(),
        };
        let outcome = run.outcome();
        let paper_line = match run.paper.paper_outcome() {
            None => format!("ours: {}", outcome.short_text()),
            Some(says) => format!("ours: {} · the paper: {says}", outcome.short_text()),
        };
        let caption_lead = match figures {
            Some(f) => format!(
                "**Fig. {} (ours{}).** The paper's caption: \"{}\".",
                f.states.number,
                reading_suffix(run.reading),
                f.states.caption
            ),
            None => format!("**Fig. B (ours{}).** The baseline: no anomaly.", reading_suffix(run.reading)),
        };
        let mut subtitle = Vec::new();
        if !plot.windows.is_empty() {
            subtitle.push(schedule_text(&plot.windows));
        }
        subtitle.push(format!(
            "reading “{}”: {} · {}",
            run.reading.keyword(),
            run.reading.figure_text(!plot.windows.is_empty()),
            integrator_text(&run.summary)
        ));
        subtitle.push(paper_line);
        jobs.push(FigureJob {
            stem: states_stem(run.paper, run.reading),
            figure: RunFigure::States(StatesFigure {
                run: plot,
                panels: (0..plot.subsystems.len()).collect(),
                title,
                subtitle,
                units: pendulum_units(),
            }),
            caption: format!(
                "{caption_lead} Our run under the reading `{}` ({}): {}. One panel per subsystem, x_i1 (angle, rad) \
                 solid, x_i2 (velocity, rad/s) dashed; shaded: anomaly windows.",
                run.reading.keyword(),
                run.reading.label(),
                outcome_sentence(run)
            ),
        });
    }
    jobs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_follow_the_paper() {
        assert_eq!(
            states_stem(PaperScenario::BoundedDuration, Reading::Defaults),
            "figures/fig07-bounded-duration-states"
        );
        assert_eq!(states_stem(PaperScenario::Baseline, Reading::OmegaOne), "figures/one/baseline-states");
        assert_eq!(
            flag_stem(PaperScenario::SufficientResting).unwrap(),
            "figures/fig10-sufficient-resting-anomaly-flag"
        );
        assert_eq!(flag_stem(PaperScenario::Baseline), None);
        assert_eq!(table_csv(PaperTable::Duration), "tables/table1.csv");
        assert_eq!(table_csv(PaperTable::Resting), "tables/table2.csv");
        assert_eq!(bounds_json(Reading::OmegaNorm1, PaperScenario::LongDuration), "bounds/norm1-long-duration.json");
    }
}
