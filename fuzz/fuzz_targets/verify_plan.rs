//! Fuzz target: see `harness::verify_plan`.
#![no_main]

// Each target uses one entry point of the shared harness.
#[allow(dead_code)]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    harness::verify_plan(&String::from_utf8_lossy(data));
});
