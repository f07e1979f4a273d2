//! `resilient bench-sweep`: sweep throughput (runs per second) on 1 and 2 threads and the parallel efficiency, and
//! the cost of the journal that makes a sweep resumable (the 2-thread sweep again, every run journaled).
//!
//! A benchmark, not a test: it prints medians over repeated measurements, alternating the thread counts (and the
//! journal) so that a change in the machine's load affects all alike.

use std::process::ExitCode;
use std::time::Instant;

use resilient_experiments::map::linspace;
use resilient_experiments::sweep::journal::{JOURNAL, Journal, Journaled, SYNC_INTERVAL, SYNC_RECORDS, SweepIdentity};
use resilient_experiments::sweep::{Axis, AxisValues, Design, SweepPlan, Targets, run_sweep};
use resilient_experiments::{ScheduleParameter, Target};
use resilient_simulation::{IntegratorChoice, IntegratorKind, Overrides};
use resilient_text::list::count;

use crate::cli::BenchSweepArgs;
use crate::commands::parallel::pool;
use crate::failure::{Failure, input, run as run_failure};
use crate::overrides::override_failure;
use crate::scenarios;

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 { values[n / 2] } else { 0.5 * (values[n / 2 - 1] + values[n / 2]) }
}

/// The number of repeats below which a median is mostly noise.
const FEW_REPEATS: usize = 3;

/// A warning when the numbers are noise rather than a measurement: an efficiency above 100 % (more than linear
/// speed-up cannot come from the threads) or fewer than [`FEW_REPEATS`] repeats. The numbers are printed as measured.
fn noise_note(efficiency: f64, repeats: usize) -> Option<String> {
    let mut reasons = Vec::new();
    if efficiency > 100.0 {
        reasons.push(format!(
            "an efficiency of {efficiency:.0} % (above 100 %) is measurement noise, not superlinear speed-up"
        ));
    }
    if repeats < FEW_REPEATS {
        reasons.push(format!("with {} the median is unreliable", count(repeats, "repeat", "repeats")));
    }
    (!reasons.is_empty())
        .then(|| format!("note: noisy: {}; use --repeats ≥ 5 (and more --runs) for a measurement", reasons.join("; ")))
}

