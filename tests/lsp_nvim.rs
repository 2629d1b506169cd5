//! `htnc lsp` driven by a real, independent client: Neovim headless opens a broken file and
//! reads back its diagnostics, a hover and a definition (`tests/editors/nvim-client.lua`).
//! `.ci/run` installs Neovim when it is missing; elsewhere the test skips with a notice.

mod common;

use std::io::Write;
use std::process::Command;

use serde_json::Value;

const BROKEN: &str = "(defdomain errands
  ((:operator (!walk ?to) () () ((at ?to)))
   (:method (errand ?place) () ((!walk ?place) (fetch ?place)))
   (:method (fetch ?place) () ((!wlak ?place)))))
";

#[test]
fn neovim_shows_the_diagnostics_a_hover_and_a_definition() {
    if Command::new("nvim").arg("--version").output().is_err() {
        let _ = std::io::stderr().write_all(b"NOTICE: skipping: Neovim (nvim) not found; .ci/run installs it\n");
        return;
    }
    let dir = common::scratch("nvim");
    let file = dir.join("errands.htn");
    std::fs::write(&file, BROKEN).expect("write");
    let out = dir.join("out.json");
    let run = Command::new("nvim")
        .args(["--headless", "--clean", "-c"])
        .arg(format!("luafile {}", common::root().join("tests/editors/nvim-client.lua").display()))
        .env("HTNC_BIN", env!("CARGO_BIN_EXE_htnc"))
        .env("HTNC_FILE", &file)
        .env("HTNC_OUT", &out)
        // `fetch` in `(fetch ?place)` of line 2, and its use again for the definition.
        .env("HTNC_HOVER", "2,48")
        .env("HTNC_DEFINITION", "2,48")
        .current_dir(&dir)
        .output()
        .expect("run nvim");
    let text = std::fs::read_to_string(&out).unwrap_or_else(|e| {
        panic!("no output ({e}): {}{}", String::from_utf8_lossy(&run.stdout), String::from_utf8_lossy(&run.stderr))
    });
    let v: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(v["published"], true, "{v}");
    let unknown = v["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .find(|d| d["message"].as_str().is_some_and(|m| m.contains("!wlak")));
    let unknown = unknown.unwrap_or_else(|| panic!("the typo is reported: {v}"));
    assert_eq!((&unknown["line"], &unknown["col"]), (&Value::from(3), &Value::from(32)), "{unknown}");
    assert!(unknown["message"].as_str().expect("message").contains("did you mean `!walk`?"));
    let hover = v["hover"]["contents"]["value"].as_str().unwrap_or_else(|| panic!("a hover: {v}"));
    assert!(hover.contains("(fetch ?place)"), "{hover}");
    let definition = &v["definition"][0];
    assert_eq!(definition["range"]["start"]["line"], 3, "{v}");
    assert!(definition["uri"].as_str().expect("uri").ends_with("errands.htn"));
    std::fs::remove_dir_all(&dir).ok();
}
