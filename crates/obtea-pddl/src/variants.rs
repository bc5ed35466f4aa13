//! An ADL ground action as STRIPS-with-negation ground actions ("variants"), exactly.
//!
//! The precondition, grounded ([`crate::adl`]), is put in DNF; its disjuncts are the cases.
//! Universal effects are expanded over their typed objects; each conditional effect's
//! condition is grounded and statically simplified (a condition that is always false drops the
//! effect, one that is always true makes it unconditional; effects under the same condition are
//! merged). A delete of `p` matters only where `p` holds, so its condition is read with `p`
//! true (`(when (p) (not (p)))` is an unconditional delete); an add of `p` matters only where
//! `p` is false, so its condition is read with `p` false — unless the action may also delete
//! `p`, since an add wins over a delete. A conditional effect that cannot change the state is dropped: every literal it sets
//! is already set unconditionally (a delete counts only if nothing adds the atom, since an add
//! wins). Each remaining condition then splits every case in two — the condition holds (one
//! case per disjunct of its DNF) or it does not (one per disjunct of its negation's DNF) — and
//! cases whose literals contradict are dropped. Every case fixes which conditions hold, so in
//! any state where a case applies, the original action applies and has exactly the case's
//! effects (evaluated, as PDDL says, in the state before the action); and every state where
//! the original applies is covered by some case. So the variants, all at the action's cost,
//! have the same successors as the original: plans and optimal costs are unchanged.
//!
//! Last, a variant's net effects drop adds its precondition already requires and deletes of
//! atoms it requires false; variants that change nothing are dropped, and a variant whose
//! precondition includes another's with the same effects is dominated and dropped. The number
//! of cases is exponential in the number of conditions; [`GroundOptions::max_variants`] bounds
//! it per ground action (a limit error at the action).
//!
//! [`GroundOptions::max_variants`]: crate::GroundOptions::max_variants

use crate::adl::{bind, for_each_binding, merge, subsumes, Binding, Conj, Grounder, G};
use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::objects::{ObjId, Objects};
use crate::reach::Facts;

/// One STRIPS-with-negation case of a ground action.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Variant {
    pub pre: Conj,
    pub add: Vec<u32>,
    pub del: Vec<u32>,
}

/// An add of a universal or conditional effect, for the relaxed exploration: the atom may be
/// added for any binding of the `forall` variables around it (conditions are ignored, an
/// over-approximation).
pub(crate) struct CondAdd<'d> {
    pub vars: Vec<Typed>,
    pub domains: Vec<Vec<ObjId>>,
    pub atom: &'d AtomT,
}

/// The adds nested in `effects`, with the `forall` variables around each.
pub(crate) fn cond_adds<'d>(
    effects: &'d [Effect],
    objs: &Objects,
    outer: &[Typed],
    out: &mut Vec<CondAdd<'d>>,
) {
    for e in effects {
        match e {
            Effect::Add(a) => out.push(CondAdd {
                vars: outer.to_vec(),
                domains: outer.iter().map(|v| objs.domain(&v.ty)).collect(),
                atom: a,
            }),
            Effect::Del(_) => {}
            Effect::Forall(vars, body, _) => {
                let mut inner = outer.to_vec();
                inner.extend(vars.iter().cloned());
                cond_adds(body, objs, &inner, out);
            }
            Effect::When(_, body, _) => cond_adds(body, objs, outer, out),
        }
    }
}

/// Reaches every atom the conditional adds of the ground action `params = args` may add.
pub(crate) fn reach_cond_adds(
    adds: &[CondAdd],
    params: &[Typed],
    args: &[ObjId],
    objs: &Objects,
    pred_ids: &std::collections::HashMap<&str, u32>,
    facts: &mut Facts,
    file: &str,
) -> Result<(), PddlError> {
    for c in adds {
        let mut b = bind(params, args);
        let pred = pred_ids[c.atom.predicate.as_str()];
        for_each_binding(&c.domains, &c.vars, &mut b, &mut |b| {
            let g = c
                .atom
                .args
                .iter()
                .map(|t| match t {
                    Term::Var(v) => b.iter().rev().find(|(n, _)| n == v).map(|&(_, o)| o),
                    Term::Obj(o) => objs.index.get(o).copied(),
                })
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| {
                    PddlError::at(
                        K::Invalid,
                        file,
                        &c.atom.loc,
                        "an unbound variable or unknown object",
                    )
                })?;
            if let Some(m) = objs.type_error(&c.atom.predicate, &g) {
                return Err(PddlError::at(K::Invalid, file, &c.atom.loc, m));
            }
            facts.insert(pred, &g);
            Ok(true)
        })?;
    }
    Ok(())
}

