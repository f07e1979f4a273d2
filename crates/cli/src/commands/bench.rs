//! `resilient bench`: benchmarks that print tables (speed and memory targets live here, never in tests).
//!
//! * `scale` — generated pendulum networks of growing size: wall time, time per step per subsystem, peak heap
//!   bytes per subsystem, so linear cost shows (or does not) in one table.
//! * `bounds` — t_d* of each variant of Theorem 1 against the network size (see `bench_bounds`).
//! * `precision` — work–precision of RK4 (several dt) and DP5 (several rtol) on a paper scenario against a tight
//!   DP5 reference.

use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Subcommand};
use resilient_cases::networks::NetworkSpec;
use resilient_simulation::{IntegratorChoice, Scenario, SimulationResult, simulate};

use crate::failure::{Failure, input};
use crate::overrides::{scenario_failure, simulation_failure};
use crate::{memory, scenarios};
use resilient_text::number;

/// `resilient bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Which benchmark.
    #[command(subcommand)]
    pub which: BenchKind,
}

/// The benchmarks.
#[derive(Debug, Subcommand)]
pub enum BenchKind {
    /// Time and memory per subsystem on generated networks of growing size.
    Scale(ScaleArgs),
    /// Error against a tight reference versus wall time, for RK4 and DP5.
    Precision(PrecisionArgs),
    /// t_d* of each variant of Theorem 1 against the size of generated networks (docs/bounds.md).
    Bounds(super::bench_bounds::BoundsScalingArgs),
}

/// `resilient bench scale`.
#[derive(Debug, Args)]
pub struct ScaleArgs {
    /// Network family: `ring`, `grid` (square) or `random:DEGREE`.
    #[arg(long, default_value = "ring")]
    pub topology: String,
    /// Network sizes.
    #[arg(long, value_delimiter = ',', default_value = "100,1000,10000,100000", allow_negative_numbers = true)]
    pub sizes: Vec<usize>,
    /// Simulated seconds.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub horizon: f64,
    /// Integrator step (RK4) in seconds.
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub dt: f64,
    /// Fraction of attacked channels.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub attacked: f64,
    /// Runs per size; the wall time is their median, with the fastest and slowest beside it when more than one.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=1000), allow_negative_numbers = true)]
    pub repeat: u64,
}

/// `resilient bench precision`.
#[derive(Debug, Args)]
pub struct PrecisionArgs {
    /// The scenario.
    #[arg(default_value = "paper:bounded-duration")]
    pub scenario: String,
    /// Horizon in seconds (the default stops before the bounded-duration scenario's divergence at 2.92 s).
    #[arg(long, default_value_t = 2.5, allow_negative_numbers = true)]
    pub horizon: f64,
    /// Rounds, each running every setting once (the median is reported, with the fastest and slowest beside it).
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u64).range(1..=1000), allow_negative_numbers = true)]
    pub repeat: u64,
    /// Also draw the work–precision diagram into DIR (precision.svg, precision.png, precision.csv): a new or empty
    /// directory, or one holding only an earlier diagram.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<std::path::PathBuf>,
    /// Write the diagram into a `--plot` directory that holds other files.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: BenchArgs) -> Result<ExitCode, Failure> {
    match args.which {
        BenchKind::Scale(args) => scale(args),
        BenchKind::Precision(args) => precision(args),
        BenchKind::Bounds(args) => super::bench_bounds::run(args),
    }
}

/// The generated network of `--topology` with `n` subsystems and `--attacked`, as `resilient simulate` names it.
fn scale_network(args: &ScaleArgs, n: usize) -> Result<NetworkSpec, Failure> {
    let name = match args.topology.as_str() {
        "ring" => format!("ring:{n}"),
        "grid" => {
            let side = (n as f64).sqrt().round() as usize;
            format!("grid:{side}x{side}")
        }
        other => match other.strip_prefix("random:") {
            Some(degree) => format!("random:{n}:{degree}"),
            None => return Err(input(format!("--topology must be ring, grid or random:DEGREE, got `{other}`"))),
        },
    };
    let spec = format!("{name}:attacked={}", args.attacked);
    NetworkSpec::parse(&spec).map_err(|e| {
        input(format!(
            "network `{spec}` (--topology {}, --sizes {n}, --attacked {}): {e}",
            args.topology, args.attacked
        ))
    })
}

