//! Object matching: the demonstration's objects to the new scene's (the paper's step B), as one
//! optimal assignment (Kuhn–Munkres, from the `pathfinding` crate).
//!
//! An object is what it is and what it is part of; where a loose object rests is incidental. So
//! a demo object may be paired with any scene object of its type (and none of another), and the
//! score of a pair adds up what they share:
//! - [`TYPE_WEIGHT`], and [`ATTRIBUTE_WEIGHT`] for each attribute both have with the same value;
//! - [`KIND_WEIGHT`] when both are fixed parts, both rest somewhere, or both do neither;
//! - the similarity of their own part-whole trees (the same score over their parts, paired
//!   optimally), and of their contexts: the place each rests on (or the whole each is part of),
//!   then that one's whole, and so on up, level by level. Structure is a bonus, never a gate: a
//!   spare drive resting on a spot of another type still finds its counterpart.
//!
//! The objects the chosen cover names are assigned first, all in one problem (each with
//! [`NAMED_WEIGHT`] more). What rests on what among them cannot be scored pair by pair, so the
//! named places are then assigned once more, the named loose objects fixed, each place earning
//! [`SUPPORT_WEIGHT`] for every named object whose counterpart rests on it as the demo object
//! rests on the place (the slot a drive is taken from is the slot its counterpart is in). The
//! rest are assigned last among the scene objects left. A demo object whose id the domain uses
//! as a constant (`discard-bin`) can only be the scene object of that id.

use std::collections::{HashMap, HashSet};

use indexmap::IndexMap;
use pathfinding::kuhn_munkres::kuhn_munkres;
use pathfinding::matrix::Matrix;

use super::scene::{Object, Scene};
use crate::source::canonical;

/// What agreeing types are worth.
pub const TYPE_WEIGHT: i64 = 1;
/// What an agreeing attribute is worth.
pub const ATTRIBUTE_WEIGHT: i64 = 2;
/// What being the same kind of object (part, resting, free) is worth.
pub const KIND_WEIGHT: i64 = 4;
/// What a counterpart for a named demo object is worth beside the others.
pub const NAMED_WEIGHT: i64 = 1_000_000;
/// What a place earns for each named object whose counterpart rests on it as in the demo.
pub const SUPPORT_WEIGHT: i64 = 10_000;

/// The demonstration's objects matched to the scene's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Matching {
    /// Demo id → scene id, in the demo's object order.
    pub pairs: IndexMap<String, String>,
    /// The summed score of the named objects' pairs.
    pub similarity: i64,
}

struct Matcher<'s> {
    demo: &'s Scene,
    scene: &'s Scene,
    demo_parts: Vec<Vec<usize>>,
    scene_parts: Vec<Vec<usize>>,
    demo_index: HashMap<&'s str, usize>,
    scene_index: HashMap<&'s str, usize>,
    memo: HashMap<(usize, usize), i64>,
}

/// An optimal assignment of `rows` to `cols` by `weight` (`None`: not allowed): the pairs chosen
/// and their total weight.
fn assign(
    rows: &[usize],
    cols: &[usize],
    weight: &mut dyn FnMut(usize, usize) -> Option<i64>,
) -> (i64, Vec<(usize, usize)>) {
    if rows.is_empty() || cols.is_empty() {
        return (0, Vec::new());
    }
    // Kuhn–Munkres wants no more rows than columns; transpose otherwise. A pair that is not
    // allowed weighs so little that it is chosen only where nothing else is, and is dropped.
    let transposed = rows.len() > cols.len();
    let (r, c) = if transposed { (cols, rows) } else { (rows, cols) };
    let forbidden = -(1i64 << 50);
    let mut weights = Matrix::new(r.len(), c.len(), forbidden);
    for (i, &a) in r.iter().enumerate() {
        for (j, &b) in c.iter().enumerate() {
            let w = if transposed { weight(b, a) } else { weight(a, b) };
            weights[(i, j)] = w.unwrap_or(forbidden);
        }
    }
    let (_, chosen) = kuhn_munkres(&weights);
    let mut total = 0;
    let mut pairs = Vec::new();
    for (i, &j) in chosen.iter().enumerate() {
        if weights[(i, j)] > forbidden {
            total += weights[(i, j)];
            pairs.push(if transposed { (c[j], r[i]) } else { (r[i], c[j]) });
        }
    }
    (total, pairs)
}

/// Fixed part, resting, or neither.
fn kind(o: &Object) -> u8 {
    match (&o.part_of, &o.on) {
        (Some(_), _) => 1,
        (None, Some(_)) => 2,
        (None, None) => 0,
    }
}

