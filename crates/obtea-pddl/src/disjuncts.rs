//! A disjunctive precondition split into join alternatives for the relaxed exploration.
//!
//! The exploration joins on a schema's top-level literals only, so an action whose
//! precondition is `(and (p ?x) (or (and (= ?d up) (inc ?y ?z)) …))` is explored over every
//! `?d ?y ?z` its types allow — folding's `rotate-second-pass` has millions of such bindings,
//! though a few thousand satisfy it. Fast Downward's translator splits such an action into one
//! operator per disjunct before grounding. Here only the exploration is split: each
//! alternative is a copy of the action whose `pre` also holds one disjunct's literals, all
//! copies share the original's place in the exploration's "already found" set, and every ground
//! action still checks its whole precondition (`pre_full`) when it is compiled. So the same
//! ground actions come out, with fewer candidate bindings examined.
//!
//! The alternatives are the DNF of the precondition's quantifier-free part, in negation normal
//! form; a quantified subformula, a literal on a derived predicate, or a part whose DNF would
//! have more than [`MAX_ALTERNATIVES`] terms stands for "true" (no literal). Each alternative is
//! therefore implied by some disjunct of the whole precondition: every binding that satisfies
//! the precondition satisfies some alternative, and no ground action is lost.

use crate::ast::*;
use std::collections::HashSet;

/// The most alternatives one action is split into (and the most a subformula may have).
pub(crate) const MAX_ALTERNATIVES: usize = 64;

type Alts = Vec<Vec<PreLiteral>>;

/// The action's exploration alternatives, when its precondition has two or more.
pub(crate) fn split(a: &ActionDef, derived: &HashSet<&str>) -> Option<Vec<ActionDef>> {
    let full = a.pre_full.as_ref()?;
    let alts = alternatives(full, true, derived);
    (alts.len() >= 2).then(|| {
        alts.into_iter()
            .map(|lits| {
                let mut b = a.clone();
                b.pre.extend(lits);
                b
            })
            .collect()
    })
}

/// "No information": one alternative with no literal.
fn any() -> Alts {
    vec![vec![]]
}

/// The DNF of `c` (of its negation when `pos` is false), over-approximated as the module doc says.
fn alternatives(c: &Cond, pos: bool, derived: &HashSet<&str>) -> Alts {
    match c {
        Cond::Atom(x) if derived.contains(x.predicate.as_str()) => any(),
        Cond::Atom(x) => vec![vec![PreLiteral::Atom(pos, x.clone())]],
        Cond::Eq(x, y, loc) => vec![vec![PreLiteral::Eq(pos, x.clone(), y.clone(), loc.clone())]],
        Cond::Not(x) => alternatives(x, !pos, derived),
        Cond::And(v) if pos => product(v.iter().map(|x| alternatives(x, true, derived))),
        Cond::Or(v) if !pos => product(v.iter().map(|x| alternatives(x, false, derived))),
        Cond::And(v) | Cond::Or(v) => union(v.iter().map(|x| alternatives(x, pos, derived))),
        // (imply a b) is (or (not a) b); its negation (and a (not b)).
        Cond::Imply(a, b) if pos => union(
            [
                alternatives(a, false, derived),
                alternatives(b, true, derived),
            ]
            .into_iter(),
        ),
        Cond::Imply(a, b) => product(
            [
                alternatives(a, true, derived),
                alternatives(b, false, derived),
            ]
            .into_iter(),
        ),
        Cond::Forall(..) | Cond::Exists(..) => any(),
    }
}

/// The disjunction of the parts' alternatives; "true" if any part is, or if there are too many.
fn union(parts: impl Iterator<Item = Alts>) -> Alts {
    let mut out = Alts::new();
    for p in parts {
        if p.iter().any(Vec::is_empty) {
            return any();
        }
        out.extend(p);
        if out.len() > MAX_ALTERNATIVES {
            return any();
        }
    }
    out
}

/// The conjunction of the parts' alternatives (each with each); a part with too many
/// alternatives to multiply is left out (it stands for "true").
fn product(parts: impl Iterator<Item = Alts>) -> Alts {
    let mut out = any();
    for p in parts {
        if out.len() * p.len() > MAX_ALTERNATIVES {
            continue;
        }
        out = out
            .iter()
            .flat_map(|a| {
                p.iter().map(move |b| {
                    let mut c = a.clone();
                    c.extend(b.iter().cloned());
                    c
                })
            })
            .collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_domain;

    fn split_of(pre: &str) -> Option<Vec<Vec<String>>> {
        let d = parse_domain(
            "d.pddl",
            &format!(
                "(define (domain d) (:requirements :adl)
                 (:predicates (p ?x) (q ?x) (r ?x ?y) (s))
                 (:action a :parameters (?x ?y) :precondition {pre} :effect (s)))"
            ),
        )
        .unwrap();
        split(&d.actions[0], &HashSet::new()).map(|v| {
            v.iter()
                .map(|a| {
                    a.pre
                        .iter()
                        .map(|l| match l {
                            PreLiteral::Atom(pos, x) => format!(
                                "{}{}({})",
                                if *pos { "" } else { "~" },
                                x.predicate,
                                x.args.iter().map(Term::name).collect::<Vec<_>>().join(",")
                            ),
                            PreLiteral::Eq(pos, x, y, _) => {
                                format!("{}{}={}", if *pos { "" } else { "~" }, x.name(), y.name())
                            }
                        })
                        .collect()
                })
                .collect()
        })
    }

    #[test]
    fn a_disjunction_of_conjunctions_gives_one_alternative_each() {
        let got = split_of("(and (p ?x) (or (and (= ?x ?y) (q ?y)) (r ?x ?y)))").unwrap();
        assert_eq!(got.len(), 2);
        assert!(got[0].contains(&"?x=?y".to_string()) && got[0].contains(&"q(?y)".to_string()));
        assert!(got[1].contains(&"r(?x,?y)".to_string()));
        assert!(got.iter().all(|a| a.contains(&"p(?x)".to_string())));
    }

    #[test]
    fn implications_and_negated_conjunctions_are_disjunctions() {
        let got = split_of("(imply (p ?x) (q ?y))").unwrap();
        assert_eq!(got, vec![vec!["~p(?x)"], vec!["q(?y)"]]);
        let got = split_of("(not (and (p ?x) (q ?y)))").unwrap();
        assert_eq!(got, vec![vec!["~p(?x)"], vec!["~q(?y)"]]);
    }

    #[test]
    fn a_quantified_disjunct_leaves_the_action_unsplit() {
        // One disjunct stands for "true": any binding may satisfy it.
        assert_eq!(split_of("(or (p ?x) (exists (?z) (r ?x ?z)))"), None);
        assert_eq!(split_of("(and (p ?x) (forall (?z) (r ?x ?z)))"), None);
    }
}
