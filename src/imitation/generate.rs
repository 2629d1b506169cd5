//! Seeded new scenes for a demonstration, of the kind the paper tested imitation in.
//!
//! For a dock demonstration: the same dock and case, but the drawer and every object in it get a
//! fresh id (so matching cannot go by name), a random module has the red LED and a drive, each
//! other module holds a drive or not (at least one does), one to three spare drives lie on
//! random case spots, and the drawer's open and closed positions, the discard bin's free spot
//! and the drives' poses are drawn at random. For a block demonstration: the same number of
//! blocks with fresh ids, each on the table at a random place and heading. Both arms reach
//! everything; `reach` can be edited afterwards to test embodiment.

use rand::seq::{IndexedRandom, SliceRandom};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::scene::{Object, Pose, Reach, Relation, Scene};
use crate::ir::Value;
use crate::source::canonical;

fn is(o: &Object, ty: &str) -> bool {
    canonical(&o.kind) == ty
}

fn fresh_ids(rng: &mut ChaCha8Rng, prefix: &str, n: usize) -> Vec<String> {
    let mut ids: Vec<String> = (1..=n).map(|k| format!("{prefix}-{k}")).collect();
    ids.shuffle(rng);
    ids
}

fn small_pose(rng: &mut ChaCha8Rng, spread: f64) -> Pose {
    Pose::planar(
        rng.random_range(-0.05..0.05),
        rng.random_range(-spread..spread),
        rng.random_range(-spread..spread),
        rng.random_range(0.0..spread),
    )
}

/// A new random scene like the demonstration's initial scene `demo`.
pub fn new_scene(demo: &Scene, seed: u64) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    if demo.objects.iter().any(|o| is(o, "dockdrawer")) { dock(demo, &mut rng) } else { blocks(demo, &mut rng) }
}

fn descendants(scene: &Scene, root: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_string()];
    while let Some(id) = stack.pop() {
        for i in scene.children(Some(&id)) {
            stack.push(scene.objects[i].id.clone());
            out.push(i);
        }
    }
    out
}

