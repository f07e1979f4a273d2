//! Interruptions (Ctrl-C, `kill`, a closed terminal): outputs are written to temporary files and renamed into
//! place, so an interrupted run never leaves a half-written output; this module also removes the temporaries of
//! the writes in progress, so it leaves no stray file either.
//!
//! SIGINT, SIGTERM and SIGHUP are blocked in every thread (before any other thread starts, so the worker threads
//! inherit the mask) and taken by one thread with `sigwait`, which is an ordinary thread: it may lock, allocate and
//! print. It removes the temporaries in progress ([`resilient_output::remove_temporaries`]), says so, and exits
//! with the shell's code for a signal, 128 + the signal number (130 for Ctrl-C, 143 for SIGTERM). A sweep's journal
//! is not a temporary: it stays, and the message says how to resume ([`note_on_interrupt`]).

use std::sync::Mutex;

/// What the interrupt message adds (a sweep's journal and how to resume it).
static NOTE: Mutex<Option<String>> = Mutex::new(None);

/// Adds `note` to the message printed when a signal ends the process.
pub fn note_on_interrupt(note: String) {
    *NOTE.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(note);
}

/// Starts the signal thread. Call first in `main`, before any other thread exists.
#[cfg(unix)]
pub fn install() {
    // SAFETY: plain libc calls on a zeroed, then initialised, signal set owned by this function.
    let set = unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            libc::sigaddset(&mut set, signal);
        }
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        set
    };
    let spawned = std::thread::Builder::new().name("signals".into()).spawn(move || {
        loop {
            let mut signal: libc::c_int = 0;
            // SAFETY: `set` is an initialised signal set; `signal` is a valid out-pointer.
            if unsafe { libc::sigwait(&set, &mut signal) } != 0 {
                continue;
            }
            let removed = resilient_output::remove_temporaries();
            let name = match signal {
                libc::SIGINT => "SIGINT",
                libc::SIGTERM => "SIGTERM",
                _ => "SIGHUP",
            };
            let cleaned = match removed {
                0 => String::new(),
                1 => "; removed 1 unfinished temporary file".to_string(),
                n => format!("; removed {n} unfinished temporary files"),
            };
            let note = NOTE.lock().map(|note| note.clone()).unwrap_or_default();
            let note = note.map(|n| format!("; {n}")).unwrap_or_default();
            eprintln!("\nerror: interrupted by {name}; every output written so far is complete{cleaned}{note}");
            std::process::exit(128 + signal);
        }
    });
    if spawned.is_err() {
        // Without the thread, let the signals end the process as they would have (no cleanup, still no partial file).
        // SAFETY: as above.
        unsafe {
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        }
    }
}

/// Nothing to do where there are no POSIX signals.
#[cfg(not(unix))]
pub fn install() {}
