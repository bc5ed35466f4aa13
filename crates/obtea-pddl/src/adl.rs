//! ADL conditions on ground actions: a [`Cond`] under a binding becomes a ground formula in
//! negation normal form over the reached fluent atoms ([`G`]), with quantifiers expanded over
//! their typed objects, `imply` rewritten, equality decided, static predicates evaluated against
//! the initial state, atoms relaxed reachability never reaches made false, and derived
//! predicates replaced by their definitions (`derived.rs`). [`dnf`] then gives its disjuncts as
//! consistent literal sets, the shape one ground action's precondition has.
//!
//! All of this is exact: the formula is true in a reachable state exactly where the PDDL
//! condition is (an unreached atom is false in every reachable state).

use crate::ast::*;
use crate::derived::Derived;
use crate::error::Loc;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::objects::{ObjId, Objects};
use crate::reach::Facts;
use std::collections::HashMap;
use std::time::Instant;

/// A ground condition in negation normal form over reached fluent atom ids.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum G {
    Const(bool),
    /// `(true, a)`: atom `a` holds; `(false, a)`: it does not.
    Lit(bool, u32),
    And(Vec<G>),
    Or(Vec<G>),
}

/// A conjunction of literals, sorted by atom, no atom twice.
pub(crate) type Conj = Vec<(u32, bool)>;

impl G {
    pub fn and(v: Vec<G>) -> G {
        let mut out = Vec::with_capacity(v.len());
        for g in v {
            match g {
                G::Const(true) => {}
                G::Const(false) => return G::Const(false),
                G::And(inner) => out.extend(inner),
                g => out.push(g),
            }
        }
        match out.len() {
            0 => G::Const(true),
            1 => out.pop().expect("one item"),
            _ => G::And(out),
        }
    }
    pub fn or(v: Vec<G>) -> G {
        let mut out = Vec::with_capacity(v.len());
        for g in v {
            match g {
                G::Const(false) => {}
                G::Const(true) => return G::Const(true),
                G::Or(inner) => out.extend(inner),
                g => out.push(g),
            }
        }
        match out.len() {
            0 => G::Const(false),
            1 => out.pop().expect("one item"),
            _ => G::Or(out),
        }
    }
    /// `self` with atom `a` fixed to `value`.
    pub fn assign(&self, a: u32, value: bool) -> G {
        match self {
            G::Lit(p, x) if *x == a => G::Const(*p == value),
            G::Const(_) | G::Lit(..) => self.clone(),
            G::And(v) => G::and(v.iter().map(|x| x.assign(a, value)).collect()),
            G::Or(v) => G::or(v.iter().map(|x| x.assign(a, value)).collect()),
        }
    }
    pub fn negate(&self) -> G {
        match self {
            G::Const(b) => G::Const(!b),
            G::Lit(p, a) => G::Lit(!p, *a),
            G::And(v) => G::or(v.iter().map(G::negate).collect()),
            G::Or(v) => G::and(v.iter().map(G::negate).collect()),
        }
    }
}

/// What grounding a condition reads: the vocabulary, the reached facts, which predicates are
/// static, the derived predicates, and the bounds.
pub(crate) struct Grounder<'a> {
    pub objs: &'a Objects,
    pub pred_ids: &'a HashMap<&'a str, u32>,
    pub is_static: &'a [bool],
    pub facts: &'a Facts,
    /// The file conditions are written in (the domain's; the problem's for the goal).
    pub file: &'a str,
    pub deadline: Option<Instant>,
    /// Most DNF terms of one condition.
    pub max_terms: usize,
    pub derived: Derived<'a>,
    pub(crate) work: u64,
}

/// Variable bindings in scope, innermost last.
pub(crate) type Binding = Vec<(String, ObjId)>;

/// The binding of a schema's (or rule's) parameters to a ground instance's arguments.
pub(crate) fn bind(params: &[Typed], args: &[ObjId]) -> Binding {
    params
        .iter()
        .map(|p| p.name.clone())
        .zip(args.iter().copied())
        .collect()
}

