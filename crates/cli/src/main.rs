//! `resilient`: resilient distributed control of interconnected systems under network anomalies.

mod cli;
mod commands;
mod failure;
mod internal_error;
mod memory;
mod overrides;
mod scenarios;
mod signals;

use std::process::ExitCode;

use clap::Parser;

#[global_allocator]
static ALLOCATOR: memory::CountingAllocator = memory::CountingAllocator;

fn main() -> ExitCode {
    // Die quietly when the reader of stdout goes away (`resilient simulate … | head`), as Unix tools do, instead of
    // panicking on the failed write.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    signals::install();
    let arguments = cli::Cli::parse();
    internal_error::install();
    match commands::run(arguments) {
        Ok(code) => code,
        Err(failure) => {
            eprintln!("error: {failure}");
            failure.exit_code()
        }
    }
}
