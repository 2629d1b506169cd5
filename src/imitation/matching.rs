//! Object matching: the demonstration's objects to the new scene's, recursively over
//! part-whole trees (the paper's step B).
//!
//! Two objects are comparable only when their types agree. Their similarity is
//! [`TYPE_WEIGHT`], plus [`ATTRIBUTE_WEIGHT`] for every attribute both have with the same value,
//! plus the similarity of an optimal weighted bipartite matching of their children
//! (Kuhn–Munkres, from the `pathfinding` crate). Roots are matched the same way. An attribute
//! outweighs a child, so the module whose LED is red matches the module whose LED is red even
//! when the slots around it are occupied differently. A demo object the demonstration
//! manipulates adds [`MANIPULATED_WEIGHT`] to every comparable pairing, so its counterpart is
//! found first: a part-whole tree that holds one goes to a scene tree that can match it,
//! even when the demo had more such objects (drives, spares) than the scene has.

use std::collections::{HashMap, HashSet};

use indexmap::IndexMap;
use pathfinding::kuhn_munkres::kuhn_munkres;
use pathfinding::matrix::Matrix;

use super::scene::Scene;
use crate::source::canonical;

/// What agreeing types are worth.
pub const TYPE_WEIGHT: i64 = 1;
/// What an agreeing attribute is worth.
pub const ATTRIBUTE_WEIGHT: i64 = 2;
/// What finding a counterpart for a manipulated demo object is worth: more than any tree of
/// unmanipulated objects can add up to in practice.
pub const MANIPULATED_WEIGHT: i64 = 1000;

/// The demonstration's objects matched to the scene's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Matching {
    /// Demo id → scene id, in the demo's object order.
    pub pairs: IndexMap<String, String>,
    /// The summed similarity of the matched roots.
    pub similarity: i64,
}

struct Matcher<'s> {
    demo: &'s Scene,
    scene: &'s Scene,
    manipulated: &'s HashSet<String>,
    demo_children: Vec<Vec<usize>>,
    scene_children: Vec<Vec<usize>>,
    memo: HashMap<(usize, usize), i64>,
}

/// An optimal assignment of `rows` to `cols` by `weight`: pairs (row, col) of positive weight.
fn assign(rows: &[usize], cols: &[usize], weight: &mut dyn FnMut(usize, usize) -> i64) -> (i64, Vec<(usize, usize)>) {
    if rows.is_empty() || cols.is_empty() {
        return (0, Vec::new());
    }
    // Kuhn–Munkres wants no more rows than columns; transpose otherwise.
    let transposed = rows.len() > cols.len();
    let (r, c) = if transposed { (cols, rows) } else { (rows, cols) };
    let mut weights = Matrix::new(r.len(), c.len(), 0i64);
    for (i, &a) in r.iter().enumerate() {
        for (j, &b) in c.iter().enumerate() {
            weights[(i, j)] = if transposed { weight(b, a) } else { weight(a, b) };
        }
    }
    let (total, chosen) = kuhn_munkres(&weights);
    let pairs = chosen
        .iter()
        .enumerate()
        .filter(|&(i, &j)| weights[(i, j)] > 0)
        .map(|(i, &j)| if transposed { (c[j], r[i]) } else { (r[i], c[j]) })
        .collect();
    (total, pairs)
}

impl Matcher<'_> {
    fn similarity(&mut self, a: usize, b: usize) -> i64 {
        if let Some(&s) = self.memo.get(&(a, b)) {
            return s;
        }
        let (x, y) = (&self.demo.objects[a], &self.scene.objects[b]);
        let s = if canonical(&x.kind) != canonical(&y.kind) {
            0
        } else {
            let agreeing = x
                .attributes
                .iter()
                .filter(|(k, v)| y.attributes.get(*k).is_some_and(|w| canonical(w) == canonical(v)))
                .count() as i64;
            let (ca, cb) = (self.demo_children[a].clone(), self.scene_children[b].clone());
            let bonus = if self.manipulated.contains(&x.id) { MANIPULATED_WEIGHT } else { 0 };
            TYPE_WEIGHT + bonus + ATTRIBUTE_WEIGHT * agreeing + assign(&ca, &cb, &mut |i, j| self.similarity(i, j)).0
        };
        self.memo.insert((a, b), s);
        s
    }

    fn collect(&mut self, a: usize, b: usize, pairs: &mut IndexMap<String, String>) {
        pairs.insert(self.demo.objects[a].id.clone(), self.scene.objects[b].id.clone());
        let (ca, cb) = (self.demo_children[a].clone(), self.scene_children[b].clone());
        for (i, j) in assign(&ca, &cb, &mut |i, j| self.similarity(i, j)).1 {
            self.collect(i, j, pairs);
        }
    }
}

