//! Tasks whose actions keep their conditional effects, searched forward as they are.
//!
//! A ground action with many conditional effects compiles into exponentially many
//! STRIPS-with-negation variants (Rubik's cube's `R` moves every cubie: about a thousand
//! conditions), so the PDDL importer keeps such actions native as a [`CondTask`] and asks
//! [`search`] for an optimal plan: A* over full states with an h_max that reads each
//! conditional effect as its own relaxed operator (`hmax.rs`; admissible: a relaxed plan never
//! needs an effect whose conditions it has not reached, and one action's cost is charged per
//! operator, which h_max's maximum never sums). Effect conditions are read in the state before
//! the action and an add wins over a delete, as PDDL says.
//!
//! The plan then becomes ordinary ground actions by [`specialise`]: each step is the action
//! restricted to the state it is applied in — its precondition plus, for every conditional
//! effect, literals of that state which decide the effect's condition (a true disjunct's
//! literals if it fires, one false literal of every disjunct if it does not). Wherever such a
//! step's precondition holds, the original action applies and has exactly the step's effects,
//! so the steps are sound actions of the task, and the plan over them keeps its optimal cost.
//!
//! Invariant: everything here reads atoms as dense ids below [`CondTask::atoms`]; literals are
//! `(atom, value)` and a DNF with one empty term is "true".

mod hmax;
mod search;

pub use search::{search, CondError, CondLimits, CondOutcome, CondPlan};

/// A literal: an atom id and the value it must have (or is set to, in an effect).
pub type Lit = (u32, bool);

/// Effects under one condition (a DNF over atoms: it fires where any term holds).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CondEffect {
    pub cond: Vec<Vec<Lit>>,
    /// `(atom, true)` adds, `(atom, false)` deletes.
    pub lits: Vec<Lit>,
}

/// A ground action with a conjunctive precondition and (conditional) effects.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CondAction {
    pub name: String,
    pub cost: u64,
    pub pre: Vec<Lit>,
    pub effects: Vec<CondEffect>,
}

/// A goal formula in negation normal form, for goals whose DNF is too large to write out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GoalExpr {
    Lit(Lit),
    And(Vec<GoalExpr>),
    Or(Vec<GoalExpr>),
}

impl GoalExpr {
    pub(crate) fn holds(&self, s: &[u64]) -> bool {
        match self {
            GoalExpr::Lit(l) => holds(s, *l),
            GoalExpr::And(v) => v.iter().all(|x| x.holds(s)),
            GoalExpr::Or(v) => v.iter().any(|x| x.holds(s)),
        }
    }

    /// Literals of `s` that make the formula true there (a conjunction implying it: every
    /// conjunct, the first true disjunct), or `None` where it is false.
    pub fn implicant(&self, s: &[u64]) -> Option<Vec<Lit>> {
        let mut out = Vec::new();
        self.collect_implicant(s, &mut out).then(|| {
            out.sort_unstable();
            out.dedup();
            out
        })
    }

    fn collect_implicant(&self, s: &[u64], out: &mut Vec<Lit>) -> bool {
        match self {
            GoalExpr::Lit(l) => {
                out.push(*l);
                holds(s, *l)
            }
            GoalExpr::And(v) => v.iter().all(|x| x.collect_implicant(s, out)),
            GoalExpr::Or(v) => v
                .iter()
                .find(|x| x.holds(s))
                .is_some_and(|x| x.collect_implicant(s, out)),
        }
    }
}

/// A planning task over `atoms` atom ids.
#[derive(Clone, Debug, Default)]
pub struct CondTask {
    pub atoms: usize,
    pub init: Vec<u32>,
    /// The goal in DNF: reached where any term holds.
    pub goal: Vec<Vec<Lit>>,
    /// When set, the goal instead of `goal` (a formula whose DNF is too large).
    pub goal_formula: Option<GoalExpr>,
    pub actions: Vec<CondAction>,
}

/// A plan step as a ground action of its own: `action` restricted to the state it was applied
/// in (see the module doc). `pre`, `add` and `del` are sorted; `add` and `del` are disjoint.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Specialised {
    pub action: usize,
    pub pre: Vec<Lit>,
    pub add: Vec<u32>,
    pub del: Vec<u32>,
}

/// A state: one bit per atom.
pub(crate) type State = Vec<u64>;

pub(crate) fn words(atoms: usize) -> usize {
    atoms.div_ceil(64)
}

