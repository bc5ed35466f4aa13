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

use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::mutex::{self, ActAtoms};
use crate::objects::{ObjId, Objects};
use crate::parse::parse_cost;
use crate::reach::{Explorer, Facts, GroundOptions};
use crate::schema::{action_name, schema, value, SAtom, Schema};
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
}

/// A ground action as obtea's builder takes it: names of atoms, `~` for negated preconditions.
pub(crate) struct GroundSpec {
    pub name: String,
    pub pre: Vec<String>,
    pub add: Vec<String>,
    pub del: Vec<String>,
    pub cost: u64,
}

/// The reachable ground actions of a domain + problem (see the module doc).
pub(crate) fn ground(
    d: &Domain,
    pr: &Problem,
    objs: &Objects,
    opt: &GroundOptions,
) -> Result<(Vec<GroundSpec>, GroundStats), PddlError> {
    let pred_ids: HashMap<&str, u32> = d
        .predicates
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i as u32))
        .collect();
    let mut is_static = vec![true; d.predicates.len()];
    for a in &d.actions {
        for x in a.add.iter().chain(&a.del) {
            if let Some(&p) = pred_ids.get(x.predicate.as_str()) {
                is_static[p as usize] = false;
            }
        }
    }
    let schemas = d
        .actions
        .iter()
        .map(|a| schema(a, d, objs, &pred_ids, &is_static))
        .collect::<Result<Vec<_>, _>>()?;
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
    let specs = specs(pr, objs, &schemas, &explore, n_init, &d.file)?;
    stats.ground_actions = specs.len();
    Ok((specs, stats))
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
/// module doc), costs resolved.
fn specs(
    pr: &Problem,
    objs: &Objects,
    schemas: &[Schema],
    ex: &Explorer,
    n_init: usize,
    file: &str,
) -> Result<Vec<GroundSpec>, PddlError> {
    let id = |pred: u32, g: &[ObjId]| ex.facts.ids.get(&(pred, g.into())).copied();
    let ground = |x: &SAtom, args: &[ObjId]| -> Vec<ObjId> {
        x.args.iter().map(|a| value(a, args)).collect()
    };
    let name_of = |x: &SAtom, g: &[ObjId]| -> String {
        let names: Vec<&str> = g.iter().map(|&o| objs.names[o as usize].as_str()).collect();
        ground_name(&x.src.predicate, &names)
    };
    let mut out = Vec::with_capacity(ex.found.len());
    let mut atoms: Vec<ActAtoms> = Vec::with_capacity(ex.found.len());
    'actions: for (n, (si, args)) in ex.found.iter().enumerate() {
        let s = &schemas[*si as usize];
        // Naming a million actions takes seconds: the deadline covers this step too.
        if n & 1023 == 0 {
            ex.check_deadline(s)?;
        }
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
                continue 'actions;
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
            continue;
        }
        let name = action_name(objs, s.def, args);
        let cost = match &s.def.cost {
            _ if !pr.metric => 1,
            None => 0,
            Some((CostExpr::Const(c), _)) => *c,
            Some((CostExpr::Fn(f, fargs), loc)) => {
                let key_args: Vec<String> = fargs
                    .iter()
                    .map(|t| match t {
                        Term::Obj(o) => o.clone(),
                        Term::Var(v) => {
                            let i = s.def.params.iter().position(|p| &p.name == v).unwrap_or(0);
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
        };
        out.push(GroundSpec {
            name,
            pre,
            add,
            del,
            cost,
        });
        atoms.push(ids);
    }
    let keep = mutex::consistent(&ex.facts.atoms, n_init, &atoms);
    Ok(out
        .into_iter()
        .zip(keep)
        .filter_map(|(a, k)| k.then_some(a))
        .collect())
}
