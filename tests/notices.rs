//! A test that skips for want of the shared corpora says so where a user sees it, although
//! libtest hides what passing tests print.

mod common;

#[test]
fn skips_without_the_corpora() {
    // With the corpora present this test simply runs; the next test runs it without them.
    let _ = common::corpora("baxter");
}

#[test]
fn a_skip_notice_reaches_the_terminal() {
    let me = std::env::current_exe().expect("the test binary");
    let out = std::process::Command::new(me)
        .args(["--exact", "skips_without_the_corpora"])
        .env("HTNC_CORPORA", "/nonexistent/htnc-corpora")
        .output()
        .expect("run");
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("NOTICE: skipping: corpus folder /nonexistent/htnc-corpora/baxter"), "{stderr}");
}
