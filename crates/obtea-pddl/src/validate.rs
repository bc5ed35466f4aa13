//! An independent plan validator: replays ground action names (`move(a,b)`) on the PDDL task
//! itself — the schemas' full preconditions (static predicates and equality included) from the
//! PDDL `:init`, delete-then-add effects, the goal formula — and recomputes the cost from the
//! PDDL costs. It shares only the vocabulary ([`Objects`]) with grounding, so a grounding bug
//! shows up as a rejected plan.

use crate::ast::*;
use crate::error::PddlError;
use crate::objects::{ObjId, Objects};
use crate::parse::parse_cost;
use std::collections::{HashMap, HashSet};

/// Why a plan is not a valid solution.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PlanInvalid {
    #[error("the domain or problem is invalid: {0}")]
    Task(#[from] PddlError),
    #[error("step {step}: `{action}` is not a ground action of the domain ({why})")]
    UnknownAction {
        step: usize,
        action: String,
        why: String,
    },
    #[error("step {step}: `{action}` is not applicable: {literal} does not hold")]
    NotApplicable {
        step: usize,
        action: String,
        literal: String,
    },
    #[error("step {step}: `{action}` has no cost value `{function}` in :init")]
    NoCost {
        step: usize,
        action: String,
        function: String,
    },
    #[error("the plan ends in a state where the goal does not hold")]
    GoalNotReached,
}

type Fact = (String, Vec<ObjId>);

/// Replays `plan` (ground action names as obtea writes them) from the problem's initial state;
/// returns the plan's cost under the problem's metric (1 per action without a metric).
pub fn validate_plan<S: AsRef<str>>(
    d: &Domain,
    pr: &Problem,
    plan: &[S],
) -> Result<u64, PlanInvalid> {
    let objs = Objects::new(d, pr)?;
    let actions: HashMap<&str, &ActionDef> =
        d.actions.iter().map(|a| (a.name.as_str(), a)).collect();
    let obj = |n: &str| objs.index.get(n).copied();
    let mut state: HashSet<Fact> = HashSet::new();
    for a in &pr.init {
        let args: Option<Vec<ObjId>> = a.args.iter().map(|t| obj(t.name())).collect();
        state.insert((a.predicate.clone(), args.unwrap_or_default()));
    }
    let mut cost = 0u64;
    for (i, name) in plan.iter().enumerate() {
        let (step, name) = (i + 1, name.as_ref());
        let unknown = |why: String| PlanInvalid::UnknownAction {
            step,
            action: name.to_string(),
            why,
        };
        let (schema, rest) = name.split_once('(').unwrap_or((name, ")"));
        let inner = rest
            .strip_suffix(')')
            .ok_or_else(|| unknown("malformed name".into()))?;
        let arg_names: Vec<&str> = if inner.is_empty() {
            vec![]
        } else {
            inner.split(',').collect()
        };
        let a = actions
            .get(schema)
            .ok_or_else(|| unknown(format!("no action `{schema}`")))?;
        if arg_names.len() != a.params.len() {
            return Err(unknown(format!(
                "`{schema}` takes {} arguments",
                a.params.len()
            )));
        }
        let mut binding: HashMap<&str, ObjId> = HashMap::new();
        for (p, n) in a.params.iter().zip(&arg_names) {
            let o = obj(n).ok_or_else(|| unknown(format!("no object `{n}`")))?;
            if !objs.has_type(o, &p.ty) {
                return Err(unknown(format!("`{n}` is not of the type of `{}`", p.name)));
            }
            binding.insert(&p.name, o);
        }
        let val = |t: &Term| -> Option<ObjId> {
            match t {
                Term::Var(v) => binding.get(v.as_str()).copied(),
                Term::Obj(o) => obj(o),
            }
        };
        let fact = |x: &AtomT| -> Fact {
            (
                x.predicate.clone(),
                x.args
                    .iter()
                    .map(|t| val(t).unwrap_or(ObjId::MAX))
                    .collect(),
            )
        };
        for l in &a.pre {
            let (holds, text) = match l {
                PreLiteral::Atom(pos, x) => (
                    state.contains(&fact(x)) == *pos,
                    describe(*pos, x, &fact(x), &objs),
                ),
                PreLiteral::Eq(pos, x, y, _) => (
                    (val(x) == val(y)) == *pos,
                    format!(
                        "{}(= {} {})",
                        if *pos { "" } else { "not " },
                        x.name(),
                        y.name()
                    ),
                ),
            };
            if !holds {
                return Err(PlanInvalid::NotApplicable {
                    step,
                    action: name.to_string(),
                    literal: text,
                });
            }
        }
        for x in &a.del {
            state.remove(&fact(x));
        }
        for x in &a.add {
            state.insert(fact(x));
        }
        cost = cost.saturating_add(match &a.cost {
            _ if !pr.metric => 1,
            None => 0,
            Some((CostExpr::Const(c), _)) => *c,
            Some((CostExpr::Fn(f, args), _)) => {
                let key_args: Vec<String> = args
                    .iter()
                    .map(|t| {
                        val(t).map_or_else(
                            || t.name().to_string(),
                            |o| objs.names[o as usize].clone(),
                        )
                    })
                    .collect();
                let function = ground_name(f, &key_args);
                pr.values
                    .get(&(f.clone(), key_args))
                    .and_then(|v| parse_cost(&v.text))
                    .ok_or(PlanInvalid::NoCost {
                        step,
                        action: name.to_string(),
                        function,
                    })?
            }
        });
    }
    if holds(&pr.goal, &state, &objs) {
        Ok(cost)
    } else {
        Err(PlanInvalid::GoalNotReached)
    }
}

fn describe(pos: bool, x: &AtomT, f: &Fact, objs: &Objects) -> String {
    let names: Vec<&str> =
        f.1.iter()
            .map(|&o| objs.names.get(o as usize).map_or("?", String::as_str))
            .collect();
    let atom = ground_name(&x.predicate, &names);
    if pos {
        atom
    } else {
        format!("~{atom}")
    }
}

fn holds(c: &Cond, state: &HashSet<Fact>, objs: &Objects) -> bool {
    match c {
        Cond::Atom(a) => {
            let args: Option<Vec<ObjId>> = a
                .args
                .iter()
                .map(|t| objs.index.get(t.name()).copied())
                .collect();
            args.is_some_and(|args| state.contains(&(a.predicate.clone(), args)))
        }
        Cond::Eq(x, y, _) => x == y,
        Cond::Not(x) => !holds(x, state, objs),
        Cond::And(v) => v.iter().all(|x| holds(x, state, objs)),
        Cond::Or(v) => v.iter().any(|x| holds(x, state, objs)),
    }
}
