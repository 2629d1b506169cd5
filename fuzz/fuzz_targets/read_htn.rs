//! Fuzz target: see `harness::read_htn`.
#![no_main]

// Each target uses one entry point of the shared harness.
#[allow(dead_code)]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::read_htn(&String::from_utf8_lossy(data));
});
