//! Grounding a parsed domain + problem by relaxed reachability: the ground actions that can
//! happen, for the scenario `import` builds.
//!
//! Ground actions are found by a delete-free exploration from the initial state, the way Fast
//! Downward's translator does: a schema is instantiated only by joining its positive
//! preconditions on facts already reached (semi-naive, round by round: every new binding uses
//! at least one fact new in the previous round), so the work is proportional to the reachable
//! ground task, not to the cartesian product of objects. Parameters that occur in no positive
//! precondition range over their type. Negative preconditions on fluent predicates are ignored
//! while exploring (an over-approximation, so nothing reachable is lost).
//!
//! Static predicates (in no action's effects) are evaluated while grounding: their positive
//! preconditions take part in the join (their facts are the initial ones), negative ones are
//! tested against the initial state, and neither remains in the ground action. A negative
//! precondition on a fluent atom that is never reached is always true and is dropped, as is a
//! delete of such an atom; a ground action with `p` and `¬p` among its preconditions is dropped.
//! So is one that changes no state: every atom it adds is among its preconditions and every atom
//! it deletes it also adds (an add wins over a delete), e.g. `drive(t, l, l)` or Freecell's
//! `move(c, x, x)`. Such an action is a self-loop in every state it applies to, so no plan needs
//! it (costs are non-negative); Fast Downward's translator drops it too. Last, actions whose
//! preconditions no reachable state satisfies together by a single-predicate invariant are
//! dropped (`mutex.rs`).
//! Equality (`=` and its negation) is decided on the binding.
//!
//! Costs are required only of reachable ground actions: an unreachable one whose cost function
//! has no value in `:init` never exists. With `(:metric minimize (total-cost))` the increase is
//! the cost (0 without one), checked against [`obtea_scenario::MAX_ACTION_COST`]; without a
//! metric every action costs 1 (Fast Downward's convention). [`GroundOptions`] bound the number
//! of ground actions, the atoms reached (so the memory of the exploration and of the scenario,
//! which holds only these and the goal's) and the time spent; exceeding them is a
//! [`PddlErrorKind::Limit`] error.

use crate::adl::{bind, Binding, Grounder, G};
use crate::ast::*;
use crate::derived::Derived;
use crate::disjuncts;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::mutex::{self, ActAtoms};
use crate::objects::{ObjId, Objects};
use crate::parse::parse_cost;
use crate::reach::{Explorer, Facts, GroundOptions};
use crate::schema::{action_name, schema, value, SAtom, Schema};
use crate::variants::{compile, Compiled, Native};
use obtea_logic::{Atom, Formula, Span};
use std::collections::{HashMap, HashSet};

/// Counts of what grounding found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GroundStats {
    /// Atoms reached by the relaxed exploration (the initial ones included).
    pub reached_atoms: usize,
    /// Ground actions kept in the scenario.
    pub ground_actions: usize,
    /// Rounds of the relaxed exploration.
    pub rounds: usize,
    /// Ground actions kept with their conditional effects (too many cases to compile).
    pub conditional_actions: usize,
    /// The task was planned at import (actions kept with their conditional effects, or a
    /// goal whose DNF is over the cap: `native.rs`), so the scenario holds only the steps of
    /// the optimal plan for the problem's goal from its initial state.
    pub planned_at_import: bool,
    /// States the import's search expanded, when it ran (`obtea_planner::conditional`).
    pub conditional_expanded: Option<u64>,
    /// The time that search took (grounding excluded).
    pub conditional_search_time: Option<std::time::Duration>,
}

/// A ground action as obtea's builder takes it: names of atoms, `~` for negated preconditions.
pub(crate) struct GroundSpec {
    pub name: String,
    pub pre: Vec<String>,
    pub add: Vec<String>,
    pub del: Vec<String>,
    pub cost: u64,
}

/// A ground action kept with its conditional effects, over fact ids.
pub(crate) struct NativeSpec {
    pub name: String,
    pub cost: u64,
    pub native: Native,
}

