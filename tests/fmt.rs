//! `htnc fmt`: the layout is idempotent and never changes meaning, on every bundled file and
//! on random re-spacings of them with comments added.

mod common;

use std::path::PathBuf;

use htnc::Source;
use htnc::output::tables;
use htnc::syntax::format::format;
use htnc::syntax::tokens::{TokenKind, tokens};
use htnc::syntax::{Arena, Sexp, SexpKind, parse_sexps};
use proptest::prelude::*;

fn htn_files() -> Vec<PathBuf> {
    let mut files = common::files("domains", "htn");
    files.extend(common::files("examples", "htn"));
    files
}

/// The forms a text reads as, without their spans.
fn forms(text: &str) -> Vec<String> {
    fn shape(s: &Sexp) -> String {
        match &s.kind {
            SexpKind::List(items) => format!("({})", items.iter().map(shape).collect::<Vec<_>>().join(" ")),
            kind => format!("{kind:?}"),
        }
    }
    let (source, arena) = (Source::new("f.htn", text), Arena::default());
    let (sexps, errors) = parse_sexps(&source, &arena);
    assert!(errors.is_empty(), "{errors:?}");
    sexps.iter().map(shape).collect()
}

/// Every comment, in order.
fn comments(text: &str) -> Vec<String> {
    tokens(text)
        .into_iter()
        .filter(|t| t.kind.is_comment())
        .map(|t| text[t.span.start as usize..t.span.end as usize].trim_end().to_string())
        .collect()
}

/// The compiled tables of every domain in the text, as `compile --format json` prints them.
fn tables(name: &str, text: &str) -> Vec<String> {
    let loaded = htnc::load(vec![Source::new(name, text)], &htnc::Hooks::builtin());
    let mut out: Vec<String> = loaded
        .domains
        .iter()
        .flat_map(|d| [json(&tables::planner_json(&d.domain)), json(&tables::causes_json(&d.domain, &d.causes))])
        .collect();
    out.push(loaded.diagnostics.len().to_string());
    out
}

fn json(v: &impl serde::Serialize) -> String {
    serde_json::to_string(v).expect("JSON")
}

fn assert_same_meaning(name: &str, before: &str, after: &str) {
    assert_eq!(forms(before), forms(after), "{name}: the forms changed");
    assert_eq!(comments(before), comments(after), "{name}: the comments changed");
    assert_eq!(tables(name, before), tables(name, after), "{name}: the compiled tables changed");
}

#[test]
fn bundled_files_keep_their_meaning_and_are_laid_out_once_and_for_all() {
    for path in htn_files() {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(&path).expect("read");
        let formatted = format(&text);
        assert_same_meaning(&name, &text, &formatted);
        assert_eq!(format(&formatted), formatted, "{name}: not idempotent");
        // Only a comment or a string may run past the width (neither is broken).
        for line in formatted.lines().filter(|l| l.chars().count() > 100) {
            assert!(line.contains(';') || line.contains('"'), "{name}: too wide: {line}");
        }
    }
}

#[test]
fn the_repository_files_are_formatted() {
    let paths: Vec<String> = htn_files().iter().map(|p| p.display().to_string()).collect();
    let mut args = vec!["fmt", "--check"];
    args.extend(paths.iter().map(String::as_str));
    let run = common::htnc(&args);
    assert_eq!(run.code, 0, "run `htnc fmt` on these:\n{}{}", run.stdout, run.stderr);
}

#[test]
fn layout_follows_the_tour() {
    let text = "(defdomain d ((:operator (!a ?x) ((p ?x)) ((p ?x)) ((q ?x))) (:- (r ?x) ((p ?x)))
      ;; moves
      (:method (m ?x) one ((p ?x)) ((!a ?x)) two () ((!a ?x) (!a ?x)))))";
    let expected = "\
(defdomain d
  ((:operator (!a ?x)
              ((p ?x))
              ((p ?x))
              ((q ?x)))
   (:- (r ?x) ((p ?x)))
   ;; moves
   (:method (m ?x)
            one ((p ?x)) ((!a ?x))
            two () ((!a ?x) (!a ?x)))))
