//! Time limits: a timeout becomes a deadline without overflow, however large it is; and
//! interruption, for embedders whose user can press Ctrl-C.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// How many times [`interrupt`] was called: a deadline made before the last call has passed.
static INTERRUPTS: AtomicU64 = AtomicU64::new(0);

/// Makes every deadline made so far pass (except [`Deadline::NONE`]), so that every running
/// computation stops soon and reports what it found. The Python bindings call it on Ctrl-C;
/// a signal is process-wide, and so is this.
pub fn interrupt() {
    INTERRUPTS.fetch_add(1, Ordering::Relaxed);
}

/// How many interruptions there have been: a caller that compares this before and after a
/// computation knows whether the computation was interrupted.
pub fn interruptions() -> u64 {
    INTERRUPTS.load(Ordering::Relaxed)
}

/// A time limit of `seconds`: finite and at least 0, else `None`. A limit too large for a
/// `Duration` is `Duration::MAX`, which [`Deadline::after`] reads as no deadline, since no clock
/// would ever reach it.
pub fn timeout(seconds: f64) -> Option<Duration> {
    (seconds.is_finite() && seconds >= 0.0).then(|| Duration::try_from_secs_f64(seconds).unwrap_or(Duration::MAX))
}

/// When a computation must stop, if ever.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Deadline {
    at: Option<Instant>,
    /// The interruption count when it was made; `None`: it cannot be interrupted.
    epoch: Option<u64>,
}

impl Deadline {
    /// No deadline, not even an interruption (for work that must finish once begun).
    pub const NONE: Deadline = Deadline { at: None, epoch: None };

    /// The deadline `timeout` after `start`, or at the next [`interrupt`]. A timeout that no
    /// clock can add (`Duration::MAX`, or years past what the platform's `Instant` holds) means
    /// no time limit: it would never pass anyway.
    pub fn after(start: Instant, timeout: Option<Duration>) -> Deadline {
        Deadline { at: timeout.and_then(|t| start.checked_add(t)), epoch: Some(interruptions()) }
    }

    /// Whether the deadline has passed.
    pub fn passed(self) -> bool {
        self.epoch.is_some_and(|e| e != interruptions()) || self.at.is_some_and(|d| Instant::now() > d)
    }

    /// Whether there is a time limit at all.
    pub fn is_set(self) -> bool {
        self.at.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn any_timeout_is_a_deadline_or_none_and_never_a_panic() {
        let now = Instant::now();
        for t in [Duration::ZERO, Duration::from_secs(1), Duration::from_secs(u64::MAX), Duration::MAX] {
            let d = Deadline::after(now, Some(t));
            assert!(!d.is_set() || t < Duration::from_secs(u64::MAX / 2));
            let _ = d.passed();
        }
        assert!(Deadline::after(now, Some(Duration::ZERO)).is_set());
        assert!(!Deadline::after(now, None).is_set());
    }
}