impl Matcher<'_> {
    fn objects(&self) -> (&[Object], &[Object]) {
        (&self.demo.objects, &self.scene.objects)
    }

    /// Type, attributes and kind of a pair, or `None` when the types differ.
    fn local(&self, a: usize, b: usize) -> Option<i64> {
        let (x, y) = (&self.objects().0[a], &self.objects().1[b]);
        if canonical(&x.kind) != canonical(&y.kind) {
            return None;
        }
        let agreeing = x
            .attributes
            .iter()
            .filter(|(k, v)| y.attributes.get(*k).is_some_and(|w| canonical(w) == canonical(v)))
            .count() as i64;
        Some(TYPE_WEIGHT + ATTRIBUTE_WEIGHT * agreeing + if kind(x) == kind(y) { KIND_WEIGHT } else { 0 })
    }

    /// The similarity of two part-whole trees: the pair's own score and an optimal pairing of
    /// their parts (0 when the types differ).
    fn tree(&mut self, a: usize, b: usize) -> i64 {
        if let Some(&s) = self.memo.get(&(a, b)) {
            return s;
        }
        let s = match self.local(a, b) {
            None => 0,
            Some(own) => {
                let (pa, pb) = (self.demo_parts[a].clone(), self.scene_parts[b].clone());
                own + assign(&pa, &pb, &mut |i, j| self.local(i, j).map(|_| self.tree(i, j))).0
            }
        };
        self.memo.insert((a, b), s);
        s
    }

    /// What an object hangs from, level by level up.
    fn context(objects: &[Object], index: &HashMap<&str, usize>, o: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut at = o;
        while let Some(&p) = objects[at].parent().and_then(|p| index.get(p)) {
            if out.contains(&p) || out.len() > objects.len() {
                break;
            }
            out.push(p);
            at = p;
        }
        out
    }

    /// The score of pairing demo object `a` with scene object `b`, `None` when not allowed.
    fn score(&mut self, a: usize, b: usize) -> Option<i64> {
        self.local(a, b)?;
        let own = self.tree(a, b);
        let ca = Self::context(&self.demo.objects, &self.demo_index, a);
        let cb = Self::context(&self.scene.objects, &self.scene_index, b);
        let bonus: i64 = ca.iter().zip(&cb).map(|(&x, &y)| self.tree(x, y)).sum();
        Some(own + bonus)
    }
}