/// A ground effect literal: (add?, atom id).
pub(crate) type Lit = (bool, u32);

/// Grounds effects under `cond`, pushing `(condition, literal)` pairs.
fn ground_effects(
    g: &mut Grounder,
    effects: &[Effect],
    cond: &G,
    b: &mut Binding,
    out: &mut Vec<(G, Lit)>,
) -> Result<(), PddlError> {
    for e in effects {
        match e {
            Effect::Add(a) | Effect::Del(a) => {
                let add = matches!(e, Effect::Add(_));
                let (pred, args) = g.args(a, b)?;
                match g.facts.ids.get(&(pred, args.into())) {
                    Some(&id) => out.push((cond.clone(), (add, id))),
                    // The exploration reaches every conditional add; an unreached delete is
                    // of an atom never true.
                    None if !add => {}
                    None => {
                        return Err(PddlError::at(
                            K::Invalid,
                            g.file,
                            &a.loc,
                            "internal: a conditional add the exploration did not reach",
                        ))
                    }
                }
            }
            Effect::Forall(vars, body, loc) => {
                let domains = g.domains(vars, loc)?;
                for_each_binding(&domains, vars, b, &mut |b| {
                    ground_effects(g, body, cond, b, out)?;
                    Ok(true)
                })?;
            }
            Effect::When(c, body, _) => {
                let inner = G::and(vec![cond.clone(), g.ground(c, true, b)?]);
                if inner != G::Const(false) {
                    ground_effects(g, body, &inner, b, out)?;
                }
            }
        }
    }
    Ok(())
}

/// A ground action compiled: its variants, or — when their cases would pass
/// [`GroundOptions::max_variants`](crate::GroundOptions::max_variants) — the action kept with
/// its conditional effects ([`Native`]).
pub(crate) enum Compiled {
    Variants(Vec<Variant>),
    Native(Native),
}

/// A ground action with conditional effects kept: one case per disjunct of its precondition's
/// DNF, effects under their conditions' DNFs (an unconditional one under one empty term), the
/// conditions simplified as for variants.
pub(crate) struct Native {
    pub cases: Vec<Conj>,
    pub effects: Vec<(Vec<Conj>, Vec<Lit>)>,
}

/// The ground action of `def` on `args` compiled (see the module doc); `pre` is its grounded
/// precondition.
pub(crate) fn compile(
    g: &mut Grounder,
    def: &ActionDef,
    args: &[ObjId],
    pre: &G,
    max_variants: usize,
) -> Result<Compiled, PddlError> {
    let (always, conds) = effect_conditions(g, def, args)?;
    let what = format!("the precondition of `{}`", def.name);
    let cases = g.dnf(pre, &def.loc, &what)?;
    let mut split: Vec<(Conj, Vec<bool>)> = cases.iter().map(|c| (c.clone(), vec![])).collect();
    for (c, _) in &conds {
        let yes = g.dnf(c, &def.loc, "an effect condition")?;
        let no = g.dnf(&c.negate(), &def.loc, "an effect condition's negation")?;
        let mut next = Vec::new();
        for (t, held) in &split {
            for (terms, holds) in [(&yes, true), (&no, false)] {
                for u in terms {
                    if let Some(m) = merge(t, u) {
                        let mut h = held.clone();
                        h.push(holds);
                        next.push((m, h));
                    }
                }
            }
            if next.len() > max_variants {
                return native(g, def, cases, always, conds).map(Compiled::Native);
            }
        }
        split = next;
    }
    let mut out: Vec<Variant> = Vec::with_capacity(split.len());
    for (pre, held) in split {
        let mut set: Vec<Lit> = always.clone();
        for ((_, ls), &h) in conds.iter().zip(&held) {
            if h {
                set.extend(ls);
            }
        }
        let requires = |id: u32, v: bool| {
            pre.binary_search_by_key(&id, |l| l.0)
                .is_ok_and(|i| pre[i].1 == v)
        };
        let mut add: Vec<u32> = set.iter().filter(|l| l.0).map(|l| l.1).collect();
        add.sort_unstable();
        add.dedup();
        let mut del: Vec<u32> = set
            .iter()
            .filter(|l| !l.0 && add.binary_search(&l.1).is_err())
            .map(|l| l.1)
            .collect();
        del.sort_unstable();
        del.dedup();
        add.retain(|&a| !requires(a, true));
        del.retain(|&a| !requires(a, false));
        if !add.is_empty() || !del.is_empty() {
            out.push(Variant { pre, add, del });
        }
    }
    Ok(Compiled::Variants(undominated(out)))
}

