//! Sweeps: determinism across thread counts, shards merging back byte for byte, bad ranges rejected before any run.

use resilient_test_support::made_up as common;

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use resilient_anomaly::{AnomalySchedule, AnomalyWindow, ReplayMode};
use resilient_cases::PaperScenario;
use resilient_experiments::sweep::{
    Axis, AxisValues, Design, Distribution, Shard, SweepError, SweepFile, SweepMetadata, SweepPlan, Targets,
    merge_shards, records_csv, run_sweep,
};
use resilient_experiments::{ScheduleParameter, Target};
use resilient_model::{NeighbourStates, NetworkBuilder, SubsystemDynamics};
use resilient_simulation::{ClosedLoopSystem, Scenario, ScenarioParameters, SimulationSettings};

fn short_paper(scenario: PaperScenario) -> Scenario {
    let scenario = scenario.scenario();

    scenario
        .modified(|p| {
            p.settings.horizon = 3.5;
            p.settings.integrator = resilient_simulation::IntegratorChoice::Rk4 { dt: 2e-3 };
        })
        .expect("valid settings")
}

fn random_plan() -> SweepPlan {
    let design = Design::Random {
        runs: 12,
        seed: 2024,
        distributions: vec![
            (ScheduleParameter::Duration, Distribution::Uniform(0.3, 0.7)),
            (ScheduleParameter::Delay, Distribution::LogUniform(0.05, 0.3)),
            (ScheduleParameter::Channels, Distribution::Subsets(1, 4)),
        ],
    };
    SweepPlan::new(short_paper(PaperScenario::BoundedDuration), design, Targets::default()).unwrap()
}

fn on_threads(threads: usize, plan: &SweepPlan, runs: &[usize]) -> Vec<u8> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let records = pool.install(|| run_sweep(plan, runs, &())).unwrap();
    records_csv(plan, &records).to_csv()
}

#[test]
fn the_same_seed_gives_the_same_bytes_on_one_and_two_threads() {
    let plan = random_plan();
    let all: Vec<usize> = (0..plan.len()).collect();
    let one = on_threads(1, &plan, &all);
    let two = on_threads(2, &plan, &all);
    assert_eq!(one, two);
    let text = String::from_utf8(one).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "run,duration,delay,channels,converged,diverged_at,diverged_state,end_time,max_abs_state,tail_error,\
         mse1,mse2,mse3,mse4,steps"
    );
    assert_eq!(text.lines().count(), 13);
    // The draws follow the distributions: durations in [0.3, 0.7], delays in [0.05, 0.3], 1–4 distinct channels.
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let duration: f64 = f[1].parse().unwrap();
        let delay: f64 = f[2].parse().unwrap();
        assert!((0.3..=0.7).contains(&duration) && (0.05..=0.3).contains(&delay), "{line}");
        let channels: Vec<usize> = f[3].split(';').map(|c| c.parse().unwrap()).collect();
        assert!(!channels.is_empty() && channels.len() <= 4 && channels.windows(2).all(|p| p[0] < p[1]), "{line}");
        assert!(f[4] == "true" || f[4] == "false");
        // A diverged run has a time and a state, a converged one neither.
        assert_eq!(f[5].is_empty(), f[6].is_empty(), "{line}");
        if f[4] == "true" {
            assert!(f[5].is_empty());
        }
    }
    // A different seed draws different parameters.
    let Design::Random { distributions, .. } = plan.design().clone() else { unreachable!() };
    let other = SweepPlan::new(
        short_paper(PaperScenario::BoundedDuration),
        Design::Random { runs: 12, seed: 2025, distributions },
        Targets::default(),
    )
    .unwrap();
    assert_ne!(other.point(0), plan.point(0));
}

#[test]
fn shards_merge_back_into_the_unsharded_table_byte_for_byte() {
    let plan = random_plan();
    let all: Vec<usize> = (0..plan.len()).collect();
    let whole = on_threads(2, &plan, &all);
    let shards: Vec<(PathBuf, SweepMetadata, resilient_experiments::sweep::SweepTable)> = [3, 1, 2]
        .iter()
        .map(|&k| {
            let shard = Shard { index: k, count: 3 };
            let runs = shard.runs(plan.len());
            let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
            let records = pool.install(|| run_sweep(&plan, &runs, &())).unwrap();
            let table = records_csv(&plan, &records);
            let metadata =
                SweepMetadata::new(&plan, &records, "test".into(), "f".into(), Some(shard), 1, 0.0, String::new());
            // Round trip through text, as `resilient merge` reads the files.
            let table =
                resilient_experiments::sweep::SweepTable::parse(std::str::from_utf8(&table.to_csv()).unwrap(), "x")
                    .unwrap();
            (PathBuf::from(format!("shard{k}")), metadata, table)
        })
        .collect();
    let (metadata, merged) = merge_shards(&shards).unwrap();
    assert_eq!(merged.to_csv(), whole);
    assert_eq!(metadata.runs, 12);
    assert_eq!(metadata.shard, None);
    assert_eq!(metadata.converged + metadata.diverged + metadata.not_converged, 12);
    // A missing shard, a duplicate, or a shard of another sweep is refused.
    let err = merge_shards(&shards[..2]).unwrap_err();
    assert_eq!(err.to_string(), "shards missing: 2/3");
    let mut twice = shards.clone();
    twice[2] = shards[0].clone();
    assert!(merge_shards(&twice).unwrap_err().to_string().contains("shard 3/3 is given twice"));
    let mut foreign = shards.clone();
    foreign[1].1.fingerprint = "g".into();
    assert!(merge_shards(&foreign).unwrap_err().to_string().contains("not shards of the same sweep"));
}

