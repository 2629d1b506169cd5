//! Running htnc without the GIL, interruptible by Ctrl-C.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::Duration;

use htnc::deadline;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;

/// How often a waiting call looks for a signal (Ctrl-C) to handle.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a scoped thread with the GIL released, while this thread waits and runs
/// Python's signal handlers every 50 ms. When a handler raises (Ctrl-C's `KeyboardInterrupt`),
/// every htnc deadline is made to pass, the work stops at its next check, and the exception
/// is raised here. A call that another thread's Ctrl-C stopped raises `KeyboardInterrupt` too,
/// rather than return what it found as if its time had run out.
pub fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    let before = deadline::interruptions();
    let (outcome, signal) = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = channel();
            scope.spawn(move || {
                let _ = tx.send(catch_unwind(AssertUnwindSafe(work)));
            });
            let mut signal = None;
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(outcome) => return (Some(outcome), signal),
                    Err(RecvTimeoutError::Disconnected) => return (None, signal),
                    Err(RecvTimeoutError::Timeout) if signal.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            deadline::interrupt();
                            signal = Some(e);
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    if deadline::interruptions() != before {
        return Err(PyKeyboardInterrupt::new_err("interrupted"));
    }
    match outcome {
        Some(Ok(v)) => Ok(v),
        Some(Err(panic)) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(PyRuntimeError::new_err(format!("htnc panicked (a bug; please report it): {what}")))
        }
        None => Err(PyRuntimeError::new_err("htnc's worker thread ended without an answer (a bug; please report it)")),
    }
}
