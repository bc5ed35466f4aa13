//! The parsed PDDL domain and problem: names as written (lower-cased), every item with its
//! source location, nothing resolved or grounded yet.

use crate::error::Loc;
use std::collections::HashMap;

/// A type as written: one name, or the members of `(either a b …)`.
pub type TypeRef = Vec<String>;

/// A declared name with its type: `a - t`, `?x - (either t u)`; untyped names are `object`.
#[derive(Clone, Debug)]
pub struct Typed {
    pub name: String,
    pub ty: TypeRef,
    pub loc: Loc,
}

/// An argument of an atom: a variable `?x` or an object/constant name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Term {
    Var(String),
    Obj(String),
}

/// `(predicate args…)` where it was written.
#[derive(Clone, Debug)]
pub struct AtomT {
    pub predicate: String,
    pub args: Vec<Term>,
    pub loc: Loc,
}

/// A precondition / goal formula.
#[derive(Clone, Debug)]
pub enum Cond {
    Atom(AtomT),
    Eq(Term, Term, Loc),
    Not(Box<Cond>),
    And(Vec<Cond>),
    Or(Vec<Cond>),
    /// `(imply a b)`.
    Imply(Box<Cond>, Box<Cond>),
    /// `(forall (?x - t …) c)`, with where it was written.
    Forall(Vec<Typed>, Box<Cond>, Loc),
    /// `(exists (?x - t …) c)`.
    Exists(Vec<Typed>, Box<Cond>, Loc),
}

/// An effect beyond a plain add or delete: `(forall (…) e)` or `(when c e)`, where `e` is a
/// list of such effects and plain literals.
#[derive(Clone, Debug)]
pub enum Effect {
    Add(AtomT),
    Del(AtomT),
    Forall(Vec<Typed>, Vec<Effect>, Loc),
    When(Cond, Vec<Effect>, Loc),
}

/// One literal of a conjunctive precondition.
#[derive(Clone, Debug)]
pub enum PreLiteral {
    Atom(bool, AtomT),
    Eq(bool, Term, Term, Loc),
}

/// The value of `(increase (total-cost) …)`.
#[derive(Clone, Debug)]
pub enum CostExpr {
    Const(u64),
    Fn(String, Vec<Term>),
}

#[derive(Clone, Debug)]
pub struct ActionDef {
    pub name: String,
    pub params: Vec<Typed>,
    /// The precondition's top-level literals (all of it for a STRIPS action): grounding joins
    /// on these.
    pub pre: Vec<PreLiteral>,
    /// The whole precondition when it has more than literals (quantifiers, `or`, `imply`, a
    /// negated conjunction, a derived predicate): the ground action must satisfy it, `pre`
    /// being only a necessary part of it.
    pub pre_full: Option<Cond>,
    /// Unconditional adds and deletes.
    pub add: Vec<AtomT>,
    pub del: Vec<AtomT>,
    /// Universal and conditional effects (`forall`, `when`).
    pub effects: Vec<Effect>,
    /// The cost expression and where it was written.
    pub cost: Option<(CostExpr, Loc)>,
    pub loc: Loc,
}

#[derive(Clone, Debug)]
pub struct PredicateDef {
    pub name: String,
    pub params: Vec<Typed>,
    pub loc: Loc,
}

/// `(:derived (p ?x …) body)`: `p` holds exactly where `body` does, as the least fixpoint of
/// all derived rules (negation as failure, stratified).
#[derive(Clone, Debug)]
pub struct DerivedDef {
    pub predicate: String,
    pub params: Vec<Typed>,
    pub body: Cond,
    pub loc: Loc,
}

#[derive(Clone, Debug)]
pub struct Domain {
    pub file: String,
    pub name: String,
    pub requirements: Vec<String>,
    /// Each declared type with its parent(s) (`(either …)` gives several).
    pub types: Vec<Typed>,
    pub constants: Vec<Typed>,
    pub predicates: Vec<PredicateDef>,
    pub actions: Vec<ActionDef>,
    pub derived: Vec<DerivedDef>,
}

/// A numeric initial value `(= (f a b) N)`, kept as written; checked where it is used as a cost.
#[derive(Clone, Debug)]
pub struct NumValue {
    pub text: String,
    pub loc: Loc,
}

#[derive(Clone, Debug)]
pub struct Problem {
    pub file: String,
    pub name: String,
    pub domain: String,
    /// Where `(:domain …)` is (the file's start if it has none).
    pub domain_loc: Loc,
    pub objects: Vec<Typed>,
    pub init: Vec<AtomT>,
    pub values: HashMap<(String, Vec<String>), NumValue>,
    pub goal: Cond,
    /// Where `(:goal …)` starts.
    pub goal_loc: Loc,
    pub metric: bool,
}

impl ActionDef {
    /// Whether the action uses anything beyond STRIPS with negation and equality.
    pub fn is_adl(&self) -> bool {
        self.pre_full.is_some() || !self.effects.is_empty()
    }
}

impl Term {
    pub fn name(&self) -> &str {
        match self {
            Term::Var(s) | Term::Obj(s) => s,
        }
    }
}

/// `pred(a,b)`: the ground name obtea gives an atom or action.
pub fn ground_name<S: AsRef<str>>(pred: &str, args: &[S]) -> String {
    if args.is_empty() {
        pred.to_string()
    } else {
        let mut s = String::with_capacity(pred.len() + 2 + args.len() * 4);
        s.push_str(pred);
        s.push('(');
        for (i, a) in args.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            s.push_str(a.as_ref());
        }
        s.push(')');
        s
    }
}
