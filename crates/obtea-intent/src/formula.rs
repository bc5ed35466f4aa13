//! The parser's formulas over atom ids, how units joined by `and`/`or`/`then` combine
//! (`then` and sentence ends loosest, then `or`, then `and`; "either … or" groups first), and
//! their text in the scenario's call form, which goes through the goal checker.

use crate::frames::Join;
use obtea_scenario::{AtomId, Scenario};

#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum F {
    Lit(AtomId),
    Not(Box<F>),
    And(Vec<F>),
    Or(Vec<F>),
}

impl F {
    fn flat(v: Vec<F>, and: bool) -> Vec<F> {
        let mut out = Vec::new();
        for f in v {
            match f {
                F::And(w) if and => out.extend(w),
                F::Or(w) if !and => out.extend(w),
                f if f.is_empty() => {}
                f => {
                    if !out.contains(&f) {
                        out.push(f)
                    }
                }
            }
        }
        out
    }
    pub fn and(v: Vec<F>) -> F {
        let mut v = F::flat(v, true);
        if v.len() == 1 {
            v.pop().unwrap()
        } else {
            F::And(v)
        }
    }
    pub fn or(v: Vec<F>) -> F {
        let mut v = F::flat(v, false);
        if v.len() == 1 {
            v.pop().unwrap()
        } else {
            F::Or(v)
        }
    }
    /// `~x`, with `~~x` written `x`.
    pub fn not(x: F) -> F {
        match x {
            F::Not(y) => *y,
            x => F::Not(Box::new(x)),
        }
    }
    pub fn is_empty(&self) -> bool {
        matches!(self, F::And(v) | F::Or(v) if v.is_empty())
    }

    /// The literals' atoms, for candidate lists.
    pub fn atoms(&self, out: &mut Vec<AtomId>) {
        match self {
            F::Lit(a) => out.push(*a),
            F::Not(x) => x.atoms(out),
            F::And(v) | F::Or(v) => v.iter().for_each(|x| x.atoms(out)),
        }
    }

    /// Replaces every literal `l` for which `alt(l)` gives something by `l | alt(l)`.
    pub fn widen(self, alt: &impl Fn(AtomId) -> Option<F>) -> F {
        match self {
            F::Lit(a) => match alt(a) {
                Some(x) => F::or(vec![F::Lit(a), x]),
                None => F::Lit(a),
            },
            F::Not(x) => F::Not(x),
            F::And(v) => F::and(v.into_iter().map(|x| x.widen(alt)).collect()),
            F::Or(v) => F::or(v.into_iter().map(|x| x.widen(alt)).collect()),
        }
    }

    /// Call-form text: `On(Coffee,Table3) & ~Active(AC)`.
    pub fn text(&self, sc: &Scenario) -> String {
        fn go(f: &F, sc: &Scenario, top: bool) -> String {
            match f {
                F::Lit(a) => sc.atom_name(*a).to_string(),
                F::Not(x) => format!("~{}", go(x, sc, false)),
                F::And(v) | F::Or(v) => {
                    let op = if matches!(f, F::And(_)) { " & " } else { " | " };
                    let s = v
                        .iter()
                        .map(|x| go(x, sc, false))
                        .collect::<Vec<_>>()
                        .join(op);
                    if top {
                        s
                    } else {
                        format!("({s})")
                    }
                }
            }
        }
        go(self, sc, true)
    }
}

/// A unit: how it joins the previous one, whether "either" opens it, its formula.
pub(crate) type Unit = (Join, bool, F);

/// Units in order, each with how it joins the previous one and whether "either" opens it.
pub(crate) fn combine(units: Vec<(Join, bool, F)>) -> F {
    // Loosest level: `then` (and) and `otherwise` (or) split into chunks.
    let mut chunks: Vec<(Join, Vec<Unit>)> = Vec::new();
    for (i, (j, e, f)) in units.into_iter().enumerate() {
        if i == 0 || matches!(j, Join::Then | Join::Otherwise) {
            chunks.push((j, vec![(Join::And, e, f)]));
        } else {
            chunks.last_mut().unwrap().1.push((j, e, f));
        }
    }
    let mut acc: Option<F> = None;
    for (j, chunk) in chunks {
        let f = combine_chunk(chunk);
        acc = Some(match acc {
            None => f,
            Some(a) if j == Join::Otherwise => F::or(vec![a, f]),
            Some(a) => F::and(vec![a, f]),
        });
    }
    acc.unwrap_or(F::And(vec![]))
}

fn combine_chunk(units: Vec<(Join, bool, F)>) -> F {
    // "either A or B": the group binds before `and`.
    let mut grouped: Vec<(Join, F)> = Vec::new();
    let mut it = units.into_iter().peekable();
    while let Some((j, either, f)) = it.next() {
        if either {
            let mut alts = vec![f];
            while it.peek().is_some_and(|(j2, _, _)| *j2 == Join::Or) {
                alts.push(it.next().unwrap().2);
            }
            grouped.push((j, F::or(alts)));
        } else {
            grouped.push((j, f));
        }
    }
    // `and` binds tighter than `or`.
    let mut disjuncts: Vec<Vec<F>> = vec![vec![]];
    for (j, f) in grouped {
        if j == Join::Or && !disjuncts.last().unwrap().is_empty() {
            disjuncts.push(vec![f]);
        } else {
            disjuncts.last_mut().unwrap().push(f);
        }
    }
    F::or(disjuncts.into_iter().map(F::and).collect())
}

/// The goal that undoes a stated state: for a literal, what every action that ends it makes
/// true of the same objects instead ("open" → `IsClose(x)`), else its negation; for a negated
/// literal, the literal. `None` for a compound formula.
pub(crate) fn undo(sc: &Scenario, f: &F) -> Option<F> {
    match f {
        F::Not(g) => match g.as_ref() {
            F::Lit(a) => Some(F::Lit(*a)),
            _ => None,
        },
        F::Lit(a) => {
            let args = &sc.atoms[*a as usize].args;
            let mut enders = sc.actions.iter().filter(|x| x.del.contains(*a)).peekable();
            enders.peek()?;
            let mut common: Option<Vec<AtomId>> = None;
            for x in enders {
                let made: Vec<AtomId> = x
                    .add
                    .iter()
                    .filter(|&b| &sc.atoms[b as usize].args == args)
                    .collect();
                common = Some(match common {
                    None => made,
                    Some(c) => c.into_iter().filter(|b| made.contains(b)).collect(),
                });
            }
            Some(match common.unwrap_or_default().as_slice() {
                [b] => F::Lit(*b),
                _ => F::not(F::Lit(*a)),
            })
        }
        _ => None,
    }
}
