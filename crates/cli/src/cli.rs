//! The command line.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use resilient_anomaly::registry;

use crate::overrides::RunFlags;

/// Resilient distributed control for uncertain nonlinear interconnected systems under network anomaly.
///
/// Exit codes: 0 success, 1 the run failed (e.g. diverged with --fail-on-divergence, an output could not be
/// written), 2 bad input, 128 + N interrupted by signal N (130 Ctrl-C, 143 SIGTERM).
#[derive(Debug, Parser)]
#[command(name = "resilient", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario (a built-in `paper:…` name or a scenario file) and write its trajectory and summary.
    Simulate(SimulateArgs),
    /// Benchmarks that print tables: `scale` (networks of growing size), `precision` (work–precision), `bounds`
    /// (t_d* of each variant against the network size).
    Bench(crate::commands::bench::BenchArgs),
    /// The resilience bounds of Theorems 1–2 for a scenario, with every constant and the checks of their assumptions.
    Bounds(BoundsArgs),
    /// Find the empirical resilience threshold (largest duration, smallest resting time or largest delay for
    /// which the run still converges) by bracketing and bisection, beside the theorem's bound.
    Threshold(ThresholdArgs),
    /// Run a sweep file (a grid or seeded random sampling over schedule parameters) in parallel.
    Sweep(SweepArgs),
    /// Join the shard directories of one sweep into the full table.
    Merge(MergeArgs),
    /// Draw a resilience map over two schedule parameters (table, SVG and PNG heat map).
    Map(MapArgs),
    /// Measure sweep throughput on the paper's system: runs per second on 1 and 2 threads, parallel efficiency.
    BenchSweep(BenchSweepArgs),
    /// Validate a scenario file (or a built-in scenario) and print what it defines.
    Check(CheckArgs),
    /// Reproduce the paper's case study (Section V): every scenario under every reading, its figures, Tables I–II
    /// beside ours, the bounds, the empirical thresholds and a claim-by-claim verdict in DIR/report.md and .html.
    Paper(PaperArgs),
    /// Draw the paper's figures (anomaly flag J(t), state trajectories) of a `resilient simulate --out` directory.
    Plot(PlotArgs),
    /// Search the readings of Section V: every combination of Ω, replay mode, robust law, σ, centre layout and
    /// projection (288) on the five paper scenarios, judged against the paper's claims (a)–(i).
    Readings(ReadingsArgs),
}

/// `resilient readings`.
#[derive(Debug, Args)]
pub struct ReadingsArgs {
    /// Where to write readings.csv, readings.json, readings.svg and readings.png.
    #[command(flatten)]
    pub output: OutputDirectory,
    /// Horizon T in seconds (default: the scenarios' 15 s; the claims then judge the shortened runs).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub horizon: Option<f64>,
    /// Worker threads.
    #[command(flatten)]
    pub threads: Threads,
}

/// `--out DIR` (required) and `--force`: where a command writes, and whether it may write over an earlier run.
#[derive(Debug, Clone, Args)]
pub struct OutputDirectory {
    /// Write the outputs into this directory (created; a non-empty one needs --force).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Overwrite the files of an existing non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

/// `--out DIR` (optional) and `--force`.
#[derive(Debug, Clone, Args)]
pub struct OptionalOutputDirectory {
    /// Write the outputs into this directory (created; a non-empty one needs --force).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Overwrite the files of an existing non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

/// `--out DIR` or `--resume DIR`, and `--force`: where a sweep or a map writes, and whether it continues an
/// interrupted run there.
#[derive(Debug, Clone, Args)]
pub struct ResumableOutput {
    /// Write the outputs into this directory (created; a non-empty one needs --force).
    #[arg(long, value_name = "DIR", required_unless_present = "resume")]
    pub out: Option<PathBuf>,
    /// Continue the interrupted run whose journal is in DIR: the runs it finished are not run again, and the outputs
    /// are those of an uninterrupted run. A DIR without a journal (absent or empty) is started as with --out, so
    /// that one command line serves a first start and a requeued job.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "force"])]
    pub resume: Option<PathBuf>,
    /// Overwrite the files of an existing non-empty output directory (and the journal of an unfinished run there).
    #[arg(long)]
    pub force: bool,
}

impl ResumableOutput {
    /// The output directory (of --out or --resume).
    pub fn directory(&self) -> &std::path::Path {
        self.resume.as_deref().or(self.out.as_deref()).expect("the parser requires --out or --resume")
    }
}

/// `--threads N`.
#[derive(Debug, Clone, Copy, Args)]
pub struct Threads {
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub threads: Option<usize>,
}

/// `--tol S` and `--points N`: how a threshold search brackets and bisects.
#[derive(Debug, Clone, Copy, Args)]
pub struct SearchFlags {
    /// Bisect until the bracket is at most this wide, in seconds.
    #[arg(long, value_name = "S", default_value_t = resilient_experiments::SearchSettings::default().tolerance, allow_negative_numbers = true)]
    pub tol: f64,
    /// Points of the bracketing scan (ends included).
    #[arg(long, value_name = "N", default_value_t = resilient_experiments::SearchSettings::default().points, allow_negative_numbers = true)]
    pub points: usize,
}

/// `--bracket direct|dp5` and `--bracket-rtol R`: which integrator scans and bisects a threshold search.
#[derive(Debug, Clone, Args)]
pub struct BracketFlags {
    /// Which integrator brackets the threshold: `dp5` (the default: scan and bisection with DP5 at --bracket-rtol,
    /// a run that costs DP5 a quarter of RK4's evaluations handed to the scenario's integrator, then both ends of
    /// the bracket confirmed, and repaired where they disagree, with it, RK4 for the paper; a scenario that already
    /// runs DP5 is searched directly) or `direct` (every run with the scenario's integrator, 1.5–9× slower on the
    /// shipped scenarios; both end on a converging and a failing run of it within --tol).
    #[arg(long, value_name = "direct|dp5", value_parser = ["direct", "dp5"],
          default_value = resilient_experiments::SearchSettings::default().method.keyword())]
    pub bracket: String,
    /// DP5's relative tolerance in the bracketing runs of `--bracket dp5` (the reported ends are runs of the
    /// scenario's integrator whatever it is).
    #[arg(long, value_name = "RTOL", default_value_t = resilient_experiments::BRACKETING_RTOL, allow_negative_numbers = true)]
    pub bracket_rtol: f64,
}

