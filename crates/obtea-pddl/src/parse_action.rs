//! Actions and derived predicates as written: parameters, the precondition (its top-level
//! literals, which grounding joins on, and the whole formula when it has more), plain,
//! universal and conditional effects, the cost, and `(:derived …)` rules; every variable is
//! checked to be bound where it is used.

use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::parse::{parse_cost, P};
use crate::sexp::{Loc, Sexp};
use std::collections::HashSet;

/// Collects the top-level literals of a precondition (under `and`, and `not (or …)`); returns
/// whether they are all of it.
pub(crate) fn top_literals(c: &Cond, pos: bool, out: &mut Vec<PreLiteral>) -> bool {
    match c {
        // `and`, or a negated `or`: a conjunction; every part's literals are collected.
        Cond::And(v) | Cond::Or(v) if pos == matches!(c, Cond::And(_)) => {
            let mut all = true;
            for x in v {
                all &= top_literals(x, pos, out);
            }
            all
        }
        Cond::Not(x) => top_literals(x, !pos, out),
        Cond::Atom(a) => {
            out.push(PreLiteral::Atom(pos, a.clone()));
            true
        }
        Cond::Eq(x, y, l) => {
            out.push(PreLiteral::Eq(pos, x.clone(), y.clone(), l.clone()));
            true
        }
        _ => false,
    }
}

/// A literal as a condition.
pub(crate) fn literal_cond(l: &PreLiteral) -> Cond {
    let (pos, c) = match l {
        PreLiteral::Atom(pos, a) => (*pos, Cond::Atom(a.clone())),
        PreLiteral::Eq(pos, x, y, loc) => (*pos, Cond::Eq(x.clone(), y.clone(), loc.clone())),
    };
    if pos {
        c
    } else {
        Cond::Not(Box::new(c))
    }
}

/// A precondition literal on a derived predicate is not a fact grounding can join on: such an
/// action keeps its whole precondition in `pre_full` and only its basic literals in `pre`.
pub(crate) fn split_derived(a: &mut ActionDef, derived: &HashSet<&str>) {
    let is_derived = |l: &PreLiteral| matches!(l, PreLiteral::Atom(_, x) if derived.contains(x.predicate.as_str()));
    if !a.pre.iter().any(is_derived) {
        return;
    }
    if a.pre_full.is_none() {
        a.pre_full = Some(Cond::And(a.pre.iter().map(literal_cond).collect()));
    }
    a.pre.retain(|l| !is_derived(l));
}

/// `(:derived (p ?x - t …) body)`.
pub(crate) fn parse_derived(p: &P, s: &Sexp, v: &[Sexp]) -> Result<DerivedDef, PddlError> {
    let [_, head, body] = v else {
        return p.syntax(s, "expected `(:derived (predicate ?x …) condition)`");
    };
    let hv = p.list(head, "`(predicate ?x …)`")?;
    let Some(first) = hv.first() else {
        return p.syntax(head, "empty derived predicate head");
    };
    let predicate = p.name(first, "predicate name")?;
    let params = p.quantified(&hv[1..], ":derived")?;
    let body = p.cond(body, false)?;
    check_scope(
        p,
        &body,
        &params.iter().map(|x| x.name.clone()).collect(),
        &predicate,
    )?;
    Ok(DerivedDef {
        predicate,
        params,
        body,
        loc: s.loc().clone(),
    })
}

/// Several `:derived` rules for one predicate as one rule: `p` holds where some rule's body
/// does (the least fixpoint of a set of rules is that of their disjunction). The merged rule's
/// parameters are fresh variables of the declared predicate's types; each rule becomes
/// `(exists (its parameters) (and (= its-param fresh-param)… body))`, so a rule whose
/// parameter types are narrower than the declaration's applies only to those objects, and no
/// rule's variable names can capture another's. Rules of an undeclared predicate or with the
/// wrong number of parameters are left apart for [`crate::derived`] to report.
pub(crate) fn merge_derived_rules(
    rules: Vec<DerivedDef>,
    predicates: &[PredicateDef],
) -> Vec<DerivedDef> {
    let mut out: Vec<DerivedDef> = Vec::with_capacity(rules.len());
    let mut groups: Vec<Vec<DerivedDef>> = Vec::new();
    for r in rules {
        match groups.iter_mut().find(|g| g[0].predicate == r.predicate) {
            Some(g) => g.push(r),
            None => groups.push(vec![r]),
        }
    }
    for mut g in groups {
        let declared = predicates.iter().find(|x| x.name == g[0].predicate);
        let mergeable = g.len() > 1
            && declared.is_some_and(|x| g.iter().all(|r| r.params.len() == x.params.len()));
        let Some(declared) = declared.filter(|_| mergeable) else {
            out.append(&mut g);
            continue;
        };
        let fresh: Vec<Typed> = declared
            .params
            .iter()
            .enumerate()
            .map(|(i, t)| Typed {
                name: format!("?derived-rule-param-{i}"),
                ty: t.ty.clone(),
                loc: g[0].loc.clone(),
            })
            .collect();
        let loc = g[0].loc.clone();
        let predicate = g[0].predicate.clone();
        let disjuncts = g
            .into_iter()
            .map(|r| {
                let mut conj: Vec<Cond> = r
                    .params
                    .iter()
                    .zip(&fresh)
                    .map(|(p, f)| {
                        Cond::Eq(
                            Term::Var(p.name.clone()),
                            Term::Var(f.name.clone()),
                            r.loc.clone(),
                        )
                    })
                    .collect();
                conj.push(r.body);
                Cond::Exists(r.params, Box::new(Cond::And(conj)), r.loc)
            })
            .collect();
        out.push(DerivedDef {
            predicate,
            params: fresh,
            body: Cond::Or(disjuncts),
            loc,
        });
    }
    out
}

