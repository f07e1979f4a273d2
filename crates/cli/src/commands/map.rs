//! `resilient map`: a resilience map over two schedule parameters.

use std::process::ExitCode;

use resilient_experiments::map::{MapAxis, ResilienceMap, default_range, linspace, map_plan};
use resilient_experiments::sweep::journal::SweepIdentity;
use resilient_experiments::sweep::{SweepError, Targets, fingerprint, records_csv};
use resilient_experiments::{ScheduleParameter, Target};
use resilient_output::{scenario_settings, schedule_seeds, write_atomic};

use crate::cli::MapArgs;
use crate::commands::parallel::{pool, run_estimated};
use crate::commands::resume::{IDENTITY_KEY, Prepared, Resumable, decisive_settings};
use crate::commands::theorem_bounds;
use crate::commands::threshold::{parameter, window};
use crate::commands::write_manifest;
use crate::failure::{Failure, input, run as run_failure};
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
    let plan = map_plan(scenario, &x, &y, targets).map_err(|e| map_failure(e, &x, &y))?;
    let pool = pool(args.threads.threads)?;
    let axis_json =
        |axis: &MapAxis| serde_json::json!({ "parameter": axis.parameter.keyword(), "values": axis.values });
    let base_settings = scenario_settings(plan.base());
    // The map's definition: the scenario (by its bytes when read from a file), the axes, the window.
    let definition = serde_json::json!({
        "scenario": source.sha256.clone().unwrap_or_else(|| source.name.clone()),
        "x": axis_json(&x),
        "y": axis_json(&y),
        "window": args.window,
    });
    let identity = SweepIdentity::new(
        &plan,
        format!("map of {} ({} × {})", source.name, x_parameter.keyword(), y_parameter.keyword()),
        fingerprint(&[definition.to_string().as_bytes(), env!("CARGO_PKG_VERSION").as_bytes()]),
        &decisive_settings(plan.base(), source.sha256.as_deref()),
        None,
    );
    let mut resumable = match Resumable::prepare(&args.output, &plan, identity.clone())? {
        Prepared::Run(resumable) => resumable,
        Prepared::Finished(message) => {
            println!("{message}");
            return Ok(ExitCode::SUCCESS);
        }
    };
    println!(
        "map of {}: {} × {} = {} runs ({} × {})",
        plan.base().name(),
        x.values.len(),
        y.values.len(),
        plan.len(),
        x_parameter.keyword(),
        y_parameter.keyword()
    );
    if let Some(note) = resumable.note() {
        println!("{note}");
    }
    let runs: Vec<usize> = (0..plan.len()).collect();
    let remaining = resumable.remaining(&runs);
    let (new, _) = run_estimated(&plan, &remaining, &pool, args.yes, &resumable)?;
    let resumed = resumable.resumed();
    let records = resumable.all_records(new);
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
    let dir = args.output.directory();
    resumable.begin_outputs()?;
    write_atomic(&dir.join("map.csv"), &table.to_csv()).map_err(run_failure)?;
    resilient_plot::write_figure(&heat, &dir.join("map.svg"), &dir.join("map.png")).map_err(run_failure)?;
    let settings = serde_json::json!({
        "base": base_settings,
        "x": axis_json(&map.x),
        "y": axis_json(&map.y),
        "window": args.window,
        "threads": pool.current_num_threads(),
        "resumed": resumed,
        IDENTITY_KEY: identity,
    });
    write_manifest(dir, vec![source], settings, schedule_seeds(plan.base()), &["map.csv", "map.svg", "map.png"])?;
    resumable.finish();
    let from_journal = if resumed > 0 { format!(" ({resumed} runs from the journal)") } else { String::new() };
    println!("{converged} converged, {diverged} diverged, {bounded} bounded but not converged{from_journal}");
    for note in heat.notes.iter().skip(2) {
        println!("{note}");
    }
    println!("wrote {} (map.csv, map.svg, map.png)", dir.display());
    Ok(ExitCode::SUCCESS)
}

/// A map that cannot be made, in the CLI's spelling: an axis' values are its `--x-range` or `--y-range` (the plan
/// names them `map.x_values` or, as the sweep's, `grid.PARAMETER`), the axes themselves `--x`, `--y`.
fn map_failure(error: SweepError, x: &MapAxis, y: &MapAxis) -> Failure {
    if let SweepError::Field { field, message, .. } = &error {
        for (axis, name) in [(x, "x"), (y, "y")] {
            let parameter = axis.parameter.keyword();
            if field == &format!("grid.{parameter}") || field == &format!("map.{name}_values") {
                return input(format!("--{name}-range ({parameter}): {message}"));
            }
            if field == &format!("map.{name}") {
                return input(format!("--{name}: {message}"));
            }
        }
    }
    input(format!("the map: {error}"))
}
