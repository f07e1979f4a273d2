//! `resilient simulate`: run one scenario, print its table, write its trajectory and summary.

use std::process::ExitCode;

use resilient_cases::BUILTIN_SCENARIOS;
use resilient_output::{RunSummary, prepare_directory, trajectory_csv, write_atomic};
use resilient_simulation::{IntegratorChoice, Scenario, SimulationResult, simulate};

use crate::cli::SimulateArgs;
use crate::commands::{command_line, short};
use crate::failure::{Failure, input, run as run_failure};
use crate::scenarios;

pub fn run(args: SimulateArgs) -> Result<ExitCode, Failure> {
    if args.list {
        for (name, description) in BUILTIN_SCENARIOS {
            println!("{name:30} {description}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let spec = args.scenario.as_deref().expect("clap requires a scenario without --list");
    let mut scenario = scenarios::load(spec)?;
    args.overrides.apply(&mut scenario)?;
    scenario.settings.record_weights |= args.weights;
    let result = simulate(&scenario).map_err(input)?;
    print_table(&scenario, &result);
    if let Some(dir) = &args.out {
        prepare_directory(dir, args.force).map_err(crate::failure::output)?;
        let summary = RunSummary::new(&scenario, &result, command_line());
        let trajectory = dir.join("trajectory.csv");
        let summary_path = dir.join("summary.json");
        write_atomic(&trajectory, &trajectory_csv(&result.trajectory)).map_err(run_failure)?;
        write_atomic(&summary_path, summary.to_json().as_bytes()).map_err(run_failure)?;
        println!("wrote {} and {}", trajectory.display(), summary_path.display());
    }
    if args.fail_on_divergence && result.metrics.divergence.is_some() {
        return Err(run_failure("the run diverged (--fail-on-divergence)"));
    }
    Ok(ExitCode::SUCCESS)
}

/// The terminal table: per subsystem MSE and final Σ|z|, then the verdict.
pub fn print_table(scenario: &Scenario, result: &SimulationResult) {
    let settings = &scenario.settings;
    let controller = &scenario.system.controllers()[0];
    println!("{} — {}", scenario.name, scenario.description);
    let integrator = match settings.integrator {
        IntegratorChoice::Rk4 { dt } => format!("RK4 dt = {dt} s"),
        IntegratorChoice::Dp5 { rtol, atol } => format!("DP5 rtol = {rtol}, atol = {atol}"),
    };
    println!(
        "{integrator}, T = {} s, Ω = {}, {}, replay = {}",
        settings.horizon,
        controller.bounding_function().describe(),
        controller.basis().describe(),
        scenario.schedule.replay_mode().keyword()
    );
    println!();
    println!("{:>9}  {:>12}  {:>14}", "subsystem", "MSE(x_i1)", "final Σ|z_ik|");
    for (i, (mse, error)) in result.metrics.mse.iter().zip(&result.metrics.final_error).enumerate() {
        println!("{:>9}  {:>12}  {:>14}", i + 1, short(*mse), short(*error));
    }
    println!();
    let verdict = match &result.metrics.divergence {
        Some(divergence) => format!("DIVERGED — {divergence}"),
        None if result.metrics.converged => format!(
            "converged (max Σ|z_ik| over the last {} s below {})",
            settings.convergence_window, settings.convergence_tolerance
        ),
        None => format!(
            "bounded but not converged (max Σ|z_ik| over the last {} s: {})",
            settings.convergence_window,
            result
                .metrics
                .tail_error
                .as_ref()
                .map_or("n/a".to_string(), |e| short(e.iter().fold(0.0, |a, b| a.max(*b))))
        ),
    };
    println!("verdict: {verdict}");
    println!(
        "{} steps, {} RHS evaluations, {} segments, {:.1} ms",
        result.statistics.steps,
        result.statistics.rhs_evaluations,
        result.segments,
        1e3 * result.wall_seconds
    );
}