fn dock(demo: &Scene, rng: &mut ChaCha8Rng) -> Scene {
    let drawer = demo.objects.iter().find(|o| is(o, "dockdrawer")).expect("a dock scene has a drawer");
    let case = drawer.parent.clone().unwrap_or_else(|| "dock-case".to_string());
    // Keep everything but the drives; rename the drawer's parts.
    let mut objects: Vec<Object> = demo.objects.iter().filter(|o| !is(o, "cartridge")).cloned().collect();
    let kept = Scene { objects: objects.clone(), ..demo.clone() };
    let parts = descendants(&kept, &drawer.id);
    let names = fresh_ids(rng, "part", parts.len());
    let mut rename: std::collections::HashMap<String, String> =
        parts.iter().zip(names).map(|(&i, new)| (kept.objects[i].id.clone(), new)).collect();
    rename.insert(drawer.id.clone(), "drawer".to_string());
    for o in &mut objects {
        if let Some(new) = rename.get(&o.id) {
            o.id = new.clone();
        }
        if let Some(new) = o.parent.as_ref().and_then(|p| rename.get(p)) {
            o.parent = Some(new.clone());
        }
        o.attributes.shift_remove("colour");
    }
    let renamed = Scene { objects: objects.clone(), ..demo.clone() };
    let modules: Vec<String> = renamed.objects.iter().filter(|o| is(o, "dockmodule")).map(|o| o.id.clone()).collect();
    let part = |module: &str, ty: &str| {
        renamed
            .children(Some(module))
            .into_iter()
            .map(|i| &renamed.objects[i])
            .find(|o| is(o, ty))
            .map(|o| o.id.clone())
    };
    let red = rng.random_range(0..modules.len().max(1));
    let mut occupied: Vec<bool> = (0..modules.len()).map(|m| m == red || rng.random_bool(0.5)).collect();
    if modules.len() > 1 && occupied.iter().filter(|&&o| o).count() < 2 {
        let other = (red + 1 + rng.random_range(0..modules.len() - 1)) % modules.len();
        occupied[other] = true;
    }
    for (m, module) in modules.iter().enumerate() {
        if let Some(led) = part(module, "dockled")
            && let Some(o) = objects.iter_mut().find(|o| o.id == led)
        {
            o.attributes.insert("colour".to_string(), if m == red { "red" } else { "green" }.to_string());
        }
    }
    let spots: Vec<String> = demo
        .objects
        .iter()
        .filter(|o| o.parent.as_deref() == Some(case.as_str()) && is(o, "block"))
        .map(|o| o.id.clone())
        .collect();
    let spares = rng.random_range(1..=3);
    let ids = fresh_ids(rng, "drive", occupied.iter().filter(|&&o| o).count() + spares);
    let mut ids = ids.into_iter();
    for (m, module) in modules.iter().enumerate() {
        if occupied[m]
            && let (Some(slot), Some(id)) = (part(module, "dockslot"), ids.next())
        {
            let pose = small_pose(rng, 0.01);
            objects.push(Object {
                id,
                kind: "Cartridge".into(),
                parent: Some(slot),
                pose: Some(pose),
                attributes: Default::default(),
            });
        }
    }
    for id in ids {
        let spot = spots.choose(rng).cloned().unwrap_or_else(|| case.clone());
        let pose =
            Pose::planar(rng.random_range(-0.3..0.3), rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2), 0.05);
        objects.push(Object {
            id,
            kind: "Cartridge".into(),
            parent: Some(spot),
            pose: Some(pose),
            attributes: Default::default(),
        });
    }
    let closed = Pose::planar(0.0, rng.random_range(0.0..0.3), 0.0, 0.025);
    if let Some(o) = objects.iter_mut().find(|o| is(o, "dockdrawer")) {
        o.parent = Some(case.clone());
        o.pose = Some(closed);
    }
    objects.shuffle(rng);
    let drawer_id = "drawer".to_string();
    let target = |mode: &str, pose: Pose| {
        let (r, t) = pose.values();
        Relation::new("drawer-target", vec![Value::sym(&drawer_id), Value::sym(mode), Value::sym(&case), r, t])
    };
    let open = Pose::planar(0.0, rng.random_range(3.4..3.9), rng.random_range(-0.05..0.05), 0.025);
    let shut = Pose::planar(0.0, rng.random_range(0.0..0.2), rng.random_range(-0.05..0.05), 0.025);
    let bin = Pose::planar(
        rng.random_range(-0.5..0.5),
        rng.random_range(-2.6..-1.8),
        rng.random_range(0.4..2.1),
        rng.random_range(6.0..8.0),
    );
    let spot = |place: &str, pose: Pose| {
        let (r, t) = pose.values();
        Relation::new("free-spot", vec![Value::sym(place), r, t])
    };
    let mut relations = vec![target("open", open), target("closed", shut), spot("discard-bin", bin)];
    for s in &spots {
        relations.push(spot(s, small_pose(rng, 0.2)));
    }
    Scene { objects, gripping: ["nothing".into(), "nothing".into()], reach: Reach::default(), relations }
}

fn blocks(demo: &Scene, rng: &mut ChaCha8Rng) -> Scene {
    let on_table: Vec<usize> = demo.children(Some("table"));
    let ids = fresh_ids(rng, "block", on_table.len());
    let mut objects: Vec<Object> =
        demo.objects.iter().enumerate().filter(|(i, _)| !on_table.contains(i)).map(|(_, o)| o.clone()).collect();
    // Blocks lie on a grid of cells, one each, at a random place and heading within the cell.
    let mut cells: Vec<(i32, i32)> = (0..6).flat_map(|x| (0..4).map(move |y| (x, y))).collect();
    cells.shuffle(rng);
    for ((&i, id), (cx, cy)) in on_table.iter().zip(ids).zip(cells.into_iter().cycle()) {
        let x = -1.5 + 0.5 * f64::from(cx) + rng.random_range(-0.1..0.1);
        let y = 0.5 + 0.5 * f64::from(cy) + rng.random_range(-0.1..0.1);
        let pose = Pose::planar(rng.random_range(-std::f64::consts::PI..std::f64::consts::PI), x, y, 0.0);
        objects.push(Object { id, pose: Some(pose), parent: Some("table".into()), ..demo.objects[i].clone() });
    }
    objects.shuffle(rng);
    Scene { objects, gripping: ["nothing".into(), "nothing".into()], reach: Reach::default(), relations: Vec::new() }
}
