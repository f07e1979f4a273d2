//! A schedule and its resting times round-trip through the file format: a random valid schedule (any kind, any
//! channels, windows that may overlap in time on different channels), written as a scenario file's `[[anomaly]]`
//! blocks with the shortest decimal text of each number, loads back to the same windows — start, duration,
//! channels, kind and every kind parameter bit for bit — and the same resting times. Periodic generators load to
//! exactly `first_start + k·(duration + resting_time)`.

use std::fmt::Write as _;
use std::sync::Arc;

use proptest::prelude::*;
use resilient_anomaly::{
    AnomalyKind, AnomalySchedule, AnomalyWindow, Bias, ComponentValues, Hold, Noise, PacketDrop, Ramp, Replay,
    ReplayMode, Scale,
};
use resilient_scenario::load_str;

/// A generated window: start, duration, 0-based channels, kind.
#[derive(Debug, Clone)]
struct Window {
    start: f64,
    duration: f64,
    channels: Vec<usize>,
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    Replay(f64),
    Hold,
    Drop { probability: f64, period: f64, seed: u64 },
    Bias(Vec<f64>),
    Ramp(Vec<f64>),
    Scale(Vec<f64>),
    Noise { deviations: Vec<f64>, period: f64, seed: u64 },
}

/// Per-state values: one for every state, or (`per_state`) one per state when every channel has that order.
fn values(raw: &[f64], order: Option<usize>, per_state: bool) -> Vec<f64> {
    match order {
        Some(n) if per_state => raw.iter().cycle().take(n).copied().collect(),
        _ => vec![raw[0]],
    }
}

fn kind_strategy() -> impl Strategy<Value = (u8, Vec<f64>, f64, f64, u64, bool)> {
    (
        0u8..7,
        prop::collection::vec(-50.0f64..50.0, 1..4),
        1e-3f64..2.0,
        0.0f64..=1.0,
        0u64..=(1u64 << 53),
        any::<bool>(),
    )
}

fn network_strategy() -> impl Strategy<Value = Vec<usize>> {
    prop::collection::vec(1usize..4, 1..6)
}

type RawWindow = (f64, f64, Vec<bool>, (u8, Vec<f64>, f64, f64, u64, bool));

fn windows_strategy() -> impl Strategy<Value = Vec<RawWindow>> {
    prop::collection::vec((0.0f64..50.0, 1e-3f64..5.0, prop::collection::vec(any::<bool>(), 6), kind_strategy()), 1..10)
}

/// Keeps the windows that overlap no earlier kept window on a shared channel.
fn build(orders: &[usize], raw: Vec<RawWindow>) -> Vec<Window> {
    let mut kept: Vec<Window> = Vec::new();
    for (start, duration, mask, (kind, numbers, positive, probability, seed, per_state)) in raw {
        let mut channels: Vec<usize> = (0..orders.len()).filter(|&c| mask[c]).collect();
        if channels.is_empty() {
            channels.push(0);
        }
        let overlaps = kept.iter().any(|w| {
            w.channels.iter().any(|c| channels.contains(c))
                && start < w.start + w.duration
                && w.start < start + duration
        });
        if overlaps {
            continue;
        }
        let first = orders[channels[0]];
        let order = channels.iter().all(|&c| orders[c] == first).then_some(first);
        let kind = match kind {
            0 => Kind::Replay(positive),
            1 => Kind::Hold,
            2 => Kind::Drop { probability, period: positive, seed },
            3 => Kind::Bias(values(&numbers, order, per_state)),
            4 => Kind::Ramp(values(&numbers, order, per_state)),
            5 => Kind::Scale(values(&numbers, order, per_state)),
            _ => Kind::Noise {
                deviations: values(&numbers, order, per_state).iter().map(|v| v.abs()).collect(),
                period: positive,
                seed,
            },
        };
        kept.push(Window { start, duration, channels, kind });
    }
    kept
}