/// What grounding found.
pub(crate) struct Grounded {
    pub specs: Vec<GroundSpec>,
    pub natives: Vec<NativeSpec>,
    /// The facts reached (ids are indices), for [`Grounded::fact_names`].
    pub facts: Facts,
    pub pred_names: Vec<String>,
    /// The initial state is the facts `0..initial_atoms`.
    pub initial_atoms: usize,
    pub stats: GroundStats,
    /// The goal grounded, when it has quantifiers or derived atoms.
    pub goal: Option<Formula>,
}

impl Grounded {
    /// Each fact's name, by id.
    pub fn fact_names(&self, objs: &Objects) -> Vec<String> {
        (0..self.facts.atoms.len() as u32)
            .map(|id| fact_name(&self.facts, objs, id, &self.pred_names))
            .collect()
    }
}

/// The reachable ground actions of a domain + problem (see the module doc).
pub(crate) fn ground(
    d: &Domain,
    pr: &Problem,
    objs: &Objects,
    opt: &GroundOptions,
) -> Result<Grounded, PddlError> {
    let pred_ids: HashMap<&str, u32> = d
        .predicates
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i as u32))
        .collect();
    let mut is_static = vec![true; d.predicates.len()];
    for a in &d.actions {
        let mut written = Vec::new();
        effect_atoms(&a.effects, &mut written);
        for x in a.add.iter().chain(&a.del).chain(written) {
            if let Some(&p) = pred_ids.get(x.predicate.as_str()) {
                is_static[p as usize] = false;
            }
        }
    }
    let derived = Derived::new(d, &pred_ids, d.predicates.len())?;
    // Actions with a disjunctive precondition are explored per disjunct (`disjuncts.rs`).
    let derived_names: HashSet<&str> = d.derived.iter().map(|r| r.predicate.as_str()).collect();
    let splits: Vec<Option<Vec<ActionDef>>> = d
        .actions
        .iter()
        .map(|a| disjuncts::split(a, &derived_names))
        .collect();
    let mut schemas = Vec::with_capacity(d.actions.len());
    for (i, (a, split)) in d.actions.iter().zip(&splits).enumerate() {
        match split {
            None => schemas.push(schema(a, i as u32, d, objs, &pred_ids, &is_static)?),
            Some(alts) => {
                for b in alts {
                    schemas.push(schema(b, i as u32, d, objs, &pred_ids, &is_static)?);
                }
            }
        }
    }
    let mut facts = Facts {
        by_pred: vec![vec![]; d.predicates.len()],
        ..Default::default()
    };
    for a in &pr.init {
        let args = ground_checked(objs, a, &pr.file)?;
        facts.insert(pred_ids[a.predicate.as_str()], &args);
        if facts.atoms.len() > opt.max_atoms {
            return Err(PddlError::at(
                K::Limit,
                &pr.file,
                &a.loc,
                format!(
                    "the initial state has more than {} atoms (the atom limit)",
                    opt.max_atoms
                ),
            ));
        }
    }
    let n_init = facts.atoms.len();
    let mut explore = Explorer {
        objs,
        pred_ids: &pred_ids,
        file: &d.file,
        opt,
        facts,
        seen: HashSet::new(),
        found: vec![],
        leaves: 0,
        current: 0,
        work: 0,
    };
    let mut stats = GroundStats::default();
    let (mut lo, mut hi) = (0u32, explore.facts.atoms.len() as u32);
    for (si, s) in schemas.iter().enumerate() {
        if s.join.is_empty() {
            explore.run(si, s, None, lo, hi)?;
        }
    }
    loop {
        stats.rounds += 1;
        for (si, s) in schemas.iter().enumerate() {
            for k in 0..s.join.len() {
                let list = &explore.facts.by_pred[s.join[k].pred as usize];
                if list.last().is_some_and(|&l| l >= lo) {
                    explore.run(si, s, Some(k), lo, hi)?;
                }
            }
        }
        (lo, hi) = (hi, explore.facts.atoms.len() as u32);
        if lo == hi {
            break;
        }
    }
    stats.reached_atoms = explore.facts.atoms.len();
    let mut g = Grounder {
        objs,
        pred_ids: &pred_ids,
        is_static: &is_static,
        facts: &explore.facts,
        file: &d.file,
        deadline: opt.deadline,
        max_terms: opt.max_dnf_terms,
        derived,
        work: 0,
    };
    let pred_names: Vec<String> = d.predicates.iter().map(|p| p.name.clone()).collect();
    let (specs, natives) = specs(pr, &schemas, &explore, &mut g, n_init, opt, &pred_names)?;
    stats.ground_actions = specs.len() + natives.len();
    stats.conditional_actions = natives.len();

    let goal = if needs_grounding(&pr.goal, &g) {
        g.file = &pr.file;
        let gg = g.ground(&pr.goal, true, &mut Binding::new())?;
        Some(formula_of(&gg, &explore.facts, objs, d))
    } else {
        None
    };
    Ok(Grounded {
        specs,
        natives,
        facts: explore.facts,
        pred_names,
        initial_atoms: n_init,
        stats,
        goal,
    })
}

