//! `resilient map`: a resilience map over two schedule parameters.

use std::process::ExitCode;

use resilient_experiments::map::{MapAxis, ResilienceMap, default_range, linspace, map_plan};
use resilient_experiments::sweep::{Targets, records_csv};
use resilient_experiments::{ScheduleParameter, Target};
use resilient_output::{check_directory, scenario_settings, schedule_seeds, write_atomic};

use crate::cli::MapArgs;
use crate::commands::parallel::{pool, run_estimated};
use crate::commands::theorem_bounds;
use crate::commands::threshold::{parameter, window};
use crate::commands::{begin_outputs, write_manifest};
use crate::failure::{Failure, input, output, run as run_failure};
use crate::scenarios;

/// Values per axis when the range gives no count.
pub const DEFAULT_COUNT: usize = 24;

/// Parses `FROM:TO` or `FROM:TO:COUNT`.
fn parse_range(flag: &str, text: &str) -> Result<(f64, f64, usize), Failure> {
    let bad = || input(format!("{flag} must be FROM:TO or FROM:TO:COUNT with FROM < TO and COUNT ≥ 2, got `{text}`"));
    let parts: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(bad());
    }
    let from: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let to: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let count = match parts.get(2) {
        Some(c) => c.trim().parse().map_err(|_| bad())?,
        None => DEFAULT_COUNT,
    };
    if !from.is_finite() || !to.is_finite() || from >= to || !(2..=1000).contains(&count) {
        return Err(bad());
    }
    Ok((from, to, count))
}

pub fn run(args: MapArgs) -> Result<ExitCode, Failure> {
    let axes = [
        ScheduleParameter::Duration,
        ScheduleParameter::Resting,
        ScheduleParameter::Delay,
        ScheduleParameter::Start,
        ScheduleParameter::Magnitude,
    ];
    let x_parameter = parameter(&args.x, "--x", &axes)?;
    let y_parameter = parameter(&args.y, "--y", &axes)?;
    if x_parameter == y_parameter {
        return Err(input(format!("--x and --y are both `{}`; choose two different parameters", args.x)));
    }
    let target = window(args.window)?;
    let (scenario, source) = scenarios::load_with_source(&args.scenario)?;
    let scenario = args.overrides.apply(&scenario)?;
    let mut targets = Targets::default();
    if let Some(target) = target {
        for p in [x_parameter, y_parameter] {
            match p {
                ScheduleParameter::Duration => targets.duration = target,
                ScheduleParameter::Resting => targets.resting = target,
                ScheduleParameter::Delay => targets.delay = target,
                ScheduleParameter::Magnitude => targets.magnitude = target,
                _ => {}
            }
        }
    }
    let target_of = |p: ScheduleParameter| -> Option<Target> {
        match p {
            ScheduleParameter::Duration => Some(targets.duration),
            ScheduleParameter::Resting => Some(targets.resting),
            ScheduleParameter::Delay => Some(targets.delay),
            ScheduleParameter::Magnitude => Some(targets.magnitude),
            _ => None,
        }
    };
    let axis = |p: ScheduleParameter, flag: &str, range: &Option<String>| -> Result<MapAxis, Failure> {
        let (low, high, count) = match range {
            Some(text) => parse_range(&format!("{flag}-range"), text)?,
            None if p == ScheduleParameter::Start => {
                return Err(input(format!("{flag}: give the range of start times with {flag}-range FROM:TO[:COUNT]")));
            }
            None => {
                let (low, high) = default_range(&scenario, p, target_of(p))
                    .map_err(|e| input(format!("{flag}: {e}; give {flag}-range FROM:TO[:COUNT]")))?;
                (low, high, DEFAULT_COUNT)
            }
        };
        Ok(MapAxis { parameter: p, values: linspace(low, high, count) })
    };
    let x = axis(x_parameter, "--x", &args.x_range)?;
    let y = axis(y_parameter, "--y", &args.y_range)?;
    let plan = map_plan(scenario, &x, &y, targets).map_err(|e| input(format!("the map: {e}")))?;
    let pool = pool(args.threads.threads)?;
    check_directory(&args.output.out, args.output.force).map_err(output)?;
    println!(
        "map of {}: {} × {} = {} runs ({} × {})",
        plan.base().name(),
        x.values.len(),
        y.values.len(),
        plan.len(),
        x_parameter.keyword(),
        y_parameter.keyword()
    );
    let runs: Vec<usize> = (0..plan.len()).collect();
    let (records, _) = run_estimated(&plan, &runs, &pool, args.yes)?;
    let table = records_csv(&plan, &records);
    let map = ResilienceMap::new(&plan, x, y, records);
    let mut overlays = Vec::new();
    match theorem_bounds(plan.base()) {
        Ok(bounds) if bounds.not_applicable.is_none() => {
            for parameter in [x_parameter, y_parameter] {
                let target = target_of(parameter).unwrap_or(Target::All);
                if let Ok(bound) = bounds.bound_for(parameter, target) {
                    overlays.push((parameter, bound));
                }
            }
            if let Ok(bound) = bounds.bound_for(ScheduleParameter::Duration, Target::All)
                && !overlays.iter().any(|(p, _)| *p == ScheduleParameter::Duration)
            {
                overlays.push((ScheduleParameter::Duration, bound));
            }
        }
        Ok(bounds) => println!("theorem bounds: none — {}", bounds.not_applicable.unwrap_or_default()),
        Err(reason) => println!("theorem bounds: none — {reason}"),
    }
    for (parameter, bound) in &overlays {
        println!("theorem bound on the {}: {bound}", parameter.keyword());
    }
    let heat = map.heat_map(&overlays);
    let (converged, diverged, bounded) = map.counts();
    begin_outputs(&args.output.out, args.output.force)?;
    write_atomic(&args.output.out.join("map.csv"), &table.to_csv()).map_err(run_failure)?;
    resilient_plot::write_figure(&heat, &args.output.out.join("map.svg"), &args.output.out.join("map.png"))
        .map_err(run_failure)?;
    let axis_json =
        |axis: &MapAxis| serde_json::json!({ "parameter": axis.parameter.keyword(), "values": axis.values });
    let settings = serde_json::json!({
        "base": scenario_settings(plan.base()),
        "x": axis_json(&map.x),
        "y": axis_json(&map.y),
        "window": args.window,
        "threads": pool.current_num_threads(),
    });
    write_manifest(
        &args.output.out,
        vec![source],
        settings,
        schedule_seeds(plan.base()),
        &["map.csv", "map.svg", "map.png"],
    )?;
    println!("{converged} converged, {diverged} diverged, {bounded} bounded but not converged");
    for note in heat.notes.iter().skip(2) {
        println!("{note}");
    }
    println!("wrote {} (map.csv, map.svg, map.png)", args.output.out.display());
    Ok(ExitCode::SUCCESS)
}
