//! Building a scenario in code (random problems, PDDL import, bindings) with the same checks
//! and the same grounded result as a TOML file; problems come back as a structured
//! [`BuildError`]. The builder's input is serde-serialisable: `spec.rs` writes and reads it as a
//! versioned JSON document (what a pickled built scenario is re-grounded from).

use crate::goal::GoalError;
use crate::ground::{
    count_given_action, ground_all_atoms, Budget, GroundingLimit, GroundingLimits,
};
use crate::held::register_held_atoms;
use crate::model::*;
use crate::MAX_ACTION_COST;
use fixedbitset::FixedBitSet;
use obtea_logic::echo;
use std::collections::HashMap;

/// One problem `ScenarioBuilder::finish` found. Names are echoed safely in messages.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BuildIssue {
    #[error("type `{}` declared twice", echo(.0))]
    DuplicateType(String),
    #[error("predicate `{}` declared twice", echo(.0))]
    DuplicatePredicate(String),
    #[error("predicate `{}`: unknown type `{}`", echo(.predicate), echo(.ty))]
    UnknownType { predicate: String, ty: String },
    #[error("alias `{}`: unknown object `{}`", echo(.alias), echo(.object))]
    UnknownAliasTarget { alias: String, object: String },
    /// `context` is `action `NAME`` or `initial state`.
    #[error("{}: unknown atom `{}`", echo(.context), echo(.atom))]
    UnknownAtom { context: String, atom: String },
    /// A `~` where only atoms are allowed (effects, initial state).
    #[error("{}: `~{}`: effects and the initial state list atoms, not negations", echo(.context), echo(.atom))]
    NegatedAtom { context: String, atom: String },
    #[error("action `{}`: contradictory preconditions", echo(.action))]
    ContradictoryPreconditions { action: String },
    #[error("action `{}`: defined twice", echo(.action))]
    DuplicateAction { action: String },
    #[error("action `{}`: cost {cost} is larger than the maximum action cost {MAX_ACTION_COST} (2^40)", echo(.action))]
    CostTooLarge { action: String, cost: u64 },
    #[error("default goal: {0}")]
    DefaultGoal(GoalError),
    /// Grounding stopped; no other issue is looked for after it.
    #[error("{0}")]
    Limit(GroundingLimit),
}

/// Every problem `ScenarioBuilder::finish` found, one per line in the message.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}", .issues.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))]
pub struct BuildError {
    pub issues: Vec<BuildIssue>,
}

/// A ground action as given: name, preconditions, adds, deletes (atom names), cost.
pub type ActionSpec = (String, Vec<String>, Vec<String>, Vec<String>, u64);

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
///
/// Everything but the limits is the builder's input document (serde; see
/// [`ScenarioBuilder::to_json`]); the limits belong to the process that grounds it.
#[derive(Default, serde::Serialize, serde::Deserialize)]
pub struct ScenarioBuilder {
    pub(crate) name: String,
    #[serde(default)]
    pub(crate) description: String,
    pub(crate) types: Vec<(String, Vec<String>)>,
    pub(crate) predicates: Vec<(String, Vec<String>)>,
    pub(crate) actions: Vec<ActionSpec>,
    #[serde(default)]
    pub(crate) initial: Vec<String>,
    #[serde(default)]
    pub(crate) default_goal: Option<String>,
    #[serde(default)]
    pub(crate) aliases: Vec<(String, String)>,
    /// `None`: the scenario holds every type-correct atom. `Some(extra)`: only the atoms the
    /// actions and the initial state name, and `extra` ([`ScenarioBuilder::hold_named_atoms`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) held_atoms: Option<Vec<String>>,
    #[serde(skip)]
    pub(crate) limits: GroundingLimits,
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
    /// Holds only the atoms that matter: those the actions (preconditions, adds, deletes) and the
    /// initial state name, and `extra` (e.g. a goal's atoms, so a goal on an atom nothing adds
    /// still gets the planner's "unreachable"), instead of every type-correct atom of every
    /// predicate. A type-correct atom not held is never true: a goal's positive literal on it
    /// is false, a negative one true. The atom limit then bounds the held atoms. May be called
    /// again to hold more atoms.
    pub fn hold_named_atoms(&mut self, extra: &[&str]) -> &mut Self {
        self.held_atoms
            .get_or_insert_with(Vec::new)
            .extend(extra.iter().map(|s| s.to_string()));
        self
    }
    /// Holds every type-correct atom of every predicate again (the default), e.g. for a builder
    /// made by [`ScenarioBuilder::of`] a scenario that holds only some.
    pub fn hold_every_atom(&mut self) -> &mut Self {
        self.held_atoms = None;
        self
    }
    /// Bounds on the atoms and ground actions `finish` makes (default: `GroundingLimits::default()`).
    pub fn limits(&mut self, limits: GroundingLimits) -> &mut Self {
        self.limits = limits;
        self
    }

