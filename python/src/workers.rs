//! Worker threads: the rayon pool of `threads=`, and work that Ctrl-C can stop while the calling thread waits.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, channel};

use crate::errors::{Failure, input, keyword, panic_message};
use crate::run::{Interrupt, SIGNAL_POLL};

/// The most worker threads `threads=` may ask for.
const MAX_THREADS: i64 = 1024;

/// A rayon pool of `threads` workers (default: one per core).
pub fn pool(threads: Option<i64>) -> Result<rayon::ThreadPool, Failure> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if !(1..=MAX_THREADS).contains(&n) {
            return Err(input(format!("{} must be between 1 and {MAX_THREADS}, got {n}", keyword("threads"))));
        }
        builder = builder.num_threads(n as usize);
    }
    builder.build().map_err(|e| Failure::Run(format!("cannot start the worker threads: {e}")))
}

/// Runs `work` on a thread of its own while this thread waits and asks Python for signals; when a handler raises
/// (Ctrl-C), sets `cancel` — which `work` watches — and waits for it to stop. A panic in `work` is an internal
/// error. Returns what `work` returned and the interrupt, which holds the exception of a handler that raised.
pub fn interruptible<T: Send>(cancel: &AtomicBool, work: impl FnOnce() -> T + Send) -> (Result<T, Failure>, Interrupt) {
    std::thread::scope(|scope| {
        let (done, finished) = channel();
        let worker = scope.spawn(move || {
            let result = catch_unwind(AssertUnwindSafe(work));
            // The receiver waits until this arrives (or the sender is dropped).
            let _ = done.send(());
            result
        });
        let mut interrupt = Interrupt::new();
        while let Err(RecvTimeoutError::Timeout) = finished.recv_timeout(SIGNAL_POLL) {
            if interrupt.poll() {
                cancel.store(true, Ordering::SeqCst);
            }
        }
        let result = match worker.join() {
            Ok(Ok(value)) => Ok(value),
            Ok(Err(payload)) | Err(payload) => Err(Failure::Internal(panic_message(payload.as_ref()))),
        };
        (result, interrupt)
    })
}
