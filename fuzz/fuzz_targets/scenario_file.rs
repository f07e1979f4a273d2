//! Scenario files: any text either becomes a valid scenario (whose `check` report can be printed) or one error that
//! names the file. Never a panic, never an abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match resilient_scenario::load_str(text, "fuzz.toml") {
        Ok(file) => {
            assert!(!file.report().is_empty());
            let _ = file.warnings();
        }
        Err(error) => {
            let message = error.to_string();
            assert!(message.starts_with("fuzz.toml"), "{message}");
            assert!(!error.message.is_empty(), "{message}");
        }
    }
});