fn engine_kind(kind: &Kind) -> Arc<dyn AnomalyKind> {
    match kind {
        Kind::Replay(delay) => Arc::new(Replay { delay: *delay }),
        Kind::Hold => Arc::new(Hold),
        Kind::Drop { probability, period, seed } => {
            Arc::new(PacketDrop { probability: *probability, period: *period, seed: *seed })
        }
        Kind::Bias(v) => Arc::new(Bias { offsets: ComponentValues(v.clone()) }),
        Kind::Ramp(v) => Arc::new(Ramp { rates: ComponentValues(v.clone()) }),
        Kind::Scale(v) => Arc::new(Scale { gains: ComponentValues(v.clone()) }),
        Kind::Noise { deviations, period, seed } => {
            Arc::new(Noise { deviations: ComponentValues(deviations.clone()), period: *period, seed: *seed })
        }
    }
}

/// `[a, b]` with the shortest text that reads back as the same f64.
fn list(values: &[f64]) -> String {
    format!("[{}]", values.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(", "))
}

fn scalar_or_list(values: &[f64], as_list: bool) -> String {
    if values.len() == 1 && !as_list { format!("{:?}", values[0]) } else { list(values) }
}

/// The scenario file: one subsystem per order, one `[[anomaly]]` block per window.
fn write_file(orders: &[usize], windows: &[Window], mode: ReplayMode, style: u64) -> String {
    let mut text = String::new();
    if mode == ReplayMode::Controller {
        text.push_str("replay = \"controller\"\n");
    }
    for (i, &order) in orders.iter().enumerate() {
        let zeros = vec!["0"; order].join(", ");
        writeln!(
            text,
            "[[subsystem]]\nname = \"s{i}\"\norder = {order}\ninitial_state = [{zeros}]\ngain = 2\nnominal = \"0\"\n"
        )
        .unwrap();
    }
    let mut horizon: f64 = 1.0;
    for (h, w) in windows.iter().enumerate() {
        let bit = |k: u32| (style >> ((h as u32 * 3 + k) % 64)) & 1 == 1;
        horizon = horizon.max(w.start + w.duration + 1.0);
        text.push_str("[[anomaly]]\n");
        if bit(0) {
            writeln!(text, "start = {:?}", w.start).unwrap();
        } else {
            writeln!(text, "starts = [{:?}]", w.start).unwrap();
        }
        writeln!(text, "duration = {:?}", w.duration).unwrap();
        let channels: Vec<String> =
            w.channels.iter().map(|&c| if bit(1) { format!("\"s{c}\"") } else { format!("{}", c + 1) }).collect();
        if w.channels.len() == orders.len() && bit(2) {
            text.push_str("channels = \"all\"\n");
        } else {
            writeln!(text, "channels = [{}]", channels.join(", ")).unwrap();
        }
        match &w.kind {
            Kind::Replay(delay) => {
                if bit(2) {
                    text.push_str("kind = \"replay\"\n");
                }
                writeln!(text, "delay = {delay:?}").unwrap();
            }
            Kind::Hold => text.push_str("kind = \"hold\"\n"),
            Kind::Drop { probability, period, seed } => {
                writeln!(text, "kind = \"drop\"\nprobability = {probability:?}\nperiod = {period:?}\nseed = {seed}")
                    .unwrap()
            }
            Kind::Bias(v) => writeln!(text, "kind = \"bias\"\noffset = {}", scalar_or_list(v, bit(0))).unwrap(),
            Kind::Ramp(v) => writeln!(text, "kind = \"ramp\"\nrate = {}", scalar_or_list(v, bit(0))).unwrap(),
            Kind::Scale(v) => writeln!(text, "kind = \"scale\"\ngain = {}", scalar_or_list(v, bit(0))).unwrap(),
            Kind::Noise { deviations, period, seed } => writeln!(
                text,
                "kind = \"noise\"\ndeviation = {}\nperiod = {period:?}\nseed = {seed}",
                scalar_or_list(deviations, bit(0))
            )
            .unwrap(),
        }
        text.push('\n');
    }
    writeln!(text, "[simulation]\nintegrator = \"dp5\"\nhorizon = {horizon:?}").unwrap();
    text
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

fn assert_same_schedule(expected: &AnomalySchedule, loaded: &AnomalySchedule, text: &str) -> Result<(), TestCaseError> {
    prop_assert_eq!(expected.windows().len(), loaded.windows().len(), "{}", text);
    prop_assert_eq!(expected.replay_mode(), loaded.replay_mode());
    for (e, l) in expected.windows().iter().zip(loaded.windows()) {
        prop_assert!(same(e.start, l.start), "start {} vs {}\n{}", e.start, l.start, text);
        prop_assert!(same(e.duration, l.duration), "duration {} vs {}\n{}", e.duration, l.duration, text);
        prop_assert_eq!(&e.channels, &l.channels, "{}", text);
        prop_assert_eq!(e.kind.name(), l.kind.name());
        let (pe, pl) = (e.kind.parameters(), l.kind.parameters());
        prop_assert_eq!(pe.len(), pl.len(), "{:?} vs {:?}", pe, pl);
        for ((ne, ve), (nl, vl)) in pe.iter().zip(&pl) {
            prop_assert_eq!(ne, nl);
            prop_assert!(same(*ve, *vl), "{} = {} vs {}\n{}", ne, ve, vl, text);
        }
    }
    let (re, rl) = (expected.resting_times(), loaded.resting_times());
    prop_assert_eq!(re.len(), rl.len());
    for (a, b) in re.iter().zip(&rl) {
        prop_assert!(same(*a, *b), "resting time {} vs {}", a, b);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn schedules_round_trip_through_scenario_files(
        orders in network_strategy(),
        raw in windows_strategy(),
        controller in any::<bool>(),
        style in any::<u64>(),
    ) {
        let windows = build(&orders, raw);
        let mode = if controller && windows.iter().any(|w| matches!(w.kind, Kind::Replay(_))) {
            ReplayMode::Controller
        } else {
            ReplayMode::Measurements
        };
        let engine: Vec<AnomalyWindow> = windows
            .iter()
            .map(|w| AnomalyWindow { start: w.start, duration: w.duration, channels: w.channels.clone(), kind: engine_kind(&w.kind) })
            .collect();
        let expected = AnomalySchedule::new(engine, mode, orders.len()).expect("the generated schedule is valid");
        let text = write_file(&orders, &windows, mode, style);
        let file = load_str(&text, "roundtrip.toml").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        assert_same_schedule(&expected, file.scenario.schedule(), &text)?;
    }

    #[test]
    fn periodic_generators_load_to_exact_products(
        first in 0.0f64..10.0,
        duration in 1e-3f64..2.0,
        resting in 0.0f64..3.0,
        count in 1usize..40,
        delay in 1e-3f64..1.0,
    ) {
        let text = format!(
            "[[subsystem]]\nname = \"a\"\norder = 1\ninitial_state = [0]\ngain = 2\nnominal = \"0\"\n\n\
             [[anomaly]]\nfirst_start = {first:?}\ncount = {count}\nresting_time = {resting:?}\nduration = {duration:?}\n\
             delay = {delay:?}\nchannels = [1]\n\n[simulation]\nintegrator = \"dp5\"\nhorizon = {:?}\n",
            first + count as f64 * (duration + resting) + 1.0
        );
        let file = load_str(&text, "periodic.toml").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        let windows = file.scenario.schedule().windows();
        prop_assert_eq!(windows.len(), count);
        let period = duration + resting;
        for (k, w) in windows.iter().enumerate() {
            prop_assert!(same(w.start, first + k as f64 * period), "window {}: {} vs {}", k, w.start, first + k as f64 * period);
            prop_assert!(same(w.duration, duration));
            prop_assert!(same(w.delay().unwrap(), delay));
        }
        for (k, r) in file.scenario.schedule().resting_times().iter().enumerate() {
            let expected = (first + (k + 1) as f64 * period) - (first + k as f64 * period + duration);
            prop_assert!(same(*r, expected), "resting time {}: {} vs {}", k, r, expected);
            prop_assert!((r - resting).abs() <= 1e-9 * (1.0 + first + count as f64 * period), "{} vs {}", r, resting);
        }
    }
}