    /// Grounds and checks; every problem is reported, except that a grounding limit stops the
    /// build at once.
    pub fn finish(self) -> Result<Scenario, BuildError> {
        let mut errs: Vec<BuildIssue> = Vec::new();
        let mut sc = Scenario::empty(&self.name, &self.description, "");
        self.add_types(&mut sc, &mut errs);
        self.add_predicates(&mut sc, &mut errs);
        // Aliases first: atom names may use them, and the held atoms are found by name.
        for (alias, obj) in &self.aliases {
            match sc.index.objects.get(obj) {
                Some(&o) => sc.aliases.push((alias.clone(), o)),
                None => errs.push(BuildIssue::UnknownAliasTarget {
                    alias: alias.clone(),
                    object: obj.clone(),
                }),
            }
        }
        match &self.held_atoms {
            None => ground_all_atoms(&mut sc, &self.limits).map_err(|(_, limit)| stop(limit))?,
            Some(extra) => {
                let named = self.actions.iter().flat_map(|(_, pre, add, del, _)| {
                    pre.iter().chain(add).chain(del).map(String::as_str)
                });
                let names = extra
                    .iter()
                    .map(String::as_str)
                    .chain(named)
                    .chain(self.initial.iter().map(String::as_str));
                register_held_atoms(&mut sc, names, &self.limits).map_err(stop)?
            }
        }
        let n = sc.n_atoms();
        self.add_actions(&mut sc, &mut errs)?;
        sc.finish_index();
        let mut init = FixedBitSet::with_capacity(n);
        for a in &self.initial {
            if let Some((_, id)) = resolve(&sc, a, &mut errs, "initial state", false) {
                init.insert(id as usize);
            }
        }
        sc.initial_state = State(init);
        if let Some(g) = &self.default_goal {
            if let Err(e) = sc.parse_goal(g) {
                errs.push(BuildIssue::DefaultGoal(e));
            }
            sc.default_goal = Some(g.clone());
        }
        if errs.is_empty() {
            Ok(sc)
        } else {
            Err(BuildError { issues: errs })
        }
    }

    /// The types and their objects (an object may be of several types).
    fn add_types(&self, sc: &mut Scenario, errs: &mut Vec<BuildIssue>) {
        for (t, objs) in &self.types {
            if sc.index.types.contains_key(t) {
                errs.push(BuildIssue::DuplicateType(t.clone()));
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
                // The object's few types, not `ids`, tell a repeat (linear in the type's size).
                let types = &mut sc.objects[id as usize].types;
                if !types.contains(&tid) {
                    types.push(tid);
                    ids.push(id);
                }
            }
            sc.index.types.insert(t.clone(), tid);
            sc.types.push(ObjectType {
                name: t.clone(),
                objects: ids,
            });
        }
    }

    /// The predicates, their parameter types resolved.
    fn add_predicates(&self, sc: &mut Scenario, errs: &mut Vec<BuildIssue>) {
        for (p, params) in &self.predicates {
            let tys: Result<Vec<TypeId>, BuildIssue> = params
                .iter()
                .map(|t| {
                    sc.type_id(t).ok_or_else(|| BuildIssue::UnknownType {
                        predicate: p.clone(),
                        ty: t.clone(),
                    })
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
                Ok(_) => errs.push(BuildIssue::DuplicatePredicate(p.clone())),
                Err(e) => errs.push(e),
            }
        }
    }

    /// The ground actions with their literals resolved; the given-action budget stops the
    /// build at once.
    fn add_actions(&self, sc: &mut Scenario, errs: &mut Vec<BuildIssue>) -> Result<(), BuildError> {
        let mut budget = Budget::new(self.limits);
        let mut schema_of: HashMap<String, usize> = HashMap::new();
        for (name, pre, add, del, cost) in &self.actions {
            count_given_action(&mut budget, pre.len() + add.len() + del.len()).map_err(stop)?;
            let what = format!("action `{name}`");
            if *cost > MAX_ACTION_COST {
                errs.push(BuildIssue::CostTooLarge {
                    action: name.clone(),
                    cost: *cost,
                });
            }
            let (mut pos, mut neg) = (Vec::new(), Vec::new());
            for l in pre {
                if let Some((positive, a)) = resolve(sc, l, errs, &what, true) {
                    let v = if positive { &mut pos } else { &mut neg };
                    v.push(a);
                }
            }
            let p = SparseCondition {
                pos: AtomSet::from_atoms(pos),
                neg: AtomSet::from_atoms(neg),
            };
            let atoms = |list: &[String], errs: &mut Vec<BuildIssue>| -> AtomSet {
                list.iter()
                    .filter_map(|l| resolve(sc, l, errs, &what, false).map(|(_, a)| a))
                    .collect()
            };
            let a_set = atoms(add, errs);
            let d_set = atoms(del, errs).difference(&a_set);
            if p.is_contradictory() {
                errs.push(BuildIssue::ContradictoryPreconditions {
                    action: name.clone(),
                });
            }
            if sc.index.actions.contains_key(name) {
                errs.push(BuildIssue::DuplicateAction {
                    action: name.clone(),
                });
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
        Ok(())
    }
}

/// The build error of a grounding limit: it stops the build at once.
fn stop(limit: GroundingLimit) -> BuildError {
    BuildError {
        issues: vec![BuildIssue::Limit(limit)],
    }
}

/// A literal's polarity and atom; `~` only where `negation_allowed` (preconditions).
fn resolve(
    sc: &Scenario,
    name: &str,
    errs: &mut Vec<BuildIssue>,
    context: &str,
    negation_allowed: bool,
) -> Option<(bool, AtomId)> {
    let (positive, atom) = match name.trim().strip_prefix('~') {
        Some(rest) => (false, rest.trim()),
        None => (true, name.trim()),
    };
    if !positive && !negation_allowed {
        errs.push(BuildIssue::NegatedAtom {
            context: context.to_string(),
            atom: atom.to_string(),
        });
        return None;
    }
    match sc.atom_by_name(atom) {
        Some(a) => Some((positive, a)),
        None => {
            errs.push(BuildIssue::UnknownAtom {
                context: context.to_string(),
                atom: atom.to_string(),
            });
            None
        }
    }
}