impl<'a> Grounder<'a> {
    fn tick(&mut self, loc: &Loc) -> Result<(), PddlError> {
        self.work += 1;
        if self.work & 4095 == 0 {
            if let Some(t) = self.deadline {
                if Instant::now() >= t {
                    return Err(PddlError::at(
                        K::Limit,
                        self.file,
                        loc,
                        "grounding reached its deadline",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The object a term names under `b`.
    pub fn value(&self, t: &Term, b: &Binding, loc: &Loc) -> Result<ObjId, PddlError> {
        match t {
            Term::Var(v) => b
                .iter()
                .rev()
                .find(|(n, _)| n == v)
                .map(|&(_, o)| o)
                .ok_or_else(|| {
                    PddlError::at(
                        K::Invalid,
                        self.file,
                        loc,
                        format!("variable `{v}` is not bound"),
                    )
                }),
            Term::Obj(o) => self.objs.index.get(o).copied().ok_or_else(|| {
                PddlError::at(
                    K::Invalid,
                    self.file,
                    loc,
                    format!("unknown object or constant `{o}`"),
                )
            }),
        }
    }

    /// The ground arguments of an atom under `b`, checked (predicate, arity, types).
    pub fn args(&self, a: &AtomT, b: &Binding) -> Result<(u32, Vec<ObjId>), PddlError> {
        self.objs.check_atom(a, self.file)?;
        let args = a
            .args
            .iter()
            .map(|t| self.value(t, b, &a.loc))
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(m) = self.objs.type_error(&a.predicate, &args) {
            return Err(PddlError::at(K::Invalid, self.file, &a.loc, m));
        }
        Ok((self.pred_ids[a.predicate.as_str()], args))
    }

    /// `c` (negated when `pos` is false) under `b` as a ground formula.
    pub fn ground(&mut self, c: &Cond, pos: bool, b: &mut Binding) -> Result<G, PddlError> {
        Ok(match c {
            Cond::Atom(a) => {
                self.tick(&a.loc)?;
                let (pred, args) = self.args(a, b)?;
                let g = self.atom(pred, &args, a)?;
                if pos {
                    g
                } else {
                    g.negate()
                }
            }
            Cond::Eq(x, y, loc) => {
                G::Const((self.value(x, b, loc)? == self.value(y, b, loc)?) == pos)
            }
            Cond::Not(x) => self.ground(x, !pos, b)?,
            Cond::And(v) | Cond::Or(v) => {
                let parts = v
                    .iter()
                    .map(|x| self.ground(x, pos, b))
                    .collect::<Result<Vec<_>, _>>()?;
                if matches!(c, Cond::And(_)) == pos {
                    G::and(parts)
                } else {
                    G::or(parts)
                }
            }
            Cond::Imply(x, y) => {
                let (gx, gy) = (self.ground(x, !pos, b)?, self.ground(y, pos, b)?);
                if pos {
                    G::or(vec![gx, gy])
                } else {
                    G::and(vec![gx, gy])
                }
            }
            Cond::Forall(vars, body, loc) | Cond::Exists(vars, body, loc) => {
                let conj = matches!(c, Cond::Forall(..)) == pos;
                let mut parts = Vec::new();
                let domains = self.domains(vars, loc)?;
                let mut stop = false;
                for_each_binding(&domains, vars, b, &mut |b| {
                    let g = self.ground(body, pos, b)?;
                    // A false conjunct or a true disjunct decides the whole quantifier.
                    stop = g == G::Const(!conj);
                    parts.push(g);
                    Ok(!stop)
                })?;
                if stop {
                    G::Const(!conj)
                } else if conj {
                    G::and(parts)
                } else {
                    G::or(parts)
                }
            }
        })
    }

    /// A ground atom as a formula: a derived atom's definition, a static atom's value, a
    /// reached fluent atom's literal, or false.
    fn atom(&mut self, pred: u32, args: &[ObjId], at: &AtomT) -> Result<G, PddlError> {
        if self.derived.is_derived(pred) {
            return self.derived_atom(pred, args, at);
        }
        Ok(match self.facts.ids.get(&(pred, args.into())) {
            None => G::Const(false),
            Some(_) if self.is_static[pred as usize] => G::Const(true),
            Some(&id) => G::Lit(true, id),
        })
    }

    /// The objects each quantified variable ranges over.
    pub fn domains(&self, vars: &[Typed], loc: &Loc) -> Result<Vec<Vec<ObjId>>, PddlError> {
        vars.iter()
            .map(|v| {
                self.objs
                    .check_type(&v.ty, self.file, loc, &format!("variable `{}`", v.name))?;
                Ok(self.objs.domain(&v.ty))
            })
            .collect()
    }

    /// [`dnf`] of `g`, with this grounder's term cap; `loc` locates a limit error.
    pub fn dnf(&self, g: &G, loc: &Loc, what: &str) -> Result<Vec<Conj>, PddlError> {
        dnf(g, self.max_terms).ok_or_else(|| {
            PddlError::at(
                K::Limit,
                self.file,
                loc,
                format!(
                    "{what} has more than {} disjuncts in DNF (the term limit)",
                    self.max_terms
                ),
            )
        })
    }
}

/// Calls `f` with `b` extended by every binding of `vars` over `domains` (in order), until
/// `f` returns false.
pub(crate) fn for_each_binding(
    domains: &[Vec<ObjId>],
    vars: &[Typed],
    b: &mut Binding,
    f: &mut dyn FnMut(&mut Binding) -> Result<bool, PddlError>,
) -> Result<bool, PddlError> {
    let Some((dom, rest)) = domains.split_first() else {
        return f(b);
    };
    for &o in dom {
        b.push((vars[0].name.clone(), o));
        let go_on = for_each_binding(rest, &vars[1..], b, f);
        b.pop();
        if !go_on? {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The disjunctive normal form of `g`: consistent terms, none a superset of another; `None`
/// when it has more than `cap` terms at any step.
pub(crate) fn dnf(g: &G, cap: usize) -> Option<Vec<Conj>> {
    match g {
        G::Const(true) => Some(vec![vec![]]),
        G::Const(false) => Some(vec![]),
        G::Lit(p, a) => Some(vec![vec![(*a, *p)]]),
        G::Or(v) => {
            let mut out = Vec::new();
            for x in v {
                out.extend(dnf(x, cap)?);
                if out.len() > cap.saturating_mul(4) {
                    out = minimal(out);
                    if out.len() > cap {
                        return None;
                    }
                }
            }
            let out = minimal(out);
            (out.len() <= cap).then_some(out)
        }
        G::And(v) => {
            let mut acc: Vec<Conj> = vec![vec![]];
            for x in v {
                let d = dnf(x, cap)?;
                let mut next = Vec::new();
                for t in &acc {
                    for u in &d {
                        if let Some(m) = merge(t, u) {
                            next.push(m);
                        }
                    }
                    if next.len() > cap.saturating_mul(4) {
                        next = minimal(next);
                        if next.len() > cap {
                            return None;
                        }
                    }
                }
                acc = minimal(next);
                if acc.len() > cap {
                    return None;
                }
                if acc.is_empty() {
                    break;
                }
            }
            Some(acc)
        }
    }
}

/// The conjunction of two terms, `None` when they contradict each other.
pub(crate) fn merge(t: &Conj, u: &Conj) -> Option<Conj> {
    let mut out = Vec::with_capacity(t.len() + u.len());
    let (mut i, mut j) = (0, 0);
    while i < t.len() && j < u.len() {
        match t[i].0.cmp(&u[j].0) {
            std::cmp::Ordering::Less => {
                out.push(t[i]);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(u[j]);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                if t[i].1 != u[j].1 {
                    return None;
                }
                out.push(t[i]);
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&t[i..]);
    out.extend_from_slice(&u[j..]);
    Some(out)
}

/// Whether every literal of `small` is in `big` (both sorted).
pub(crate) fn subsumes(small: &Conj, big: &Conj) -> bool {
    let mut j = 0;
    small.iter().all(|l| {
        while j < big.len() && big[j].0 < l.0 {
            j += 1;
        }
        j < big.len() && big[j] == *l
    })
}

/// The terms no other term subsumes, duplicates removed (absorption: `a ∨ (a ∧ b)` is `a`).
pub(crate) fn minimal(mut terms: Vec<Conj>) -> Vec<Conj> {
    terms.sort_by_key(Vec::len);
    terms.dedup();
    let mut out: Vec<Conj> = Vec::with_capacity(terms.len());
    for t in terms {
        if !out.iter().any(|k| subsumes(k, &t)) {
            out.push(t);
        }
    }
    out
}
