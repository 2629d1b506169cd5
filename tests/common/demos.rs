//! Demonstrations of our own in the SMILE format: a dock of any size laid out as SMILE names
//! its objects, a task planned in it, and the plan written down step by step as a SMILE
//! recording would keep it (each step's object types and what each hand holds).

use htnc::CompiledDomain;
use htnc::imitation::{Profile, Scene};
use htnc::ir::{Network, Symbol, TaskTemplate, Term, Value};
use htnc::logic::State;
use serde_json::{Value as Json, json};

/// A dock as SMILE lays it out: `dock-body` with `modules` modules (`dock-body_K` with slot
/// `_1`, switch `_2`, LED `_3`), drives `cN` in the slots of `filled` (listed after their slot),
/// a case `dock-case` with `spots` spots and one spare on each of the first `spares`, a table
/// and a discard bin. The LED of module `red` is red, the others green; poses make it a scene
/// the robot can work in (drawer closed, both arms reaching everything).
pub fn dock_scene(modules: usize, filled: &[usize], red: usize, spots: usize, spares: usize) -> Scene {
    let mut objects = vec![json!({"id": "table", "type": "Block"}), json!({"id": "dock-case", "type": "DockCase"})];
    let pose = |x: f64, z: f64| json!({"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [[x], [0.0], [z]]});
    objects.push(json!({"id": "dock-body", "type": "DockDrawer", "on": "dock-case", "pose": pose(0.2, 0.025)}));
    let mut drive = 0;
    for k in 1..=modules {
        let m = format!("dock-body_{k}");
        objects.push(json!({"id": m, "type": "DockModule", "part_of": "dock-body"}));
        objects.push(json!({"id": format!("{m}_1"), "type": "DockSlot", "part_of": m}));
        if filled.contains(&k) {
            drive += 1;
            objects.push(json!({"id": format!("c{drive}"), "type": "Cartridge", "on": format!("{m}_1"), "pose": pose(0.0, 0.01)}));
        }
        objects.push(json!({"id": format!("{m}_2"), "type": "DockSwitch", "part_of": m}));
        let colour = if k == red { "red" } else { "green" };
        objects
            .push(json!({"id": format!("{m}_3"), "type": "DockLED", "part_of": m, "attributes": {"colour": colour}}));
    }
    for j in 1..=spots {
        let s = format!("dock-case_{j}");
        objects.push(json!({"id": s, "type": "Block", "part_of": "dock-case"}));
        if j <= spares {
            drive += 1;
            objects.push(
                json!({"id": format!("c{drive}"), "type": "Cartridge", "on": s, "pose": pose(0.05 * j as f64, 0.05)}),
            );
        }
    }
    objects.push(json!({"id": "discard-bin", "type": "Block"}));
    let mut relations = vec![
        json!([
            "drawer-target",
            "dock-body",
            "open",
            "dock-case",
            [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            [[3.6], [0.0], [0.025]]
        ]),
        json!([
            "drawer-target",
            "dock-body",
            "closed",
            "dock-case",
            [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            [[0.1], [0.0], [0.025]]
        ]),
    ];
    for z in [6.0, 7.0, 8.0] {
        relations.push(json!(["free-spot", "discard-bin", [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [[-2.0], [1.0], [z]]]));
    }
    let text = json!({ "objects": objects, "relations": relations }).to_string();
    Scene::from_json(&text, &super::profile()).expect("a dock of our own")
}

/// Plans `intentions` (`(TASK ARG…)` with symbols and numbers) in `scene` and writes the plan as
/// a SMILE demonstration.
pub fn demonstrate(d: &CompiledDomain, scene: &Scene, profile: &Profile, intentions: &[Json]) -> Json {
    let tasks = intentions
        .iter()
        .map(|i| {
            let items = i.as_array().expect("[TASK, ARG…]");
            let task = d.domain.task(Symbol::intern(items[0].as_str().expect("a name"))).expect("a task of the domain");
            let args = items[1..].iter().map(|a| Term::Const(Value::from_json(a).expect("a value"))).collect();
            TaskTemplate { task, args, span: Default::default() }
        })
        .collect();
    let init = State::from_facts(&d.domain, &scene.facts(profile));
    let outcome =
        htnc::planner::plan(&d.domain, init.clone(), &Network::sequence(tasks), &Default::default()).expect("plan");
    let plan = outcome
        .plans
        .into_iter()
        .next()
        .unwrap_or_else(|| panic!("no plan for the demonstration: {:?}", outcome.failure));
    let actions = plan.actions.iter().map(|a| (d.domain.tasks[a.task.index()].name, a.args.clone(), None)).collect();
    let obs = htnc::explain::observations::replay(&d.domain, &scene.facts(profile), actions).expect("the plan replays");
    let objects: serde_json::Map<String, Json> =
        scene.objects.iter().map(|o| (o.id.clone(), Json::String(o.kind.clone()))).collect();
    let holding = Symbol::intern("gripping");
    let steps: Vec<Json> = plan
        .actions
        .iter()
        .zip(&obs.states)
        .map(|(a, state)| {
            let held = |arm: f64| {
                let facts = state.facts(&d.domain);
                facts
                    .iter()
                    .find(|f| f.pred == holding && f.args[0] == Value::Float(arm))
                    .map_or("nothing".to_string(), |f| f.args[1].to_string())
            };
            let name = d.domain.tasks[a.task.index()].name.as_str().trim_start_matches('!').replace('-', " ");
            let args: Vec<Json> = a.args.iter().map(|v| serde_json::to_value(v).expect("JSON")).collect();
            json!({"state": {"objects": objects, "gripping": [held(1.0), held(2.0)]}, "task": name, "args": args})
        })
        .collect();
    json!({"name": "ours", "steps": steps})
}