/// The action's effect literals: the unconditional ones, and the rest grouped by their
/// (simplified, never constant) condition. A condition that cannot change the state is dropped.
#[allow(clippy::type_complexity)]
fn effect_conditions(
    g: &mut Grounder,
    def: &ActionDef,
    args: &[ObjId],
) -> Result<(Vec<Lit>, Vec<(G, Vec<Lit>)>), PddlError> {
    let mut b = bind(&def.params, args);
    let mut lits: Vec<(G, Lit)> = Vec::new();
    let plain: Vec<Effect> = def
        .add
        .iter()
        .map(|a| Effect::Add(a.clone()))
        .chain(def.del.iter().map(|a| Effect::Del(a.clone())))
        .collect();
    ground_effects(g, &plain, &G::Const(true), &mut b, &mut lits)?;
    ground_effects(g, &def.effects, &G::Const(true), &mut b, &mut lits)?;
    // A delete of `p` only matters where `p` holds, so its condition may read `p` as true; an
    // add of `p` only matters where `p` is false, so its condition may read `p` as false —
    // unless the action may also delete `p` (an add wins over a delete).
    let deleted: Vec<u32> = lits.iter().filter(|x| !x.1 .0).map(|x| x.1 .1).collect();
    for (c, (add, id)) in &mut lits {
        if !*add || !deleted.contains(id) {
            *c = c.assign(*id, !*add);
        }
    }
    let mut always: Vec<Lit> = vec![];
    let mut conds: Vec<(G, Vec<Lit>)> = vec![];
    for (c, l) in lits {
        if c == G::Const(false) {
            continue;
        }
        if c == G::Const(true) {
            always.push(l);
        } else if let Some(k) = conds.iter_mut().find(|k| k.0 == c) {
            k.1.push(l);
        } else {
            conds.push((c, vec![l]));
        }
    }
    let added = |id: u32, conds: &[(G, Vec<Lit>)]| {
        always.contains(&(true, id)) || conds.iter().any(|k| k.1.contains(&(true, id)))
    };
    let all_conds = conds.clone();
    conds.retain(|(_, ls)| {
        !ls.iter()
            .all(|&(add, id)| always.contains(&(add, id)) && (add || !added(id, &all_conds)))
    });
    Ok((always, conds))
}

/// The action with its conditional effects kept, each condition in DNF.
fn native(
    g: &mut Grounder,
    def: &ActionDef,
    cases: Vec<Conj>,
    always: Vec<Lit>,
    conds: Vec<(G, Vec<Lit>)>,
) -> Result<Native, PddlError> {
    let mut effects = Vec::with_capacity(conds.len() + 1);
    if !always.is_empty() {
        effects.push((vec![vec![]], always));
    }
    for (c, ls) in conds {
        effects.push((g.dnf(&c, &def.loc, "an effect condition")?, ls));
    }
    Ok(Native { cases, effects })
}

/// Drops variants whose precondition includes another's with the same effects.
fn undominated(mut v: Vec<Variant>) -> Vec<Variant> {
    v.sort_by_key(|x| x.pre.len());
    let mut out: Vec<Variant> = Vec::with_capacity(v.len());
    for x in v {
        if !out
            .iter()
            .any(|k| k.add == x.add && k.del == x.del && subsumes(&k.pre, &x.pre))
        {
            out.push(x);
        }
    }
    out
}
