//! A fuzz test in the normal suite for flag values: `--record`, `--box`, `--max-memory`, `--shard` and generated
//! network names (`network:ring:N…`), from strings near their grammar and from arbitrary text. Each gives a valid
//! value or a message naming the flag; never a panic.

use proptest::prelude::*;
use resilient_cases::networks::NetworkSpec;
use resilient_cli::values::{parse_box, parse_bytes, parse_record};
use resilient_experiments::sweep::Shard;

/// Inputs per test; the five tests of this file feed 5 × CASES inputs together.
const CASES: u32 = 1000;

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        "-?[0-9]{1,4}(\\.[0-9]{1,3})?(e-?[0-9]{1,3})?",
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e400".to_string()),
        Just("".to_string()),
        Just("18446744073709551616".to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn record_lists(text in prop_oneof!["(all|[0-9]{1,3}(, ?[0-9]{0,3}){0,6})", "\\PC{0,20}"], count in 1usize..20) {
        match parse_record(&text, count) {
            Ok(Some(list)) => {
                prop_assert!(list.iter().all(|&i| i < count));
                let mut sorted = list.clone();
                sorted.sort_unstable();
                sorted.dedup();
                prop_assert_eq!(sorted.len(), list.len(), "no subsystem twice");
            }
            Ok(None) => prop_assert_eq!(text.trim(), "all"),
            Err(message) => prop_assert!(message.starts_with("--record: "), "{}", message),
        }
    }

    #[test]
    fn boxes(
        groups in prop::collection::vec(prop::collection::vec((number(), number()), 0..4), 0..5),
        separators in any::<u8>(),
        raw in "\\PC{0,30}",
        orders in prop::collection::vec(1usize..4, 1..5),
    ) {
        let text = if separators % 5 == 0 {
            raw
        } else {
            groups
                .iter()
                .map(|g| g.iter().map(|(a, b)| format!("{a}:{b}")).collect::<Vec<_>>().join(","))
                .collect::<Vec<_>>()
                .join(if separators % 2 == 0 { ";" } else { "," })
        };
        match parse_box(&text, &orders) {
            Ok(boxes) => {
                prop_assert_eq!(boxes.len(), orders.len());
                for (b, &order) in boxes.iter().zip(&orders) {
                    prop_assert_eq!(b.lower().len(), order);
                    for (low, high) in b.lower().iter().zip(b.upper()) {
                        prop_assert!(low.is_finite() && high.is_finite() && low <= high);
                    }
                }
            }
            Err(message) => prop_assert!(message.starts_with("--box `"), "{}", message),
        }
    }

    #[test]
    fn sizes(text in prop_oneof!["[0-9]{0,25}(\\.[0-9]{0,3})? ?(k|K|M|G|T|Ki|Mi|Gi|Ti|B|x|)B?", "\\PC{0,12}"]) {
        match parse_bytes("--max-memory", &text) {
            Ok(bytes) => prop_assert!(bytes >= 1000),
            Err(message) => prop_assert!(message.starts_with("--max-memory: "), "{}", message),
        }
    }

    #[test]
    fn shards(text in prop_oneof!["-?[0-9]{0,22} ?/ ?-?[0-9]{0,22}", "\\PC{0,12}"]) {
        match Shard::parse(&text) {
            Ok(shard) => {
                prop_assert!(1 <= shard.index && shard.index <= shard.count);
                let runs = shard.runs(100);
                prop_assert!(runs.iter().all(|&r| r < 100 && r % shard.count == shard.index - 1));
            }
            Err(error) => prop_assert!(error.to_string().starts_with("--shard must be K/N")),
        }
    }

    #[test]
    fn network_names(
        text in prop_oneof![
            "(ring|grid|random|star):[0-9x]{0,9}(:[0-9.]{0,4})?(:attacked=[0-9.e-]{0,6})?(:seed=[0-9-]{0,22})?",
            "\\PC{0,24}",
        ]
    ) {
        match NetworkSpec::parse(&text) {
            Ok(spec) => {
                // Rings and grids of one subsystem (no neighbours) are networks too (README, Large networks).
                prop_assert!((1..=resilient_cases::networks::MAX_SUBSYSTEMS).contains(&spec.subsystems), "{}", text);
                prop_assert!((0.0..=1.0).contains(&spec.attacked_fraction));
                // Build the small ones all the way.
                if spec.subsystems <= 200 {
                    let name = format!("network:{text}");
                    prop_assert!(resilient_cases::builtin(&name).is_some_and(|s| s.is_ok()), "{}", name);
                }
            }
            Err(message) => prop_assert!(!message.trim().is_empty()),
        }
    }
}