/// `spec`'s scenario with the bench's horizon and step.
fn scale_scenario(args: &ScaleArgs, spec: &NetworkSpec) -> Result<Scenario, Failure> {
    spec.scenario()
        .modified(|p| {
            p.settings.horizon = args.horizon;
            p.settings.integrator = IntegratorChoice::Rk4 { dt: args.dt };
            p.settings.sample_interval = args.horizon / 10.0;
        })
        .map_err(scenario_failure)
}

fn scale(args: ScaleArgs) -> Result<ExitCode, Failure> {
    // Every size and setting is checked before the table starts (on the smallest network for the settings).
    for &n in &args.sizes {
        scale_network(&args, n)?;
    }
    let smallest = args.sizes.iter().copied().min().unwrap_or(1);
    scale_scenario(&args, &scale_network(&args, smallest)?)?;
    println!(
        "generated {} networks, {} s simulated, RK4 dt = {} s, {:.0}% of channels replayed, {} threads",
        args.topology,
        args.horizon,
        args.dt,
        100.0 * args.attacked,
        rayon::current_num_threads()
    );
    let spread = args.repeat > 1;
    if spread {
        println!("median wall time of {} per size", resilient_text::list::count(args.repeat as usize, "run", "runs"));
    }
    print!(
        "{:>8} {:>8} {:>10} {:>12} {:>18} {:>14} {:>12} {:>14}",
        "N", "steps", "wall s", "RHS evals", "ns/step/subsystem", "peak heap MB", "bytes/subsys", "scenario B/sub"
    );
    println!("{}", if spread { format!(" {:>17}", "fastest–slowest s") } else { String::new() });
    let mut previous: Option<(usize, f64)> = None;
    for &n in &args.sizes {
        let spec = scale_network(&args, n)?;
        let before = memory::reset_peak();
        let scenario = scale_scenario(&args, &spec)?;
        let n = scenario.system().network().len();
        let built = memory::current_bytes() - before;
        let (result, timing) = timed(&scenario, args.repeat as usize)?;
        let wall = timing.median;
        let peak = memory::peak_bytes() - before;
        let per_step = 1e9 * wall / (result.statistics.steps as f64 * n as f64);
        print!(
            "{:>8} {:>8} {:>10.4} {:>12} {:>18.1} {:>14.2} {:>12.0} {:>14.0}",
            n,
            result.statistics.steps,
            wall,
            result.statistics.rhs_evaluations,
            per_step,
            peak as f64 / 1e6,
            peak as f64 / n as f64,
            built as f64 / n as f64
        );
        let range = format!("{:.4}–{:.4}", timing.fastest, timing.slowest);
        println!("{}", if spread { format!(" {range:>17}") } else { String::new() });
        if let Some((m, w)) = previous {
            println!("{:>8} time ratio to N = {m}: {:.2} (×{:.0} subsystems)", "", wall / w, n as f64 / m as f64);
        }
        previous = Some((n, wall));
        drop(scenario);
    }
    Ok(ExitCode::SUCCESS)
}

/// The wall times in seconds of repeated runs of one scenario: their median (the upper one of an even count), the
/// fastest and the slowest.
#[derive(Debug, Clone, Copy)]
struct Timing {
    median: f64,
    fastest: f64,
    slowest: f64,
}

