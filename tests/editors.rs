//! The editor grammars in `editors/` highlight exactly the words the reader gives a meaning.

use std::collections::BTreeSet;
use std::path::Path;

fn read(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The words the reader dispatches on (`Some("a" | "b") =>` arms and `== Some("a")` tests of
/// a form's head), and `nil`, its empty list.
fn reader_keywords() -> BTreeSet<String> {
    let forms = read("src/syntax/forms.rs");
    let mut words: BTreeSet<String> = ["nil".to_string()].into();
    for (at, _) in forms.match_indices("Some(\"") {
        let rest = &forms[at + "Some(".len()..];
        let Some(close) = rest.find(')') else { continue };
        let is_head = rest[close..].starts_with(") =>") || forms[..at].ends_with("== ");
        if is_head {
            words.extend(rest[..close].split(" | ").map(|w| w.trim_matches('"').to_string()));
        }
    }
    words
}

/// The alternatives of the TextMate grammar's keyword and language-constant patterns.
fn textmate_keywords() -> BTreeSet<String> {
    let grammar: serde_json::Value = serde_json::from_str(&read("editors/vscode/syntaxes/htn.tmLanguage.json"))
        .expect("the TextMate grammar is JSON");
    let mut words = BTreeSet::new();
    for pattern in grammar["patterns"].as_array().expect("patterns") {
        let name = pattern["name"].as_str().unwrap_or_default();
        if !(name.starts_with("keyword.") || name.starts_with("constant.language.")) {
            continue;
        }
        let regex = pattern["match"].as_str().expect("a keyword pattern is a match");
        // `(?i)(?<![^\s()";])(a|b)(?![^\s()";])`: the alternatives between the lookarounds.
        let after = regex.split_once("\";])(").expect("a lookbehind, then the words").1;
        let inner = after.split_once(")(?!").expect("the words, then a lookahead").0;
        words.extend(inner.split('|').map(str::to_string));
    }
    words
}

/// The words of the Vim syntax file's `syntax keyword` lines.
fn vim_keywords() -> BTreeSet<String> {
    read("editors/vim/syntax/htn.vim")
        .lines()
        .filter_map(|l| l.strip_prefix("syntax keyword "))
        .flat_map(|l| l.split_whitespace().skip(1).map(str::to_string).collect::<Vec<_>>())
        .collect()
}

/// The strings of the Emacs mode's `(htn-mode--words '(…))` lists.
fn emacs_keywords() -> BTreeSet<String> {
    let mode = read("editors/emacs/htn-mode.el");
    let mut words = BTreeSet::new();
    for (at, _) in mode.match_indices("(htn-mode--words '(") {
        let list = &mode[at + "(htn-mode--words '(".len()..];
        let list = &list[..list.find(')').expect("a closing parenthesis")];
        words.extend(list.split('"').skip(1).step_by(2).map(str::to_string));
    }
    words
}

/// The keywords the language server's semantic tokens colour (`KEYWORDS` and `LOGICAL`).
fn lsp_keywords() -> BTreeSet<String> {
    let source = read("src/lsp/tokens.rs");
    let mut words = BTreeSet::new();
    for name in ["KEYWORDS", "LOGICAL"] {
        let at = source.find(&format!("const {name}: &[&str] =")).unwrap_or_else(|| panic!("{name}"));
        let list = &source[at..];
        let list = &list[list.find("&[\"").expect("list")..list.find("];").expect("end")];
        words.extend(list.split('"').skip(1).step_by(2).map(str::to_string));
    }
    words
}

#[test]
fn every_editor_highlights_the_reader_keywords() {
    let reader = reader_keywords();
    assert!(reader.contains(":method") && reader.contains("imply"), "reader keywords: {reader:?}");
    let editors = [
        ("VS Code", textmate_keywords()),
        ("Vim", vim_keywords()),
        ("Emacs", emacs_keywords()),
        ("htnc lsp", lsp_keywords()),
    ];
    for (editor, words) in editors {
        assert_eq!(words, reader, "{editor} highlights other words than the reader knows");
    }
}

#[test]
fn the_vscode_extension_points_at_its_files() {
    let package: serde_json::Value = serde_json::from_str(&read("editors/vscode/package.json")).expect("JSON");
    let language = &package["contributes"]["languages"][0];
    assert_eq!(language["extensions"][0], ".htn");
    let grammar = &package["contributes"]["grammars"][0];
    assert_eq!(grammar["scopeName"], "source.htn");
    // The language client: started for .htn files, with the executable as a setting.
    assert_eq!(package["activationEvents"][0], "onLanguage:htn");
    assert_eq!(package["contributes"]["configuration"]["properties"]["htnc.path"]["default"], "htnc");
    let main = package["main"].as_str().expect("main");
    assert_eq!(main, "./out/extension.js");
    let client = read("editors/vscode/src/extension.ts");
    assert!(client.contains("\"htnc.path\"") || client.contains("get<string>(\"path\""), "{client}");
    assert!(client.contains("args: [\"lsp\"]"));
    for file in [&language["configuration"], &grammar["path"]] {
        let file = file.as_str().expect("a path");
        let text = read(&format!("editors/vscode/{}", file.trim_start_matches("./")));
        serde_json::from_str::<serde_json::Value>(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
    }
}
