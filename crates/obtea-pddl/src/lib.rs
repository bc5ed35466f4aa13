//! PDDL in and out, with an own small parser (the `pddl` crate is EUPL-1.2, copyleft).
//!
//! Import ([`parse_domain`], [`parse_problem`], [`to_scenario`]) supports STRIPS with `:typing`
//! (type hierarchies, `object` as the root), `:negative-preconditions`, `:equality` (`=` in
//! preconditions), `:action-costs` (`(increase (total-cost) N)` or `(increase (total-cost)
//! (f ?x …))` with `f`'s values from `:init`), domain constants, objects, `:init`, and a `:goal`
//! with `and` / `or` / `not` (`:disjunctive-preconditions` is accepted for the goal only).
//! Lifted actions are grounded over every type-correct argument tuple, dropping those whose
//! static preconditions (predicates no action changes) fail in the initial state. Costs follow
//! Fast Downward: with `(:metric minimize (total-cost))` the increases are the costs (0 for an
//! action without one); without a metric every action costs 1. Names are lower-cased.
//! Any other requirement or construct is an error that names it, with `file:line:col`.
//!
//! Export ([`scenario_to_pddl`]) writes a scenario as a domain with one parameterless action per
//! ground action (over the scenario's predicates, untyped) and a problem with its initial state
//! and a goal given in DNF.

mod export;
mod sexp;

pub use export::{pddl_names, scenario_to_pddl};
pub use sexp::{Loc, Sexp};

use obtea_logic::{Atom, Formula, Span};
use obtea_scenario::{Scenario, ScenarioBuilder};
use std::collections::{BTreeMap, HashMap, HashSet};

#[derive(Debug, Clone, thiserror::Error)]
#[error("{0}")]
pub struct PddlError(pub String);

impl PddlError {
    pub(crate) fn at(file: &str, loc: &Loc, m: String) -> PddlError {
        PddlError(format!("{file}:{}:{}: {m}", loc.line, loc.col))
    }
}

const SUPPORTED: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":action-costs",
    ":equality",
    ":disjunctive-preconditions",
];

/// An argument of an atom: a variable `?x` or an object/constant name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Term {
    Var(String),
    Obj(String),
}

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
    Eq(Term, Term),
    Not(Box<Cond>),
    And(Vec<Cond>),
    Or(Vec<Cond>),
}

#[derive(Clone, Debug)]
pub enum CostExpr {
    Const(u64),
    Fn(String, Vec<Term>, Loc),
}

#[derive(Clone, Debug)]
pub struct ActionDef {
    pub name: String,
    pub params: Vec<(String, String)>,
    pub pre: Vec<(bool, Cond)>,
    pub pre_formula: Option<Cond>,
    pub add: Vec<AtomT>,
    pub del: Vec<AtomT>,
    pub cost: Option<CostExpr>,
    pub loc: Loc,
}

#[derive(Clone, Debug)]
pub struct Domain {
    pub file: String,
    pub name: String,
    pub requirements: Vec<String>,
    /// Type → parent.
    pub types: Vec<(String, String)>,
    pub constants: Vec<(String, String)>,
    pub predicates: Vec<(String, Vec<String>)>,
    pub actions: Vec<ActionDef>,
}

#[derive(Clone, Debug)]
pub struct Problem {
    pub file: String,
    pub name: String,
    pub domain: String,
    pub objects: Vec<(String, String)>,
    pub init: Vec<AtomT>,
    /// Numeric initial values `(= (f a b) 5)`.
    pub values: HashMap<(String, Vec<String>), u64>,
    pub goal: Cond,
    pub metric: bool,
}

struct P<'a> {
    file: &'a str,
}

