//! Pretty JSON: serde_json's layout (two-space indents, one member or element per line),
//! except that an array of scalars stays on one line.
//!
//! Trees list the actions under each node (`leaves`); one number per line, indented as deep as
//! the node, made a plan or cover n levels deep print O(n³) bytes (706 MB for a 1,000-step
//! recursion). Inline, the same tree prints O(n²) bytes at most, and an action reads as
//! `["!tick", 3]`.

use std::fmt::Write;

use serde_json::Value as Json;

/// `value` as pretty JSON with a final newline.
pub fn pretty(value: &Json) -> String {
    let mut out = String::new();
    write_value(value, 0, &mut out);
    out.push('\n');
    out
}

fn write_value(value: &Json, depth: usize, out: &mut String) {
    crate::stack::deep(|| match value {
        Json::Array(items) if items.iter().all(is_scalar) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                scalar(item, out);
            }
            out.push(']');
        }
        Json::Array(items) => block(('[', ']'), items.iter().map(|v| (None, v)), depth, out),
        Json::Object(members) if members.is_empty() => out.push_str("{}"),
        Json::Object(members) => block(('{', '}'), members.iter().map(|(k, v)| (Some(k), v)), depth, out),
        _ => scalar(value, out),
    })
}

/// An array or object, one element or member per line, indented one level past `depth`.
fn block<'a>(
    (open, close): (char, char),
    entries: impl Iterator<Item = (Option<&'a String>, &'a Json)>,
    depth: usize,
    out: &mut String,
) {
    out.push(open);
    for (i, (key, value)) in entries.enumerate() {
        out.push_str(if i > 0 { ",\n" } else { "\n" });
        indent(depth + 1, out);
        if let Some(key) = key {
            scalar(&Json::from(key.as_str()), out);
            out.push_str(": ");
        }
        write_value(value, depth + 1, out);
    }
    out.push('\n');
    indent(depth, out);
    out.push(close);
}

fn indent(depth: usize, out: &mut String) {
    out.extend(std::iter::repeat_n("  ", depth));
}

fn is_scalar(value: &Json) -> bool {
    !matches!(value, Json::Array(_) | Json::Object(_))
}

/// A scalar in serde_json's own spelling (escapes, shortest round-tripping floats).
fn scalar(value: &Json, out: &mut String) {
    // Writing to a String cannot fail.
    let _ = write!(out, "{value}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_arrays_stay_on_one_line_and_the_rest_is_serde_jsons_layout() {
        let value = serde_json::json!({
            "plan": [["!tick", 2], ["!tock", "a \"b\"", 1.5, null, true]],
            "leaves": [],
            "empty": {},
            "tree": {"task": ["count", 2], "children": [{"task": ["count", 1], "children": []}]},
        });
        let text = pretty(&value);
        let expected = r#"{
  "plan": [
    ["!tick", 2],
    ["!tock", "a \"b\"", 1.5, null, true]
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
  }
}
"#;
        assert_eq!(text, expected);
        assert_eq!(serde_json::from_str::<Json>(&text).expect("valid JSON"), value);
    }

    #[test]
    fn a_tree_two_thousand_levels_deep_prints_on_a_small_stack() {
        let text = std::thread::Builder::new()
            .stack_size(128 << 10)
            .spawn(|| {
                let mut tree = Json::Array(Vec::new());
                for i in 0..2_000 {
                    let node = [("n".to_string(), Json::from(i)), ("children".to_string(), Json::Array(vec![tree]))];
                    tree = Json::Object(node.into_iter().collect());
                }
                let text = pretty(&tree);
                // serde_json's drop recurses once per level: take the tree apart level by level.
                let mut parts = vec![tree];
                while let Some(part) = parts.pop() {
                    match part {
                        Json::Array(items) => parts.extend(items),
                        Json::Object(members) => parts.extend(members.into_iter().map(|(_, v)| v)),
                        _ => {}
                    }
                }
                text
            })
            .expect("spawn")
            .join()
            .expect("no stack overflow");
        assert_eq!(text.lines().count(), 2_000 * 5 + 1);
    }
}
