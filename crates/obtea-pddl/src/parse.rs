//! PDDL text → [`Domain`] / [`Problem`]: sections, typed lists, conditions and effects of the
//! supported fragment (STRIPS with negation, equality, costs; ADL; derived predicates), every refusal located at `file:line:col`.
//!
//! Requirement flags of the fragment (`:strips :typing :negative-preconditions :equality
//! :action-costs :disjunctive-preconditions`), ADL's (`:adl`, quantified preconditions, conditional
//! effects) and `:derived-predicates` are accepted. Flags of features with no instantaneous
//! propositional reading (durative actions, numeric fluents, timed literals, preferences,
//! constraints) are refused at the flag.

use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::parse_action::{merge_derived_rules, parse_action, parse_derived, split_derived};
use crate::sexp::{self, Loc, Sexp};
use std::collections::{HashMap, HashSet};

/// Flags accepted (see the module doc).
const ACCEPTED: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":action-costs",
    ":equality",
    ":disjunctive-preconditions",
    ":adl",
    ":conditional-effects",
    ":quantified-preconditions",
    ":existential-preconditions",
    ":universal-preconditions",
    ":derived-predicates",
];

pub(crate) struct P<'a> {
    pub file: &'a str,
}

impl P<'_> {
    pub(crate) fn err<T>(&self, kind: K, at: &Sexp, m: impl Into<String>) -> Result<T, PddlError> {
        Err(PddlError::at(kind, self.file, at.loc(), m))
    }
    pub(crate) fn syntax<T>(&self, at: &Sexp, m: impl Into<String>) -> Result<T, PddlError> {
        self.err(K::Syntax, at, m)
    }
    pub(crate) fn unsupported<T>(&self, at: &Sexp, m: impl Into<String>) -> Result<T, PddlError> {
        self.err(K::Unsupported, at, m)
    }
    pub(crate) fn list<'s>(&self, e: &'s Sexp, what: &str) -> Result<&'s [Sexp], PddlError> {
        match e.list() {
            Some(v) => Ok(v),
            None => self.syntax(e, format!("expected {what}, found {}", e.describe())),
        }
    }
    pub(crate) fn sym<'s>(&self, e: &'s Sexp, what: &str) -> Result<&'s str, PddlError> {
        match e.sym() {
            Some(s) => Ok(s),
            None => self.syntax(e, format!("expected {what}, found {}", e.describe())),
        }
    }
    pub(crate) fn name(&self, e: &Sexp, what: &str) -> Result<String, PddlError> {
        let s = self.sym(e, what)?;
        if is_name(s) {
            Ok(s.to_string())
        } else {
            self.syntax(e, format!("`{s}` is not a valid {what}"))
        }
    }
    /// `(define (KIND name) …)`: returns name and the sections.
    pub(crate) fn define<'s>(
        &self,
        top: &'s Sexp,
        kind: &str,
    ) -> Result<(String, &'s [Sexp]), PddlError> {
        let v = self.list(top, "`(define …)`")?;
        if v.first().and_then(Sexp::sym) != Some("define") {
            return self.syntax(top, "expected `(define …)`");
        }
        let head = v
            .get(1)
            .map(|h| self.list(h, &format!("`({kind} NAME)`")))
            .transpose()?;
        match head {
            Some([k, n]) if k.sym() == Some(kind) => {
                Ok((self.name(n, &format!("{kind} name"))?, &v[2..]))
            }
            _ => self.syntax(
                v.get(1).unwrap_or(top),
                format!("expected `({kind} NAME)` after `define`"),
            ),
        }
    }
    /// A type after `-`: a name or `(either a b …)`.
    pub(crate) fn type_ref(&self, t: &Sexp) -> Result<TypeRef, PddlError> {
        if t.head() == Some("either") {
            let v = &self.list(t, "a type")?[1..];
            if v.is_empty() {
                return self.syntax(t, "`(either)` names no type");
            }
            v.iter().map(|x| self.name(x, "type name")).collect()
        } else {
            Ok(vec![self.name(t, "type name")?])
        }
    }
    /// `a b - t c` → [(a,t),(b,t),(c,object)]; `?x` names for parameters.
    pub(crate) fn typed_list(&self, items: &[Sexp], what: &str) -> Result<Vec<Typed>, PddlError> {
        let mut out = Vec::new();
        let mut pending: Vec<(String, Loc)> = Vec::new();
        let mut i = 0;
        while i < items.len() {
            if items[i].sym() == Some("-") {
                let Some(t) = items.get(i + 1) else {
                    return self.syntax(&items[i], "`-` without a type");
                };
                let ty = self.type_ref(t)?;
                out.extend(pending.drain(..).map(|(name, loc)| Typed {
                    name,
                    ty: ty.clone(),
                    loc,
                }));
                i += 2;
            } else {
                let s = self.sym(&items[i], what)?;
                let ok = match s.strip_prefix('?') {
                    Some(v) => is_name(v),
                    None => is_name(s),
                };
                if !ok {
                    return self.syntax(&items[i], format!("`{s}` is not a valid {what}"));
                }
                pending.push((s.to_string(), items[i].loc().clone()));
                i += 1;
            }
        }
        out.extend(pending.into_iter().map(|(name, loc)| Typed {
            name,
            ty: vec!["object".into()],
            loc,
        }));
        Ok(out)
    }
    pub(crate) fn term(&self, e: &Sexp) -> Result<Term, PddlError> {
        let s = self.sym(e, "a variable or an object")?;
        match s.strip_prefix('?') {
            Some(v) if is_name(v) => Ok(Term::Var(s.to_string())),
            Some(_) => self.syntax(e, format!("`{s}` is not a valid variable")),
            None => Ok(Term::Obj(self.name(e, "object name")?)),
        }
    }
    pub(crate) fn atom(&self, e: &Sexp) -> Result<AtomT, PddlError> {
        let v = self.list(e, "an atom `(predicate args…)`")?;
        let Some(first) = v.first() else {
            return self.syntax(e, "empty atom `()`");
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
    /// A condition: `and`, `or`, `not`, `imply`, `forall`, `exists`, atoms, and with
    /// `in_goal` false also `=`.
    pub(crate) fn cond(&self, e: &Sexp, in_goal: bool) -> Result<Cond, PddlError> {
        let v = self.list(e, "a condition")?;
        let subs = |v: &[Sexp]| -> Result<Vec<Cond>, PddlError> {
            v.iter().map(|c| self.cond(c, in_goal)).collect()
        };
        match e.head() {
            Some("and") => Ok(Cond::And(subs(&v[1..])?)),
            Some("or") => Ok(Cond::Or(subs(&v[1..])?)),
            Some("not") if v.len() == 2 => Ok(Cond::Not(Box::new(self.cond(&v[1], in_goal)?))),
            Some("not") => self.syntax(e, "`not` takes exactly one condition"),
            Some("imply") if v.len() == 3 => Ok(Cond::Imply(
                Box::new(self.cond(&v[1], in_goal)?),
                Box::new(self.cond(&v[2], in_goal)?),
            )),
            Some("imply") => self.syntax(e, "`imply` takes exactly two conditions"),
            Some(k @ ("forall" | "exists")) => {
                let [_, vars, body] = v else {
                    return self.syntax(e, format!("expected `({k} (?x - type …) condition)`"));
                };
                let vars = self.quantified(self.list(vars, "a variable list")?, k)?;
                let body = Box::new(self.cond(body, in_goal)?);
                let loc = e.loc().clone();
                Ok(if k == "forall" {
                    Cond::Forall(vars, body, loc)
                } else {
                    Cond::Exists(vars, body, loc)
                })
            }
            Some("=") if in_goal => self.unsupported(e, "`=` in the goal is not supported"),
            Some("=") if v.len() == 3 => Ok(Cond::Eq(
                self.term(&v[1])?,
                self.term(&v[2])?,
                e.loc().clone(),
            )),
            Some("=") => self.syntax(e, "`=` takes exactly two terms"),
            Some(k @ ("when" | "preference" | ">" | "<" | ">=" | "<=")) => self.unsupported(
                e,
                format!(
                    "`{k}` is not supported in a condition (no numeric or preference conditions)"
                ),
            ),
            _ if v.is_empty() => Ok(Cond::And(vec![])),
            _ => Ok(Cond::Atom(self.atom(e)?)),
        }
    }
    /// The variable list of a quantifier: `(?x - t ?y)`, variables only, none twice.
    pub(crate) fn quantified(&self, items: &[Sexp], what: &str) -> Result<Vec<Typed>, PddlError> {
        let vars = self.typed_list(items, "variable")?;
        let mut seen = HashSet::new();
        for x in &vars {
            if !x.name.starts_with('?') {
                return Err(PddlError::at(
                    K::Syntax,
                    self.file,
                    &x.loc,
                    format!(
                        "`{}` in the variables of `{what}` is not a variable",
                        x.name
                    ),
                ));
            }
            if !seen.insert(x.name.as_str()) {
                return Err(PddlError::at(
                    K::Invalid,
                    self.file,
                    &x.loc,
                    format!("variable `{}` declared twice", x.name),
                ));
            }
        }
        Ok(vars)
    }
}

/// PDDL names: a letter, then letters, digits, `-` and `_`.
pub(crate) fn is_name(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_alphabetic())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

/// Parses a domain file; `file` names it in error locations.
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
        functions: HashMap::new(),
        actions: vec![],
        derived: vec![],
    };
    let mut action_names: HashSet<String> = HashSet::new();
    for s in sections {
        let v = p.list(s, "a domain section `(:… )`")?;
        match s.head() {
            Some(":requirements") => {
                for r in &v[1..] {
                    let flag = p.sym(r, "a requirement")?;
                    if !ACCEPTED.contains(&flag) {
                        return p.unsupported(
                            r,
                            format!(
                                "unsupported requirement {flag} (supported: {})",
                                ACCEPTED.join(" ")
                            ),
                        );
                    }
                    d.requirements.push(flag.to_string());
                }
            }
            Some(":types") => d.types.extend(p.typed_list(&v[1..], "type name")?),
            Some(":constants") => d.constants.extend(p.typed_list(&v[1..], "constant name")?),
            Some(":predicates") => {
                for pr in &v[1..] {
                    let pv = p.list(pr, "a predicate declaration")?;
                    let Some(first) = pv.first() else {
                        return p.syntax(pr, "empty predicate declaration");
                    };
                    let name = p.name(first, "predicate name")?;
                    if let Some(prev) = d.predicates.iter().find(|x| x.name == name) {
                        return p.err(
                            K::Invalid,
                            pr,
                            format!(
                                "predicate `{name}` declared twice (first at {}:{})",
                                prev.loc.line, prev.loc.col
                            ),
                        );
                    }
                    let params = p.typed_list(&pv[1..], "parameter")?;
                    d.predicates.push(PredicateDef {
                        name,
                        params,
                        loc: pr.loc().clone(),
                    });
                }
            }
            Some(":functions") => {
                for f in &v[1..] {
                    if f.sym() == Some("-") || f.sym() == Some("number") {
                        continue;
                    }
                    let fv = p.list(f, "a function declaration")?;
                    let Some(head) = fv.first() else {
                        return p.syntax(f, "expected a function declaration `(f ?x - t)`");
                    };
                    let name = p.name(head, "function name")?;
                    let arity = fv[1..]
                        .iter()
                        .filter(|x| x.sym().is_some_and(|s| s.starts_with('?')))
                        .count();
                    d.functions.insert(name, arity);
                }
            }
            Some(":action") => {
                let a = parse_action(&p, s, v)?;
                if !action_names.insert(a.name.clone()) {
                    return p.err(K::Invalid, s, format!("action `{}` declared twice", a.name));
                }
                d.actions.push(a);
            }
            Some(":derived") => d.derived.push(parse_derived(&p, s, v)?),
            Some(k @ (":durative-action" | ":axiom" | ":constraints" | ":process" | ":event")) => {
                return p.unsupported(
                    s,
                    format!("`{k}` is not supported (instantaneous actions only)"),
                )
            }
            Some(k) => return p.syntax(s, format!("unknown domain section `{k}`")),
            None => return p.syntax(s, "expected a section such as `(:action …)`"),
        }
    }
    d.derived = merge_derived_rules(std::mem::take(&mut d.derived), &d.predicates);
    let derived: HashSet<&str> = d.derived.iter().map(|x| x.predicate.as_str()).collect();
    for a in &mut d.actions {
        split_derived(a, &derived);
    }
    Ok(d)
}

