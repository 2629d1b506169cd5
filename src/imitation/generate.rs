//! Seeded new scenes for a demonstration: a program of the scene profile's generator, the first
//! whose condition the demonstration's scene meets, run step by step (see `profile::Step`) with
//! a ChaCha8 generator, so the same seed gives the same scene on every machine. The library
//! knows the steps, never the set-up they describe.

use std::collections::HashMap;

use rand::seq::{IndexedRandom, SliceRandom};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::profile::{Arg, PoseRange, Profile, Range, Selector, Step};
use super::scene::{Object, Pose, Relation, Scene};
use crate::ir::Value;
use crate::source::canonical;

/// A new random scene like `demo`, made by the first program of the profile that applies (the
/// demo scene itself, objects shuffled, when none does).
pub fn new_scene(demo: &Scene, profile: &Profile, seed: u64) -> Scene {
    let mut g =
        Generator { rng: ChaCha8Rng::seed_from_u64(seed), scene: demo.clone(), marked: None, fresh: HashMap::new() };
    let program = profile.generator.iter().find(|p| g.first(&p.when_type).is_some());
    for step in program.map(|p| p.steps.as_slice()).unwrap_or_default() {
        g.run(step);
    }
    g.number_fresh_ids();
    g.scene.objects.shuffle(&mut g.rng);
    g.scene
}

struct Generator {
    rng: ChaCha8Rng,
    scene: Scene,
    /// The object a `mark` step chose.
    marked: Option<String>,
    /// Objects given a fresh id, by prefix, to be numbered in random order at the end.
    fresh: HashMap<String, Vec<String>>,
}

impl Generator {
    fn is(o: &Object, ty: &str) -> bool {
        canonical(&o.kind) == canonical(ty)
    }

    /// The id of the first object of a type.
    fn first(&self, ty: &str) -> Option<String> {
        self.scene.objects.iter().find(|o| Self::is(o, ty)).map(|o| o.id.clone())
    }

    fn sample(&mut self, r: Range) -> f64 {
        match r {
            Range::Fixed(x) => x,
            Range::Between(a, b) if b > a => self.rng.random_range(a..b),
            Range::Between(a, _) => a,
        }
    }

    fn pose(&mut self, p: PoseRange) -> Pose {
        let (angle, x, y, z) = (self.sample(p.angle), self.sample(p.x), self.sample(p.y), self.sample(p.z));
        Pose::planar(angle, x, y, z)
    }

    /// A placeholder id for a new object; numbered at the end.
    fn fresh_id(&mut self, prefix: &str) -> String {
        let ids = self.fresh.entry(prefix.to_string()).or_default();
        let id = format!("\u{0}{prefix}\u{0}{}", ids.len());
        ids.push(id.clone());
        id
    }

    fn selects(&self, o: &Object, s: &Selector) -> bool {
        s.kind.as_ref().is_none_or(|k| Self::is(o, k))
            && s.part_of_type
                .as_ref()
                .is_none_or(|t| o.part_of.as_deref().and_then(|w| self.scene.object(w)).is_some_and(|w| Self::is(w, t)))
    }

