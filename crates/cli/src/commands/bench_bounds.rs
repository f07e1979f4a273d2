//! `resilient bench bounds`: how t_d* of each variant of Theorem 1 (docs/bounds.md) scales with the size of
//! generated networks, with the exponent between consecutive sizes.

use std::process::ExitCode;

use clap::Args;
use resilient_bounds::{AnalysisOptions, BoxChoice, SamplingSettings, StateBox, Variant, analyse};
use resilient_cases::networks::NetworkSpec;

use crate::failure::{Failure, input};

/// `resilient bench bounds`.
#[derive(Debug, Args)]
pub struct BoundsScalingArgs {
    /// Network families: `ring`, `grid` (square), `random:DEGREE`.
    #[arg(long, value_delimiter = ',', default_value = "ring,grid,random:4")]
    pub topology: Vec<String>,
    /// Network sizes (a grid takes the nearest square).
    #[arg(long, value_delimiter = ',', default_value = "4,16,100,1000,10000")]
    pub sizes: Vec<usize>,
    /// The box of the Lipschitz estimates, the same for every subsystem: every coordinate in [−H, H] (a stated
    /// box, so that no baseline run of the large networks is needed).
    #[arg(long, value_name = "H", default_value_t = 3.0)]
    pub half_width: f64,
    /// Low-discrepancy samples per constant and subsystem.
    #[arg(long, default_value_t = 256)]
    pub samples: usize,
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
    println!(
        "t_d* (Theorem 1) of each variant on generated networks; Lipschitz constants over [−{h}, {h}]^n per \
         subsystem, {} samples; log10 of seconds; exponent: d log t_d* / d log N from the row above",
        args.samples,
        h = args.half_width
    );
    println!(
        "{:<10} {:>7} {:>9} {:>9} {:>9} {:>11} {:>11} {:>11} {:>9} {:>9} {:>9}",
        "network", "N", "M L_β", "D_β top", "D_β att", "paper", "topology", "attacked", "exp pap", "exp top", "exp att"
    );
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
            let report = analyse(&scenario, &options).map_err(input)?;
            let log10 = |v: usize| report.variants[v].duration.t_d_bound.log10().unwrap_or(f64::NAN);
            let logs = [log10(0), log10(1), log10(2)];
            let exponent = |k: usize| match previous {
                Some((m, before)) if m != n && logs[k].is_finite() && before[k].is_finite() => {
                    format!("{:.3}", (logs[k] - before[k]) / ((n as f64).log10() - (m as f64).log10()))
                }
                _ => "-".to_string(),
            };
            let cell = |value: f64| if value.is_finite() { format!("{value:.4}") } else { "-".to_string() };
            println!(
                "{:<10} {:>7} {:>9.4} {:>9.4} {:>9.4} {:>11} {:>11} {:>11} {:>9} {:>9} {:>9}",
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
                exponent(2)
            );
            previous = Some((n, logs));
        }
    }
    Ok(ExitCode::SUCCESS)
}