";
    assert_eq!(format(text), expected);
    assert_eq!(format(expected), expected);
}

#[test]
fn comments_stay_on_their_lines_and_one_blank_line_is_kept() {
    let text = "(a ; after a\n\n\n b #| inside |# c\n ; before d\n d) ; after the list\n\n\n(e)";
    let expected = "(a ; after a\n\n  b #| inside |#\n  c\n  ; before d\n  d) ; after the list\n\n(e)\n";
    assert_eq!(format(text), expected);
    assert_eq!(format(expected), expected);
}

#[test]
fn a_symbol_may_start_with_a_space_the_grammar_does_not_skip() {
    // A no-break space, a vertical tab or an em space is a symbol character to the grammar.
    let text = "(defdomain d ((:operator (!a \u{a0}x \u{0b}y \u{2003}z) () () ())))";
    let formatted = format(text);
    assert_same_meaning("nbsp.htn", text, &formatted);
    assert!(formatted.contains("(!a \u{a0}x \u{0b}y \u{2003}z)"), "{formatted}");
}

#[test]
fn a_file_that_does_not_read_is_left_alone_with_its_errors() {
    let dir = common::scratch("fmt");
    let broken = dir.join("broken.htn");
    std::fs::write(&broken, "(defdomain d ((:operator (!a) () () ())").expect("write");
    let messy = dir.join("messy.htn");
    std::fs::write(&messy, "(defdomain d (   (:operator (!a) () () ())))").expect("write");
    let (b, m) = (broken.to_str().expect("path"), messy.to_str().expect("path"));
    let run = common::htnc(&["fmt", b]);
    assert_eq!(run.code, 1);
    assert!(run.stderr.contains("not formatted") && run.stderr.contains("never closed"), "{}", run.stderr);
    assert_eq!(std::fs::read_to_string(&broken).expect("read"), "(defdomain d ((:operator (!a) () () ())");
    let check = common::htnc(&["fmt", "--check", m]);
    assert_eq!((check.code, check.stdout.trim()), (1, format!("would reformat {m}").as_str()));
    assert_eq!(common::htnc(&["fmt", m]).code, 0);
    assert_eq!(common::htnc(&["fmt", "--check", m]).code, 0);
    assert!(std::fs::read_to_string(&messy).expect("read") == "(defdomain d\n  ((:operator (!a) () () ())))\n");
    std::fs::remove_dir_all(&dir).ok();
}

/// The text re-spaced: between tokens, random blanks, line breaks and comments (a line comment
/// is always followed by a line break, so it never swallows the next token).
fn respace(text: &str, choices: &[u8]) -> String {
    let mut out = String::new();
    for (i, t) in tokens(text).into_iter().enumerate() {
        let pick = choices.get(i % choices.len().max(1)).copied().unwrap_or(0);
        out.push_str(match pick % 6 {
            0 => " ",
            1 => "\n",
            2 => "\n\n\n",
            3 => " #| c |# ",
            4 => " ; note\n",
            _ => "   ",
        });
        out.push_str(&text[t.span.start as usize..t.span.end as usize]);
        if t.kind == TokenKind::LineComment {
            out.push('\n');
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn re_spaced_files_keep_their_meaning_and_format_idempotently(
        file in 0usize..64,
        choices in prop::collection::vec(any::<u8>(), 1..40),
    ) {
        let files = htn_files();
        let path = &files[file % files.len()];
        let text = respace(&std::fs::read_to_string(path).expect("read"), &choices);
        let formatted = format(&text);
        assert_same_meaning(&path.display().to_string(), &text, &formatted);
        prop_assert_eq!(format(&formatted), formatted);
    }
}
