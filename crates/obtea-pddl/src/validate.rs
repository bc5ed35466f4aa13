//! An independent plan validator: replays ground action names (`move(a,b)`, or a compiled
//! variant's `move(a,b)#2`, which is the same action) on the PDDL task itself — the schemas'
//! full preconditions (static predicates, equality, quantifiers over the typed objects,
//! disjunctions and implications included) from the PDDL `:init`, universal and conditional
//! effects evaluated in the state before the action and applied delete-then-add, derived
//! predicates as the stratified least fixpoint of their rules in each state, the goal formula —
//! and recomputes the cost from the PDDL costs. It shares only the vocabulary ([`Objects`])
//! with grounding, so a grounding or compilation bug shows up as a rejected plan.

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
        let base = match name.rsplit_once('#') {
            Some((b, k)) if !k.is_empty() && k.bytes().all(|c| c.is_ascii_digit()) => b,
            _ => name,
        };
        let (schema, rest) = base.split_once('(').unwrap_or((base, ")"));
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
        let world = World::new(&state, d, &objs);
        if let Some(c) = &a.pre_full {
            let mut b: Binding = binding.iter().map(|(k, v)| (k.to_string(), *v)).collect();
            if !world.holds(c, &mut b) {
                return Err(PlanInvalid::NotApplicable {
                    step,
                    action: name.to_string(),
                    literal: "its precondition".into(),
                });
            }
        }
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
        let mut adds: Vec<Fact> = a.add.iter().map(fact).collect();
        let mut dels: Vec<Fact> = a.del.iter().map(fact).collect();
        let mut b: Binding = binding.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        world.effects(&a.effects, &mut b, &mut adds, &mut dels);
        for x in dels {
            state.remove(&x);
        }
        state.extend(adds);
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
    if World::new(&state, d, &objs).holds(&pr.goal, &mut Binding::new()) {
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

type Binding = Vec<(String, ObjId)>;

/// A state with its derived atoms, for evaluating conditions.
struct World<'a> {
    state: &'a HashSet<Fact>,
    derived: HashSet<Fact>,
    objs: &'a Objects,
}

impl<'a> World<'a> {
    /// The state and its derived atoms: per stratum, the rules applied until nothing changes.
    fn new(state: &'a HashSet<Fact>, d: &Domain, objs: &'a Objects) -> World<'a> {
        let mut w = World {
            state,
            derived: HashSet::new(),
            objs,
        };
        for stratum in strata(d) {
            loop {
                let mut new = Vec::new();
                for r in &stratum {
                    let domains: Vec<Vec<ObjId>> =
                        r.params.iter().map(|p| objs.domain(&p.ty)).collect();
                    w.bindings(&domains, &r.params, &mut Binding::new(), &mut |w, b| {
                        let f = (r.predicate.clone(), b.iter().map(|x| x.1).collect());
                        if !w.derived.contains(&f) && w.holds(&r.body, b) {
                            new.push(f);
                        }
                    });
                }
                if new.is_empty() {
                    break;
                }
                w.derived.extend(new);
            }
        }
        w
    }

    fn bindings(
        &self,
        domains: &[Vec<ObjId>],
        vars: &[Typed],
        b: &mut Binding,
        f: &mut dyn FnMut(&Self, &mut Binding),
    ) {
        let Some((dom, rest)) = domains.split_first() else {
            return f(self, b);
        };
        for &o in dom {
            b.push((vars[0].name.clone(), o));
            self.bindings(rest, &vars[1..], b, f);
            b.pop();
        }
    }

    fn value(&self, t: &Term, b: &Binding) -> Option<ObjId> {
        match t {
            Term::Var(v) => b.iter().rev().find(|x| &x.0 == v).map(|x| x.1),
            Term::Obj(o) => self.objs.index.get(o).copied(),
        }
    }

    fn fact(&self, a: &AtomT, b: &Binding) -> Option<Fact> {
        let args: Option<Vec<ObjId>> = a.args.iter().map(|t| self.value(t, b)).collect();
        Some((a.predicate.clone(), args?))
    }

    fn holds(&self, c: &Cond, b: &mut Binding) -> bool {
        match c {
            Cond::Atom(a) => self
                .fact(a, b)
                .is_some_and(|f| self.state.contains(&f) || self.derived.contains(&f)),
            Cond::Eq(x, y, _) => {
                let (x, y) = (self.value(x, b), self.value(y, b));
                x.is_some() && x == y
            }
            Cond::Not(x) => !self.holds(x, b),
            Cond::And(v) => v.iter().all(|x| self.holds(x, b)),
            Cond::Or(v) => v.iter().any(|x| self.holds(x, b)),
            Cond::Imply(x, y) => !self.holds(x, b) || self.holds(y, b),
            Cond::Forall(vars, body, _) | Cond::Exists(vars, body, _) => {
                let all = matches!(c, Cond::Forall(..));
                let domains: Vec<Vec<ObjId>> =
                    vars.iter().map(|v| self.objs.domain(&v.ty)).collect();
                let mut result = all;
                self.bindings(&domains, vars, b, &mut |w, b| {
                    if result == all && w.holds(body, b) != all {
                        result = !all;
                    }
                });
                result
            }
        }
    }

    /// The adds and deletes of `effects` in this state (conditions read here, before the
    /// action changes anything).
    fn effects(
        &self,
        effects: &[Effect],
        b: &mut Binding,
        adds: &mut Vec<Fact>,
        dels: &mut Vec<Fact>,
    ) {
        for e in effects {
            match e {
                Effect::Add(a) => adds.extend(self.fact(a, b)),
                Effect::Del(a) => dels.extend(self.fact(a, b)),
                Effect::When(c, v, _) => {
                    if self.holds(c, b) {
                        self.effects(v, b, adds, dels);
                    }
                }
                Effect::Forall(vars, v, _) => {
                    let domains: Vec<Vec<ObjId>> =
                        vars.iter().map(|x| self.objs.domain(&x.ty)).collect();
                    self.bindings(&domains, vars, b, &mut |w, b| w.effects(v, b, adds, dels));
                }
            }
        }
    }
}

/// The derived rules by stratum: a rule's stratum is above those of the predicates it reads
/// negated and not below those it reads positively (rules that are not stratified, which
/// import refuses, end up in the last stratum).
fn strata(d: &Domain) -> Vec<Vec<&DerivedDef>> {
    let n = d.derived.len();
    let index: HashMap<&str, usize> = d
        .derived
        .iter()
        .enumerate()
        .map(|(i, r)| (r.predicate.as_str(), i))
        .collect();
    let mut deps: Vec<Vec<(usize, bool)>> = vec![vec![]; n];
    for (i, r) in d.derived.iter().enumerate() {
        let mut m = vec![];
        crate::derived::mentions(&r.body, true, &mut m);
        deps[i] = m
            .into_iter()
            .filter_map(|(p, pos)| index.get(p.as_str()).map(|&j| (j, pos)))
            .collect();
    }
    let mut level = vec![0usize; n];
    for _ in 0..=n {
        for i in 0..n {
            for &(j, pos) in &deps[i] {
                let need = (level[j] + usize::from(!pos)).min(n);
                level[i] = level[i].max(need);
            }
        }
    }
    let mut out: Vec<Vec<&DerivedDef>> = vec![vec![]; level.iter().max().map_or(0, |m| m + 1)];
    for (i, r) in d.derived.iter().enumerate() {
        out[level[i]].push(r);
    }
    out
}
