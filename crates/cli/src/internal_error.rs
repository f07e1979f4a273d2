//! A panic is a bug, and is reported as one: one `error: internal error: …` line that names the command and the
//! place in the source, asks for a report, and exits with code 70 (`EX_SOFTWARE` of sysexits.h). The raw backtrace
//! is printed only when `RUST_BACKTRACE` is set. Outputs stay atomic, as on a signal: the temporaries of the writes in
//! progress are removed (see [`resilient_output::remove_temporaries`]).

/// The exit code of an internal error (sysexits' `EX_SOFTWARE`).
pub const EXIT_CODE: i32 = 70;

/// Test hook: `RESILIENT_INJECT_PANIC=start` makes the command panic as it starts (`write`: while an output is
/// being written, see [`resilient_output::write_atomic_with`]), so that the tests can see a panic reported.
pub const INJECT: &str = "RESILIENT_INJECT_PANIC";

/// Replaces the default panic message (a `thread 'main' panicked at …` paragraph) by one report line.
pub fn install() {
    std::panic::set_hook(Box::new(|info| {
        let command = std::env::args().nth(1).map_or_else(|| "resilient".to_string(), |c| format!("resilient {c}"));
        let place =
            info.location().map_or_else(String::new, |l| format!(" at {}:{}:{}", l.file(), l.line(), l.column()));
        let payload = info.payload();
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_string());
        let removed = resilient_output::remove_temporaries();
        let cleaned = match removed {
            0 => String::new(),
            1 => " (1 unfinished temporary file removed)".to_string(),
            n => format!(" ({n} unfinished temporary files removed)"),
        };
        eprintln!(
            "error: internal error: `{command}` panicked{place}: {message}; this is a bug in resilient {}, please \
             report it with the command line and its input files{cleaned}",
            env!("CARGO_PKG_VERSION")
        );
        if std::env::var_os("RUST_BACKTRACE").is_some_and(|v| v != "0") {
            eprintln!("{}", std::backtrace::Backtrace::force_capture());
        }
        std::process::exit(EXIT_CODE);
    }));
    if std::env::var(INJECT).is_ok_and(|v| v == "start") {
        panic!("{INJECT}=start");
    }
}
