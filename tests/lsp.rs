//! `htnc lsp` in process: every request on the bundled domains and on broken files, through a
//! real `lsp_server::Connection` pair (`common::lsp::TestServer`).

mod common;

use std::path::PathBuf;

use common::lsp::{TestServer, at, find, uri};
use serde_json::{Value, json};

/// A scratch workspace with the blocks domain and its problem, and Monroe.
fn workspace(name: &str) -> (PathBuf, TestServer) {
    let dir = common::scratch(&format!("lsp-{name}"));
    for f in ["domains/blocks.htn", "examples/blocks-problem.htn", "domains/monroe.htn"] {
        let from = common::root().join(f);
        std::fs::copy(&from, dir.join(from.file_name().expect("name"))).expect("copy");
    }
    let server = TestServer::start(&dir);
    (dir, server)
}

fn text(dir: &std::path::Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).expect("read")
}

fn doc(uri: &str, position: Value) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": position })
}

fn references(uri: &str, position: Value, with_definitions: bool) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": position, "context": { "includeDeclaration": with_definitions } })
}

fn formatting(uri: &str) -> Value {
    json!({ "textDocument": { "uri": uri }, "options": { "tabSize": 2, "insertSpaces": true } })
}

#[test]
fn diagnostics_follow_the_edits_with_the_use_underlined_and_the_definition_related() {
    let (dir, mut s) = workspace("diagnostics");
    let broken = dir.join("broken.htn");
    let u = uri(&broken);
    let source =
        "(defdomain d\n  ((:operator (!move ?from ?to) () () ())\n   (:method (travel ?to) () ((!move ?to)))))\n";
    let mark = s.open(&u, source);
    let diagnostics = s.diagnostics(&u, mark);
    insta::assert_json_snapshot!("lsp_diagnostics_arity", s.redact(&Value::Array(diagnostics.clone())));
    let arity = diagnostics.iter().find(|d| d["code"] == "htnc::check::arity_mismatch").expect("the arity error");
    assert_eq!(arity["range"]["start"], at(2, 29), "the use, not the definition, is underlined");
    assert_eq!(arity["relatedInformation"][0]["location"]["range"]["start"], at(1, 14));
    // Typing the missing argument clears it.
    let mark = s.edit(&u, 2, json!({ "start": at(2, 39), "end": at(2, 39) }), " ?to");
    let after = s.diagnostics(&u, mark);
    assert!(after.iter().all(|d| d["code"] != "htnc::check::arity_mismatch"), "{after:?}");
    // An unclosed list is reported at once, and the rest of the file still checked.
    let mark = s.edit(&u, 3, json!({ "start": at(2, 43), "end": at(2, 44) }), "");
    let unclosed = s.diagnostics(&u, mark);
    assert!(unclosed.iter().any(|d| d["code"] == "htnc::syntax::unclosed_list"), "{unclosed:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_problem_file_is_checked_with_its_domain() {
    let (dir, mut s) = workspace("problem");
    let problem = uri(&dir.join("blocks-problem.htn"));
    let text = text(&dir, "blocks-problem.htn").replace("(move a b)", "(mvoe a b)");
    let mark = s.open(&problem, &text);
    let d = s.diagnostics(&problem, mark);
    assert!(d.iter().any(|d| d["code"] == "htnc::check::unknown_task"), "{d:?}");
    // The quick fix replaces the name with the suggestion.
    let range = d.iter().find(|d| d["code"] == "htnc::check::unknown_task").expect("unknown task")["range"].clone();
    let actions = s.request(
        "textDocument/codeAction",
        json!({ "textDocument": { "uri": problem }, "range": range, "context": { "diagnostics": [] } }),
    );
    insta::assert_json_snapshot!("lsp_code_action", s.redact(&actions));
    let edit = &actions[0]["edit"]["changes"][&problem][0];
    assert_eq!(edit["newText"], "move");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hover_shows_signatures_branches_effects_producers_hooks_and_doc_comments() {
    let (dir, mut s) = workspace("hover");
    let monroe = text(&dir, "monroe.htn");
    let u = uri(&dir.join("monroe.htn"));
    // A task used as a subtask: its methods and branches, and the `;;` comment above them.
    let task = s.request("textDocument/hover", doc(&u, find(&monroe, "(get-to ?leader ?loc)", 0, 2)));
    insta::assert_json_snapshot!("lsp_hover_task", s.redact(&task));
    let md = task["contents"]["value"].as_str().expect("markdown");
    assert!(
        md.contains("already-there") && md.contains("as-cargo") && md.contains("Getting an object somewhere"),
        "{md}"
    );
    let op = s.request("textDocument/hover", doc(&u, find(&monroe, "(!navegate-vehicle ?person ?veh ?loc)", 0, 2)));
    insta::assert_json_snapshot!("lsp_hover_operator", s.redact(&op));
    let blocks = text(&dir, "blocks.htn");
    let b = uri(&dir.join("blocks.htn"));
    let pred = s.request("textDocument/hover", doc(&b, find(&blocks, "(clear ?b)", 0, 2)));
    insta::assert_json_snapshot!("lsp_hover_predicate", s.redact(&pred));
    assert!(pred["contents"]["value"].as_str().expect("md").contains("proved by the axiom `(clear ?x)`"));
    let hook_doc = "(defdomain h ((:method (m ?x) ((assign ?y (+ ?x 1))) ())))";
    let h = uri(&dir.join("hook.htn"));
    s.open(&h, hook_doc);
    let hook = s.request("textDocument/hover", doc(&h, find(hook_doc, "(+", 0, 1)));
    let md = hook["contents"]["value"].as_str().expect("markdown").to_string();
    assert!(md.starts_with("function hook `+`"), "{md}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn definitions_and_references_cross_files_and_stay_in_a_variables_clause() {
    let (dir, mut s) = workspace("navigate");
    let blocks = text(&dir, "blocks.htn");
    let b = uri(&dir.join("blocks.htn"));
    let p = uri(&dir.join("blocks-problem.htn"));
    let problem = text(&dir, "blocks-problem.htn");
    // `move` in the problem file goes to its method in the domain.
    let def = s.request("textDocument/definition", doc(&p, find(&problem, "(move a b)", 0, 1)));
    insta::assert_json_snapshot!("lsp_definition_move", s.redact(&def));
    assert_eq!(def.as_array().map(Vec::len), Some(1), "{def}");
    assert_eq!(def[0]["uri"], b);
    assert_eq!(def[0]["range"]["start"], find(&blocks, "(move ?b ?dest)", 0, 1));
    let refs = s.request("textDocument/references", references(&b, find(&blocks, "(move ?b ?dest)", 0, 1), false));
    insta::assert_json_snapshot!("lsp_references_move", s.redact(&refs));
    let files: Vec<&Value> = refs.as_array().expect("refs").iter().map(|r| &r["uri"]).collect();
    assert!(files.contains(&&json!(p)) && files.contains(&&json!(b)), "{refs}");
    // A variable's references are those of its clause only.
    let var = s.request("textDocument/references", references(&b, find(&blocks, "?x)", 0, 1), true));
    let lines: Vec<u64> =
        var.as_array().expect("refs").iter().map(|r| r["range"]["start"]["line"].as_u64().expect("line")).collect();
    let axiom_line = find(&blocks, "(:- (clear ?x)", 0, 0)["line"].as_u64().expect("line");
    assert!(!lines.is_empty() && lines.iter().all(|&l| l == axiom_line), "{var}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rename_changes_every_file_and_refuses_collisions() {
    let (dir, mut s) = workspace("rename");
    let blocks = text(&dir, "blocks.htn");
    let b = uri(&dir.join("blocks.htn"));
    let p = uri(&dir.join("blocks-problem.htn"));
    let position = find(&blocks, "(move ?b ?dest)", 0, 1);
    let prepared = s.request("textDocument/prepareRename", doc(&b, position.clone()));
    assert_eq!(prepared["start"], position);
    let mut params = doc(&b, position.clone());
    params["newName"] = json!("relocate");
    let edit = s.request("textDocument/rename", params.clone());
    insta::assert_json_snapshot!("lsp_rename_move", s.redact(&edit));
    let changes = edit["changes"].as_object().expect("changes");
    assert_eq!(changes.len(), 2, "{edit}");
    assert_eq!(changes[&p].as_array().map(Vec::len), Some(2));
    let count = blocks.matches("(move ").count();
    assert_eq!(changes[&b].as_array().map(Vec::len), Some(count));
    params["newName"] = json!("get-clear");
    let refused = s.request("textDocument/rename", params.clone());
    assert!(refused["error"].as_str().expect("refused").contains("already a task `get-clear`"), "{refused}");
    params["newName"] = json!("!move");
    let refused = s.request("textDocument/rename", params);
    assert!(refused["error"].as_str().expect("refused").contains("primitive"), "{refused}");
    // A variable: every occurrence in its clause, written with `?`.
    let mut var = doc(&b, find(&blocks, "?dest", 0, 1));
    var["newName"] = json!("to");
    let edit = s.request("textDocument/rename", var.clone());
    let edits = edit["changes"][&b].as_array().expect("edits");
    assert!(edits.iter().all(|e| e["newText"] == "?to"));
    assert_eq!(edits.len(), blocks.matches("?dest").count());
    var["newName"] = json!("?from");
    let refused = s.request("textDocument/rename", var);
    assert!(refused["error"].as_str().expect("refused").contains("already a variable"), "{refused}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_outline_lists_operators_methods_with_branches_axioms_and_problems() {
    let (dir, mut s) = workspace("symbols");
    let b = uri(&dir.join("blocks.htn"));
    let symbols = s.request("textDocument/documentSymbol", json!({ "textDocument": { "uri": b } }));
    insta::assert_json_snapshot!("lsp_document_symbols", s.redact(&symbols));
    let items = symbols[0]["children"].as_array().expect("items");
    assert_eq!(items.len(), 7);
    let moves = items.iter().find(|i| i["name"] == "move").expect("move");
    assert_eq!(moves["children"].as_array().map(Vec::len), Some(5));
    let p = uri(&dir.join("blocks-problem.htn"));
    let problem = s.request("textDocument/documentSymbol", json!({ "textDocument": { "uri": p } }));
    assert_eq!(problem[0]["name"], "tower");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn completion_offers_tasks_predicates_hooks_variables_and_keywords_by_place() {
    let (dir, mut s) = workspace("complete");
    let u = uri(&dir.join("new.htn"));
    let mut source = std::fs::read_to_string(dir.join("blocks.htn")).expect("read");
    let end = source.rfind(")))").expect("end");
    source.insert_str(end + 1, "\n   (:method (tidy ?x) ((on ?x ?y)) ((get-c ");
    let labels = |v: &Value| -> Vec<String> {
        v.as_array().expect("items").iter().map(|i| i["label"].as_str().expect("label").to_string()).collect()
    };
    s.open(&u, &source);
    let completion = s.request("textDocument/completion", doc(&u, find(&source, "((get-c ", 0, 7)));
    insta::assert_json_snapshot!("lsp_completion_subtask", labels(&completion));
    let tasks = labels(&completion);
    assert!(tasks.contains(&"get-clear".to_string()) && tasks.contains(&"!stack".to_string()), "{tasks:?}");
    assert!(!tasks.contains(&"ontable".to_string()));
    let literal = labels(&s.request("textDocument/completion", doc(&u, find(&source, "((on ?x ?y))", 0, 2))));
    assert!(literal.contains(&"ontable".to_string()) && literal.contains(&"not".to_string()), "{literal:?}");
    assert!(literal.contains(&"<".to_string()), "the hooks: {literal:?}");
    let cursor = find(&source, "((get-c ", 0, 8);
    s.edit(&u, 2, json!({ "start": cursor, "end": cursor }), "?");
    let after = json!({ "line": cursor["line"], "character": cursor["character"].as_u64().expect("column") + 1 });
    let vars = labels(&s.request("textDocument/completion", doc(&u, after)));
    assert_eq!(vars, ["?x", "?y"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// The semantic tokens, decoded to (line, column, text, type, modifiers).
fn decoded(source: &str, tokens: &Value) -> Vec<(u64, u64, String, u64, u64)> {
    let data: Vec<u64> = tokens["data"].as_array().expect("data").iter().map(|v| v.as_u64().expect("u32")).collect();
    let lines: Vec<&str> = source.lines().collect();
    let (mut line, mut col) = (0u64, 0u64);
    data.chunks(5)
        .map(|c| {
            line += c[0];
            col = if c[0] == 0 { col + c[1] } else { c[1] };
            let text: String = lines[line as usize].chars().skip(col as usize).take(c[2] as usize).collect();
            (line, col, text, c[3], c[4])
        })
        .collect()
}

#[test]
fn semantic_tokens_come_from_the_reader() {
    let (dir, mut s) = workspace("tokens");
    let source = "#| a #| nested |# comment |#\n(defdomain d ((:- (clear ?x) ((not (on ?_above ?x))))\n  (:operator (!pick ?b) ((clear ?b)) () ((held ?b))) ; \"no string\"\n  (:method (m ?b) () ((!pick ?b) (call + 1 2.5)))))\n";
    let u = uri(&dir.join("tokens.htn"));
    s.open(&u, source);
    let tokens = s.request("textDocument/semanticTokens/full", json!({ "textDocument": { "uri": u } }));
    let all = decoded(source, &tokens);
    insta::assert_json_snapshot!("lsp_semantic_tokens", all);
    let of = |t: &str| all.iter().find(|x| x.2 == t).unwrap_or_else(|| panic!("{t}: {all:?}")).clone();
    let legend = ["comment", "string", "number", "keyword", "operator", "parameter", "function", "property", "macro"];
    let kind = |t: &str| legend[of(t).3 as usize];
    assert_eq!(of("#| a #| nested |# comment |#").3, 0, "a nested comment is one comment");
    assert_eq!(kind("defdomain"), "keyword");
    assert_eq!(kind("not"), "operator");
    assert_eq!((kind("?_above"), of("?_above").4), ("parameter", 4));
    assert_eq!((kind("!pick"), of("!pick").4), ("function", 3), "a primitive task's definition");
    assert_eq!(kind("held"), "property");
    assert_eq!(kind("; \"no string\""), "comment");
    assert_eq!(kind("2.5"), "number");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn formatting_returns_the_canonical_layout_and_refuses_broken_files() {
    let (dir, mut s) = workspace("format");
    let u = uri(&dir.join("messy.htn"));
    let messy = "(defdomain d (   (:operator (!a) () () ())\n\n\n   (:method (m) () ((!a)))))";
    s.open(&u, messy);
    let edits = s.request("textDocument/formatting", formatting(&u));
    insta::assert_json_snapshot!("lsp_formatting", edits);
    assert_eq!(edits[0]["newText"], htnc::syntax::format::format(messy));
    let b = uri(&dir.join("broken.htn"));
    s.open(&b, "(defdomain d ((:operator (!a) () () ())");
    let refused = s.request("textDocument/formatting", formatting(&b));
    assert!(refused["error"].as_str().expect("refused").contains("syntax error"), "{refused}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn names_typed_while_editing_do_not_grow_the_symbol_table() {
    let (dir, mut s) = workspace("symbols-flat");
    let u = uri(&dir.join("typing.htn"));
    s.open(&u, "(defdomain typing ((:operator (!a) () () ())))");
    s.request("textDocument/hover", doc(&u, at(0, 0)));
    for i in 0..300 {
        // Each edit writes a name no check has seen.
        let text = format!("(defdomain typing ((:operator (!a) () () ()) (:method (m{i}) () ((!a)))))");
        s.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": u, "version": i + 2 }, "contentChanges": [{ "text": text }] }),
        );
    }
    s.request("textDocument/hover", doc(&u, at(0, 0)));
    let kept: Vec<String> = (0..300).map(|i| format!("m{i}")).filter(|n| htnc::ir::Symbol::is_global(n)).collect();
    assert!(kept.is_empty(), "interned for good: {kept:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn files_changed_on_disk_are_read_again_unless_open() {
    let (dir, mut s) = workspace("watched");
    let path = dir.join("more-problems.htn");
    std::fs::write(&path, "(defproblem more blocks ((ontable a)) ((mvoe a b)))\n").expect("write");
    let u = uri(&path);
    let mark = s.published.len();
    s.notify("workspace/didChangeWatchedFiles", json!({ "changes": [{ "uri": u, "type": 1 }] }));
    let d = s.diagnostics(&u, mark);
    assert!(d.iter().any(|d| d["code"] == "htnc::check::unknown_task"), "{d:?}");
    std::fs::remove_file(&path).expect("remove");
    let mark = s.published.len();
    s.notify("workspace/didChangeWatchedFiles", json!({ "changes": [{ "uri": u, "type": 3 }] }));
    let cleared = s.diagnostics(&u, mark);
    assert!(cleared.is_empty(), "a deleted file's diagnostics are cleared: {cleared:?}");
    std::fs::remove_dir_all(&dir).ok();
}