/// Matches the demo objects to the scene's: the `named` ones (ids) first, all in one optimal
/// assignment, then the others among the scene objects left; `constants` (ids the domain uses
/// as constants) only pair with the scene object of the same id. Ties go the same way on every
/// run.
pub fn match_scenes(demo: &Scene, scene: &Scene, named: &HashSet<String>, constants: &HashSet<String>) -> Matching {
    let mut m = Matcher {
        demo,
        scene,
        demo_parts: demo.part_lists(),
        scene_parts: scene.part_lists(),
        demo_index: demo.objects.iter().enumerate().map(|(i, o)| (o.id.as_str(), i)).collect(),
        scene_index: scene.objects.iter().enumerate().map(|(i, o)| (o.id.as_str(), i)).collect(),
        memo: HashMap::new(),
    };
    let allowed = |a: &Object, b: &Object| !constants.contains(&a.id) || a.id == b.id;
    let named_rows: Vec<usize> = (0..demo.objects.len()).filter(|&i| named.contains(&demo.objects[i].id)).collect();
    let other_rows: Vec<usize> = (0..demo.objects.len()).filter(|&i| !named.contains(&demo.objects[i].id)).collect();
    let all_cols: Vec<usize> = (0..scene.objects.len()).collect();
    let (_, mut first) = assign(&named_rows, &all_cols, &mut |a, b| {
        if allowed(&demo.objects[a], &scene.objects[b]) { m.score(a, b).map(|s| s + NAMED_WEIGHT) } else { None }
    });
    // The named places again, the named loose objects fixed: a place where a counterpart rests
    // as in the demo earns the support weight.
    let loose: HashMap<usize, usize> = first.iter().copied().filter(|&(a, _)| demo.objects[a].on.is_some()).collect();
    let places: Vec<usize> = named_rows.iter().copied().filter(|a| !loose.contains_key(a)).collect();
    let held: HashSet<usize> = loose.values().copied().collect();
    let open_cols: Vec<usize> = (0..scene.objects.len()).filter(|b| !held.contains(b)).collect();
    let supports = |a: usize, b: usize| -> i64 {
        let resting = loose.iter().filter(|&(&x, &y)| {
            demo.objects[x].on.as_deref() == Some(demo.objects[a].id.as_str())
                && scene.objects[y].on.as_deref() == Some(scene.objects[b].id.as_str())
        });
        SUPPORT_WEIGHT * resting.count() as i64
    };
    let (_, placed) = assign(&places, &open_cols, &mut |a, b| {
        if allowed(&demo.objects[a], &scene.objects[b]) {
            m.score(a, b).map(|s| s + NAMED_WEIGHT + supports(a, b))
        } else {
            None
        }
    });
    first.retain(|(a, _)| loose.contains_key(a));
    first.extend(placed);
    let similarity = first.iter().filter_map(|&(a, b)| m.score(a, b)).sum();
    let taken: HashSet<usize> = first.iter().map(|&(_, b)| b).collect();
    let free_cols: Vec<usize> = all_cols.into_iter().filter(|b| !taken.contains(b)).collect();
    let (_, rest) = assign(&other_rows, &free_cols, &mut |a, b| {
        if allowed(&demo.objects[a], &scene.objects[b]) { m.score(a, b) } else { None }
    });
    let found: HashMap<usize, usize> = first.into_iter().chain(rest).collect();
    let pairs = (0..demo.objects.len())
        .filter_map(|a| found.get(&a).map(|&b| (demo.objects[a].id.clone(), scene.objects[b].id.clone())))
        .collect();
    Matching { pairs, similarity }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::imitation::profile::Profile;

    fn scene(text: &str) -> Scene {
        Scene::from_json(text, &Profile::default()).expect("scene")
    }

    fn module(m: &str, led: &str, drive: bool, whole: &str) -> String {
        let drive = if drive {
            format!(r#",{{"id": "{m}-drive", "type": "Cartridge", "on": "{m}-slot"}}"#)
        } else {
            String::new()
        };
        format!(
            r#"{{"id": "{m}", "type": "DockModule", "part_of": "{whole}"}},
               {{"id": "{m}-slot", "type": "DockSlot", "part_of": "{m}"}}{drive},
               {{"id": "{m}-led", "type": "DockLED", "part_of": "{m}", "attributes": {{"colour": "{led}"}}}}"#
        )
    }

    fn names(ids: &[&str]) -> HashSet<String> {
        ids.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn the_drive_of_the_red_module_matches_the_drive_of_the_red_module() {
        let demo = scene(&format!(
            r#"{{"objects": [{{"id": "dock", "type": "DockDrawer"}}, {}, {}, {}]}}"#,
            module("a", "red", true, "dock"),
            module("b", "green", true, "dock"),
            module("c", "green", false, "dock")
        ));
        let new = scene(&format!(
            r#"{{"objects": [{{"id": "dock", "type": "DockDrawer"}}, {}, {}, {}]}}"#,
            module("x", "green", true, "dock"),
            module("y", "green", false, "dock"),
            module("z", "red", true, "dock")
        ));
        let m = match_scenes(&demo, &new, &names(&["a-drive", "b-drive"]), &HashSet::new());
        assert_eq!(m.pairs["a-drive"], "z-drive");
        assert_eq!(m.pairs["b-drive"], "x-drive");
        assert_eq!(m.pairs["a"], "z");
        assert_eq!(m.pairs["c"], "y");
    }

    #[test]
    fn a_loose_object_finds_a_counterpart_wherever_it_rests() {
        // The demo's spare rests on a block; the scene's on a prism.
        let demo = scene(
            r#"{"objects": [{"id": "case", "type": "DockCase"}, {"id": "spot", "type": "Block", "part_of": "case"},
                {"id": "spare", "type": "Cartridge", "on": "spot"}]}"#,
        );
        let new = scene(
            r#"{"objects": [{"id": "case", "type": "DockCase"}, {"id": "prism", "type": "Prism", "part_of": "case"},
                {"id": "drive", "type": "Cartridge", "on": "prism"}]}"#,
        );
        let m = match_scenes(&demo, &new, &names(&["spare"]), &HashSet::new());
        assert_eq!(m.pairs.get("spare").map(String::as_str), Some("drive"));
    }

    #[test]
    fn types_never_mix_and_constants_keep_their_ids() {
        let demo = scene(r#"{"objects": [{"id": "bin", "type": "Block"}, {"id": "p", "type": "Prism"}]}"#);
        let new = scene(r#"{"objects": [{"id": "q", "type": "Block"}, {"id": "bin", "type": "Block"}]}"#);
        let m = match_scenes(&demo, &new, &names(&["bin", "p"]), &names(&["bin"]));
        assert_eq!(m.pairs.get("bin").map(String::as_str), Some("bin"));
        assert!(!m.pairs.contains_key("p"));
    }
}