#[inline]
pub(crate) fn holds(s: &[u64], (a, v): Lit) -> bool {
    (s[a as usize >> 6] >> (a & 63) & 1 == 1) == v
}

pub(crate) fn all_hold(s: &[u64], lits: &[Lit]) -> bool {
    lits.iter().all(|&l| holds(s, l))
}

fn dnf_holds(s: &[u64], dnf: &[Vec<Lit>]) -> bool {
    dnf.iter().any(|t| all_hold(s, t))
}

impl CondTask {
    pub(crate) fn initial_state(&self) -> State {
        let mut s = vec![0u64; words(self.atoms)];
        for &a in &self.init {
            s[a as usize >> 6] |= 1 << (a & 63);
        }
        s
    }

    pub(crate) fn is_goal(&self, s: &[u64]) -> bool {
        match &self.goal_formula {
            Some(f) => f.holds(s),
            None => dnf_holds(s, &self.goal),
        }
    }

    /// The state `plan` (applicable in turn from the initial state) ends in, or `None`.
    pub fn final_state(&self, plan: &[usize]) -> Option<State> {
        self.replay(plan, |_, _, _| Some(()))
    }

    /// Applies `plan` from the initial state, showing `visit` each step (its index, action and
    /// the state it is applied in); the last state, or `None` if a step does not apply or
    /// `visit` says so.
    fn replay(
        &self,
        plan: &[usize],
        mut visit: impl FnMut(usize, &CondAction, &[u64]) -> Option<()>,
    ) -> Option<State> {
        let mut s = self.initial_state();
        let (mut next, mut scratch) = (Vec::new(), Vec::new());
        for &i in plan {
            let a = self.actions.get(i)?;
            if !all_hold(&s, &a.pre) {
                return None;
            }
            visit(i, a, &s)?;
            self.apply(a, &s, &mut next, &mut scratch);
            std::mem::swap(&mut s, &mut next);
        }
        Some(s)
    }

    /// The successor of `s` under `a` (its precondition already checked) into `out`, with
    /// `scratch` for the literals that fire.
    pub(crate) fn apply(&self, a: &CondAction, s: &[u64], out: &mut State, scratch: &mut Vec<Lit>) {
        scratch.clear();
        for e in &a.effects {
            if dnf_holds(s, &e.cond) {
                scratch.extend_from_slice(&e.lits);
            }
        }
        out.clear();
        out.extend_from_slice(s);
        // Deletes first: an add wins over a delete of the same atom.
        for &(x, _) in scratch.iter().filter(|l| !l.1) {
            out[x as usize >> 6] &= !(1 << (x & 63));
        }
        for &(x, _) in scratch.iter().filter(|l| l.1) {
            out[x as usize >> 6] |= 1 << (x & 63);
        }
    }
}

/// The steps of `plan` (action indices, applicable in turn from the initial state) as ground
/// actions restricted to the states they are applied in; `None` if a step does not apply.
pub fn specialise(task: &CondTask, plan: &[usize]) -> Option<Vec<Specialised>> {
    let mut out = Vec::with_capacity(plan.len());
    task.replay(plan, |i, a, s| {
        let mut pre = a.pre.clone();
        let mut fired: Vec<Lit> = Vec::new();
        for e in &a.effects {
            match e.cond.iter().find(|t| all_hold(s, t)) {
                Some(t) => {
                    pre.extend_from_slice(t);
                    fired.extend_from_slice(&e.lits);
                }
                None => {
                    // Every term has a literal false here; its negation keeps the effect off.
                    for t in &e.cond {
                        let &(x, v) = t.iter().find(|&&l| !holds(s, l))?;
                        pre.push((x, !v));
                    }
                }
            }
        }
        pre.sort_unstable();
        pre.dedup();
        let mut add: Vec<u32> = fired.iter().filter(|l| l.1).map(|l| l.0).collect();
        add.sort_unstable();
        add.dedup();
        let mut del: Vec<u32> = fired
            .iter()
            .filter(|l| !l.1 && add.binary_search(&l.0).is_err())
            .map(|l| l.0)
            .collect();
        del.sort_unstable();
        del.dedup();
        // An add the precondition requires true (a delete it requires false) changes nothing
        // wherever the step applies.
        add.retain(|&x| pre.binary_search(&(x, true)).is_err());
        del.retain(|&x| pre.binary_search(&(x, false)).is_err());
        out.push(Specialised {
            action: i,
            pre,
            add,
            del,
        });
        Some(())
    })?;
    Some(out)
}

#[cfg(test)]
mod tests;