/// An error at the first variable of `c` bound neither by `scope` nor by a quantifier around it.
fn check_scope(p: &P, c: &Cond, scope: &Vec<String>, owner: &str) -> Result<(), PddlError> {
    let unbound = |t: &Term, at: &Loc| match t {
        Term::Var(x) if !scope.contains(x) => Err(PddlError::at(
            K::Invalid,
            p.file,
            at,
            format!("variable `{x}` is not bound in `{owner}`"),
        )),
        _ => Ok(()),
    };
    match c {
        Cond::Atom(a) => a.args.iter().try_for_each(|t| unbound(t, &a.loc)),
        Cond::Eq(x, y, l) => unbound(x, l).and_then(|_| unbound(y, l)),
        Cond::Not(x) => check_scope(p, x, scope, owner),
        Cond::Imply(x, y) => {
            check_scope(p, x, scope, owner)?;
            check_scope(p, y, scope, owner)
        }
        Cond::And(v) | Cond::Or(v) => v.iter().try_for_each(|x| check_scope(p, x, scope, owner)),
        Cond::Forall(vars, body, _) | Cond::Exists(vars, body, _) => {
            let mut inner = scope.clone();
            inner.extend(vars.iter().map(|x| x.name.clone()));
            check_scope(p, body, &inner, owner)
        }
    }
}

/// [`check_scope`] over effects: a `forall` binds its variables in its body.
fn check_effect_scope(
    p: &P,
    e: &Effect,
    scope: &Vec<String>,
    owner: &str,
) -> Result<(), PddlError> {
    match e {
        Effect::Add(a) | Effect::Del(a) => check_scope(p, &Cond::Atom(a.clone()), scope, owner),
        Effect::Forall(vars, body, _) => {
            let mut inner = scope.clone();
            inner.extend(vars.iter().map(|x| x.name.clone()));
            body.iter()
                .try_for_each(|x| check_effect_scope(p, x, &inner, owner))
        }
        Effect::When(c, body, _) => {
            check_scope(p, c, scope, owner)?;
            body.iter()
                .try_for_each(|x| check_effect_scope(p, x, scope, owner))
        }
    }
}

