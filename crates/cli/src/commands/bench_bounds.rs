//! `resilient bench bounds`: how t_d* of each variant of Theorem 1 (docs/bounds.md) scales with the size of
//! generated networks, with the exponent between consecutive sizes; beside it, on rings, the empirical duration
//! threshold (a short-horizon search) and its ratio to each t_d*; and a log–log figure of t_d* against M.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use resilient_bounds::{AnalysisOptions, BoundsReport, BoxChoice, SamplingSettings, StateBox, Variant, analyse};
use resilient_cases::networks::NetworkSpec;
use resilient_experiments::threshold_request::Varied;
use resilient_experiments::{SearchSettings, ThresholdOutcome};
use resilient_simulation::Overrides;

use crate::cli::BracketFlags;
use crate::failure::{Failure, input};

/// `resilient bench bounds`.
#[derive(Debug, Args)]
pub struct BoundsScalingArgs {
    /// Network families: `ring`, `grid` (square), `random:DEGREE`.
    #[arg(long, value_delimiter = ',', default_value = "ring,grid,random:4")]
    pub topology: Vec<String>,
    /// Network sizes (a grid takes the nearest square).
    #[arg(long, value_delimiter = ',', default_value = "4,16,100,1000,10000", allow_negative_numbers = true)]
    pub sizes: Vec<usize>,
    /// The box of the Lipschitz estimates, the same for every subsystem: every coordinate in [−H, H] (a stated
    /// box, so that no baseline run of the large networks is needed).
    #[arg(long, value_name = "H", default_value_t = 3.0, allow_negative_numbers = true)]
    pub half_width: f64,
    /// Low-discrepancy samples per constant and subsystem.
    #[arg(long, default_value_t = 256, allow_negative_numbers = true)]
    pub samples: usize,
    /// Search the empirical duration threshold on rings of at most this many subsystems (0: none).
    #[arg(long, value_name = "N", default_value_t = 1000, allow_negative_numbers = true)]
    pub threshold_max: usize,
    /// The horizon of the threshold runs (default: the networks' 15 s; the windows start at 2, 5 and 8 s, and a
    /// ring of 16 has not settled within 10 s even without an anomaly).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub threshold_horizon: Option<f64>,
    /// Points of the threshold search's bracketing scan.
    #[arg(long, default_value_t = 8, allow_negative_numbers = true)]
    pub points: usize,
    /// The threshold search's bisection tolerance (seconds).
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub tol: f64,
    /// Which integrator brackets the threshold, as `resilient threshold --bracket`.
    #[command(flatten)]
    pub bracket: BracketFlags,
    /// Write the figure (`bounds_scaling.svg`, `.png`) and the table (`bounds_scaling.csv`) into DIR.
    #[arg(long, value_name = "DIR", conflicts_with = "plot")]
    pub out: Option<PathBuf>,
    /// Write the figure as FILE (`.png` or `.svg`; the other format beside it).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// One analysed network.
struct Row {
    family: String,
    n: usize,
    /// D_β of each variant.
    propagation: [f64; 3],
    /// log10 t_d* of each variant (NaN when undefined).
    logs: [f64; 3],
    /// The outcome of the duration threshold search, when searched.
    threshold: Option<ThresholdOutcome>,
    /// Per variant: the assumptions of Theorem 1 that fail (empty: the ratio is a conservativeness).
    failing: [Vec<String>; 3],
}

impl Row {
    /// The empirical threshold, or the largest duration searched when the runs never fail (then a lower estimate
    /// of the threshold: `true`).
    fn empirical(&self) -> Option<(f64, bool)> {
        match self.threshold? {
            ThresholdOutcome::Found { converges, .. } => Some((converges, false)),
            ThresholdOutcome::NeverFails { up_to } => Some((up_to, true)),
            ThresholdOutcome::FailsEverywhere { .. } => None,
        }
    }
}

/// The duration threshold search of `scenario`, and the analysis that checked its run.
fn threshold(
    args: &BoundsScalingArgs,
    scenario: &resilient_simulation::Scenario,
    options: &AnalysisOptions,
) -> Result<(ThresholdOutcome, BoundsReport), Failure> {
    let short = Overrides { horizon: args.threshold_horizon, ..Overrides::default() }.apply(scenario).map_err(input)?;
    let checked = AnalysisOptions { check_run: true, ..options.clone() };
    let report = analyse(&short, &checked).map_err(input)?;
    let problem = Varied::parse("duration").map_err(|e| input(e.to_string()))?.problem(&short, None).map_err(|e| {
        input(match e {
            resilient_experiments::threshold_request::VariedError::Request(e) => e.to_string(),
            resilient_experiments::threshold_request::VariedError::Threshold(e) => e.to_string(),
        })
    })?;
    let search = problem.run(&search_settings(args)?, None).map_err(crate::failure::run)?;
    Ok((search.search.outcome, report))
}

/// The threshold search of `--tol`, `--points`, `--bracket` and `--bracket-rtol`.
fn search_settings(args: &BoundsScalingArgs) -> Result<SearchSettings, Failure> {
    let method = super::threshold::method(&args.bracket)?;
    Ok(SearchSettings { tolerance: args.tol, points: args.points, minimum: None, maximum: None, method })
}

/// The generated network's name for a family and size.
fn network_name(family: &str, n: usize) -> Result<String, Failure> {
    match family {
        "ring" => Ok(format!("ring:{n}")),
        "grid" => {
            let side = ((n as f64).sqrt().round() as usize).max(1);
            Ok(format!("grid:{side}x{side}"))
        }
        other => match other.strip_prefix("random:") {
            Some(degree) => Ok(format!("random:{n}:{degree}")),
            None => Err(input(format!("--topology must be ring, grid or random:DEGREE, got `{other}`"))),
        },
    }
}

pub fn run(args: BoundsScalingArgs) -> Result<ExitCode, Failure> {
    if !(args.half_width.is_finite() && args.half_width > 0.0) {
        return Err(input(format!("--half-width must be a finite number > 0, got {}", args.half_width)));
    }
    if args.samples == 0 {
        return Err(input("--samples must be at least 1"));
    }
    if let Some(horizon) = args.threshold_horizon
        && !(horizon.is_finite() && horizon > 0.0)
    {
        return Err(input(format!("--threshold-horizon must be a finite number > 0, got {horizon}")));
    }
    let horizon = args.threshold_horizon.unwrap_or(resilient_cases::networks::NETWORK_HORIZON);
    if let Some(plot) = &args.plot
        && !matches!(plot.extension().and_then(|e| e.to_str()), Some("png" | "svg"))
    {
        return Err(input(format!("--plot {}: the file must end in .png or .svg", plot.display())));
    }
    if let Some(plot) = &args.plot {
        resilient_output::check_file_destination(plot).map_err(crate::failure::output)?;
    }
    if let Some(dir) = &args.out {
        // The figure and table are rewritten on each run: any directory is accepted, if it can take them.
        resilient_output::check_directory(dir, true).map_err(crate::failure::output)?;
    }
    search_settings(&args)?.validate().map_err(super::threshold::setting_failure)?;
    // Every family is named right before the table starts (a size a family cannot have is a row of its own).
    for family in &args.topology {
        network_name(family, 4)?;
    }
    println!(
        "t_d* (Theorem 1) of each variant on generated networks; Lipschitz constants over [−{h}, {h}]^n per \
         subsystem, {} samples; log10 of seconds; exponent: d log t_d* / d log N from the row above",
        args.samples,
        h = args.half_width
    );
    if args.threshold_max > 0 {
        println!(
            "threshold: the empirical duration threshold (resilient threshold --vary duration --bracket {}) on rings \
             of N ≤ {}, runs of {horizon} s, {} scan points, tolerance {} s; `>` never failed up to it; ratio: \
             log10(threshold / t_d*)",
            args.bracket.bracket, args.threshold_max, args.points, args.tol
        );
    }
    println!(
        "{:<10} {:>7} {:>9} {:>9} {:>9} {:>11} {:>11} {:>11} {:>9} {:>9} {:>9} {:>10} {:>8} {:>8} {:>8}",
        "network",
        "N",
        "M L_β",
        "D_β top",
        "D_β att",
        "paper",
        "topology",
        "attacked",
        "exp pap",
        "exp top",
        "exp att",
        "threshold",
        "rat pap",
        "rat top",
        "rat att"
    );
    let mut rows: Vec<Row> = Vec::new();
    for family in &args.topology {
        let mut previous: Option<(usize, [f64; 3])> = None;
        for &size in &args.sizes {
            let name = network_name(family, size)?;
            let spec = match NetworkSpec::parse(&name) {
                Ok(spec) => spec,
                Err(reason) => {
                    // A size the family cannot have (a random graph of degree 4 needs at least 5 subsystems).
                    println!("{family:<10} {size:>7} no network `{name}`: {reason}");
                    continue;
                }
            };
            let scenario = spec.scenario();
            let network = scenario.system().network();
            let n = network.len();
            let boxes = (0..n)
                .map(|i| StateBox::symmetric(network.order(i), args.half_width))
                .collect::<Result<Vec<_>, _>>()
                .map_err(input)?;
            let options = AnalysisOptions {
                state_box: BoxChoice::Given(boxes),
                sampling: SamplingSettings { samples: args.samples, ..SamplingSettings::default() },
                check_run: false,
                variants: Variant::ALL.to_vec(),
                ..AnalysisOptions::default()
            };
            // (A ring too small for its attacked fraction, 0.1 of N rounded, has no window to lengthen.)
            let searched = family == "ring" && n <= args.threshold_max && !scenario.schedule().is_empty();
            let (threshold, report) = if searched {
                let (outcome, report) = threshold(&args, &scenario, &options)?;
                (Some(outcome), report)
            } else {
                (None, analyse(&scenario, &options).map_err(input)?)
            };
            let log10 = |v: usize| report.variants[v].duration.t_d_bound.log10().unwrap_or(f64::NAN);
            let logs = [log10(0), log10(1), log10(2)];
            let exponent = |k: usize| match previous {
                Some((m, before)) if m != n && logs[k].is_finite() && before[k].is_finite() => {
                    format!("{:.3}", (logs[k] - before[k]) / ((n as f64).log10() - (m as f64).log10()))
                }
                _ => "-".to_string(),
            };
            let cell = |value: f64| if value.is_finite() { format!("{value:.4}") } else { "-".to_string() };
            let failing =
                [0, 1, 2].map(|v| if searched { report.failing_assumptions(&report.variants[v]) } else { Vec::new() });
            let propagation = [0, 1, 2].map(|v| report.variants[v].coupling.propagation);
            let row = Row { family: family.clone(), n, propagation, logs, threshold, failing };
            let at_least = |lower: bool| if lower { ">" } else { "" };
            let ratio = |k: usize| match row.empirical() {
                Some((e, lower)) if logs[k].is_finite() && e > 0.0 => {
                    // `c`: a conservativeness (every checked assumption holds); `f`: the formula's value.
                    let mark = if row.failing[k].is_empty() { "c" } else { "f" };
                    format!("{}{:.2}{mark}", at_least(lower), e.log10() - logs[k])
                }
                _ => "-".to_string(),
            };
            let threshold_cell = match (row.threshold, row.empirical()) {
                (None, _) => "-".to_string(),
                (Some(_), Some((e, lower))) => format!("{}{e:.3}", at_least(lower)),
                (Some(_), None) => "fails".to_string(),
            };
            println!(
                "{:<10} {:>7} {:>9.4} {:>9.4} {:>9.4} {:>11} {:>11} {:>11} {:>9} {:>9} {:>9} {:>10} {:>8} {:>8} {:>8}",
                family,
                n,
                report.variants[0].coupling.propagation,
                report.variants[1].coupling.propagation,
                report.variants[2].coupling.propagation,
                cell(logs[0]),
                cell(logs[1]),
                cell(logs[2]),
                exponent(0),
                exponent(1),
                exponent(2),
                threshold_cell,
                ratio(0),
                ratio(1),
                ratio(2)
            );
            previous = Some((n, logs));
            rows.push(row);
        }
    }
    if let Some(row) = rows.iter().find(|r| r.empirical().is_some()) {
        for (k, variant) in Variant::ALL.iter().enumerate() {
            let failing = &row.failing[k];
            if failing.is_empty() {
                println!(
                    "ratio {} (c): every checked assumption holds on the {horizon} s run: a conservativeness",
                    variant.name()
                );
            } else {
                println!(
                    "ratio {} (f): the formula's value, not a guarantee: {} fails",
                    variant.name(),
                    failing.join("; ")
                );
            }
        }
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| input(format!("--out {}: {e}", dir.display())))?;
        write_figure(&args, horizon, &rows, &dir.join("bounds_scaling.svg"), &dir.join("bounds_scaling.png"))?;
        resilient_output::write_atomic(&dir.join("bounds_scaling.csv"), csv(&rows).as_bytes())
            .map_err(crate::failure::output)?;
        println!("wrote {} (bounds_scaling.svg, bounds_scaling.png, bounds_scaling.csv)", dir.display());
    } else if let Some(plot) = &args.plot {
        let (svg, png) = (plot.with_extension("svg"), plot.with_extension("png"));
        write_figure(&args, horizon, &rows, &svg, &png)?;
        println!("wrote {} and {}", svg.display(), png.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The table as CSV: one row per network, log10 of the seconds (empty when undefined).
fn csv(rows: &[Row]) -> String {
    let finite = |v: f64| if v.is_finite() { v.to_string() } else { String::new() };
    let mut out = String::from(
        "network,N,D_beta_paper,D_beta_topology,D_beta_attacked,t_d_bound_log10_paper,t_d_bound_log10_topology,\
         t_d_bound_log10_attacked,threshold,threshold_is_lower_estimate,assumptions_hold_paper,assumptions_hold_topology,assumptions_hold_attacked\n",
    );
    for r in rows {
        let hold = |k: usize| if r.threshold.is_some() { r.failing[k].is_empty().to_string() } else { String::new() };
        let empirical = r.empirical();
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.family,
            r.n,
            finite(r.propagation[0]),
            finite(r.propagation[1]),
            finite(r.propagation[2]),
            finite(r.logs[0]),
            finite(r.logs[1]),
            finite(r.logs[2]),
            empirical.map_or(String::new(), |(e, _)| finite(e)),
            empirical.map_or(String::new(), |(_, lower)| lower.to_string()),
            hold(0),
            hold(1),
            hold(2)
        ));
    }
    out
}

/// The log–log figure: t_d* of each variant against M, one line per variant and family, and the empirical
/// thresholds of the rings.
fn write_figure(
    args: &BoundsScalingArgs,
    horizon: f64,
    rows: &[Row],
    svg: &std::path::Path,
    png: &std::path::Path,
) -> Result<(), Failure> {
    use resilient_plot::{LegendCorner, LogLogChart, RGBColor, Series};
    // One hue per variant; the families, which nearly coincide, in shades of it (darkest first).
    let colours = [
        [RGBColor(200, 60, 20), RGBColor(230, 130, 90), RGBColor(245, 185, 160)],
        [RGBColor(0, 90, 170), RGBColor(80, 150, 215), RGBColor(160, 200, 235)],
        [RGBColor(20, 140, 60), RGBColor(90, 190, 120), RGBColor(165, 220, 180)],
    ];
    let mut series = Vec::new();
    for (k, variant) in Variant::ALL.iter().enumerate() {
        for (f, family) in args.topology.iter().enumerate() {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| &r.family == family && r.logs[k].is_finite() && r.logs[k].abs() < 300.0)
                .map(|r| (r.n as f64, 10f64.powf(r.logs[k])))
                .collect();
            if !points.is_empty() {
                series.push(Series {
                    // One legend entry per variant; the other families are its lighter shades.
                    name: match (f, variant) {
                        (0, Variant::Attacked) => "t_d* attacked (drawn over topology where equal)".into(),
                        (0, _) => format!("t_d* {}", variant.name()),
                        _ => String::new(),
                    },
                    colour: colours[k][f.min(2)],
                    points,
                    labels: Vec::new(),
                });
            }
        }
    }
    let thresholds: Vec<(f64, f64, bool)> = rows
        .iter()
        .filter_map(|r| r.empirical().filter(|(e, _)| *e > 0.0).map(|(e, lower)| (r.n as f64, e, lower)))
        .collect();
    if !thresholds.is_empty() {
        series.push(Series {
            name: format!("empirical threshold, ring ({horizon} s runs; ≥: none failed)"),
            colour: RGBColor(0, 0, 0),
            points: thresholds.iter().map(|&(n, e, _)| (n, e)).collect(),
            labels: thresholds.iter().map(|&(_, _, lower)| if lower { " ≥".into() } else { String::new() }).collect(),
        });
    }
    let chart = LogLogChart {
        size: (1000, 720),
        title: "Theorem 1's t_d* against the network size M".into(),
        subtitle: format!(
            "variants of docs/bounds.md, shades dark to light: {}; Lipschitz constants over [−{h}, {h}]^n",
            args.topology.join(", "),
            h = args.half_width
        ),
        legend: LegendCorner::Emptiest,
        x_label: "M (subsystems)".into(),
        y_label: "anomaly duration (s)".into(),
        series,
    };
    resilient_plot::write_figure(&chart, svg, png).map_err(crate::failure::run)
}