/// Runs `scenario` `repeat` times (at least once): the last run's result and the runs' [`Timing`].
fn timed(scenario: &Scenario, repeat: usize) -> Result<(SimulationResult, Timing), Failure> {
    let mut walls = Vec::with_capacity(repeat);
    let mut last = None;
    for _ in 0..repeat.max(1) {
        // The previous run's result goes first, so that a peak-memory reading sees one run at a time.
        drop(last.take());
        let start = Instant::now();
        let result = simulate(scenario).map_err(simulation_failure)?;
        walls.push(start.elapsed().as_secs_f64());
        last = Some(result);
    }
    Ok((last.expect("at least one run"), Timing::of(walls)))
}

impl Timing {
    /// The median, fastest and slowest of `walls` (at least one).
    fn of(mut walls: Vec<f64>) -> Self {
        walls.sort_by(f64::total_cmp);
        Timing { median: walls[walls.len() / 2], fastest: walls[0], slowest: walls[walls.len() - 1] }
    }
}

fn max_error(result: &SimulationResult, reference: &SimulationResult) -> f64 {
    let columns: Vec<usize> =
        (0..result.trajectory.columns().len()).filter(|&c| result.trajectory.columns()[c].starts_with('x')).collect();
    result
        .trajectory
        .rows()
        .zip(reference.trajectory.rows())
        .map(|(a, b)| columns.iter().map(|&c| (a[c] - b[c]).abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max)
}

fn precision(args: PrecisionArgs) -> Result<ExitCode, Failure> {
    let base = scenarios::load(&args.scenario)?;
    if let Some(dir) = &args.plot {
        // Checked before the runs: a directory holding other files is refused without --force.
        let own = |name: &str| matches!(name, "precision.svg" | "precision.png" | "precision.csv");
        resilient_output::prepare_directory_for(dir, args.force, own).map_err(crate::failure::output)?;
    }
    let with = |integrator| {
        base.modified(|p| {
            p.settings.horizon = args.horizon;
            p.settings.sample_interval = 0.01;
            p.settings.integrator = integrator;
        })
        .map_err(scenario_failure)
    };
    let (reference, _) = timed(&with(IntegratorChoice::Dp5 { rtol: 1e-13, atol: 1e-15 })?, 1)?;
    if reference.metrics.divergence.is_some() {
        return Err(input("the reference run diverges inside the horizon; choose a shorter --horizon"));
    }
    println!(
        "{} over [0, {}] s; error = max over samples (every 0.01 s) and states of |x − x_ref|, reference DP5 rtol 1e-13",
        args.scenario, args.horizon
    );
    println!(
        "median wall time of {}, with the fastest and slowest; the settings interleaved round by round",
        resilient_text::list::count(args.repeat as usize, "run", "runs")
    );
    println!(
        "{:>6} {:>10} {:>8} {:>10} {:>12} {:>12} {:>12} {:>12}",
        "method", "setting", "steps", "RHS evals", "wall ms", "fastest ms", "slowest ms", "max error"
    );
    let mut settings: Vec<(String, IntegratorChoice)> = [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4]
        .into_iter()
        .map(|dt| (format!("dt={dt}"), IntegratorChoice::Rk4 { dt }))
        .collect();
    settings.extend(
        [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
            .into_iter()
            .map(|rtol| (format!("rtol={rtol:e}"), IntegratorChoice::Dp5 { rtol, atol: rtol * 1e-3 })),
    );
    let scenarios = settings.iter().map(|(_, integrator)| with(*integrator)).collect::<Result<Vec<_>, _>>()?;
    // Each round runs every setting once: a machine whose speed drifts during the benchmark (a shared VM) moves
    // every setting alike instead of the ones that happened to run while it was slow. A run is deterministic, so
    // the first round's results give the counts and errors, and one result is alive at a time.
    let rounds = args.repeat as usize;
    let mut walls = vec![Vec::with_capacity(rounds); scenarios.len()];
    let mut outcomes = Vec::with_capacity(scenarios.len());
    for round in 0..rounds {
        for (k, scenario) in scenarios.iter().enumerate() {
            let start = Instant::now();
            let result = simulate(scenario).map_err(simulation_failure)?;
            walls[k].push(start.elapsed().as_secs_f64());
            if round == 0 {
                outcomes.push((result.statistics, max_error(&result, &reference)));
            }
        }
    }
    let mut rows: Vec<PrecisionRow> = Vec::new();
    for (((label, integrator), walls), (statistics, error)) in settings.into_iter().zip(walls).zip(outcomes) {
        let timing = Timing::of(walls);
        println!(
            "{:>6} {:>10} {:>8} {:>10} {:>12.3} {:>12.3} {:>12.3} {:>12}",
            integrator.keyword(),
            label,
            statistics.steps,
            statistics.rhs_evaluations,
            1e3 * timing.median,
            1e3 * timing.fastest,
            1e3 * timing.slowest,
            number::significant(error)
        );
        rows.push(PrecisionRow { integrator, label, timing, error });
    }
    if let Some(dir) = &args.plot {
        draw_precision(dir, &args, &rows)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// One setting of `bench precision`: its integrator, its label (`dt=…`, `rtol=…`), wall times and error.
struct PrecisionRow {
    integrator: IntegratorChoice,
    label: String,
    timing: Timing,
    /// max |x − x_ref| over the samples and states.
    error: f64,
}

/// The work–precision diagram (error against median wall time, both logarithmic) and its table.
fn draw_precision(dir: &std::path::Path, args: &PrecisionArgs, rows: &[PrecisionRow]) -> Result<(), Failure> {
    use resilient_plot::{LogLogChart, RGBColor, Series};
    let of = |keyword: &'static str| rows.iter().filter(move |r| r.integrator.keyword() == keyword);
    let series = |keyword: &'static str, name: &str, colour: RGBColor| Series {
        name: name.to_string(),
        colour,
        points: of(keyword).map(|r| (1e3 * r.timing.median, r.error.max(1e-16))).collect(),
        labels: of(keyword).map(|r| format!(" {}", r.label)).collect(),
    };
    let chart = LogLogChart {
        size: (1000, 720),
        title: format!(
            "Work–precision: {} over [0, {}] s",
            resilient_text::title::scenario(&args.scenario),
            args.horizon
        ),
        subtitle: format!(
            "max |x − x_ref| over the samples against the median wall time of {}; reference DP5 rtol 1e-13",
            resilient_text::list::count(args.repeat as usize, "run", "interleaved rounds")
        ),
        x_label: "wall time (ms)".into(),
        y_label: "max error".into(),
        series: vec![
            series("rk4", "RK4 (fixed step dt)", RGBColor(0, 90, 170)),
            series("dp5", "DP5 (rtol; atol = 1e-3 rtol)", RGBColor(200, 60, 20)),
        ],
        legend: resilient_plot::LegendCorner::UpperRight,
    };
    let mut csv = String::from("method,setting,wall_ms,wall_ms_fastest,wall_ms_slowest,max_error\n");
    for row in rows {
        let Timing { median, fastest, slowest } = row.timing;
        let (keyword, label, error) = (row.integrator.keyword(), &row.label, row.error);
        // Milliseconds to the nanosecond the clock resolves, not the binary tail of the seconds' product.
        let ms = |seconds: f64| format!("{:.6}", 1e3 * seconds);
        csv.push_str(&format!("{keyword},{label},{},{},{},{error}\n", ms(median), ms(fastest), ms(slowest)));
    }
    resilient_output::write_atomic(&dir.join("precision.csv"), csv.as_bytes()).map_err(crate::failure::output)?;
    resilient_plot::write_figure(&chart, &dir.join("precision.svg"), &dir.join("precision.png"))
        .map_err(crate::failure::run)?;
    println!("wrote {} (precision.svg, precision.png, precision.csv)", dir.display());
    Ok(())
}
