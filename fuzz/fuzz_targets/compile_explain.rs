//! Fuzz target: see `harness::compile_explain`.
#![no_main]

// Each target uses one entry point of the shared harness.
#[allow(dead_code)]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|spec: harness::Spec| {
    harness::compile_explain(&spec);
});
