//! Learning a skill: the chosen cover of a demonstration written into the domain's text as a
//! new method, its objects and other values turned into parameters (the paper's growable
//! knowledge base).

use std::collections::{HashMap, HashSet};

use super::{ImitationError, choose_cover, demo_objects, intention_text};
use crate::explain::Observations;
use crate::ir::{Symbol, Value};
use crate::pipeline::CompiledDomain;
use crate::tree::Intention;

/// Parameter names of a skill: one per demo object (named after it), one per other value
/// (`?vK`), never two alike, so no two parameters merge.
#[derive(Default)]
struct Names {
    taken: HashSet<String>,
    objects: HashMap<Symbol, String>,
    values: usize,
}

impl Names {
    /// The parameter of a demo object (the same one each time it occurs).
    fn object(&mut self, id: Symbol) -> (String, bool) {
        if let Some(name) = self.objects.get(&id) {
            return (name.clone(), false);
        }
        let name = self.fresh(variable(&id.as_str()));
        self.objects.insert(id, name.clone());
        (name, true)
    }

    /// A parameter of its own for a value.
    fn value(&mut self) -> String {
        loop {
            self.values += 1;
            let name = format!("?v{}", self.values);
            if !self.taken.contains(&name) {
                self.taken.insert(name.clone());
                return name;
            }
        }
    }

    fn fresh(&mut self, base: String) -> String {
        let name = if self.taken.contains(&base) {
            (2..).map(|k| format!("{base}-{k}")).find(|n| !self.taken.contains(n)).unwrap_or_default()
        } else {
            base
        };
        self.taken.insert(name.clone());
        name
    }
}

/// A variable name for an object id: `?` and the id with anything but letters, digits, `-`
/// and `_` replaced by `-`; never an ignorable `?_x` (that would let EXPLAIN leave it unknown).
fn variable(id: &str) -> String {
    let clean: String = id.chars().map(|c| if c.is_alphanumeric() || c == '-' || c == '_' { c } else { '-' }).collect();
    if clean.is_empty() || clean.starts_with('_') { format!("?o{clean}") } else { format!("?{clean}") }
}

/// The learned method's text: `(:method (SKILL PARAM…) learned () (INTENTION…))`, where each
/// demo object becomes a parameter named after it and every other non-symbol value (numbers,
/// poses) a parameter `?vK` of its own, so the skill is not tied to one pose or arm.
pub fn skill_method(
    d: &CompiledDomain,
    name: &str,
    intentions: &[Intention],
    objects: &HashSet<Symbol>,
) -> Result<String, ImitationError> {
    let mut names = Names::default();
    let mut params: Vec<String> = Vec::new();
    let mut subtasks = Vec::new();
    for i in intentions {
        let mut words = vec![d.domain.tasks[i.task.index()].name.to_string()];
        for a in i.args.iter() {
            let word = match a {
                Some(Value::Sym(s)) if objects.contains(s) => {
                    let (v, new) = names.object(*s);
                    if new {
                        params.push(v.clone());
                    }
                    v
                }
                Some(Value::Sym(s)) => s.to_string(),
                Some(_) => {
                    let v = names.value();
                    params.push(v.clone());
                    v
                }
                None => return Err(ImitationError::UnknownArgument { intention: intention_text(d, i) }),
            };
            words.push(word);
        }
        subtasks.push(format!("({})", words.join(" ")));
    }
    let head = std::iter::once(name.to_string()).chain(params).collect::<Vec<_>>().join(" ");
    Ok(format!(
        "   ;; Learned from a demonstration by `htnc learn`.\n   (:method ({head})\n            learned\n            ()\n            ({}))",
        subtasks.join("\n             ")
    ))
}

/// The domain's text with the skill `name` learned from `obs` added as its last method.
pub fn learn(
    d: &CompiledDomain,
    text: &str,
    obs: &Observations,
    name: &str,
    profile: &super::Profile,
) -> Result<String, ImitationError> {
    let skill = crate::source::canonical(name);
    if d.domain.task(Symbol::intern(&skill)).is_some() || d.domain.task(Symbol::intern(&format!("!{skill}"))).is_some()
    {
        return Err(ImitationError::SkillName(skill));
    }
    if skill.is_empty()
        || skill.starts_with(['!', '?', ':'])
        || skill.chars().any(|c| c.is_whitespace() || "()\";".contains(c))
    {
        return Err(ImitationError::SkillSyntax(skill));
    }
    let chosen = choose_cover(d, obs, None)?;
    let method = skill_method(d, &skill, &chosen.intentions, &demo_objects(d, obs, profile))?;
    let close = items_close(text, d.domain.name).ok_or_else(|| {
        ImitationError::Demo(format!("cannot find the item list of domain `{}` in its file", d.domain.name))
    })?;
    Ok(format!("{}\n{method}{}", &text[..close], &text[close..]))
}

/// The byte offset of the `)` closing the item list of `(defdomain NAME (ITEM…))`.
fn items_close(text: &str, name: Symbol) -> Option<usize> {
    let (source, arena) = (crate::Source::new("domain", text), crate::syntax::Arena::default());
    let (forms, _) = crate::syntax::parse_sexps(&source, &arena);
    forms.iter().find_map(|f| {
        let items = f.as_list()?;
        let head = items.first()?.as_symbol()?;
        let named = items.get(1)?.as_symbol()?;
        if crate::source::canonical(head) != "defdomain" || crate::source::canonical(named) != *name.as_str() {
            return None;
        }
        let list = items.get(2).filter(|l| l.as_list().is_some())?;
        Some(list.span.end as usize - 1)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_names_never_collide() {
        let mut names = Names::default();
        let (a, _) = names.object(Symbol::intern("v1"));
        let (b, _) = names.object(Symbol::intern("a b"));
        let (c, _) = names.object(Symbol::intern("a-b"));
        let d = names.value();
        let (e, _) = names.object(Symbol::intern("_hidden"));
        let (again, new) = names.object(Symbol::intern("a b"));
        assert_eq!([a.as_str(), &b, &c, &d, &e], ["?v1", "?a-b", "?a-b-2", "?v2", "?o_hidden"]);
        assert_eq!((again, new), (b, false));
    }
}