impl P<'_> {
    fn err<T>(&self, at: &Sexp, m: impl Into<String>) -> Result<T, PddlError> {
        Err(PddlError::at(self.file, at.loc(), m.into()))
    }
    fn list<'s>(&self, e: &'s Sexp, what: &str) -> Result<&'s [Sexp], PddlError> {
        match e.list() {
            Some(v) => Ok(v),
            None => self.err(e, format!("expected {what}, found {}", e.describe())),
        }
    }
    fn sym<'s>(&self, e: &'s Sexp, what: &str) -> Result<&'s str, PddlError> {
        match e.sym() {
            Some(s) => Ok(s),
            None => self.err(e, format!("expected {what}, found {}", e.describe())),
        }
    }
    fn name(&self, e: &Sexp, what: &str) -> Result<String, PddlError> {
        let s = self.sym(e, what)?;
        if s.starts_with(|c: char| c.is_ascii_alphabetic())
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            Ok(s.to_string())
        } else {
            self.err(e, format!("`{s}` is not a valid {what}"))
        }
    }
    /// `(define (KIND name) …)`: returns name and the sections.
    fn define<'s>(&self, top: &'s Sexp, kind: &str) -> Result<(String, &'s [Sexp]), PddlError> {
        let v = self.list(top, "`(define …)`")?;
        if v.first().and_then(Sexp::sym) != Some("define") {
            return self.err(top, "expected `(define …)`");
        }
        let head = v
            .get(1)
            .map(|h| self.list(h, &format!("`({kind} NAME)`")))
            .transpose()?;
        match head {
            Some([k, n]) if k.sym() == Some(kind) => {
                Ok((self.name(n, &format!("{kind} name"))?, &v[2..]))
            }
            _ => self.err(
                v.get(1).unwrap_or(top),
                format!("expected `({kind} NAME)` after `define`"),
            ),
        }
    }
    /// `a b - t c` → [(a,t),(b,t),(c,object)].
    fn typed_list(&self, items: &[Sexp], what: &str) -> Result<Vec<(String, String)>, PddlError> {
        let mut out = Vec::new();
        let mut pending = Vec::new();
        let mut i = 0;
        while i < items.len() {
            if items[i].sym() == Some("-") {
                let t = items.get(i + 1).ok_or_else(|| {
                    PddlError::at(self.file, items[i].loc(), "`-` without a type".into())
                })?;
                if t.head() == Some("either") {
                    return self.err(t, "`either` types are not supported");
                }
                let t = self.name(t, "type name")?;
                out.extend(pending.drain(..).map(|n| (n, t.clone())));
                i += 2;
            } else {
                let s = self.sym(&items[i], what)?;
                let n = if let Some(v) = s.strip_prefix('?') {
                    format!(
                        "?{}",
                        self.name(&Sexp::Sym(v.into(), items[i].loc().clone()), what)?
                    )
                } else {
                    self.name(&items[i], what)?
                };
                pending.push(n);
                i += 1;
            }
        }
        out.extend(pending.into_iter().map(|n| (n, "object".to_string())));
        Ok(out)
    }
    fn term(&self, e: &Sexp) -> Result<Term, PddlError> {
        let s = self.sym(e, "a variable or an object")?;
        Ok(if s.starts_with('?') {
            Term::Var(s.to_string())
        } else {
            Term::Obj(self.name(e, "object name")?)
        })
    }
    fn atom(&self, e: &Sexp) -> Result<AtomT, PddlError> {
        let v = self.list(e, "an atom `(predicate args…)`")?;
        let Some(first) = v.first() else {
            return self.err(e, "empty atom `()`");
        };
        let predicate = self.name(first, "predicate name")?;
        let args = v[1..]
            .iter()
            .map(|a| self.term(a))
            .collect::<Result<_, _>>()?;
        Ok(AtomT {
            predicate,
            args,
            loc: e.loc().clone(),
        })
    }
    fn cond(&self, e: &Sexp, in_goal: bool) -> Result<Cond, PddlError> {
        let v = self.list(e, "a condition")?;
        match e.head() {
            Some("and") => Ok(Cond::And(
                v[1..]
                    .iter()
                    .map(|c| self.cond(c, in_goal))
                    .collect::<Result<_, _>>()?,
            )),
            Some("or") if in_goal => Ok(Cond::Or(
                v[1..]
                    .iter()
                    .map(|c| self.cond(c, in_goal))
                    .collect::<Result<_, _>>()?,
            )),
            Some("or") => self.err(
                e,
                "`or` in action preconditions is not supported (only in the goal)",
            ),
            Some("not") if v.len() == 2 => Ok(Cond::Not(Box::new(self.cond(&v[1], in_goal)?))),
            Some("not") => self.err(e, "`not` takes exactly one condition"),
            Some("=") if v.len() == 3 => Ok(Cond::Eq(self.term(&v[1])?, self.term(&v[2])?)),
            Some(
                k @ ("imply" | "forall" | "exists" | "when" | "preference" | ">" | "<" | ">="
                | "<="),
            ) => self.err(
                e,
                format!("`{k}` is not supported (STRIPS with negative preconditions only)"),
            ),
            _ if v.is_empty() => Ok(Cond::And(vec![])),
            _ => Ok(Cond::Atom(self.atom(e)?)),
        }
    }
}

