//! A task with ground actions kept native (too many cases of conditional effects to compile,
//! `variants.rs`) is planned here, at import: the whole ground task — the compiled actions and
//! the native ones — goes to `obtea_planner::conditional::search` (A* with a conditional
//! h_max), and the optimal plan's steps, each specialised to the state it is applied in, are
//! the scenario's actions. A specialised step is an exact restriction of its action (the
//! planner module's doc argues it), so every plan of the scenario is a plan of the task, and
//! the optimal one keeps its cost: the planner run on the scenario finds that cost again, and
//! its tree is the plan's regression chain (reactive along the plan; other states fall back
//! to replanning).
//!
//! The same route plans a goal whose DNF has more terms than the cap (a conjunction of
//! derived atoms, each a disjunction, multiplies out): the search reads the goal as a formula,
//! and the scenario's goal becomes the conjunction of literals the plan's last state makes
//! true that implies it (every conjunct, the first true disjunct) — what the tree then
//! reaches, at the same optimal cost.
//!
//! When the search proves the goal unreachable, the scenario keeps the compiled actions only
//! (also unable to reach it), so planning reports the goal unreachable as usual.

use crate::error::{PddlError, PddlErrorKind as K};
use crate::ground::{GroundSpec, Grounded};
use crate::objects::Objects;
use crate::reach::GroundOptions;
use obtea_logic::{Atom, Formula, Span};
use obtea_planner::conditional::{
    search, specialise, CondAction, CondEffect, CondError, CondLimits, CondOutcome, CondTask,
    GoalExpr, Lit, Specialised,
};
use std::collections::HashMap;

/// The scenario's ground actions for `grounded` (see the module doc), and the goal that
/// replaces `goal` when `as_formula` (its DNF is too large).
pub(crate) fn plan_steps(
    grounded: &mut Grounded,
    objs: &Objects,
    goal: &Formula,
    as_formula: bool,
    opt: &GroundOptions,
    problem_file: &str,
) -> Result<(Vec<GroundSpec>, Option<Formula>), PddlError> {
    let names = &grounded.fact_names(objs);
    let ids: HashMap<&str, u32> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i as u32))
        .collect();
    let unknown = |what: &str| {
        PddlError::in_file(
            K::Invalid,
            problem_file,
            format!("internal: the atom `{what}` of a ground action was never reached"),
        )
    };
    let mut actions: Vec<CondAction> = Vec::new();
    for s in &grounded.specs {
        let lit = |n: &str| -> Result<Lit, PddlError> {
            let (n, v) = n.strip_prefix('~').map_or((n, true), |m| (m, false));
            ids.get(n).map(|&i| (i, v)).ok_or_else(|| unknown(n))
        };
        let pre = s.pre.iter().map(|n| lit(n)).collect::<Result<_, _>>()?;
        let mut lits: Vec<Lit> = Vec::with_capacity(s.add.len() + s.del.len());
        for n in &s.add {
            lits.push((lit(n)?.0, true));
        }
        for n in &s.del {
            lits.push((lit(n)?.0, false));
        }
        actions.push(CondAction {
            name: s.name.clone(),
            cost: s.cost,
            pre,
            effects: vec![CondEffect {
                cond: vec![vec![]],
                lits,
            }],
        });
    }
    let compiled = actions.len();
    for n in &grounded.natives {
        let effects: Vec<CondEffect> = n
            .native
            .effects
            .iter()
            .map(|(cond, ls)| CondEffect {
                cond: cond.clone(),
                lits: ls.iter().map(|&(add, id)| (id, add)).collect(),
            })
            .collect();
        for case in &n.native.cases {
            actions.push(CondAction {
                name: n.name.clone(),
                cost: n.cost,
                pre: case.clone(),
                effects: effects.clone(),
            });
        }
    }
    let (goal_terms, goal_formula) = if as_formula {
        (vec![], Some(goal_expr(goal, true, &ids)))
    } else {
        (dnf_terms(goal, opt, &ids, problem_file)?, None)
    };
    let task = CondTask {
        atoms: names.len(),
        init: (0..grounded.initial_atoms as u32).collect(),
        goal: goal_terms,
        goal_formula,
        actions,
    };
    let limits = CondLimits {
        deadline: opt.deadline,
        max_bytes: opt.max_search_bytes,
    };
    grounded.stats.planned_at_import = true;
    let start = std::time::Instant::now();
    let outcome = search(&task, &limits);
    grounded.stats.conditional_search_time = Some(start.elapsed());
    let outcome = outcome.map_err(|e| {
        let what = match e {
            CondError::Timeout { .. } => "the time limit",
            CondError::Memory { .. } => "the memory limit",
        };
        PddlError::in_file(
            K::Limit,
            problem_file,
            format!(
                "planning at import ({}) stopped at {what}: {e}",
                if as_formula {
                    "the goal's DNF is too large".to_string()
                } else {
                    format!(
                        "{} ground actions kept with their conditional effects",
                        grounded.natives.len()
                    )
                }
            ),
        )
    })?;
    let plan = match outcome {
        CondOutcome::Unsolvable { expanded } => {
            grounded.stats.conditional_expanded = Some(expanded);
            return Ok((std::mem::take(&mut grounded.specs), None));
        }
        CondOutcome::Plan { plan, expanded } => {
            grounded.stats.conditional_expanded = Some(expanded);
            plan
        }
    };
    let steps = specialise(&task, &plan.steps).ok_or_else(|| {
        PddlError::in_file(
            K::Invalid,
            problem_file,
            "internal: the plan found does not apply",
        )
    })?;
    // One ground action per distinct specialisation; `name#k` when an action has several.
    let mut distinct: Vec<Specialised> = Vec::new();
    for st in steps {
        if !distinct.contains(&st) {
            distinct.push(st);
        }
    }
    let reached = match &task.goal_formula {
        Some(f) => {
            let last = task.final_state(&plan.steps);
            let lits = last
                .as_deref()
                .and_then(|s| f.implicant(s))
                .ok_or_else(|| {
                    PddlError::in_file(
                        K::Invalid,
                        problem_file,
                        "internal: the plan misses the goal",
                    )
                })?;
            Some(conjunction(&lits, names))
        }
        None => None,
    };
    let base = |i: usize| task.actions[i].name.as_str();
    let mut count: HashMap<&str, usize> = HashMap::new();
    for d in &distinct {
        *count.entry(base(d.action)).or_default() += 1;
    }
    let mut seen: HashMap<&str, usize> = HashMap::new();
    let name = |id: u32| names[id as usize].clone();
    let specs = distinct
        .iter()
        .map(|st| {
            let (i, pre, add, del) = (&st.action, &st.pre, &st.add, &st.del);
            let b = base(*i);
            let k = seen.entry(b).or_default();
            *k += 1;
            GroundSpec {
                name: if count[b] > 1 && *i >= compiled {
                    format!("{b}#{k}")
                } else {
                    b.to_string()
                },
                pre: pre
                    .iter()
                    .map(|&(x, v)| if v { name(x) } else { format!("~{}", name(x)) })
                    .collect(),
                add: add.iter().map(|&x| name(x)).collect(),
                del: del.iter().map(|&x| name(x)).collect(),
                cost: task.actions[*i].cost,
            }
        })
        .collect();
    Ok((specs, reached))
}

