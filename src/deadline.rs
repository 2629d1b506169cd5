//! Time limits: a timeout becomes a deadline without overflow, however large it is.

use std::time::{Duration, Instant};

/// When a computation must stop, if ever.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Deadline(Option<Instant>);

impl Deadline {
    /// No deadline.
    pub const NONE: Deadline = Deadline(None);

    /// The deadline `timeout` after `start`. A timeout that no clock can add (`Duration::MAX`,
    /// or years past what the platform's `Instant` holds) means no deadline: it would never
    /// pass anyway.
    pub fn after(start: Instant, timeout: Option<Duration>) -> Deadline {
        Deadline(timeout.and_then(|t| start.checked_add(t)))
    }

    /// Whether the deadline has passed.
    pub fn passed(self) -> bool {
        self.0.is_some_and(|d| Instant::now() > d)
    }

    /// Whether there is a deadline at all.
    pub fn is_set(self) -> bool {
        self.0.is_some()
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