fn flatten_pre(
    c: &Cond,
    pos: bool,
    out: &mut Vec<(bool, Cond)>,
    file: &str,
) -> Result<(), PddlError> {
    match c {
        Cond::And(v) if pos => v.iter().try_for_each(|x| flatten_pre(x, pos, out, file)),
        Cond::Not(x) => flatten_pre(x, !pos, out, file),
        Cond::Atom(_) | Cond::Eq(..) => {
            out.push((pos, c.clone()));
            Ok(())
        }
        Cond::And(_) | Cond::Or(_) => Err(PddlError(format!(
            "{file}: a negated conjunction in a precondition is not supported"
        ))),
    }
}

/// Parses a domain file.
pub fn parse_domain(file: &str, text: &str) -> Result<Domain, PddlError> {
    let p = P { file };
    let top = sexp::parse(file, text)?;
    let (name, sections) = p.define(&top, "domain")?;
    let mut d = Domain {
        file: file.into(),
        name,
        requirements: vec![":strips".into()],
        types: vec![],
        constants: vec![],
        predicates: vec![],
        actions: vec![],
    };
    for s in sections {
        let v = p.list(s, "a domain section `(:… )`")?;
        match s.head() {
            Some(":requirements") => {
                let mut bad = Vec::new();
                for r in &v[1..] {
                    let r = p.sym(r, "a requirement")?;
                    if SUPPORTED.contains(&r) {
                        d.requirements.push(r.to_string());
                    } else {
                        bad.push(r.to_string());
                    }
                }
                if !bad.is_empty() {
                    return p.err(
                        s,
                        format!(
                            "unsupported requirement(s) {} (supported: {})",
                            bad.join(", "),
                            SUPPORTED.join(" ")
                        ),
                    );
                }
            }
            Some(":types") => d.types = p.typed_list(&v[1..], "type name")?,
            Some(":constants") => d.constants = p.typed_list(&v[1..], "constant name")?,
            Some(":predicates") => {
                for pr in &v[1..] {
                    let pv = p.list(pr, "a predicate declaration")?;
                    let Some(first) = pv.first() else {
                        return p.err(pr, "empty predicate declaration");
                    };
                    let pname = p.name(first, "predicate name")?;
                    let params = p.typed_list(&pv[1..], "parameter")?;
                    d.predicates
                        .push((pname, params.into_iter().map(|(_, t)| t).collect()));
                }
            }
            Some(":functions") => {
                for f in &v[1..] {
                    if f.sym() == Some("-") || f.sym() == Some("number") {
                        continue;
                    }
                    p.list(f, "a function declaration")?;
                }
            }
            Some(":action") => d.actions.push(parse_action(&p, s, v)?),
            Some(k) => return p.err(s, format!("unsupported domain section `{k}`")),
            None => return p.err(s, "expected a section such as `(:action …)`"),
        }
    }
    Ok(d)
}

