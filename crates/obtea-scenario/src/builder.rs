//! Building a scenario in code (random problems, PDDL import, bindings) with the same checks
//! and the same grounded result as a TOML file.

use crate::build::atom_name;
use crate::model::*;
use fixedbitset::FixedBitSet;
use std::collections::HashMap;

/// Collects types, predicates and ground actions; `finish` grounds atoms and resolves names.
///
/// ```
/// use obtea_scenario::ScenarioBuilder;
/// let mut b = ScenarioBuilder::new("switch");
/// b.add_type("Lamp", &["L1"]);
/// b.add_predicate("On", &["Lamp"]);
/// b.add_action("TurnOn(L1)", &["~On(L1)"], &["On(L1)"], &[], 1);
/// let sc = b.finish().unwrap();
/// assert_eq!(sc.actions.len(), 1);
/// assert!(sc.parse_goal("On(L1)").is_ok());
/// ```
/// A ground action as given: name, preconditions, adds, deletes (atom names), cost.
type ActionSpec = (String, Vec<String>, Vec<String>, Vec<String>, u64);

#[derive(Default)]
pub struct ScenarioBuilder {
    name: String,
    description: String,
    types: Vec<(String, Vec<String>)>,
    predicates: Vec<(String, Vec<String>)>,
    actions: Vec<ActionSpec>,
    initial: Vec<String>,
    default_goal: Option<String>,
    aliases: Vec<(String, String)>,
}

impl ScenarioBuilder {
    pub fn new(name: &str) -> Self {
        ScenarioBuilder {
            name: name.to_string(),
            ..Default::default()
        }
    }
    pub fn description(&mut self, d: &str) -> &mut Self {
        self.description = d.to_string();
        self
    }
    /// Adds a type with its objects; an object may be listed under several types.
    pub fn add_type(&mut self, name: &str, objects: &[&str]) -> &mut Self {
        self.types
            .push((name.into(), objects.iter().map(|s| s.to_string()).collect()));
        self
    }
    pub fn add_predicate(&mut self, name: &str, params: &[&str]) -> &mut Self {
        self.predicates
            .push((name.into(), params.iter().map(|s| s.to_string()).collect()));
        self
    }
    /// A ground action; literals are atom names (`On(L1)`), preconditions may be negated (`~On(L1)`).
    pub fn add_action(
        &mut self,
        name: &str,
        pre: &[&str],
        add: &[&str],
        del: &[&str],
        cost: u64,
    ) -> &mut Self {
        let v = |x: &[&str]| x.iter().map(|s| s.to_string()).collect();
        self.actions
            .push((name.into(), v(pre), v(add), v(del), cost));
        self
    }
    pub fn initial(&mut self, atoms: &[&str]) -> &mut Self {
        self.initial = atoms.iter().map(|s| s.to_string()).collect();
        self
    }
    pub fn default_goal(&mut self, goal: &str) -> &mut Self {
        self.default_goal = Some(goal.into());
        self
    }
    pub fn alias(&mut self, alias: &str, object: &str) -> &mut Self {
        self.aliases.push((alias.into(), object.into()));
        self
    }

