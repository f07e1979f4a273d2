//! `resilient paper`: the case study of Section V reproduced — runs, figures, tables, bounds, thresholds and a
//! claim-by-claim verdict in `DIR/report.md` and `DIR/report.html`.

use std::process::ExitCode;

use resilient_experiments::SearchSettings;
use resilient_report::layout::{REPORT_HTML, REPORT_MD};
use resilient_report::{PaperReport, Reading, ReportError, ReportSettings, prepare_report_directory, write_report};

use crate::cli::PaperArgs;
use crate::commands::parallel::pool;
use crate::failure::{Failure, input, output, run as run_failure};

fn failure(error: ReportError) -> Failure {
    match error {
        ReportError::Settings(_) | ReportError::Input(_) => input(error),
        ReportError::Output(e) => output(e),
        ReportError::Simulation(_) | ReportError::Plot(_) => run_failure(error),
    }
}

/// The command as a user types it: `resilient paper --out DIR` (not the path of the binary).
pub fn run(args: PaperArgs) -> Result<ExitCode, Failure> {
    let readings = match &args.readings {
        None => Reading::ALL.to_vec(),
        Some(list) => {
            let mut readings = vec![Reading::Defaults];
            for keyword in list {
                let reading = Reading::from_keyword(keyword.trim()).ok_or_else(|| {
                    let all: Vec<&str> = Reading::ALL.iter().map(|r| r.keyword()).collect();
                    input(format!("--readings: `{keyword}` is not a reading; give {}", all.join(", ")))
                })?;
                if !readings.contains(&reading) {
                    readings.push(reading);
                }
            }
            readings
        }
    };
    let settings = ReportSettings {
        readings,
        horizon: args.run.horizon,
        dt: args.run.dt,
        thresholds: (!args.no_thresholds).then_some(SearchSettings {
            tolerance: args.search.tol,
            points: args.search.points,
            minimum: None,
            maximum: None,
            method: super::threshold::method(&args.bracket)?,
        }),
        command: super::command_line(),
        explore: args.explore,
    };
    settings.validate().map_err(failure)?;
    prepare_report_directory(&args.out, args.force).map_err(failure)?;
    let pool = pool(args.threads.threads)?;
    let progress = |line: &str| eprintln!("{line}");
    let written = pool.install(|| {
        let report = PaperReport::build(&settings, &progress)?;
        write_report(&report, &args.out, true, &progress)
    });
    let written = written.map_err(failure)?;
    println!(
        "wrote {} and {REPORT_HTML} ({} files) in {:.1} s",
        args.out.join(REPORT_MD).display(),
        written.files.len(),
        written.total_seconds
    );
    Ok(ExitCode::SUCCESS)
}
