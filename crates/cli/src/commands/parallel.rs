//! What the experiment commands share: the thread pool, the progress bar, the run-count estimate and the
//! confirmation of large sweeps.

use std::io::{BufRead, IsTerminal, Write};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use resilient_experiments::sweep::journal::Journaled;
use resilient_experiments::sweep::{Progress, RunRecord, SweepError, SweepPlan, run_sweep};
use resilient_text::duration;

use crate::commands::resume::Resumable;
use crate::failure::{Failure, input, run as run_failure};

/// Sweeps with more runs than this need `--yes` (or a "y" on a terminal).
pub const LARGE_SWEEP: usize = 1000;
/// Sweeps estimated to take longer than this (seconds) need `--yes` too.
pub const LONG_SWEEP: f64 = 3600.0;
/// Sweeps estimated to need more memory than this (bytes) need `--yes` too.
pub const BIG_SWEEP: f64 = 4e9;

/// The memory a sweep needs at its peak, estimated: each worker holds one run's trajectory table
/// ([`resilient_simulation::Scenario::trajectory_bytes`]), and the table of results grows by one record per run
/// (kept as numbers, then as CSV text).
pub fn estimated_memory(plan: &SweepPlan, runs: usize, threads: usize) -> f64 {
    let per_run = plan.base().trajectory_bytes();
    let columns = (plan.subsystems() + plan.varied().len() + 8) as f64;
    let per_record = 96.0 + 8.0 * columns + 24.0 * columns;
    threads.min(runs).max(1) as f64 * per_run + runs as f64 * per_record
}

/// A rayon pool of `threads` workers (default: one per core).
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 || n > 1024 {
            return Err(input(format!("--threads must be between 1 and 1024, got {n}")));
        }
        builder = builder.num_threads(n);
    }
    builder.build().map_err(|e| run_failure(format!("cannot start the worker threads: {e}")))
}

/// A progress bar with ETA on a terminal's standard error, hidden otherwise.
pub fn progress_bar(total: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {elapsed} elapsed, ETA {eta}") {
        bar.set_style(style);
    }
    bar
}

/// Counts finished runs on a progress bar.
pub struct Bar(pub ProgressBar);

impl Progress for Bar {
    fn finished(&self, _record: &RunRecord) {
        self.0.inc(1);
    }
}

/// Runs `runs` of `plan` on `pool`: one run alone first to estimate the time (its result is kept), the estimate
/// printed, a large sweep confirmed (`yes`, or a "y" typed on a terminal), then the journal opened
/// ([`Resumable::open`]) and the rest run in parallel with a progress bar, every finished run journaled. Returns
/// the records in run order and the wall-clock seconds.
pub fn run_estimated(
    plan: &SweepPlan,
    runs: &[usize],
    pool: &rayon::ThreadPool,
    yes: bool,
    resumable: &Resumable,
) -> Result<(Vec<RunRecord>, f64), Failure> {
    let start = Instant::now();
    let threads = pool.current_num_threads();
    if runs.is_empty() {
        return Ok((vec![], 0.0));
    }
    let first = run_sweep(plan, &runs[..1], &()).map_err(run_failure)?;
    let one = start.elapsed().as_secs_f64();
    let estimate = one * (runs.len() - 1) as f64 / threads.min(runs.len()).max(1) as f64;
    let memory = estimated_memory(plan, runs.len(), threads);
    println!(
        "{} runs on {threads} thread{}; estimated {} (from one run of {}) and {} of memory",
        runs.len(),
        if threads == 1 { "" } else { "s" },
        duration::elapsed(one + estimate),
        duration::elapsed(one),
        duration::bytes(memory)
    );
    if (runs.len() > LARGE_SWEEP || one + estimate > LONG_SWEEP || memory > BIG_SWEEP) && !yes {
        confirm(runs.len(), one + estimate, memory)?;
    }
    let journal = resumable.open()?;
    journal.append(&first[0]).map_err(run_failure)?;
    let bar = progress_bar(runs.len());
    bar.inc(1);
    let progress = Bar(bar);
    let journaled = Journaled::new(&journal, &progress);
    let rest = pool.install(|| run_sweep(plan, &runs[1..], &journaled));
    let failure = journaled.failure();
    progress.0.finish_and_clear();
    let mut rest = match (rest, failure) {
        (Err(SweepError::Cancelled), Some(error)) => {
            return Err(run_failure(format!("{error}; the runs journaled before it are kept, resume with --resume")));
        }
        (rest, _) => rest.map_err(run_failure)?,
    };
    journal.sync().map_err(run_failure)?;
    let mut records = first;
    records.append(&mut rest);
    Ok((records, start.elapsed().as_secs_f64()))
}

fn confirm(runs: usize, seconds: f64, memory: f64) -> Result<(), Failure> {
    let refusal = || {
        input(format!(
            "this sweep has {runs} runs, estimated {} and {} of memory (sweeps of more than {LARGE_SWEEP} runs, \
             {} h or {} need confirming); pass --yes to start it",
            duration::elapsed(seconds),
            duration::bytes(memory),
            LONG_SWEEP / 3600.0,
            duration::bytes(BIG_SWEEP)
        ))
    };
    if !(std::io::stdin().is_terminal() && std::io::stderr().is_terminal()) {
        return Err(refusal());
    }
    eprint!(
        "{runs} runs, estimated {} and {} of memory. Start? [y/N] ",
        duration::elapsed(seconds),
        duration::bytes(memory)
    );
    let _ = std::io::stderr().flush();
    let mut answer = String::new();
    std::io::stdin().lock().read_line(&mut answer).map_err(|e| input(format!("reading the answer: {e}")))?;
    if matches!(answer.trim(), "y" | "Y" | "yes") { Ok(()) } else { Err(refusal()) }
}
