//! `resilient plot`: the paper's figures (anomaly flag J(t), state trajectories) of any `resilient simulate --out`
//! directory.

use std::process::ExitCode;

use resilient_report::{ReportError, plot_run_directory};

use crate::cli::PlotArgs;
use crate::failure::{Failure, input, output, run as run_failure};

pub fn run(args: PlotArgs) -> Result<ExitCode, Failure> {
    let written =
        plot_run_directory(&args.run, args.output.out.as_deref(), args.output.force).map_err(|e| match e {
            ReportError::Output(e) => output(e),
            ReportError::Plot(_) | ReportError::Simulation(_) => run_failure(e),
            ReportError::Settings(_) | ReportError::Input(_) => input(e),
        })?;
    for file in &written {
        println!("wrote {}", file.display());
    }
    Ok(ExitCode::SUCCESS)
}