/// A cost as written: a non-negative integer (`5`, or with a zero fraction: `5.0`, `5.000`)
/// at most `MAX_ACTION_COST`.
pub(crate) fn parse_cost(text: &str) -> Option<u64> {
    let int = match text.split_once('.') {
        Some((int, frac)) if !frac.is_empty() && frac.bytes().all(|b| b == b'0') => int,
        Some(_) => return None,
        None => text,
    };
    int.parse::<u64>()
        .ok()
        .filter(|&c| c <= obtea_scenario::MAX_ACTION_COST)
}

/// Parses a problem file; `file` names it in error locations.
pub fn parse_problem(file: &str, text: &str) -> Result<Problem, PddlError> {
    let p = P { file };
    let top = sexp::parse(file, text)?;
    let (name, sections) = p.define(&top, "problem")?;
    let mut pr = Problem {
        file: file.into(),
        name,
        domain: String::new(),
        domain_loc: top.loc().clone(),
        objects: vec![],
        init: vec![],
        values: HashMap::new(),
        goal: Cond::And(vec![]),
        goal_loc: top.loc().clone(),
        metric: false,
    };
    let mut has_goal = false;
    for s in sections {
        let v = p.list(s, "a problem section `(:… )`")?;
        match s.head() {
            Some(":domain") if v.len() == 2 => {
                pr.domain = p.name(&v[1], "domain name")?;
                pr.domain_loc = v[1].loc().clone();
            }
            Some(":requirements") => {}
            Some(":objects") => pr.objects.extend(p.typed_list(&v[1..], "object name")?),
            Some(":init") => init(&p, &v[1..], &mut pr)?,
            Some(":goal") if v.len() == 2 => {
                pr.goal = p.cond(&v[1], true)?;
                pr.goal_loc = v[1].loc().clone();
                has_goal = true;
            }
            Some(":metric") => {
                let ok = v.len() == 3
                    && v[1].sym() == Some("minimize")
                    && v[2].head() == Some("total-cost");
                if !ok {
                    return p.unsupported(s, "only `(:metric minimize (total-cost))` is supported");
                }
                pr.metric = true;
            }
            Some(":constraints") => return p.unsupported(s, "`:constraints` is not supported"),
            Some(k) => return p.syntax(s, format!("unknown or malformed problem section `{k}`")),
            None => return p.syntax(s, "expected a section such as `(:init …)`"),
        }
    }
    if !has_goal {
        return Err(PddlError::in_file(
            K::Syntax,
            file,
            "the problem has no `(:goal …)`",
        ));
    }
    Ok(pr)
}

