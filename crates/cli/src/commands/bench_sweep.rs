//! `resilient bench-sweep`: sweep throughput (runs per second) on 1 and 2 threads and the parallel efficiency.
//!
//! A benchmark, not a test: it prints medians over repeated measurements, alternating the thread counts so that
//! a change in the machine's load affects both alike.

use std::process::ExitCode;
use std::time::Instant;

use resilient_experiments::map::linspace;
use resilient_experiments::sweep::{Axis, AxisValues, Design, SweepPlan, Targets, run_sweep};
use resilient_experiments::{ScheduleParameter, Target};
use resilient_simulation::IntegratorChoice;

use crate::cli::BenchSweepArgs;
use crate::commands::parallel::pool;
use crate::failure::{Failure, input, run as run_failure};
use crate::scenarios;

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 { values[n / 2] } else { 0.5 * (values[n / 2 - 1] + values[n / 2]) }
}

pub fn run(args: BenchSweepArgs) -> Result<ExitCode, Failure> {
    if !(1..=100_000).contains(&args.runs) || !(1..=1000).contains(&args.repeats) {
        return Err(input("--runs must be in 1..=100000 and --repeats in 1..=1000"));
    }
    let mut scenario = scenarios::load(&args.scenario)?;
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(input(format!("--dt must be a finite number > 0, got {}", args.dt)));
    }
    scenario.settings.integrator = IntegratorChoice::Rk4 { dt: args.dt };
    if let Some(horizon) = args.horizon {
        scenario.settings.horizon = horizon;
    }
    let tau = scenario.schedule.max_delay();
    if tau <= 0.0 {
        return Err(input(format!(
            "{}: the benchmark varies the replay delay, and this scenario has none",
            args.scenario
        )));
    }
    let values = linspace(0.9 * tau, 1.1 * tau, args.runs.max(2));
    let values = values[..args.runs].to_vec();
    let (first, last) = (values[0], values[values.len() - 1]);
    let design = Design::Grid(vec![Axis { parameter: ScheduleParameter::Delay, values: AxisValues::Seconds(values) }]);
    let targets = Targets { delay: Target::All, ..Targets::default() };
    let plan = SweepPlan::new(scenario, design, targets).map_err(input)?;
    let runs: Vec<usize> = (0..plan.len()).collect();
    let counts = [1usize, 2];
    let pools: Vec<rayon::ThreadPool> = counts.iter().map(|&n| pool(Some(n))).collect::<Result<_, _>>()?;
    println!(
        "sweep benchmark: {}, {} runs per measurement (τ from {:.4} to {:.4} s), RK4 dt = {} s, T = {} s, {} repeats",
        plan.base().name,
        plan.len(),
        first,
        last,
        args.dt,
        plan.base().settings.horizon,
        args.repeats
    );
    // Warm up (page in the code, fill the caches), then measure, alternating the thread counts.
    let warm = pools[0].install(|| run_sweep(&plan, &runs[..1], &())).map_err(run_failure)?;
    let mut times = vec![Vec::new(); counts.len()];
    let mut outcomes = (0, 0);
    for _ in 0..args.repeats {
        for (k, pool) in pools.iter().enumerate() {
            let start = Instant::now();
            let records = pool.install(|| run_sweep(&plan, &runs, &())).map_err(run_failure)?;
            times[k].push(start.elapsed().as_secs_f64());
            outcomes = (records.iter().filter(|r| r.converged).count(), records.len());
        }
    }
    drop(warm);
    println!("{:>7}  {:>15}  {:>8}  {:>8}  {:>10}", "threads", "median wall (s)", "runs/s", "speed-up", "efficiency");
    let medians: Vec<f64> = times.iter_mut().map(|t| median(t)).collect();
    for (k, &threads) in counts.iter().enumerate() {
        let speedup = medians[0] / medians[k];
        println!(
            "{threads:>7}  {:>15.3}  {:>8.1}  {:>8.2}  {:>9.0} %",
            medians[k],
            plan.len() as f64 / medians[k],
            speedup,
            100.0 * speedup / threads as f64
        );
    }
    println!(
        "{} of {} runs converged; the machine's other load shows in these numbers (medians of {} repeats)",
        outcomes.0, outcomes.1, args.repeats
    );
    Ok(ExitCode::SUCCESS)
}