/// `--all`: every subsystem in a text report's per-subsystem listings.
#[derive(Debug, Clone, Copy, Args)]
pub struct ListingFlag {
    /// List every subsystem. Without it, in a network of more than 12 subsystems a listing of more than 12 rows
    /// shows the first 8 and the last 2 and says which were left out (a list of values also gives their range).
    #[arg(long)]
    pub all: bool,
}

impl ListingFlag {
    /// The listing the flag asks for.
    pub fn listing(self) -> resilient_text::listing::Listing {
        resilient_text::listing::Listing::all_when(self.all)
    }
}

/// `--horizon T` and `--dt DT`: a shorter run, another RK4 step.
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct HorizonAndStep {
    /// Horizon T in seconds.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub horizon: Option<f64>,
    /// RK4 step in seconds (default 1e-3).
    #[arg(long, value_name = "DT", allow_negative_numbers = true)]
    pub dt: Option<f64>,
}

/// `resilient paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Write the report (report.md, report.html, figures, tables, every run's files) into this directory. A
    /// previous report there is replaced; any other non-empty directory needs --force.
    #[arg(long, value_name = "DIR", default_value = "paper-report")]
    pub out: PathBuf,
    /// Write into a non-empty directory that does not hold a previous report.
    #[arg(long)]
    pub force: bool,
    /// The readings besides the defaults: a comma-separated list of one, norm1, controller, sign (default: all four);
    /// `default` alone runs the defaults only.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub readings: Option<Vec<String>>,
    /// A shorter horizon or another RK4 step, for quick checks (the report says its numbers are not the paper's
    /// setting).
    #[command(flatten)]
    pub run: HorizonAndStep,
    /// How the threshold searches bracket and bisect.
    #[command(flatten)]
    pub search: SearchFlags,
    /// Which integrator brackets each threshold search.
    #[command(flatten)]
    pub bracket: BracketFlags,
    /// Skip the threshold searches.
    #[arg(long)]
    pub no_thresholds: bool,
    /// Worker threads.
    #[command(flatten)]
    pub threads: Threads,
    /// Also search every reading of the open choices (288 × 5 scenarios, as `resilient readings`) and add its
    /// section, figure and tables to the report.
    #[arg(long)]
    pub explore: bool,
}

/// `resilient plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A directory written by `resilient simulate SCENARIO --out DIR` (trajectory.csv and summary.json).
    pub run: PathBuf,
    /// Write the figures here instead of into the run's directory (new, empty, or holding only earlier figures;
    /// one that holds other files needs --force).
    #[command(flatten)]
    pub output: OptionalOutputDirectory,
}

/// `resilient check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// A scenario file (`FILE.toml`) or a built-in scenario (`paper:bounded-duration`).
    pub scenario: String,
    /// Every subsystem in the report's listings.
    #[command(flatten)]
    pub listing: ListingFlag,
}

