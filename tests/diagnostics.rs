//! Rendering diagnostics: any line length, one column rule (characters) in text and JSON.

mod common;

use htnc::diagnostics::{Style, render, to_json};
use htnc::{Hooks, Source};
use proptest::prelude::*;

/// Inputs whose only error sits at the end of a very long line, for every command that reads
/// a domain or problem file.
#[test]
fn errors_on_very_long_lines_render_in_every_command() {
    let dir = common::scratch("long-lines");
    let long = [
        ("unclosed-comments", "#| ".repeat(100_000)),
        ("spaces-then-close", format!("{})", " ".repeat(70_000))),
        (
            "long-symbol",
            format!("(defdomain d ((:operator (!{} ) () () ()) (:method (m) () ((!x))))", "a".repeat(80_000)),
        ),
    ];
    for (name, text) in &long {
        let path = dir.join(format!("{name}.htn"));
        std::fs::write(&path, text).expect("write");
        let p = path.to_str().expect("utf-8 path");
        for args in [
            vec!["check", p],
            vec!["compile", p, "--emit", "planner"],
            vec!["plan", p, p],
            vec!["explain", p, "examples/blocks-tower.json"],
            vec!["generate", p, p, "--count", "1", "-o", "/dev/null"],
        ] {
            let run = common::htnc(&args);
            assert_eq!(run.code, 1, "{name}: htnc {}: {}", args[0], run.stderr);
            assert!(run.stderr.contains("htnc::"), "{name}: htnc {}: no diagnostic code: {}", args[0], run.stderr);
            assert!(run.stderr.lines().all(|l| l.len() < 600), "{name}: htnc {}: unclipped line", args[0]);
        }
    }
}

/// `[file:LINE:COLUMN]` of every rendered diagnostic.
fn text_positions(rendered: &str) -> Vec<(usize, usize)> {
    rendered
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix(",-[")?.strip_suffix(']').map(str::to_string))
        .map(|loc| {
            let mut parts = loc.rsplitn(3, ':');
            let column = parts.next().and_then(|c| c.parse().ok()).expect("column");
            let line = parts.next().and_then(|c| c.parse().ok()).expect("line");
            (line, column)
        })
        .collect()
}

#[test]
fn text_and_json_count_columns_the_same_way_after_non_ascii_text() {
    let text = "; Größe, Maße, 東京, emoji 🤖\n(defdomain d ((:operator (!ü ?ß) ((höhe ?ß)) () ()) (:method (m) () ((!ü 1 2) (!nö)))))\n\u{feff}(défproblem)";
    let source = Source::new("nonascii.htn", text);
    let loaded = htnc::load(vec![source.clone()], &Hooks::builtin());
    assert!(loaded.diagnostics.len() >= 3, "{}", common::rendered(&loaded));
    for (_, d) in &loaded.diagnostics {
        let rendered = render(d, &source, Style::PLAIN);
        let json = to_json(d, &source);
        let primary = &json["labels"][0]["start"];
        let want = (primary["line"].as_u64().unwrap() as usize, primary["column"].as_u64().unwrap() as usize);
        assert_eq!(text_positions(&rendered).first(), Some(&want), "{rendered}\n{json}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Whatever the lines and spans, rendering returns text (labels past the end included).
    #[test]
    fn rendering_never_panics(
        lines in prop::collection::vec((0usize..90_000, "[a-zé東 ]{0,3}"), 1..4),
        start in 0usize..300_000,
        len in 0usize..100_000,
    ) {
        let text: String = lines.iter().map(|(n, s)| format!("{}{s}\n", "x".repeat(*n))).collect();
        let mut at = start.min(text.len());
        while !text.is_char_boundary(at) { at -= 1; }
        let mut end = (at + len).min(text.len());
        while !text.is_char_boundary(end) { end -= 1; }
        let e = htnc::syntax::SyntaxError::StrayClose { span: htnc::source::Span::new(at, end) };
        let out = render(&e, &Source::new("p", text.as_str()), Style::PLAIN);
        prop_assert!(out.contains("unexpected"));
    }
}