pub fn run(args: BenchSweepArgs) -> Result<ExitCode, Failure> {
    if !(1..=100_000).contains(&args.runs) || !(1..=1000).contains(&args.repeats) {
        return Err(input("--runs must be in 1..=100000 and --repeats in 1..=1000"));
    }
    // The benchmark runs RK4, at the default step unless --dt says otherwise.
    let dt = args.run.dt.unwrap_or(IntegratorChoice::DEFAULT_DT);
    let overrides = Overrides {
        integrator: Some(IntegratorKind::Rk4),
        dt: Some(dt),
        horizon: args.run.horizon,
        ..Overrides::default()
    };
    let scenario = overrides.apply(&scenarios::load(&args.scenario)?).map_err(override_failure)?;
    let tau = scenario.schedule().max_delay();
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
    let threads = [1usize, 2];
    let pools: Vec<rayon::ThreadPool> = threads.iter().map(|&n| pool(Some(n))).collect::<Result<_, _>>()?;
    println!(
        "sweep benchmark: {}, {} per measurement (τ from {:.4} to {:.4} s), RK4 dt = {} s, T = {} s, {}",
        plan.base().name(),
        count(plan.len(), "run", "runs"),
        first,
        last,
        dt,
        plan.base().settings().horizon,
        count(args.repeats, "repeat", "repeats")
    );
    // Warm up (page in the code, fill the caches), then measure, alternating the thread counts and the journal.
    let warm = pools[0].install(|| run_sweep(&plan, &runs[..1], &())).map_err(run_failure)?;
    let scratch = Scratch::new()?;
    let identity = SweepIdentity::new(&plan, "bench-sweep".into(), "bench-sweep".into(), &serde_json::json!({}), None);
    let mut times = vec![Vec::new(); threads.len()];
    let mut journaled_times = Vec::new();
    let mut outcomes = (0, 0);
    let mut last = Vec::new();
    for _ in 0..args.repeats {
        for (k, pool) in pools.iter().enumerate() {
            let start = Instant::now();
            let records = pool.install(|| run_sweep(&plan, &runs, &())).map_err(run_failure)?;
            times[k].push(start.elapsed().as_secs_f64());
            outcomes = (records.iter().filter(|r| r.converged).count(), records.len());
            last = records;
        }
        // As `resilient sweep` does it: the journal created, every run appended, synced at the end.
        let start = Instant::now();
        let journal = Journal::create(&scratch.0.join(JOURNAL), &identity).map_err(run_failure)?;
        let journaled = Journaled::new(&journal, &());
        pools[1].install(|| run_sweep(&plan, &runs, &journaled)).map_err(run_failure)?;
        if let Some(error) = journaled.failure() {
            return Err(run_failure(error));
        }
        journal.sync().map_err(run_failure)?;
        journaled_times.push(start.elapsed().as_secs_f64());
    }
    drop(warm);
    // The journal alone: the sweep's records appended from one thread, without the runs between them.
    let mut alone = Vec::new();
    for _ in 0..args.repeats {
        let start = Instant::now();
        let journal = Journal::create(&scratch.0.join(JOURNAL), &identity).map_err(run_failure)?;
        for record in &last {
            journal.append(record).map_err(run_failure)?;
        }
        journal.sync().map_err(run_failure)?;
        alone.push(start.elapsed().as_secs_f64());
    }
    let alone = median(&mut alone);
    println!("{:>7}  {:>15}  {:>8}  {:>8}  {:>10}", "threads", "median wall (s)", "runs/s", "speed-up", "efficiency");
    let medians: Vec<f64> = times.iter_mut().map(|t| median(t)).collect();
    let mut largest_efficiency = 0.0f64;
    for (k, &threads) in threads.iter().enumerate() {
        let speedup = medians[0] / medians[k];
        let efficiency = 100.0 * speedup / threads as f64;
        largest_efficiency = largest_efficiency.max(if threads > 1 { efficiency } else { 0.0 });
        println!(
            "{threads:>7}  {:>15.3}  {:>8.1}  {:>8.2}  {:>9.0} %",
            medians[k],
            plan.len() as f64 / medians[k],
            speedup,
            efficiency
        );
    }
    let with_journal = median(&mut journaled_times);
    println!(
        "{:>7}  {:>15.3}  {:>8.1}  (2 threads, every run journaled: {:+.3} s, {:+.1} % of the sweep)",
        "journal",
        with_journal,
        plan.len() as f64 / with_journal,
        with_journal - medians[1],
        100.0 * (with_journal - medians[1]) / medians[1]
    );
    println!(
        "the journal alone: {} written and synced (every {SYNC_RECORDS} records or {} s) in {:.2} ms, {:.1} µs a \
         record, {:.2} % of the 2-thread sweep",
        count(last.len(), "record", "records"),
        SYNC_INTERVAL.as_secs_f64(),
        1e3 * alone,
        1e6 * alone / last.len().max(1) as f64,
        100.0 * alone / medians[1]
    );
    println!(
        "{} of {} converged; the machine's other load shows in these numbers (medians of {})",
        outcomes.0,
        count(outcomes.1, "run", "runs"),
        count(args.repeats, "repeat", "repeats")
    );
    if let Some(note) = noise_note(largest_efficiency, args.repeats) {
        println!("{note}");
    }
    Ok(ExitCode::SUCCESS)
}

/// A temporary directory for the benchmark's journal, removed when dropped.
struct Scratch(std::path::PathBuf);

impl Scratch {
    fn new() -> Result<Self, Failure> {
        let dir = std::env::temp_dir().join(format!("resilient-bench-sweep-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| run_failure(format!("{}: {e}", dir.display())))?;
        Ok(Scratch(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn superlinear_or_few_repeats_are_flagged_as_noise() {
        let note = noise_note(118.0, 1).unwrap();
        assert!(note.contains("118 % (above 100 %)") && note.contains("with 1 repeat the median"), "{note}");
        assert!(noise_note(118.0, 5).unwrap().contains("use --repeats ≥ 5"));
        assert!(noise_note(92.0, 2).unwrap().contains("with 2 repeats the median is unreliable"));
        assert_eq!(noise_note(92.0, 5), None);
    }
}