    /// Every part of `id`, transitively.
    fn parts(&self, id: &str) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack = vec![id.to_string()];
        while let Some(at) = stack.pop() {
            for (i, o) in self.scene.objects.iter().enumerate() {
                if o.part_of.as_deref() == Some(at.as_str()) {
                    stack.push(o.id.clone());
                    out.push(i);
                }
            }
        }
        out
    }

    fn rename(&mut self, from: &str, to: &str) {
        for o in &mut self.scene.objects {
            if o.id == from {
                o.id = to.to_string();
            }
            for place in [&mut o.part_of, &mut o.on] {
                if place.as_deref() == Some(from) {
                    *place = Some(to.to_string());
                }
            }
        }
    }

    fn add(&mut self, kind: &str, prefix: &str, on: String, pose: Pose) {
        let id = self.fresh_id(prefix);
        let object = Object {
            id,
            kind: kind.to_string(),
            part_of: None,
            on: Some(on),
            pose: Some(pose),
            attributes: Default::default(),
        };
        self.scene.objects.push(object);
    }

    fn run(&mut self, step: &Step) {
        match step {
            Step::Rename { kind, to, parts } => {
                let Some(id) = self.first(kind) else { return };
                let members: Vec<String> =
                    self.parts(&id).into_iter().map(|i| self.scene.objects[i].id.clone()).collect();
                for p in members {
                    let new = self.fresh_id(parts);
                    self.rename(&p, &new);
                }
                self.rename(&id, &canonical(to));
            }
            Step::Remove { kind } => self.scene.objects.retain(|o| !Self::is(o, kind)),
            Step::Mark { kind, key, value, otherwise } => {
                let candidates: Vec<usize> =
                    (0..self.scene.objects.len()).filter(|&i| Self::is(&self.scene.objects[i], kind)).collect();
                let chosen = candidates.choose(&mut self.rng).copied();
                self.marked = chosen.map(|i| self.scene.objects[i].id.clone());
                for i in candidates {
                    let v = if Some(i) == chosen { value } else { otherwise };
                    self.scene.objects[i].attributes.insert(key.clone(), v.clone());
                }
            }
            Step::Fill { kind, ids, into, beside_marked, probability, at_least, pose } => {
                let marked_whole =
                    self.marked.as_deref().and_then(|m| self.scene.object(m)).and_then(|m| m.part_of.clone());
                let places: Vec<(String, bool)> = self
                    .scene
                    .objects
                    .iter()
                    .filter(|o| Self::is(o, into))
                    .map(|o| (o.id.clone(), *beside_marked && o.part_of.is_some() && o.part_of == marked_whole))
                    .collect();
                let mut fill: Vec<bool> = places
                    .iter()
                    .map(|(_, forced)| *forced || self.rng.random_bool(probability.clamp(0.0, 1.0)))
                    .collect();
                // Top up to `at_least`, choosing among the empty places at random.
                let mut empty: Vec<usize> = (0..fill.len()).filter(|&i| !fill[i]).collect();
                empty.shuffle(&mut self.rng);
                while fill.iter().filter(|&&f| f).count() < (*at_least).min(fill.len()) {
                    let Some(i) = empty.pop() else { break };
                    fill[i] = true;
                }
                for ((place, _), f) in places.into_iter().zip(fill) {
                    if f {
                        let p = self.pose(*pose);
                        self.add(kind, ids, place, p);
                    }
                }
            }
            Step::Scatter { kind, ids, count, onto, pose } => {
                let places: Vec<String> =
                    self.scene.objects.iter().filter(|o| self.selects(o, onto)).map(|o| o.id.clone()).collect();
                let n = if count.1 > count.0 { self.rng.random_range(count.0..=count.1) } else { count.0 };
                for _ in 0..n {
                    let Some(place) = places.choose(&mut self.rng).cloned() else { break };
                    let p = self.pose(*pose);
                    self.add(kind, ids, place, p);
                }
            }
            Step::Arrange { on, ids, cells, origin, spacing, jitter } => {
                let on = canonical(on);
                let mut grid: Vec<(u32, u32)> = (0..cells.0).flat_map(|x| (0..cells.1).map(move |y| (x, y))).collect();
                grid.shuffle(&mut self.rng);
                let resting: Vec<usize> = (0..self.scene.objects.len())
                    .filter(|&i| self.scene.objects[i].on.as_deref() == Some(on.as_str()))
                    .collect();
                for (i, (cx, cy)) in resting.into_iter().zip(grid.into_iter().cycle()) {
                    let j = jitter.abs();
                    let x =
                        origin.0 + spacing * f64::from(cx) + if j > 0.0 { self.rng.random_range(-j..j) } else { 0.0 };
                    let y =
                        origin.1 + spacing * f64::from(cy) + if j > 0.0 { self.rng.random_range(-j..j) } else { 0.0 };
                    let heading = self.rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                    let old = self.scene.objects[i].id.clone();
                    let new = self.fresh_id(ids);
                    self.rename(&old, &new);
                    self.scene.objects[i].pose = Some(Pose::planar(heading, x, y, 0.0));
                }
            }
            Step::Pose { kind, pose } => {
                let p = self.pose(*pose);
                if let Some(o) = self.scene.objects.iter_mut().find(|o| Self::is(o, kind)) {
                    o.pose = Some(p);
                }
            }
            Step::Relation { predicate, args, for_each } => {
                let targets: Vec<Option<String>> = match for_each {
                    Some(s) => {
                        self.scene.objects.iter().filter(|o| self.selects(o, s)).map(|o| Some(o.id.clone())).collect()
                    }
                    None => vec![None],
                };
                for target in targets {
                    let values = self.relation_args(args, target.as_deref());
                    self.scene.relations.push(Relation::new(predicate, values));
                }
            }
        }
    }

    fn relation_args(&mut self, args: &[Arg], each: Option<&str>) -> Vec<Value> {
        let mut out = Vec::new();
        for a in args {
            match a {
                Arg::Pose { pose } => {
                    let (r, t) = self.pose(*pose).values();
                    out.extend([r, t]);
                }
                Arg::IdOf { id_of } => out.push(Value::sym(&self.first(id_of).unwrap_or_default())),
                Arg::Each { .. } => out.push(Value::sym(each.unwrap_or_default())),
                Arg::Value(v) => {
                    out.push(Value::from_json_with_matrices(v).unwrap_or_else(|_| Value::sym(&v.to_string())))
                }
            }
        }
        out
    }

    /// Gives the new objects of each prefix the ids `PREFIX-1…` in random order.
    fn number_fresh_ids(&mut self) {
        let fresh = std::mem::take(&mut self.fresh);
        let mut prefixes: Vec<&String> = fresh.keys().collect();
        prefixes.sort();
        for prefix in prefixes {
            let placeholders = &fresh[prefix];
            let mut numbers: Vec<usize> = (1..=placeholders.len()).collect();
            numbers.shuffle(&mut self.rng);
            for (p, n) in placeholders.iter().zip(numbers) {
                let id = canonical(&format!("{prefix}-{n}"));
                self.rename(p, &id);
                for r in &mut self.scene.relations {
                    for a in &mut r.args {
                        if *a == Value::sym(p) {
                            *a = Value::sym(&id);
                        }
                    }
                }
            }
        }
    }
}
