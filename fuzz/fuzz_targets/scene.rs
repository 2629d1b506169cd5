//! Fuzz target: see `harness::scene`.
#![no_main]

// Each target uses one entry point of the shared harness.
#[allow(dead_code)]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::scene(&String::from_utf8_lossy(data));
});
