//! Random and truncated inputs never make parsing or checking panic.

mod common;

use htnc::{Hooks, Source};
use proptest::prelude::*;

fn parse_and_check(text: &str) {
    let loaded = htnc::load(vec![Source::new("input.htn", text)], &Hooks::builtin());
    // Rendering must not panic either, whatever the spans.
    let _ = common::rendered(&loaded);
}

/// Tokens of the language, so that random inputs get past the reader often.
fn token() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "(",
        ")",
        "(",
        ")",
        "defdomain",
        "defproblem",
        ":operator",
        ":method",
        ":-",
        ":unordered",
        "!a",
        "m",
        "?x",
        "?_y",
        "and",
        "or",
        "not",
        "forall",
        "assign",
        "call",
        "+",
        "<",
        "1",
        "2.5",
        "\"s t\"",
        "nil",
        "#|",
        "|#",
        ";c\n",
        " ",
        "\n",
    ])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_do_not_panic(text in "\\PC{0,200}") {
        parse_and_check(&text);
    }

    #[test]
    fn random_token_soup_does_not_panic(tokens in prop::collection::vec(token(), 0..80)) {
        parse_and_check(&tokens.join(" "));
    }

    #[test]
    fn truncated_domains_do_not_panic(cut in 0usize..4000, which in 0usize..3) {
        let files = [common::files("domains", "htn"), common::files("tests/cases/ok", "htn")].concat();
        let text = std::fs::read_to_string(&files[which % files.len()]).expect("read");
        let mut end = cut.min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        parse_and_check(&text[..end]);
    }
}