pub(crate) fn parse_action(p: &P, s: &Sexp, v: &[Sexp]) -> Result<ActionDef, PddlError> {
    let name = p.name(v.get(1).unwrap_or(s), "action name")?;
    let mut a = ActionDef {
        name,
        params: vec![],
        pre: vec![],
        pre_full: None,
        add: vec![],
        del: vec![],
        effects: vec![],
        cost: None,
        loc: s.loc().clone(),
    };
    let mut i = 2;
    while i < v.len() {
        let key = p.sym(&v[i], "`:parameters`, `:precondition` or `:effect`")?;
        let Some(val) = v.get(i + 1) else {
            return p.syntax(&v[i], format!("`{key}` without a value"));
        };
        match key {
            ":parameters" => {
                a.params = p.typed_list(p.list(val, "a parameter list")?, "parameter")?;
                let mut seen = HashSet::new();
                if let Some(dup) = a.params.iter().find(|x| !seen.insert(x.name.as_str())) {
                    return Err(PddlError::at(
                        K::Invalid,
                        p.file,
                        &dup.loc,
                        format!("parameter `{}` declared twice", dup.name),
                    ));
                }
            }
            ":precondition" => {
                let c = p.cond(val, false)?;
                if !top_literals(&c, true, &mut a.pre) {
                    a.pre_full = Some(c);
                }
            }
            ":effect" => effect(p, val, &mut a)?,
            // PDDL 1.2's extra (existentially read) variables and action expansions.
            k @ (":vars" | ":expansion" | ":only-in-expansions") => {
                return p.unsupported(&v[i], format!("`{k}` is not supported (PDDL 1.2 ADL)"))
            }
            k => return p.syntax(&v[i], format!("unknown action key `{k}`")),
        }
        i += 2;
    }
    let declared: HashSet<&str> = a.params.iter().map(|x| x.name.as_str()).collect();
    let check = |t: &Term, at: &Loc| match t {
        Term::Var(x) if !declared.contains(x.as_str()) => Err(PddlError::at(
            K::Invalid,
            p.file,
            at,
            format!("variable `{x}` is not a parameter of `{}`", a.name),
        )),
        _ => Ok(()),
    };
    for l in &a.pre {
        match l {
            PreLiteral::Atom(_, at) => at.args.iter().try_for_each(|t| check(t, &at.loc))?,
            PreLiteral::Eq(_, x, y, loc) => {
                check(x, loc)?;
                check(y, loc)?
            }
        }
    }
    for at in a.add.iter().chain(&a.del) {
        at.args.iter().try_for_each(|t| check(t, &at.loc))?;
    }
    if let Some((CostExpr::Fn(_, args), loc)) = &a.cost {
        args.iter().try_for_each(|t| check(t, loc))?;
    }
    let scope: Vec<String> = a.params.iter().map(|x| x.name.clone()).collect();
    if let Some(c) = &a.pre_full {
        check_scope(p, c, &scope, &a.name)?;
    }
    for e in &a.effects {
        check_effect_scope(p, e, &scope, &a.name)?;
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
                return p.unsupported(
                    &v[1],
                    "only `(increase (total-cost) …)` is supported (:action-costs)",
                );
            }
            if a.cost.is_some() {
                return p.err(K::Invalid, e, "a second `increase` of total-cost");
            }
            let cost = match &v[2] {
                Sexp::Sym(n, _) => CostExpr::Const(parse_cost(n).ok_or_else(|| {
                    PddlError::at(
                        K::Invalid,
                        p.file,
                        v[2].loc(),
                        format!(
                            "`{n}` is not a cost (a non-negative integer at most {})",
                            obtea_scenario::MAX_ACTION_COST
                        ),
                    )
                })?),
                Sexp::List(..) => {
                    let at = p.atom(&v[2])?;
                    CostExpr::Fn(at.predicate, at.args)
                }
            };
            a.cost = Some((cost, v[2].loc().clone()));
            Ok(())
        }
        Some("forall" | "when") => {
            let x = nested_effect(p, e)?;
            a.effects.push(x);
            Ok(())
        }
        Some(k @ ("decrease" | "assign" | "scale-up" | "scale-down" | "increase" | "not")) => p
            .unsupported(
                e,
                format!(
                "unsupported effect `{k}` (the only numeric effect is `(increase (total-cost) …)`)"
            ),
            ),
        _ if v.is_empty() => Ok(()),
        _ => {
            a.add.push(p.atom(e)?);
            Ok(())
        }
    }
}

/// A `forall` or `when` effect and what it contains (plain literals, `and`, nested `forall`
/// and `when`; no cost inside).
fn nested_effect(p: &P, e: &Sexp) -> Result<Effect, PddlError> {
    let v = p.list(e, "an effect")?;
    let body = |x: &Sexp| -> Result<Vec<Effect>, PddlError> {
        let mut out = vec![];
        effect_list(p, x, &mut out)?;
        Ok(out)
    };
    match (e.head(), v) {
        (Some("forall"), [_, vars, inner]) => Ok(Effect::Forall(
            p.quantified(p.list(vars, "a variable list")?, "forall")?,
            body(inner)?,
            e.loc().clone(),
        )),
        (Some("when"), [_, c, inner]) => Ok(Effect::When(
            p.cond(c, false)?,
            body(inner)?,
            e.loc().clone(),
        )),
        (Some(k), _) => p.syntax(e, format!("expected `({k} … …)` with two parts")),
        (None, _) => p.syntax(e, "expected an effect"),
    }
}

fn effect_list(p: &P, e: &Sexp, out: &mut Vec<Effect>) -> Result<(), PddlError> {
    let v = p.list(e, "an effect")?;
    match e.head() {
        Some("and") => v[1..].iter().try_for_each(|x| effect_list(p, x, out)),
        Some("not") if v.len() == 2 => {
            out.push(Effect::Del(p.atom(&v[1])?));
            Ok(())
        }
        Some("forall" | "when") => {
            out.push(nested_effect(p, e)?);
            Ok(())
        }
        Some(k @ ("increase" | "decrease" | "assign" | "scale-up" | "scale-down" | "not")) => p
            .unsupported(
                e,
                format!("`{k}` inside `forall`/`when` is not supported (costs are unconditional)"),
            ),
        _ if v.is_empty() => Ok(()),
        _ => {
            out.push(Effect::Add(p.atom(e)?));
            Ok(())
        }
    }
}
