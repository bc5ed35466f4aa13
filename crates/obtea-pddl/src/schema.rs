//! Action schemas resolved for grounding: parameters with their type domains, preconditions
//! split into the join (positive atoms), static negatives, fluent negatives and (in)equalities,
//! and a join order from each starting atom (next, the atom with the most variables bound).

use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::objects::{ObjId, Objects};
use crate::variants::{cond_adds, CondAdd};
use std::collections::HashMap;

/// A schema argument after resolution: a parameter index or an object.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Arg {
    Var(usize),
    Obj(ObjId),
}

pub(crate) struct SAtom<'d> {
    pub pred: u32,
    pub args: Vec<Arg>,
    pub src: &'d AtomT,
}

pub(crate) struct Schema<'d> {
    pub def: &'d ActionDef,
    /// The domain action this schema explores (several schemas explore one action whose
    /// disjunctive precondition was split, `disjuncts.rs`): ground actions are found once per
    /// action and arguments.
    pub action: u32,
    /// Per parameter: the objects of its type, and membership by object id.
    pub domains: Vec<Vec<ObjId>>,
    pub member: Vec<Vec<bool>>,
    /// Positive preconditions: the join.
    pub join: Vec<SAtom<'d>>,
    /// Per starting atom, the join order.
    pub orders: Vec<Vec<usize>>,
    pub neg_static: Vec<SAtom<'d>>,
    pub neg_fluent: Vec<SAtom<'d>>,
    pub eqs: Vec<(bool, Arg, Arg)>,
    /// Parameters in no join atom.
    pub free: Vec<usize>,
    /// The join atoms over fluent predicates: the positive preconditions that stay.
    pub fluent_join: Vec<usize>,
    pub add: Vec<SAtom<'d>>,
    pub del: Vec<SAtom<'d>>,
    /// Adds of universal and conditional effects, for the exploration.
    pub cond_adds: Vec<CondAdd<'d>>,
}

/// Resolves one action schema.
pub(crate) fn schema<'d>(
    a: &'d ActionDef,
    action: u32,
    d: &Domain,
    objs: &Objects,
    pred_ids: &HashMap<&str, u32>,
    is_static: &[bool],
) -> Result<Schema<'d>, PddlError> {
    let vars: HashMap<&str, usize> = a
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect();
    let mut domains = Vec::new();
    let mut member = Vec::new();
    for p in &a.params {
        objs.check_param(p, &a.name, &d.file)?;
        let dom = objs.domain(&p.ty);
        let mut m = vec![false; objs.names.len()];
        for &o in &dom {
            m[o as usize] = true;
        }
        domains.push(dom);
        member.push(m);
    }
    let arg = |t: &Term| -> Arg {
        match t {
            Term::Var(v) => Arg::Var(vars[v.as_str()]),
            Term::Obj(o) => Arg::Obj(objs.index[o]),
        }
    };
    let satom = |x: &'d AtomT| -> Result<SAtom<'d>, PddlError> {
        objs.check_atom(x, &d.file)?;
        Ok(SAtom {
            pred: pred_ids[x.predicate.as_str()],
            args: x.args.iter().map(arg).collect(),
            src: x,
        })
    };
    let mut s = Schema {
        def: a,
        action,
        domains,
        member,
        join: vec![],
        orders: vec![],
        neg_static: vec![],
        neg_fluent: vec![],
        eqs: vec![],
        free: vec![],
        fluent_join: vec![],
        add: a.add.iter().map(satom).collect::<Result<_, _>>()?,
        del: a.del.iter().map(satom).collect::<Result<_, _>>()?,
        cond_adds: vec![],
    };
    cond_adds(&a.effects, objs, &[], &mut s.cond_adds);
    for c in &s.cond_adds {
        objs.check_atom(c.atom, &d.file)?;
    }
    for l in &a.pre {
        match l {
            PreLiteral::Atom(true, x) => s.join.push(satom(x)?),
            PreLiteral::Atom(false, x) => {
                let sa = satom(x)?;
                if is_static[sa.pred as usize] {
                    s.neg_static.push(sa)
                } else {
                    s.neg_fluent.push(sa)
                }
            }
            PreLiteral::Eq(pos, x, y, loc) => {
                for t in [x, y] {
                    if let Term::Obj(o) = t {
                        if !objs.index.contains_key(o) {
                            return Err(PddlError::at(
                                K::Invalid,
                                &d.file,
                                loc,
                                format!("unknown object or constant `{o}`"),
                            ));
                        }
                    }
                }
                s.eqs.push((*pos, arg(x), arg(y)))
            }
        }
    }
    let vars_of = |x: &SAtom| -> Vec<usize> {
        x.args
            .iter()
            .filter_map(|a| match a {
                Arg::Var(v) => Some(*v),
                Arg::Obj(_) => None,
            })
            .collect()
    };
    let mut covered = vec![false; a.params.len()];
    for x in &s.join {
        for v in vars_of(x) {
            covered[v] = true;
        }
    }
    s.fluent_join = (0..s.join.len())
        .filter(|&j| !is_static[s.join[j].pred as usize])
        .collect();
    s.free = (0..a.params.len()).filter(|&v| !covered[v]).collect();
    // Join order from each starting atom: next, the atom with the most variables bound.
    for k in 0..s.join.len() {
        let mut bound = vec![false; a.params.len()];
        let mut order = vec![k];
        let mut left: Vec<usize> = (0..s.join.len()).filter(|&j| j != k).collect();
        vars_of(&s.join[k])
            .into_iter()
            .for_each(|v| bound[v] = true);
        while !left.is_empty() {
            let score = |j: usize| {
                let vs = vars_of(&s.join[j]);
                let b = vs.iter().filter(|&&v| bound[v]).count();
                (b, usize::MAX - (vs.len() - b))
            };
            let (pos, &j) = left
                .iter()
                .enumerate()
                .max_by_key(|(_, &j)| score(j))
                .expect("left is not empty");
            left.remove(pos);
            vars_of(&s.join[j])
                .into_iter()
                .for_each(|v| bound[v] = true);
            order.push(j);
        }
        s.orders.push(order);
    }
    Ok(s)
}

pub(crate) fn value(a: &Arg, args: &[ObjId]) -> ObjId {
    match *a {
        Arg::Var(v) => args[v],
        Arg::Obj(o) => o,
    }
}

pub(crate) fn action_name(objs: &Objects, def: &ActionDef, args: &[ObjId]) -> String {
    let names: Vec<&str> = args
        .iter()
        .map(|&o| objs.names[o as usize].as_str())
        .collect();
    ground_name(&def.name, &names)
}