fn init(p: &P, facts: &[Sexp], pr: &mut Problem) -> Result<(), PddlError> {
    let ground = |at: &AtomT, f: &Sexp| -> Result<Vec<String>, PddlError> {
        at.args
            .iter()
            .map(|t| match t {
                Term::Obj(o) => Ok(o.clone()),
                Term::Var(x) => p.err(K::Invalid, f, format!("variable `{x}` in :init")),
            })
            .collect()
    };
    for f in facts {
        match f.head() {
            Some("=") => {
                let fv = f.list().unwrap_or_default();
                let (Some(lhs), Some(val), 3) = (fv.get(1), fv.get(2), fv.len()) else {
                    return p.syntax(f, "expected `(= (f …) N)`");
                };
                let at = p.atom(lhs)?;
                let args = ground(&at, f)?;
                let text = p.sym(val, "a number")?.to_string();
                let key = (at.predicate, args);
                if let Some(first) = pr.values.get(&key) {
                    // Keeping either value would make the cost depend on line order.
                    return p.err(
                        K::Invalid,
                        f,
                        format!(
                            "a second value for `{}` in :init (the first, {}, is at line {})",
                            ground_name(&key.0, &key.1),
                            first.text,
                            first.loc.line
                        ),
                    );
                }
                pr.values.insert(
                    key,
                    NumValue {
                        text,
                        loc: val.loc().clone(),
                    },
                );
            }
            // Closed world: negative initial facts are the default.
            Some("not") => {}
            Some("at")
                if f.list().is_some_and(|v| {
                    v.len() == 3 && v[1].sym().is_some_and(|s| s.parse::<f64>().is_ok())
                }) =>
            {
                return p.unsupported(f, "timed initial literals are not supported")
            }
            _ => {
                let at = p.atom(f)?;
                ground(&at, f)?;
                pr.init.push(at);
            }
        }
    }
    Ok(())
}