fn parse_action(p: &P, s: &Sexp, v: &[Sexp]) -> Result<ActionDef, PddlError> {
    let name = p.name(v.get(1).unwrap_or(s), "action name")?;
    let mut a = ActionDef {
        name,
        params: vec![],
        pre: vec![],
        pre_formula: None,
        add: vec![],
        del: vec![],
        cost: None,
        loc: s.loc().clone(),
    };
    let mut i = 2;
    while i < v.len() {
        let key = p.sym(&v[i], "`:parameters`, `:precondition` or `:effect`")?;
        let Some(val) = v.get(i + 1) else {
            return p.err(&v[i], format!("`{key}` without a value"));
        };
        match key {
            ":parameters" => {
                a.params = p.typed_list(p.list(val, "a parameter list")?, "parameter")?
            }
            ":precondition" => {
                let c = p.cond(val, false)?;
                flatten_pre(&c, true, &mut a.pre, p.file).map_err(|_| {
                    PddlError::at(
                        p.file,
                        val.loc(),
                        "a negated conjunction in a precondition is not supported".into(),
                    )
                })?;
                a.pre_formula = Some(c);
            }
            ":effect" => effect(p, val, &mut a)?,
            k => return p.err(&v[i], format!("unsupported action key `{k}`")),
        }
        i += 2;
    }
    let declared: HashSet<&str> = a.params.iter().map(|(n, _)| n.as_str()).collect();
    let check = |t: &Term, at: &Loc| match t {
        Term::Var(x) if !declared.contains(x.as_str()) => Err(PddlError::at(
            p.file,
            at,
            format!("variable `{x}` is not a parameter of `{}`", a.name),
        )),
        _ => Ok(()),
    };
    for (_, c) in &a.pre {
        match c {
            Cond::Atom(at) => at.args.iter().try_for_each(|t| check(t, &at.loc))?,
            Cond::Eq(x, y) => {
                check(x, &a.loc)?;
                check(y, &a.loc)?
            }
            _ => {}
        }
    }
    for at in a.add.iter().chain(&a.del) {
        at.args.iter().try_for_each(|t| check(t, &at.loc))?;
    }
    if let Some(CostExpr::Fn(_, args, loc)) = &a.cost {
        args.iter().try_for_each(|t| check(t, loc))?;
    }
    Ok(a)
}

fn effect(p: &P, e: &Sexp, a: &mut ActionDef) -> Result<(), PddlError> {
    let v = p.list(e, "an effect")?;
    match e.head() {
        Some("and") => v[1..].iter().try_for_each(|x| effect(p, x, a)),
        Some("not") if v.len() == 2 => {
            a.del.push(p.atom(&v[1])?);
            Ok(())
        }
        Some("increase") if v.len() == 3 => {
            if v[1].head() != Some("total-cost") || v[1].list().map(<[Sexp]>::len) != Some(1) {
                return p.err(&v[1], "only `(increase (total-cost) …)` is supported (:action-costs)");
            }
            if a.cost.is_some() {
                return p.err(e, "a second `increase` of total-cost");
            }
            a.cost = Some(match &v[2] {
                Sexp::Sym(n, _) => CostExpr::Const(n.parse().or_else(|_| p.err(&v[2], format!("`{n}` is not a non-negative integer cost")))?),
                Sexp::List(..) => {
                    let at = p.atom(&v[2])?;
                    CostExpr::Fn(at.predicate, at.args, at.loc)
                }
            });
            Ok(())
        }
        Some(k @ ("forall" | "when" | "decrease" | "assign" | "scale-up" | "scale-down" | "increase" | "not")) => {
            p.err(e, format!("unsupported effect `{k}` (conditional, universal and numeric effects other than `(increase (total-cost) …)` are not supported)"))
        }
        _ if v.is_empty() => Ok(()),
        _ => {
            a.add.push(p.atom(e)?);
            Ok(())
        }
    }
}

