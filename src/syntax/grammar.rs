//! `grammar/htn.pest` as the definition of the surface syntax: the reader (`sexp`) must give
//! the very trees and errors that a parser generated from the grammar gives, on the repository's
//! files, on the shared corpora and on random texts made of the grammar's hard cases.

use pest::Parser as _;
use pest_derive::Parser;
use proptest::prelude::*;

use super::error::SyntaxError;
use super::scan::MAX_NESTING;
use super::sexp::{Arena, Sexp, SexpKind, atom, parse_sexps, scanned, unescape};
use crate::source::{Span, canonical};

#[derive(Parser)]
#[grammar = "../grammar/htn.pest"]
struct HtnParser;

/// The grammar's reading of a text: pest's parse tree converted as the reader builds its own.
fn grammar_sexps<'a>(text: &'a str, arena: &'a Arena, errors: &mut Vec<SyntaxError>) -> Vec<Sexp<'a>> {
    // The pre-scan guards pest's recursion and its backtracking on an unclosed `#|`.
    let Some(text) = scanned(text, errors) else { return Vec::new() };
    let file = HtnParser::parse(Rule::file, text).expect("the grammar accepts every text").next();
    file.into_iter().flat_map(|file| file.into_inner()).filter_map(|pair| convert(pair, arena, errors)).collect()
}

fn convert<'a>(
    pair: pest::iterators::Pair<'a, Rule>,
    arena: &'a Arena,
    errors: &mut Vec<SyntaxError>,
) -> Option<Sexp<'a>> {
    let s = pair.as_span();
    let span = Span::new(s.start(), s.end());
    let opening = |width: usize| Span::new(s.start(), s.start() + width);
    let kind = match pair.as_rule() {
        Rule::list => {
            let mut items = Vec::new();
            for inner in pair.into_inner() {
                if inner.as_rule() != Rule::close {
                    items.extend(convert(inner, arena, errors));
                } else if inner.as_str().is_empty() {
                    errors.push(SyntaxError::UnclosedList { span: opening(1) });
                }
            }
            SexpKind::List(arena.list(items.into_iter()))
        }
        Rule::atom => atom(pair.as_str(), arena, span, errors)?,
        Rule::string => {
            let raw = pair.into_inner().next().map_or("", |p| p.as_str());
            SexpKind::String(arena.name(std::borrow::Cow::Owned(canonical(&unescape(raw)))))
        }
        Rule::stray_close => {
            errors.push(SyntaxError::StrayClose { span });
            return None;
        }
        Rule::unterminated_string => {
            errors.push(SyntaxError::UnterminatedString { span: opening(1) });
            return None;
        }
        Rule::unterminated_comment => {
            errors.push(SyntaxError::UnterminatedComment { span: opening(2) });
            return None;
        }
        Rule::EOI => return None,
        rule => unreachable!("the grammar's file holds no {rule:?} at its top"),
    };
    Some(Sexp { kind, span })
}

fn assert_same_reading(name: &str, text: &str) {
    let (mut by_reader, mut by_grammar) = (Vec::new(), Vec::new());
    let (reader_arena, grammar_arena) = (Arena::default(), Arena::default());
    let read = parse_sexps(text, &reader_arena, &mut by_reader);
    let parsed = grammar_sexps(text, &grammar_arena, &mut by_grammar);
    assert_eq!(read, parsed, "{name}: the reader's trees differ from the grammar's");
    assert_eq!(by_reader, by_grammar, "{name}: the reader's errors differ from the grammar's");
}

/// Every file under `dir` written in the s-expression syntax.
fn sexp_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for path in entries.flatten().map(|e| e.path()) {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if path.is_dir() {
            sexp_files(&path, out);
        } else if ["htn", "shop", "shop2", "shop3", "lisp", "hddl", "obs"].contains(&ext) {
            out.push(path);
        }
    }
}

#[test]
fn the_reader_reads_every_file_as_the_grammar_does() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["domains", "examples", "tests", "fuzz", "editors"] {
        sexp_files(&root.join(dir), &mut files);
    }
    let corpora = std::env::var_os("HTNC_CORPORA").map_or_else(|| root.join("../shared/corpora"), Into::into);
    let before = files.len();
    sexp_files(&corpora, &mut files);
    if files.len() == before {
        eprintln!("notice: no corpus files under {}; only the repository's files are read", corpora.display());
    }
    assert!(before >= 10, "the repository's own files were not found");
    for path in files {
        let bytes = std::fs::read(&path).unwrap();
        assert_same_reading(&path.display().to_string(), &String::from_utf8_lossy(&bytes));
    }
}

#[test]
fn every_kind_of_error_is_read_as_the_grammar_reads_it() {
    for text in [
        "(a (b",
        ") a)",
        "(a \"b",
        "(a \"b\\",
        "(a \"b\\\"",
        "(a #| b",
        "(a #| #| |# b",
        "(?)",
        "(1e999 99999999999999999999 ?)",
        "\u{feff}(a\u{feff}b \u{a0}c\u{0b}d)",
        "(a\"b\"c)\"d\"#|e|#f;g\nh",
        "a#|b |# c",
        &"(".repeat(MAX_NESTING + 1),
        &format!("{}{}", "(".repeat(200), "#| ".repeat(57)),
    ] {
        assert_same_reading(&format!("{text:?}"), text);
    }
}

/// Texts made of the pieces where the reader and a careless grammar would part: delimiters,
/// escapes, comment marks, the byte order mark, non-ASCII whitespace, numbers and variables.
fn tricky_text() -> impl Strategy<Value = String> {
    let pieces = [
        "(",
        ")",
        "\"",
        "\\",
        ";",
        "\n",
        "\r",
        "\t",
        " ",
        "#|",
        "|#",
        "#",
        "|",
        "\u{feff}",
        "\u{a0}",
        "\u{0b}",
        "?",
        "?x",
        "1",
        "-2.5e3",
        "+",
        ".",
        "e",
        "9999999999999999999999",
        "1e999",
        "a",
        "Ab",
        "é",
        "\u{0}",
    ];
    prop::collection::vec(prop::sample::select(pieces.to_vec()), 0..40).prop_map(|parts| parts.concat())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn random_texts_are_read_as_the_grammar_reads_them(text in tricky_text()) {
        assert_same_reading(&format!("{text:?}"), &text);
    }
}