/// The atoms `effects` may add or delete.
fn effect_atoms<'d>(effects: &'d [Effect], out: &mut Vec<&'d AtomT>) {
    for e in effects {
        match e {
            Effect::Add(a) | Effect::Del(a) => out.push(a),
            Effect::Forall(_, v, _) | Effect::When(_, v, _) => effect_atoms(v, out),
        }
    }
}

/// Whether a goal uses quantifiers, `imply` or derived predicates (else it is taken as written).
fn needs_grounding(c: &Cond, g: &Grounder) -> bool {
    match c {
        Cond::Atom(a) => g
            .pred_ids
            .get(a.predicate.as_str())
            .is_some_and(|&p| g.derived.is_derived(p)),
        Cond::Eq(..) => false,
        Cond::Not(x) => needs_grounding(x, g),
        Cond::And(v) | Cond::Or(v) => v.iter().any(|x| needs_grounding(x, g)),
        Cond::Imply(..) | Cond::Forall(..) | Cond::Exists(..) => true,
    }
}

/// A ground condition as an obtea goal formula (true: an empty `and`; false: an empty `or`).
fn formula_of(g: &G, facts: &Facts, objs: &Objects, d: &Domain) -> Formula {
    match g {
        G::Const(true) => Formula::And(vec![]),
        G::Const(false) => Formula::Or(vec![]),
        G::Lit(pos, id) => {
            let (pred, args) = &facts.atoms[*id as usize];
            let atom = Formula::Atom(Atom {
                predicate: d.predicates[*pred as usize].name.clone(),
                args: args
                    .iter()
                    .map(|&o| objs.names[o as usize].clone())
                    .collect(),
                span: Span::default(),
            });
            if *pos {
                atom
            } else {
                Formula::Not(Box::new(atom))
            }
        }
        G::And(v) => Formula::And(v.iter().map(|x| formula_of(x, facts, objs, d)).collect()),
        G::Or(v) => Formula::Or(v.iter().map(|x| formula_of(x, facts, objs, d)).collect()),
    }
}

/// The object ids of a ground atom's arguments, checked (predicate, arity, objects, types).
fn ground_checked(objs: &Objects, a: &AtomT, file: &str) -> Result<Vec<ObjId>, PddlError> {
    let ids = objs.check_atom(a, file)?;
    let args: Vec<ObjId> = ids
        .into_iter()
        .map(|x| {
            x.ok_or_else(|| {
                PddlError::at(
                    K::Invalid,
                    file,
                    &a.loc,
                    "a variable where an object is needed",
                )
            })
        })
        .collect::<Result<_, _>>()?;
    if let Some(m) = objs.type_error(&a.predicate, &args) {
        return Err(PddlError::at(K::Invalid, file, &a.loc, m));
    }
    Ok(args)
}