/// Parses a problem file.
pub fn parse_problem(file: &str, text: &str) -> Result<Problem, PddlError> {
    let p = P { file };
    let top = sexp::parse(file, text)?;
    let (name, sections) = p.define(&top, "problem")?;
    let mut pr = Problem {
        file: file.into(),
        name,
        domain: String::new(),
        objects: vec![],
        init: vec![],
        values: HashMap::new(),
        goal: Cond::And(vec![]),
        metric: false,
    };
    let mut has_goal = false;
    for s in sections {
        let v = p.list(s, "a problem section `(:… )`")?;
        match s.head() {
            Some(":domain") if v.len() == 2 => pr.domain = p.name(&v[1], "domain name")?,
            Some(":requirements") => {}
            Some(":objects") => pr.objects = p.typed_list(&v[1..], "object name")?,
            Some(":init") => {
                for f in &v[1..] {
                    if f.head() == Some("=") {
                        let fv = f.list().unwrap_or_default();
                        let (Some(lhs), Some(val)) = (fv.get(1), fv.get(2)) else {
                            return p.err(f, "expected `(= (f …) N)`");
                        };
                        let at = p.atom(lhs)?;
                        let n: u64 = p
                            .sym(val, "a number")?
                            .parse()
                            .or_else(|_| p.err(val, "expected a non-negative integer"))?;
                        let args = at
                            .args
                            .iter()
                            .map(|t| match t {
                                Term::Obj(o) => Ok(o.clone()),
                                Term::Var(x) => p.err(lhs, format!("variable `{x}` in :init")),
                            })
                            .collect::<Result<Vec<_>, _>>()?;
                        pr.values.insert((at.predicate, args), n);
                    } else if f.head() == Some("not") {
                        // Closed world: negative initial facts are the default.
                    } else {
                        let at = p.atom(f)?;
                        if let Some(t) = at.args.iter().find(|t| matches!(t, Term::Var(_))) {
                            return p.err(f, format!("variable {t:?} in :init"));
                        }
                        pr.init.push(at);
                    }
                }
            }
            Some(":goal") if v.len() == 2 => {
                pr.goal = p.cond(&v[1], true)?;
                has_goal = true;
            }
            Some(":metric") => {
                let ok = v.len() == 3
                    && v[1].sym() == Some("minimize")
                    && v[2].head() == Some("total-cost");
                if !ok {
                    return p.err(s, "only `(:metric minimize (total-cost))` is supported");
                }
                pr.metric = true;
            }
            Some(k) => return p.err(s, format!("unsupported or malformed problem section `{k}`")),
            None => return p.err(s, "expected a section such as `(:init …)`"),
        }
    }
    if !has_goal {
        return Err(PddlError(format!("{file}: the problem has no `(:goal …)`")));
    }
    Ok(pr)
}

/// A scenario imported from PDDL and the problem's goal as an obtea formula.
pub struct Imported {
    pub scenario: Scenario,
    pub goal: Formula,
}

fn atom_name(pred: &str, args: &[String]) -> String {
    if args.is_empty() {
        pred.to_string()
    } else {
        format!("{pred}({})", args.join(","))
    }
}

