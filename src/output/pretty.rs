//! Pretty JSON: serde_json's layout (two-space indents, one member or element per line),
//! except that an array of scalars stays on one line.
//!
//! Trees list the actions under each node (`leaves`); one number per line, indented as deep as
//! the node, made a plan or cover n levels deep print O(n³) bytes (704 MB for a 1,000-step
//! recursion). Inline, the same tree prints O(n²) bytes at most, and an action reads as
//! `["!tick", 3]`.
//!
//! The layout is applied to serde_json's compact text, not to a `serde_json::Value`: a value
//! cannot hold an integer past 64 bits (cover counts can be any size and are written as JSON
//! integers), and a pass over text with a depth counter needs no stack however deep the tree.

use crate::source::{json_scalar_end, string_end};

/// `value` as pretty JSON with a final newline.
pub fn pretty(value: &impl serde::Serialize) -> serde_json::Result<String> {
    Ok(layout(&serde_json::to_string(value)?))
}

/// Lays out compact JSON text (as serde_json writes it: no whitespace outside strings).
pub fn layout(compact: &str) -> String {
    let bytes = compact.as_bytes();
    let mut out = String::with_capacity(compact.len() * 2);
    let mut depth = 0usize;
    // Inside an array of scalars: its commas are followed by a space, not a new line.
    let mut inline = false;
    let mut at = 0;
    while at < bytes.len() {
        let b = bytes[at];
        match b {
            b'"' => {
                let end = string_end(bytes, at);
                out.push_str(&compact[at..end]);
                at = end;
                continue;
            }
            b'[' if scalars_only(bytes, at) => {
                inline = true;
                out.push('[');
            }
            // An empty array is one of scalars (above).
            b'{' if bytes.get(at + 1) == Some(&b'}') => {
                out.push_str("{}");
                at += 2;
                continue;
            }
            b'[' | b'{' => {
                depth += 1;
                out.push(b as char);
                newline(depth, &mut out);
            }
            b']' if inline => {
                inline = false;
                out.push(']');
            }
            b']' | b'}' => {
                depth = depth.saturating_sub(1);
                newline(depth, &mut out);
                out.push(b as char);
            }
            b',' if inline => out.push_str(", "),
            b',' => {
                out.push(',');
                newline(depth, &mut out);
            }
            b':' => out.push_str(": "),
            _ => {
                // A number or literal: copy up to the next delimiter in one piece.
                let end = json_scalar_end(bytes, at);
                out.push_str(&compact[at..end]);
                at = end;
                continue;
            }
        }
        at += 1;
    }
    out.push('\n');
    out
}

/// Whether the array opening at `start` holds no array or object. Scanning stops at the first
/// one or at the array's end, so the look-ahead adds at most one pass over the text.
fn scalars_only(bytes: &[u8], start: usize) -> bool {
    let mut at = start + 1;
    while at < bytes.len() {
        match bytes[at] {
            b'"' => at = string_end(bytes, at),
            b']' => return true,
            b'[' | b'{' => return false,
            _ => at += 1,
        }
    }
    true
}

fn newline(depth: usize, out: &mut String) {
    // Indents are copied from a run of spaces, a line's worth at a time, not two at a time.
    const SPACES: &str = "                                                                ";
    out.push('\n');
    let mut left = 2 * depth;
    while left > 0 {
        let n = left.min(SPACES.len());
        out.push_str(&SPACES[..n]);
        left -= n;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_arrays_stay_on_one_line_and_the_rest_is_serde_jsons_layout() {
        let value = serde_json::json!({
            "plan": [["!tick", 2], ["!tock", "a \"b\" [c], {d}: e\\", 1.5, null, true]],
            "leaves": [],
            "empty": {},
            "tree": {"task": ["count", 2], "children": [{"task": ["count", 1], "children": []}]},
            "mixed": [1, {"k": [2]}],
        });
        let text = pretty(&value).expect("JSON");
        let expected = r#"{
  "plan": [
    ["!tick", 2],
    ["!tock", "a \"b\" [c], {d}: e\\", 1.5, null, true]
  ],
  "leaves": [],
  "empty": {},
  "tree": {
    "task": ["count", 2],
    "children": [
      {
        "task": ["count", 1],
        "children": []
      }
    ]
  },
  "mixed": [
    1,
    {
      "k": [2]
    }
  ]
}
"#;
        assert_eq!(text, expected);
        assert_eq!(serde_json::from_str::<serde_json::Value>(&text).expect("valid JSON"), value);
    }

    #[test]
    fn integers_of_any_size_are_kept_digit_for_digit() {
        #[derive(serde::Serialize)]
        struct Counts {
            count: Box<serde_json::value::RawValue>,
            small: u128,
        }
        let big = format!("{}0", u128::MAX);
        let count = serde_json::value::RawValue::from_string(big.clone()).expect("raw");
        let text = pretty(&Counts { count, small: u128::MAX }).expect("JSON");
        assert!(text.contains(&format!("\"count\": {big},")), "{text}");
        assert!(text.contains(&format!("\"small\": {}\n", u128::MAX)), "{text}");
    }

    #[test]
    fn a_tree_a_thousand_levels_deep_is_laid_out_on_a_small_stack() {
        let compact = format!("{}{}", r#"{"n":1,"children":["#.repeat(1_000), "]}".repeat(1_000));
        let lines = std::thread::Builder::new()
            .stack_size(64 << 10)
            .spawn(move || layout(&compact).lines().count())
            .expect("spawn")
            .join()
            .expect("no stack overflow");
        // Five lines a level (`{`, `\"n\"`, `\"children\": [`, `]`, `}`), four for the innermost.
        assert_eq!(lines, 1_000 * 5 - 1);
    }
}