/// `resilient simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A built-in scenario (`paper:bounded-duration`, `network:ring:1000`, see --list) or a scenario file
    /// (`FILE.toml`).
    #[arg(required_unless_present = "list")]
    pub scenario: Option<String>,
    /// Write trajectory.csv and summary.json into this directory (without it, print the table only).
    #[command(flatten)]
    pub output: OptionalOutputDirectory,
    /// Also write every weight θ̂_ik (columns theta{i}_{k}), not only ‖θ̂_i‖.
    #[arg(long)]
    pub weights: bool,
    /// Subsystems whose signals go into the trajectory: `all`, or 1-based numbers `1,2,5` (default: all, or the
    /// first four for generated networks).
    #[arg(long, value_name = "all|LIST")]
    pub record: Option<String>,
    /// Exit with code 1 when the run diverges.
    #[arg(long)]
    pub fail_on_divergence: bool,
    /// List the built-in scenarios.
    #[arg(long)]
    pub list: bool,
    /// Every subsystem in the table printed after the run.
    #[command(flatten)]
    pub listing: ListingFlag,
    /// Changes to the scenario's settings.
    #[command(flatten)]
    pub overrides: RunFlags,
}

/// `resilient bounds`.
#[derive(Debug, Args)]
pub struct BoundsArgs {
    /// A scenario (a built-in `paper:…` name, see `resilient simulate --list`).
    pub scenario: String,
    /// θ̄, the bound on ‖θ*_i‖ and ‖θ̂_i‖ (default: the projection's bound when every subsystem projects, else 1).
    #[arg(long, value_name = "THETA_BAR", allow_negative_numbers = true)]
    pub theta_bar: Option<f64>,
    /// λ̄, the bound on |λ*_i| and |λ̂_i| (default: the projection's bound when every subsystem projects, else 1).
    #[arg(long, value_name = "LAMBDA_BAR", allow_negative_numbers = true)]
    pub lambda_bar: Option<f64>,
    /// θ̄ and λ̄ from the baseline run (no anomaly): the supremum of ‖θ̂_i‖ and of |λ̂_i| over it, × 1.1 + 0.01.
    #[arg(long, conflicts_with_all = ["theta_bar", "lambda_bar"])]
    pub bounds_from_run: bool,
    /// Which variants of the bounds to show beside the printed ones (docs/bounds.md).
    #[arg(long, value_name = "paper|topology|attacked|all", default_value = "all")]
    pub variant: String,
    /// ϑ_i of Theorem 2: one value for every subsystem, or one per subsystem separated by commas (default 1).
    #[arg(long, value_name = "V[,V...]", value_delimiter = ',', allow_negative_numbers = true)]
    pub vartheta: Option<Vec<f64>>,
    /// L_α, instead of estimating it over the box.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_alpha: Option<f64>,
    /// L_β (ℓ1 over all neighbour states together), instead of estimating it.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_beta: Option<f64>,
    /// L_π (‖·‖₂ on both sides), instead of estimating it.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_pi: Option<f64>,
    /// L_Ω, instead of estimating it.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub lipschitz_omega: Option<f64>,
    /// The box of the Lipschitz estimates: `H` (every coordinate in [−H, H]), `LO:HI,LO:HI` (one range per state
    /// coordinate x_ik, the same for every subsystem) or `LO:HI,LO:HI;LO:HI,LO:HI;…` (one group per subsystem).
    /// Default: the baseline run's box, each side grown by 10% of its width plus 0.1.
    #[arg(long = "box", value_name = "BOX", allow_hyphen_values = true)]
    pub state_box: Option<String>,
    /// Low-discrepancy samples per constant and subsystem (default 4096), before local refinement.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub samples: Option<usize>,
    /// Print the report as JSON (fields named as the paper names them; every subsystem's values).
    #[arg(long, conflicts_with = "all")]
    pub json: bool,
    /// Every subsystem in the text report's listings.
    #[command(flatten)]
    pub listing: ListingFlag,
    /// Changes to the scenario's settings (they change the runs behind the box and the checks).
    #[command(flatten)]
    pub overrides: RunFlags,
}

/// The help of `--vary`, with the registered kinds that have a magnitude.
fn vary_help() -> String {
    let kinds = registry::kinds();
    let magnitudes: Vec<String> =
        kinds.iter().filter_map(|k| k.magnitude.map(|m| format!("{} {}", k.name, m.noun))).collect();
    let names: Vec<&str> = kinds.iter().filter(|k| k.magnitude.is_some()).map(|k| k.name).collect();
    format!(
        "What to search: duration (largest, starts kept), resting (smallest, later windows shifted), delay (largest), \
         or magnitude (largest; {}) — also named by kind: {}",
        magnitudes.join(", "),
        names.join(", ")
    )
}

