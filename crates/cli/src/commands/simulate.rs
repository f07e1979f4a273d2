//! `resilient simulate`: run one scenario, print its table, write its trajectory and summary.

use std::process::ExitCode;

use resilient_cases::BUILTIN_SCENARIOS;
use resilient_output::{RunDirectory, check_directory};
use resilient_simulation::{IntegratorChoice, Scenario, SimulationResult, simulate_observed};

use crate::cli::SimulateArgs;
use crate::commands::command_line;
use crate::commands::progress::RunProgress;
use crate::failure::{Failure, input, output, run as run_failure};
use crate::overrides::{scenario_failure, simulation_failure};
use crate::scenarios;
use resilient_text::listing::{Entry, Listing, omitted};
use resilient_text::number;

pub fn run(args: SimulateArgs) -> Result<ExitCode, Failure> {
    if args.list {
        for (name, description) in BUILTIN_SCENARIOS {
            println!("{name:30} {description}");
        }
        for (name, description) in [
            ("network:ring:N", "N pendulums on a ring (generated; see the README)"),
            ("network:grid:RxC", "R×C pendulums on a grid"),
            ("network:random:N:DEGREE", "N pendulums on a random graph of mean degree DEGREE"),
            ("", "append :attacked=F (default 0.1) and :seed=S (default 1) to any network name"),
        ] {
            println!("{name:30} {description}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let spec = args.scenario.as_deref().expect("clap requires a scenario without --list");
    let (scenario, source) = scenarios::load_with_source(spec)?;
    let scenario = args.overrides.apply(&scenario)?;
    let recorded = match &args.record {
        Some(record) => {
            Some(resilient_cli::values::parse_record(record, scenario.system().network().len()).map_err(input)?)
        }
        None => None,
    };
    let scenario = scenario
        .modified(|p| {
            p.settings.record_weights |= args.weights;
            if let Some(recorded) = recorded {
                p.settings.recorded_subsystems = recorded;
            }
        })
        .map_err(scenario_failure)?;
    // Refuse an output directory before the run, not after it.
    if let Some(dir) = &args.output.out {
        check_directory(dir, args.output.force).map_err(output)?;
    }
    let mut progress = RunProgress::new(scenario.settings().horizon);
    let result = simulate_observed(&scenario, &mut progress);
    progress.finish();
    let result = result.map_err(simulation_failure)?;
    print_table(&scenario, &result, args.listing.listing());
    if let Some(dir) = &args.output.out {
        let command = command_line();
        let run = RunDirectory { scenario: &scenario, result: &result, source: &source, command: &command };
        let files = run.write(dir, args.output.force).map_err(output)?;
        println!("wrote {} ({})", dir.display(), files.join(", "));
    }
    if args.fail_on_divergence && result.metrics.divergence.is_some() {
        return Err(run_failure("the run diverged (--fail-on-divergence)"));
    }
    Ok(ExitCode::SUCCESS)
}

/// The terminal table: per subsystem MSE and final Σ|z| (a large network's shortened as `listing` says, with the
/// largest of each), then the verdict.
pub fn print_table(scenario: &Scenario, result: &SimulationResult, listing: Listing) {
    let settings = &scenario.settings();
    let controller = &scenario.system().controllers()[0];
    println!("{} — {}", scenario.name(), scenario.description());
    let integrator = match settings.integrator {
        IntegratorChoice::Rk4 { dt } => format!("RK4 dt = {dt} s"),
        IntegratorChoice::Dp5 { rtol, atol } => format!("DP5 rtol = {rtol}, atol = {atol}"),
    };
    println!(
        "{integrator}, T = {} s, Ω = {}, robust law {}, {}, replay = {}",
        settings.horizon,
        controller.bounding_function().describe(),
        controller.robust_law().describe(),
        controller.basis().describe(),
        scenario.schedule().replay_mode().keyword()
    );
    println!();
    // A diverged run's headline is its divergence (docs/model.md §6); its MSE covers only the time before it.
    let (mse_header, error_header) = match &result.metrics.divergence {
        Some(divergence) => {
            println!(
                "DIVERGED at t = {:.4} s: the MSE below covers [0, {:.4}] s only",
                divergence.time, divergence.time
            );
            ("MSE until t_div", "last Σ|z_ik|")
        }
        None => ("MSE(x_i1)", "final Σ|z_ik|"),
    };
    println!("{:>9}  {:>15}  {:>14}", "subsystem", mse_header, error_header);
    let rows: Vec<(usize, (&f64, &f64))> =
        result.metrics.mse.iter().zip(&result.metrics.final_error).enumerate().collect();
    for entry in listing.entries(rows.len()) {
        match entry {
            Entry::Item(i) => {
                let (mse, error) = rows[i].1;
                println!("{:>9}  {:>15}  {:>14}", i + 1, number::significant(*mse), number::significant(*error));
            }
            Entry::Omitted(range) => println!("  {}; --all lists every one", omitted(&range, "subsystems")),
        }
    }
    if listing.shortens(rows.len()) {
        let worst_mse = rows.iter().max_by(|a, b| a.1.0.total_cmp(b.1.0)).expect("non-empty");
        let worst_error = rows.iter().max_by(|a, b| a.1.1.total_cmp(b.1.1)).expect("non-empty");
        println!(
            "{:>9}  {:>15}  {:>14}   largest MSE: subsystem {}",
            "max",
            number::significant(*worst_mse.1.0),
            "",
            worst_mse.0 + 1
        );
        println!(
            "{:>9}  {:>15}  {:>14}   largest final Σ|z|: subsystem {}",
            "max",
            "",
            number::significant(*worst_error.1.1),
            worst_error.0 + 1
        );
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
                .map_or("n/a".to_string(), |e| number::significant(e.iter().fold(0.0, |a, b| a.max(*b))))
        ),
    };
    println!("verdict: {verdict}");
    let rejected = match result.statistics.rejected_steps {
        0 => String::new(),
        n => format!(" ({n} rejected)"),
    };
    let events = match result.statistics.switching_events {
        0 => String::new(),
        n => format!(", {n} switching events"),
    };
    println!(
        "{} steps{rejected}, {} RHS evaluations{events}, {} segment{}, {:.1} ms",
        result.statistics.steps,
        result.statistics.rhs_evaluations,
        result.segments,
        if result.segments == 1 { "" } else { "s" },
        1e3 * result.wall_seconds
    );
}