/// The goal's DNF over fact ids. An atom never reached is false in every state: a term needing
/// it is dropped, a negated one is always true.
fn dnf_terms(
    goal: &Formula,
    opt: &GroundOptions,
    ids: &HashMap<&str, u32>,
    problem_file: &str,
) -> Result<Vec<Vec<Lit>>, PddlError> {
    let dnf = goal
        .dnf(opt.max_dnf_terms)
        .map_err(|e| PddlError::in_file(K::Limit, problem_file, format!("the goal: {e}")))?;
    Ok(dnf
        .terms
        .iter()
        .filter_map(|t| {
            t.iter()
                .filter_map(|l| match ids.get(l.atom.as_str()) {
                    Some(&i) => Some(Some((i, l.positive))),
                    None if l.positive => Some(None),
                    None => None,
                })
                .collect::<Option<Vec<Lit>>>()
        })
        .collect())
}

/// The goal in negation normal form over fact ids; an atom never reached is false.
fn goal_expr(f: &Formula, positive: bool, ids: &HashMap<&str, u32>) -> GoalExpr {
    let all = |v: &[Formula]| v.iter().map(|x| goal_expr(x, positive, ids)).collect();
    match f {
        Formula::Atom(a) => match ids.get(a.key().as_str()) {
            Some(&i) => GoalExpr::Lit((i, positive)),
            // Never true: `p` is false (an empty disjunction), `¬p` true (an empty conjunction).
            None if positive => GoalExpr::Or(vec![]),
            None => GoalExpr::And(vec![]),
        },
        Formula::Not(x) => goal_expr(x, !positive, ids),
        Formula::And(v) if positive => GoalExpr::And(all(v)),
        Formula::And(v) => GoalExpr::Or(all(v)),
        Formula::Or(v) if positive => GoalExpr::Or(all(v)),
        Formula::Or(v) => GoalExpr::And(all(v)),
    }
}

/// The literals as a formula, atoms named as the scenario names them (`pred(a,b)`).
fn conjunction(lits: &[Lit], names: &[String]) -> Formula {
    Formula::And(
        lits.iter()
            .map(|&(x, v)| {
                let n = &names[x as usize];
                let (predicate, args) = match n.split_once('(') {
                    Some((p, rest)) => (
                        p.to_string(),
                        rest.trim_end_matches(')')
                            .split(',')
                            .map(str::to_string)
                            .collect(),
                    ),
                    None => (n.clone(), vec![]),
                };
                let atom = Formula::Atom(Atom {
                    predicate,
                    args,
                    span: Span::default(),
                });
                if v {
                    atom
                } else {
                    Formula::Not(Box::new(atom))
                }
            })
            .collect(),
    )
}
