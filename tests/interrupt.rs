//! `deadline::interrupt` is process-wide, so its test has a process (a test binary) of its own:
//! in the library's unit tests it would stop every explanation running beside it. The Python
//! package's tests interrupt a real explanation with Ctrl-C (`python/tests/test_interrupt.py`).

use std::time::Instant;

use htnc::deadline::{Deadline, interrupt, interruptions};

#[test]
fn an_interruption_passes_every_deadline_made_before_it_but_none() {
    let before = Deadline::after(Instant::now(), None);
    let count = interruptions();
    assert!(!before.passed());
    interrupt();
    assert_eq!(interruptions(), count + 1);
    assert!(before.passed());
    assert!(!Deadline::NONE.passed());
    assert!(!Deadline::after(Instant::now(), None).passed());
}