    /// Grounds and checks; every problem is reported (one message per line).
    pub fn finish(self) -> Result<Scenario, Vec<String>> {
        let mut errs = Vec::new();
        let mut sc = Scenario::empty(&self.name, &self.description, "");
        for (t, objs) in &self.types {
            if sc.index.types.contains_key(t) {
                errs.push(format!("type `{t}` declared twice"));
                continue;
            }
            let tid = sc.types.len() as TypeId;
            let mut ids = Vec::new();
            for o in objs {
                let id = *sc.index.objects.entry(o.clone()).or_insert_with(|| {
                    sc.objects.push(Object {
                        name: o.clone(),
                        types: vec![],
                    });
                    (sc.objects.len() - 1) as ObjectId
                });
                if !ids.contains(&id) {
                    ids.push(id);
                    sc.objects[id as usize].types.push(tid);
                }
            }
            sc.index.types.insert(t.clone(), tid);
            sc.types.push(ObjectType {
                name: t.clone(),
                objects: ids,
            });
        }
        for (p, params) in &self.predicates {
            let tys: Result<Vec<TypeId>, String> = params
                .iter()
                .map(|t| {
                    sc.type_id(t)
                        .ok_or_else(|| format!("predicate `{p}`: unknown type `{t}`"))
                })
                .collect();
            match tys {
                Ok(tys) if !sc.index.predicates.contains_key(p) => {
                    sc.index
                        .predicates
                        .insert(p.clone(), sc.predicates.len() as PredicateId);
                    sc.predicates.push(Predicate {
                        name: p.clone(),
                        params: tys,
                    });
                }
                Ok(_) => errs.push(format!("predicate `{p}` declared twice")),
                Err(e) => errs.push(e),
            }
        }
        ground_all_atoms(&mut sc);
        for (alias, obj) in &self.aliases {
            match sc.index.objects.get(obj) {
                Some(&o) => sc.aliases.push((alias.clone(), o)),
                None => errs.push(format!("alias `{alias}`: unknown object `{obj}`")),
            }
        }
        let n = sc.n_atoms();
        let resolve = |sc: &Scenario,
                       name: &str,
                       errs: &mut Vec<String>,
                       what: &str|
         -> Option<(bool, usize)> {
            let (positive, atom) = match name.trim().strip_prefix('~') {
                Some(rest) => (false, rest.trim()),
                None => (true, name.trim()),
            };
            match sc.atom_by_name(atom) {
                Some(a) => Some((positive, a as usize)),
                None => {
                    errs.push(format!("{what}: unknown atom `{atom}`"));
                    None
                }
            }
        };
        let mut schema_of: HashMap<String, usize> = HashMap::new();
        for (name, pre, add, del, cost) in &self.actions {
            let what = format!("action `{name}`");
            let mut p = Condition::empty(n);
            for l in pre {
                if let Some((pos, a)) = resolve(&sc, l, &mut errs, &what) {
                    if pos {
                        p.pos.insert(a)
                    } else {
                        p.neg.insert(a)
                    }
                }
            }
            let mut a_set = FixedBitSet::with_capacity(n);
            for l in add {
                if let Some((true, a)) = resolve(&sc, l, &mut errs, &what) {
                    a_set.insert(a);
                }
            }
            let mut d_set = FixedBitSet::with_capacity(n);
            for l in del {
                if let Some((true, a)) = resolve(&sc, l, &mut errs, &what) {
                    d_set.insert(a);
                }
            }
            d_set.difference_with(&a_set);
            if p.is_contradictory() {
                errs.push(format!("{what}: contradictory preconditions"));
            }
            if sc.index.actions.contains_key(name) {
                errs.push(format!("{what}: defined twice"));
                continue;
            }
            let pred = name.split('(').next().unwrap_or(name).to_string();
            let schema = *schema_of.entry(pred.clone()).or_insert_with(|| {
                sc.schemas.push(ActionSchema {
                    predicate: pred.clone(),
                    signature: pred.clone(),
                    cost: *cost,
                });
                sc.schemas.len() - 1
            });
            sc.index
                .actions
                .insert(name.clone(), sc.actions.len() as ActionId);
            sc.actions.push(GroundAction {
                name: name.clone(),
                schema,
                args: vec![],
                pre: p,
                add: a_set,
                del: d_set,
                cost: *cost,
            });
        }
        sc.finish_index();
        let mut init = FixedBitSet::with_capacity(n);
        for a in &self.initial {
            if let Some((_, id)) = resolve(&sc, a, &mut errs, "initial state") {
                init.insert(id);
            }
        }
        sc.initial_state = State(init);
        if let Some(g) = &self.default_goal {
            if let Err(e) = sc.parse_goal(g) {
                errs.push(format!("default goal: {e}"));
            }
            sc.default_goal = Some(g.clone());
        }
        if errs.is_empty() {
            Ok(sc)
        } else {
            Err(errs)
        }
    }
}

/// Every type-correct grounding of every predicate, in predicate order then odometer order.
pub(crate) fn ground_all_atoms(sc: &mut Scenario) {
    for (pid, pred) in sc.predicates.iter().enumerate() {
        let domains: Vec<&[ObjectId]> = pred
            .params
            .iter()
            .map(|&t| sc.types[t as usize].objects.as_slice())
            .collect();
        crate::build::for_each_tuple(&domains, |args| {
            let id = sc.atoms.len() as AtomId;
            let name = atom_name(
                &pred.name,
                args.iter().map(|&o| sc.objects[o as usize].name.as_str()),
            );
            sc.atoms.push(AtomInfo {
                predicate: pid as PredicateId,
                args: args.to_vec(),
                name,
            });
            sc.index
                .atoms
                .insert((pid as PredicateId, args.to_vec()), id);
        });
    }
}