/// The ground actions found as builder input: static and never-true literals dropped (see the
/// module doc), costs resolved; an ADL action becomes its variants (`variants.rs`), named
/// `name#k` when there are several, or is kept with its conditional effects.
fn specs(
    pr: &Problem,
    schemas: &[Schema],
    ex: &Explorer,
    g: &mut Grounder,
    n_init: usize,
    opt: &GroundOptions,
    preds: &[String],
) -> Result<(Vec<GroundSpec>, Vec<NativeSpec>), PddlError> {
    let objs = g.objs;
    let mut out = Vec::with_capacity(ex.found.len());
    let mut natives = Vec::new();
    let mut atoms: Vec<ActAtoms> = Vec::with_capacity(ex.found.len());
    for (n, (si, args)) in ex.found.iter().enumerate() {
        let s = &schemas[*si as usize];
        // Naming a million actions takes seconds: the deadline covers this step too.
        if n & 1023 == 0 {
            ex.check_deadline(s)?;
        }
        let name = action_name(objs, s.def, args);
        let found = if s.def.is_adl() {
            match adl_specs(g, s.def, args, opt, preds)? {
                Ok(found) => found,
                Err(native) => {
                    let cost = cost_of(pr, objs, s.def, args, &name, g.file)?;
                    natives.push(NativeSpec { name, cost, native });
                    continue;
                }
            }
        } else {
            strips_spec(s, args, ex, objs).into_iter().collect()
        };
        if found.is_empty() {
            continue;
        }
        let cost = cost_of(pr, objs, s.def, args, &name, g.file)?;
        let several = found.len() > 1;
        for (k, (mut spec, ids)) in found.into_iter().enumerate() {
            spec.cost = cost;
            spec.name = if several {
                format!("{name}#{}", k + 1)
            } else {
                name.clone()
            };
            out.push(spec);
            atoms.push(ids);
            if out.len() + natives.len() > opt.max_ground_actions {
                return Err(PddlError::at(
                    K::Limit,
                    g.file,
                    &s.def.loc,
                    format!(
                        "grounding reached the limit of {} ground actions",
                        opt.max_ground_actions
                    ),
                ));
            }
        }
    }
    let keep = mutex::consistent(&ex.facts.atoms, n_init, &atoms);
    let out = out
        .into_iter()
        .zip(keep)
        .filter_map(|(a, k)| k.then_some(a))
        .collect();
    Ok((out, natives))
}

/// The atom's name as the builder takes it.
fn fact_name(facts: &Facts, objs: &Objects, id: u32, preds: &[String]) -> String {
    let (p, args) = &facts.atoms[id as usize];
    let names: Vec<&str> = args
        .iter()
        .map(|&o| objs.names[o as usize].as_str())
        .collect();
    ground_name(&preds[*p as usize], &names)
}

/// The variants of an ADL ground action as builder input (name and cost set by the caller),
/// or the action kept native when it has too many.
#[allow(clippy::type_complexity)]
fn adl_specs(
    g: &mut Grounder,
    def: &ActionDef,
    args: &[ObjId],
    opt: &GroundOptions,
    preds: &[String],
) -> Result<Result<Vec<(GroundSpec, ActAtoms)>, Native>, PddlError> {
    let mut b = bind(&def.params, args);
    let pre_cond = match &def.pre_full {
        Some(c) => c.clone(),
        None => Cond::And(
            def.pre
                .iter()
                .map(crate::parse_action::literal_cond)
                .collect(),
        ),
    };
    let pre = g.ground(&pre_cond, true, &mut b)?;
    if pre == G::Const(false) {
        return Ok(Ok(vec![]));
    }
    let facts = g.facts;
    let variants = match compile(g, def, args, &pre, opt.max_variants)? {
        Compiled::Variants(v) => v,
        Compiled::Native(n) => return Ok(Err(n)),
    };
    Ok(Ok(variants
        .into_iter()
        .map(|v| {
            let name = |id: u32| fact_name(facts, g.objs, id, preds);
            let spec = GroundSpec {
                name: String::new(),
                pre: v
                    .pre
                    .iter()
                    .map(|&(a, pos)| {
                        if pos {
                            name(a)
                        } else {
                            format!("~{}", name(a))
                        }
                    })
                    .collect(),
                add: v.add.iter().map(|&a| name(a)).collect(),
                del: v.del.iter().map(|&a| name(a)).collect(),
                cost: 0,
            };
            let ids = ActAtoms {
                pre: v.pre.iter().filter(|l| l.1).map(|l| l.0).collect(),
                add: v.add,
                del: v.del,
            };
            (spec, ids)
        })
        .collect()))
}