/// Matches every demo object that has a comparable counterpart, the `manipulated` ones (ids)
/// first; ties go the same way on every run (Kuhn–Munkres is deterministic for a given order).
pub fn match_scenes(demo: &Scene, scene: &Scene, manipulated: &HashSet<String>) -> Matching {
    let mut m = Matcher {
        demo,
        scene,
        manipulated,
        demo_children: demo.child_lists(),
        scene_children: scene.child_lists(),
        memo: HashMap::new(),
    };
    let (ra, rb) = (demo.children(None), scene.children(None));
    let (similarity, roots) = assign(&ra, &rb, &mut |i, j| m.similarity(i, j));
    let mut found = IndexMap::new();
    for (a, b) in roots {
        m.collect(a, b, &mut found);
    }
    let pairs = demo.objects.iter().filter_map(|o| found.get(&o.id).map(|s| (o.id.clone(), s.clone()))).collect();
    Matching { pairs, similarity }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(text: &str) -> Scene {
        Scene::from_json(text).expect("scene")
    }

    #[test]
    fn the_red_module_matches_the_red_module_wherever_it_sits() {
        let module = |m: &str, led: &str, drive: bool| {
            let drive = if drive {
                format!(r#",{{"id": "{m}-drive", "type": "Cartridge", "parent": "{m}-slot"}}"#)
            } else {
                String::new()
            };
            format!(
                r#"{{"id": "{m}", "type": "DockModule", "parent": "dock"}},
                   {{"id": "{m}-slot", "type": "DockSlot", "parent": "{m}"}}{drive},
                   {{"id": "{m}-led", "type": "DockLED", "parent": "{m}", "attributes": {{"colour": "{led}"}}}}"#
            )
        };
        let demo = scene(&format!(
            r#"{{"objects": [{{"id": "dock", "type": "DockDrawer"}}, {}, {}, {}]}}"#,
            module("a", "red", true),
            module("b", "green", true),
            module("c", "green", false)
        ));
        let new = scene(&format!(
            r#"{{"objects": [{{"id": "dock", "type": "DockDrawer"}}, {}, {}, {}]}}"#,
            module("x", "green", true),
            module("y", "green", false),
            module("z", "red", true)
        ));
        let m = match_scenes(&demo, &new, &HashSet::new());
        assert_eq!(m.pairs["a"], "z");
        assert_eq!(m.pairs["a-drive"], "z-drive");
        assert_eq!(m.pairs["b"], "x");
        assert_eq!(m.pairs["c"], "y");
        assert!(!m.pairs.contains_key("c-drive"));
    }

    #[test]
    fn manipulated_objects_get_counterparts_first() {
        let slot = |id: &str, drive: Option<&str>| {
            let drive =
                drive.map_or(String::new(), |d| format!(r#",{{"id": "{d}", "type": "Cartridge", "parent": "{id}"}}"#));
            format!(r#"{{"id": "{id}", "type": "DockSlot"}}{drive}"#)
        };
        let demo = scene(&format!(r#"{{"objects": [{}, {}]}}"#, slot("s1", Some("d1")), slot("s2", Some("d2"))));
        let new = scene(&format!(r#"{{"objects": [{}, {}]}}"#, slot("t1", None), slot("t2", Some("e2"))));
        assert_eq!(match_scenes(&demo, &new, &HashSet::new()).pairs.get("d2"), None);
        let m = match_scenes(&demo, &new, &HashSet::from(["d2".to_string()]));
        assert_eq!(m.pairs["d2"], "e2");
        assert_eq!(m.pairs["s2"], "t2");
    }

    #[test]
    fn objects_of_other_types_stay_unmatched() {
        let demo = scene(r#"{"objects": [{"id": "b", "type": "Block"}, {"id": "p", "type": "Prism"}]}"#);
        let new = scene(r#"{"objects": [{"id": "q", "type": "Block"}]}"#);
        let m = match_scenes(&demo, &new, &HashSet::new());
        assert_eq!(m.pairs.len(), 1);
        assert_eq!(m.pairs["b"], "q");
    }
}