#[test]
fn a_grid_enumerates_every_combination_with_the_last_parameter_fastest() {
    let design = Design::Grid(vec![
        Axis { parameter: ScheduleParameter::Duration, values: AxisValues::Seconds(vec![0.2, 0.4]) },
        Axis {
            parameter: ScheduleParameter::Channels,
            values: AxisValues::Channels(vec![vec![0], vec![1, 2], vec![3]]),
        },
    ]);
    let plan = SweepPlan::new(short_paper(PaperScenario::SufficientResting), design, Targets::default()).unwrap();
    assert_eq!(plan.len(), 6);
    assert_eq!(plan.point(0).duration, Some(0.2));
    assert_eq!(plan.point(2).channels, Some(vec![3]));
    assert_eq!(plan.point(3).duration, Some(0.4));
    assert_eq!(plan.point(4).channels, Some(vec![1, 2]));
    let scenario = plan.scenario(4).unwrap();
    assert!(scenario.schedule().windows().iter().all(|w| w.duration == 0.4 && w.channels == vec![1, 2]));
}

/// A subsystem that counts its evaluations: a run that starts evaluates it.
#[derive(Debug)]
struct Counting(Arc<AtomicUsize>);

impl SubsystemDynamics for Counting {
    fn order(&self) -> usize {
        1
    }
    fn nominal_dynamics(&self, x: &[f64]) -> f64 {
        self.0.fetch_add(1, Ordering::Relaxed);
        -x[0]
    }
    fn model_uncertainty(&self, _x: &[f64], _t: f64) -> f64 {
        0.0
    }
    fn interconnection(&self, _neighbours: &NeighbourStates<'_>) -> f64 {
        0.0
    }
}

#[test]
fn a_bad_range_is_rejected_before_any_run_starts() {
    let evaluations = Arc::new(AtomicUsize::new(0));
    let mut builder = NetworkBuilder::new();
    builder.add_subsystem("counting", Arc::new(Counting(evaluations.clone())), vec![]);
    let system = ClosedLoopSystem::new(
        builder.build().unwrap(),
        vec![resilient_test_support::controllers::plain_controller(common::GAIN)],
        vec![1.0],
    )
    .unwrap();
    let schedule = AnomalySchedule::new(
        vec![AnomalyWindow::replay(0.5, 0.2, 0.1, vec![0]), AnomalyWindow::replay(1.5, 0.2, 0.1, vec![0])],
        ReplayMode::Measurements,
        1,
    )
    .unwrap();
    let base = ScenarioParameters {
        name: "counting".into(),
        description: String::new(),
        system,
        schedule,
        settings: SimulationSettings { horizon: 3.0, ..Default::default() },
    }
    .check()
    .expect("a valid scenario");
    // Durations up to 1.2 s: from 1.0 s on, window 1 grows into window 2 (which starts 1 s after it).
    let file =
        SweepFile::parse("base = \"counting\"\n[grid]\nduration = { from = 0.2, to = 1.2, step = 0.1 }\n").unwrap();
    let (design, targets) = file.design().unwrap();
    let err = SweepPlan::new(base.clone(), design, targets).unwrap_err();
    let SweepError::InvalidRuns { invalid, total, run, .. } = &err else { panic!("{err}") };
    assert_eq!((*invalid, *total, *run), (2, 11, 9));
    let message = err.to_string();
    assert!(message.contains("2 of 11 runs cannot be made, so no run was started"), "{message}");
    assert!(message.contains("run 9 (duration = 1.1)"), "{message}");
    assert!(message.contains("overlap"), "{message}");
    // Out-of-range values are named by their field.
    for (text, fragment) in [
        ("[grid]\nduration = [0.5, -0.1]\n", "grid.duration: durations must be finite and > 0, got -0.1"),
        ("[grid]\ndelay = { from = 0.3, to = 0.1, count = 3 }\n", "grid.delay: the range from 0.3 to 0.1 is empty"),
        ("[grid]\nchannels = [[1, 2]]\n", "grid.channels: channel 2 does not exist"),
        ("[random]\nruns = 0\nduration = { uniform = [0.1, 0.2] }\n", "random.runs: must be between 1"),
        ("[random]\nruns = 5\nresting = { log_uniform = [0, 1] }\n", "log_uniform needs a range above 0"),
        ("[random]\nruns = 5\nchannels = { subsets = [1, 3] }\n", "subset sizes [1, 3] must satisfy"),
        ("[grid]\nresting = [0.5]\nresting_window = 2\n", "window 2 is the last window"),
    ] {
        let file = SweepFile::parse(&format!("base = \"counting\"\n{text}")).unwrap();
        let err = file.design().and_then(|(d, t)| SweepPlan::new(base.clone(), d, t)).unwrap_err();
        assert!(err.to_string().contains(fragment), "{err} should contain {fragment}");
    }
    assert_eq!(evaluations.load(Ordering::Relaxed), 0, "no run may start");
    // The valid part of the range runs (and evaluates the dynamics).
    let file =
        SweepFile::parse("base = \"counting\"\n[grid]\nduration = { from = 0.2, to = 0.9, step = 0.1 }\n").unwrap();
    let (design, targets) = file.design().unwrap();
    let plan = SweepPlan::new(base, design, targets).unwrap();
    assert_eq!(plan.targets().duration, Target::All);
    let records = run_sweep(&plan, &[0, 7], &()).unwrap();
    assert_eq!(records.len(), 2);
    assert!(records.iter().all(|r| r.converged));
    assert!(evaluations.load(Ordering::Relaxed) > 0);
}