/// `resilient threshold`.
#[derive(Debug, Args)]
pub struct ThresholdArgs {
    /// A scenario (`paper:bounded-duration`, see `resilient simulate --list`).
    pub scenario: String,
    /// What to search: duration (largest, starts kept), resting (smallest, later windows shifted), delay (largest),
    /// or magnitude (largest; each kind's strength) — also the magnitude of the windows of one kind, named by the
    /// kind (the help lists the kinds with a magnitude).
    #[arg(long, value_name = "duration|resting|delay|magnitude|KIND", help = vary_help())]
    pub vary: String,
    /// Vary only window K (1-based, in start order); for resting, the resting time after window K (default 1).
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub window: Option<usize>,
    /// How the search brackets and bisects.
    #[command(flatten)]
    pub search: SearchFlags,
    /// Lower end of the searched range, in seconds.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub min: Option<f64>,
    /// Upper end of the searched range, in seconds.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub max: Option<f64>,
    /// Worker threads.
    #[command(flatten)]
    pub threads: Threads,
    /// Which integrator brackets the threshold.
    #[command(flatten)]
    pub bracket: BracketFlags,
    /// Print the report as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Changes to the scenario's settings.
    #[command(flatten)]
    pub overrides: RunFlags,
}

/// `resilient sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The sweep file (TOML; see the README).
    pub file: PathBuf,
    /// Write results.csv and sweep.json (and results.parquet with --parquet) into this directory.
    #[command(flatten)]
    pub output: ResumableOutput,
    /// Run only the K-th of N deterministic slices (runs r with r mod N = K − 1); join them with `resilient merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Worker threads.
    #[command(flatten)]
    pub threads: Threads,
    /// Also write results.parquet (needs a build with the `parquet` feature).
    #[arg(long)]
    pub parquet: bool,
    /// Start a large sweep without asking.
    #[arg(long)]
    pub yes: bool,
}

/// `resilient merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard directories (each written by `resilient sweep --shard K/N`).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Write the full results.csv and sweep.json (and results.parquet with --parquet) into this directory.
    #[command(flatten)]
    pub output: OutputDirectory,
    /// Also write results.parquet (needs a build with the `parquet` feature).
    #[arg(long)]
    pub parquet: bool,
}

/// `resilient map`.
#[derive(Debug, Args)]
pub struct MapArgs {
    /// A scenario (`paper:sufficient-resting`, see `resilient simulate --list`).
    pub scenario: String,
    /// The parameter along x: duration, resting, delay or start.
    #[arg(long, value_name = "PARAMETER", default_value = "duration")]
    pub x: String,
    /// The parameter along y: resting, delay, duration or start.
    #[arg(long, value_name = "PARAMETER")]
    pub y: String,
    /// The x values: FROM:TO or FROM:TO:COUNT (default: the threshold search's range, 24 values).
    #[arg(long, value_name = "FROM:TO[:COUNT]")]
    pub x_range: Option<String>,
    /// The y values: FROM:TO or FROM:TO:COUNT.
    #[arg(long, value_name = "FROM:TO[:COUNT]")]
    pub y_range: Option<String>,
    /// Change only window K (for resting: the resting time after window K; default 1).
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub window: Option<usize>,
    /// Write map.csv, map.svg and map.png into this directory.
    #[command(flatten)]
    pub output: ResumableOutput,
    /// Worker threads.
    #[command(flatten)]
    pub threads: Threads,
    /// Start a large map without asking.
    #[arg(long)]
    pub yes: bool,
    /// Changes to the scenario's settings.
    #[command(flatten)]
    pub overrides: RunFlags,
}

/// `resilient bench-sweep`.
#[derive(Debug, Args)]
pub struct BenchSweepArgs {
    /// The base scenario; the benchmark varies its first resting time over a grid (all runs go the full horizon).
    #[arg(long, value_name = "SCENARIO", default_value = "paper:sufficient-resting")]
    pub scenario: String,
    /// Runs per measurement.
    #[arg(long, value_name = "N", default_value_t = 32, allow_negative_numbers = true)]
    pub runs: usize,
    /// Measurements per thread count (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 5, allow_negative_numbers = true)]
    pub repeats: usize,
    /// The horizon (default: the scenario's) and the RK4 step of the runs.
    #[command(flatten)]
    pub run: HorizonAndStep,
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    /// clap's own consistency checks of every command (unique argument ids, valid defaults, conflicts that name real
    /// arguments), run here without starting the binary. clap makes them only with debug assertions, as in the test
    /// profile CI uses: two flattened groups that both name a field `rtol` passed every release-profile test, where
    /// the two values share one id.
    #[test]
    fn every_command_line_is_well_formed() {
        super::Cli::command().debug_assert();
    }
}
