//! Flag values: `--record`, `--box`, `--shard`, `--max-memory` and generated network names
//! (`network:ring:N…`). The first byte picks the parser (and a network size), the rest is the value.
#![no_main]

use libfuzzer_sys::fuzz_target;
use resilient_cli::values::{parse_box, parse_bytes, parse_record};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else { return };
    let Ok(text) = std::str::from_utf8(rest) else { return };
    let count = 1 + (selector >> 3) as usize;
    match selector % 5 {
        0 => match parse_record(text, count) {
            Ok(Some(list)) => assert!(list.iter().all(|&i| i < count)),
            Ok(None) => {}
            Err(message) => assert!(message.starts_with("--record")),
        },
        1 => {
            let orders: Vec<usize> = (0..count).map(|i| 1 + (i * 7 + selector as usize) % 4).collect();
            match parse_box(text, &orders) {
                Ok(boxes) => {
                    assert_eq!(boxes.len(), orders.len());
                    for (b, &order) in boxes.iter().zip(&orders) {
                        assert_eq!(b.lower().len(), order);
                    }
                }
                Err(message) => assert!(message.starts_with("--box")),
            }
        }
        2 => match resilient_experiments::sweep::Shard::parse(text) {
            Ok(shard) => {
                assert!(1 <= shard.index && shard.index <= shard.count);
                let runs = shard.runs(1000);
                assert!(runs.iter().all(|&r| r < 1000 && r % shard.count == shard.index - 1));
            }
            Err(error) => assert!(!error.to_string().is_empty()),
        },
        3 => match resilient_cases::networks::NetworkSpec::parse(text) {
            Ok(spec) => {
                // Build the small ones (a network of 2·10⁶ pendulums is valid, but takes a while).
                if text.len() < 40 {
                    let name = format!("network:{text}");
                    if let Some(Ok(scenario)) = small(&name) {
                        assert!(scenario.system.network().len() >= 2);
                    }
                }
                let _ = spec;
            }
            Err(message) => assert!(!message.is_empty()),
        },
        _ => {
            if let Err(message) = parse_bytes("--max-memory", text) {
                assert!(message.starts_with("--max-memory"));
            }
        }
    }
});

/// Builds a generated network only when it has at most 500 subsystems.
fn small(name: &str) -> Option<Result<resilient_simulation::Scenario, String>> {
    let spec = resilient_cases::networks::NetworkSpec::parse(name.strip_prefix("network:")?).ok()?;
    if spec.subsystems > 500 {
        return None;
    }
    resilient_cases::builtin(name)
}
