//! `resilient readings`: every reading of Section V's open choices on the five paper scenarios, judged claim by
//! claim (readings.csv, readings.json, readings.svg/png).

use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use resilient_experiments::readings::{self, Claim, ExploreOptions, Reading};
use resilient_output::{check_directory, write_atomic};

use crate::cli::ReadingsArgs;
use crate::commands::parallel::{pool, progress_bar};
use crate::commands::{begin_outputs, write_manifest};
use crate::failure::{Failure, input, output, run as run_failure};

/// The files a search writes.
pub const OUTPUTS: [&str; 4] = ["readings.csv", "readings.json", "readings.svg", "readings.png"];

pub fn run(args: ReadingsArgs) -> Result<ExitCode, Failure> {
    if let Some(h) = args.horizon
        && !(h.is_finite() && h > 0.0)
    {
        return Err(input(format!("--horizon must be a finite number > 0, got {h}")));
    }
    let pool = pool(args.threads.threads)?;
    check_directory(&args.output.out, args.output.force).map_err(output)?;
    let all = Reading::all();
    let paper_horizon = resilient_cases::paper::PaperScenario::Baseline.scenario().settings().horizon;
    let horizon = args.horizon.unwrap_or(paper_horizon);
    println!(
        "{} readings × 5 paper scenarios ({} runs: the baseline's is shared by the two replay modes), T = {} s, on {} \
         threads",
        all.len(),
        4 * all.len() + all.len() / 2,
        resilient_text::number::exact(horizon),
        pool.current_num_threads()
    );
    let shortened = (horizon != paper_horizon).then(|| {
        format!(
            "this is not the paper's case study: T = {} s, not {} s, so a window outside [0, T] never acts and the \
             claims below judge these runs; run without --horizon for the real answer",
            resilient_text::number::exact(horizon),
            resilient_text::number::exact(paper_horizon)
        )
    });
    if let Some(note) = &shortened {
        println!("{note}");
    }
    let start = Instant::now();
    let bar = progress_bar(4 * all.len() + all.len() / 2);
    let options = ExploreOptions { horizon: args.horizon };
    let never = AtomicBool::new(false);
    let search = pool
        .install(|| {
            readings::search(
                &all,
                &options,
                &|_, total| {
                    bar.set_length(total as u64);
                    bar.inc(1)
                },
                &never,
            )
        })
        .map_err(|e| run_failure(e.to_string()))?;
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let results = search.results;
    let figure = readings::output::figure(&results, horizon);
    begin_outputs(&args.output.out, args.output.force)?;
    let dir = &args.output.out;
    write_atomic(&dir.join("readings.csv"), readings::output::to_csv(&results).as_bytes()).map_err(run_failure)?;
    let json = serde_json::to_string_pretty(&readings::output::to_json(&results, horizon)).map_err(run_failure)? + "\n";
    write_atomic(&dir.join("readings.json"), json.as_bytes()).map_err(run_failure)?;
    resilient_plot::write_figure(&figure, &dir.join("readings.svg"), &dir.join("readings.png")).map_err(run_failure)?;
    let settings = serde_json::json!({
        "horizon": horizon,
        "threads": pool.current_num_threads(),
        "readings": all.len(),
        "projection_margin": readings::PROJECTION_MARGIN,
    });
    write_manifest(dir, vec![], settings, vec![], &OUTPUTS)?;
    println!(
        "done in {}: {} runs simulated, {} taken from their twin with projection (the projection never acted there)",
        resilient_text::duration::elapsed(seconds),
        search.simulated,
        search.reused
    );
    match &shortened {
        Some(_) => println!("readings that hold each claim of Section V, judged on these shortened runs:"),
        None => println!("readings that hold each claim of Section V:"),
    }
    for claim in Claim::ALL {
        let count = results.iter().filter(|r| r.claims.holds(claim)).count();
        println!("  ({}) {:<52} {count:>3} of {}", claim.letter(), claim.text(), results.len());
    }
    let ranked = readings::output::ranked(&results);
    if let Some(best) = ranked.first() {
        let count = best.claims.count();
        let equal = ranked.iter().filter(|r| r.claims.count() == count).count();
        println!("best: {count} of 9 claims, held by {equal} readings, e.g. {}", best.reading.label());
    }
    println!("wrote {} ({})", dir.display(), OUTPUTS.join(", "));
    Ok(ExitCode::SUCCESS)
}