/// Grounds a domain and problem into a scenario (see the crate docs).
pub fn to_scenario(d: &Domain, pr: &Problem) -> Result<Imported, PddlError> {
    let ferr = |m: String| PddlError(format!("{}: {m}", pr.file));
    if !pr.domain.is_empty() && pr.domain != d.name {
        return Err(ferr(format!(
            "the problem is for domain `{}`, not `{}`",
            pr.domain, d.name
        )));
    }
    // Types and their ancestors.
    let mut parent: BTreeMap<String, String> = BTreeMap::new();
    for (t, p) in &d.types {
        if t != "object" {
            parent.insert(t.clone(), p.clone());
        }
    }
    let mut all_types: Vec<String> = vec!["object".into()];
    for (t, p) in &d.types {
        for x in [t, p] {
            if !all_types.contains(x) {
                all_types.push(x.clone());
            }
        }
    }
    let known = |t: &str| all_types.iter().any(|x| x == t);
    let ancestors = |t: &str| -> Result<Vec<String>, PddlError> {
        let mut v = vec![t.to_string()];
        let mut cur = t.to_string();
        while let Some(p) = parent.get(&cur) {
            if v.contains(p) {
                return Err(PddlError(format!(
                    "{}: the type hierarchy has a cycle through `{p}`",
                    d.file
                )));
            }
            v.push(p.clone());
            cur = p.clone();
        }
        if !v.iter().any(|x| x == "object") {
            v.push("object".into());
        }
        Ok(v)
    };
    let mut objects: Vec<(String, String)> = Vec::new();
    for (o, t) in d.constants.iter().chain(&pr.objects) {
        if !known(t) {
            return Err(ferr(format!("object `{o}` has undeclared type `{t}`")));
        }
        if objects.iter().any(|(x, _)| x == o) {
            return Err(ferr(format!("object `{o}` declared twice")));
        }
        objects.push((o.clone(), t.clone()));
    }
    let mut members: BTreeMap<String, Vec<String>> =
        all_types.iter().map(|t| (t.clone(), vec![])).collect();
    for (o, t) in &objects {
        for a in ancestors(t)? {
            members.entry(a).or_default().push(o.clone());
        }
    }
    let obj_set: HashSet<&str> = objects.iter().map(|(o, _)| o.as_str()).collect();
    let mut b = ScenarioBuilder::new(&pr.name);
    b.description(&format!("PDDL domain `{}`, problem `{}`", d.name, pr.name));
    for t in &all_types {
        let objs: Vec<&str> = members[t].iter().map(String::as_str).collect();
        b.add_type(t, &objs);
    }
    let mut pred_types: HashMap<&str, &[String]> = HashMap::new();
    for (p, params) in &d.predicates {
        if let Some(t) = params.iter().find(|t| !known(t)) {
            return Err(PddlError(format!(
                "{}: predicate `{p}` has undeclared type `{t}`",
                d.file
            )));
        }
        let ps: Vec<&str> = params.iter().map(String::as_str).collect();
        b.add_predicate(p, &ps);
        pred_types.insert(p, params);
    }
    // Static predicates: in no action's effects.
    let dynamic: HashSet<&str> = d
        .actions
        .iter()
        .flat_map(|a| a.add.iter().chain(&a.del))
        .map(|x| x.predicate.as_str())
        .collect();
    let init: HashSet<String> = pr
        .init
        .iter()
        .map(|a| {
            atom_name(
                &a.predicate,
                &a.args
                    .iter()
                    .map(|t| match t {
                        Term::Obj(o) | Term::Var(o) => o.clone(),
                    })
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    let check_atom = |a: &AtomT, file: &str| -> Result<(), PddlError> {
        let Some(tys) = pred_types.get(a.predicate.as_str()) else {
            return Err(PddlError::at(
                file,
                &a.loc,
                format!("unknown predicate `{}`", a.predicate),
            ));
        };
        if tys.len() != a.args.len() {
            return Err(PddlError::at(
                file,
                &a.loc,
                format!(
                    "`{}` takes {} argument(s), not {}",
                    a.predicate,
                    tys.len(),
                    a.args.len()
                ),
            ));
        }
        for t in &a.args {
            if let Term::Obj(o) = t {
                if !obj_set.contains(o.as_str()) {
                    return Err(PddlError::at(
                        file,
                        &a.loc,
                        format!("unknown object or constant `{o}`"),
                    ));
                }
            }
        }
        Ok(())
    };
    for a in &pr.init {
        check_atom(a, &pr.file)?;
    }
    let init_names: Vec<&str> = init.iter().map(String::as_str).collect();
    let use_costs = pr.metric;
    let mut n_ground = 0usize;
    for act in &d.actions {
        for (_, c) in &act.pre {
            if let Cond::Atom(a) = c {
                check_atom(a, &d.file)?;
            }
        }
        for a in act.add.iter().chain(&act.del) {
            check_atom(a, &d.file)?;
        }
        let mut domains = Vec::new();
        for (v, t) in &act.params {
            if !known(t) {
                return Err(PddlError::at(
                    &d.file,
                    &act.loc,
                    format!(
                        "parameter `{v}` of `{}` has undeclared type `{t}`",
                        act.name
                    ),
                ));
            }
            domains.push(members[t].clone());
        }
        let total: f64 = domains.iter().map(|x| x.len() as f64).product();
        if total > 5e6 {
            return Err(PddlError::at(
                &d.file,
                &act.loc,
                format!(
                    "grounding `{}` would enumerate {total:.0} argument tuples (limit 5000000)",
                    act.name
                ),
            ));
        }
        let mut idx = vec![0usize; domains.len()];
        if domains.iter().any(Vec::is_empty) {
            continue;
        }
        loop {
            let binding: HashMap<&str, &str> = act
                .params
                .iter()
                .zip(&idx)
                .zip(&domains)
                .map(|(((v, _), &i), dom)| (v.as_str(), dom[i].as_str()))
                .collect();
            let val = |t: &Term| -> String {
                match t {
                    Term::Var(x) => binding[x.as_str()].to_string(),
                    Term::Obj(o) => o.clone(),
                }
            };
            let ground =
                |a: &AtomT| atom_name(&a.predicate, &a.args.iter().map(val).collect::<Vec<_>>());
            let mut ok = true;
            let mut pre = Vec::new();
            for (pos, c) in &act.pre {
                match c {
                    Cond::Eq(x, y) => ok &= (val(x) == val(y)) == *pos,
                    Cond::Atom(a) => {
                        let g = ground(a);
                        if !dynamic.contains(a.predicate.as_str()) {
                            ok &= init.contains(&g) == *pos;
                        } else {
                            pre.push(if *pos { g } else { format!("~{g}") });
                        }
                    }
                    _ => {}
                }
                if !ok {
                    break;
                }
            }
            if ok {
                let args: Vec<String> = idx
                    .iter()
                    .zip(&domains)
                    .map(|(&i, dom)| dom[i].clone())
                    .collect();
                let name = atom_name(&act.name, &args);
                let cost = if !use_costs {
                    1
                } else {
                    match &act.cost {
                        None => 0,
                        Some(CostExpr::Const(c)) => *c,
                        Some(CostExpr::Fn(f, fargs, loc)) => {
                            let key = (f.clone(), fargs.iter().map(val).collect::<Vec<_>>());
                            *pr.values.get(&key).ok_or_else(|| {
                                PddlError::at(
                                    &d.file,
                                    loc,
                                    format!(
                                        "no value for `{}` in :init (needed by {name})",
                                        atom_name(f, &key.1)
                                    ),
                                )
                            })?
                        }
                    }
                };
                let (add, del): (Vec<String>, Vec<String>) = (
                    act.add.iter().map(ground).collect(),
                    act.del.iter().map(ground).collect(),
                );
                let pre_r: Vec<&str> = pre.iter().map(String::as_str).collect();
                let contradictory = pre.iter().any(|l| pre.contains(&format!("~{l}")));
                if !contradictory {
                    b.add_action(
                        &name,
                        &pre_r,
                        &add.iter().map(String::as_str).collect::<Vec<_>>(),
                        &del.iter().map(String::as_str).collect::<Vec<_>>(),
                        cost,
                    );
                    n_ground += 1;
                }
            }
            // Odometer.
            let mut done = true;
            let mut k = idx.len();
            while k > 0 {
                k -= 1;
                idx[k] += 1;
                if idx[k] < domains[k].len() {
                    done = false;
                    break;
                }
                idx[k] = 0;
            }
            if done {
                break;
            }
        }
    }
    let _ = n_ground;
    b.initial(&init_names);
    let goal = goal_formula(&pr.goal, &pr.file, &check_atom)?;
    let scenario = b.finish().map_err(|e| ferr(e.to_string()))?;
    Ok(Imported { scenario, goal })
}

fn goal_formula(
    c: &Cond,
    file: &str,
    check: &dyn Fn(&AtomT, &str) -> Result<(), PddlError>,
) -> Result<Formula, PddlError> {
    Ok(match c {
        Cond::Atom(a) => {
            check(a, file)?;
            let args = a
                .args
                .iter()
                .map(|t| match t {
                    Term::Obj(o) => Ok(o.clone()),
                    Term::Var(x) => Err(PddlError::at(
                        file,
                        &a.loc,
                        format!("variable `{x}` in the goal"),
                    )),
                })
                .collect::<Result<_, _>>()?;
            Formula::Atom(Atom {
                predicate: a.predicate.clone(),
                args,
                span: Span::default(),
            })
        }
        Cond::Not(x) => Formula::Not(Box::new(goal_formula(x, file, check)?)),
        Cond::And(v) => Formula::And(
            v.iter()
                .map(|x| goal_formula(x, file, check))
                .collect::<Result<_, _>>()?,
        ),
        Cond::Or(v) => Formula::Or(
            v.iter()
                .map(|x| goal_formula(x, file, check))
                .collect::<Result<_, _>>()?,
        ),
        Cond::Eq(..) => {
            return Err(PddlError(format!(
                "{file}: `=` in the goal is not supported"
            )))
        }
    })
}

/// Reads both files and grounds them.
pub fn from_files(
    domain: &std::path::Path,
    problem: &std::path::Path,
) -> Result<Imported, PddlError> {
    let read = |p: &std::path::Path| {
        std::fs::read_to_string(p)
            .map_err(|e| PddlError(format!("cannot read {}: {e}", p.display())))
    };
    let d = parse_domain(&domain.display().to_string(), &read(domain)?)?;
    let p = parse_problem(&problem.display().to_string(), &read(problem)?)?;
    to_scenario(&d, &p)
}