/// A STRIPS ground action as builder input (name and cost set by the caller); `None` when it
/// is never applicable or changes no state.
fn strips_spec(
    s: &Schema,
    args: &[ObjId],
    ex: &Explorer,
    objs: &Objects,
) -> Option<(GroundSpec, ActAtoms)> {
    let id = |pred: u32, g: &[ObjId]| ex.facts.ids.get(&(pred, g.into())).copied();
    let ground = |x: &SAtom, args: &[ObjId]| -> Vec<ObjId> {
        x.args.iter().map(|a| value(a, args)).collect()
    };
    let name_of = |x: &SAtom, g: &[ObjId]| -> String {
        let names: Vec<&str> = g.iter().map(|&o| objs.names[o as usize].as_str()).collect();
        ground_name(&x.src.predicate, &names)
    };
    let mut pre = Vec::new();
    let mut pos = HashSet::new();
    let mut ids = ActAtoms {
        pre: vec![],
        add: vec![],
        del: vec![],
    };
    for &j in &s.fluent_join {
        let g = ground(&s.join[j], args);
        pre.push(name_of(&s.join[j], &g));
        ids.pre.extend(id(s.join[j].pred, &g));
        pos.insert((s.join[j].pred, g));
    }
    let n_pos = pre.len();
    for x in &s.neg_fluent {
        let g = ground(x, args);
        let key = (x.pred, g);
        if pos.contains(&key) {
            return None;
        }
        let g = key.1;
        if ex.facts.contains(x.pred, &g) {
            pre.push(format!("~{}", name_of(x, &g)));
        }
    }
    let mut add = Vec::with_capacity(s.add.len());
    for x in &s.add {
        let g = ground(x, args);
        ids.add.extend(id(x.pred, &g));
        add.push(name_of(x, &g));
    }
    let mut del = Vec::with_capacity(s.del.len());
    for x in &s.del {
        let g = ground(x, args);
        if let Some(i) = id(x.pred, &g) {
            ids.del.push(i);
            del.push(name_of(x, &g));
        }
    }
    // The positive preconditions are the first `n_pos` entries (see the module doc).
    if add.iter().all(|x| pre[..n_pos].contains(x)) && del.iter().all(|x| add.contains(x)) {
        return None;
    }
    let spec = GroundSpec {
        name: String::new(),
        pre,
        add,
        del,
        cost: 0,
    };
    Some((spec, ids))
}

/// The cost of the ground action `name` of `def` on `args` (see the module doc).
fn cost_of(
    pr: &Problem,
    objs: &Objects,
    def: &ActionDef,
    args: &[ObjId],
    name: &str,
    file: &str,
) -> Result<u64, PddlError> {
    let s_def = def;
    Ok(match &s_def.cost {
        _ if !pr.metric => 1,
        None => 0,
        Some((CostExpr::Const(c), _)) => *c,
        Some((CostExpr::Fn(f, fargs), loc)) => {
            let key_args: Vec<String> = fargs
                .iter()
                .map(|t| match t {
                    Term::Obj(o) => o.clone(),
                    Term::Var(v) => {
                        let i = s_def.params.iter().position(|p| &p.name == v).unwrap_or(0);
                        objs.names[args[i] as usize].clone()
                    }
                })
                .collect();
            let key = (f.clone(), key_args);
            let Some(v) = pr.values.get(&key) else {
                return Err(PddlError::at(
                    K::Invalid,
                    file,
                    loc,
                    format!(
                        "no value for `{}` in :init (needed by the reachable action `{name}`)",
                        ground_name(f, &key.1)
                    ),
                ));
            };
            parse_cost(&v.text).ok_or_else(|| {
                    PddlError::at(
                        K::Invalid,
                        &pr.file,
                        &v.loc,
                        format!(
                            "`{}` is not a cost (a non-negative integer at most {}), needed by `{name}`",
                            v.text,
                            obtea_scenario::MAX_ACTION_COST
                        ),
                    )
                })?
        }
    })
}
