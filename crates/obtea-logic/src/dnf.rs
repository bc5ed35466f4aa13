//! Disjunctive normal form of goal formulas: literals, the `Dnf` type and its invariants, the
//! limits and errors of the expansion, and the negation normal form it starts from. The
//! expansion itself (`to_dnf`, `to_dnf_limited`) is `expand.rs`.

use std::fmt::{self, Display, Formatter};

use crate::formula::{Atom, Formula};

/// Default for `max_terms`: far above any goal in the datasets (they need at most a handful of
/// terms) yet small enough that planning every term stays feasible.
pub const DEFAULT_MAX_DNF_TERMS: usize = 4096;

/// A literal over some atom key type `A` (strings, or a scenario's atom indices).
///
/// Ordered by atom first, so sorted terms group both polarities of an atom side by side,
/// which is how contradictions are detected.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct Literal<A> {
    pub atom: A,
    pub positive: bool,
}

impl<A: Display> Display for Literal<A> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        if !self.positive {
            f.write_str("~")?;
        }
        self.atom.fmt(f)
    }
}

/// Disjunctive normal form: OR of terms, each term an AND of literals. The planner plans for
/// each term (a conjunctive goal) separately, which is why the invariants below matter: they
/// remove terms that are unsatisfiable or whose plans would be redundant.
///
/// Invariants of a value returned by [`to_dnf`]:
/// - each term is sorted (by atom, then polarity) and has no duplicate literal;
/// - no term contains both `p` and `~p`;
/// - no term equals or contains another term (absorption: `A | (A & B)` is `A`);
/// - terms are in the order the expansion first produces them, which follows the source
///   (left alternatives before right ones), so the result is deterministic.
///
/// Zero terms means the formula is unsatisfiable. A term with no literals (only from a
/// hand-built empty `And`) is always true.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Dnf<A> {
    pub terms: Vec<Vec<Literal<A>>>,
}

impl<A> Dnf<A> {
    /// True when no state satisfies the goal, so the caller can reject it before planning.
    pub fn is_contradiction(&self) -> bool {
        self.terms.is_empty()
    }

    /// Truth value under an assignment of the atom keys; equals the source formula's value.
    pub fn eval(&self, mut value: impl FnMut(&A) -> bool) -> bool {
        self.terms
            .iter()
            .any(|t| t.iter().all(|l| value(&l.atom) == l.positive))
    }
}

/// `(a & ~b) | c`; a contradiction prints as `false` and an empty term as `true`. For messages
/// only: the text is not meant to be parsed back.
impl<A: Display> Display for Dnf<A> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return f.write_str("false");
        }
        for (i, term) in self.terms.iter().enumerate() {
            if i > 0 {
                f.write_str(" | ")?;
            }
            let parens = term.len() > 1 && self.terms.len() > 1;
            if parens {
                f.write_str("(")?;
            }
            if term.is_empty() {
                f.write_str("true")?;
            }
            for (j, l) in term.iter().enumerate() {
                if j > 0 {
                    f.write_str(" & ")?;
                }
                l.fmt(f)?;
            }
            if parens {
                f.write_str(")")?;
            }
        }
        Ok(())
    }
}

/// Bounds on one DNF expansion. The expansion checks them inside its loops (every few thousand
/// steps for the deadline), so even a formula whose DNF has billions of terms stops promptly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DnfLimits {
    /// Most terms in the result and in any intermediate list.
    pub max_terms: usize,
    /// Most literals held in any one intermediate list of terms: the memory bound (each
    /// literal takes `size_of::<Literal<A>>()` bytes, a term 24 more).
    pub max_literals: usize,
    /// Stop with [`DnfError::DeadlineReached`] once this instant has passed.
    pub deadline: Option<std::time::Instant>,
}

/// Default for [`DnfLimits::max_literals`]: 2^24 literals (a few hundred MiB at most).
pub const DEFAULT_MAX_DNF_LITERALS: usize = 1 << 24;

impl DnfLimits {
    /// A term cap, the default literal bound and no deadline.
    pub fn terms(max_terms: usize) -> Self {
        DnfLimits {
            max_terms,
            max_literals: DEFAULT_MAX_DNF_LITERALS,
            deadline: None,
        }
    }
}

impl Default for DnfLimits {
    fn default() -> Self {
        DnfLimits::terms(DEFAULT_MAX_DNF_TERMS)
    }
}

/// The expansion was stopped by one of its [`DnfLimits`]. Each limit has its own variant so a
/// caller can tell a goal that is too large (term cap) from one that ran out of time or memory.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DnfError {
    #[error("goal formula expands to more than {limit} DNF terms; simplify it or raise the limit")]
    TooManyTerms { limit: usize },
    #[error("goal formula's DNF expansion needs more than {limit} literals in memory; simplify it or raise the memory limit")]
    TooManyLiterals { limit: usize },
    #[error("goal formula's DNF expansion did not finish before the deadline")]
    DeadlineReached,
}

/// Negation normal form with keys already resolved.
pub(crate) enum Nnf<A> {
    Lit(Literal<A>),
    And(Vec<Nnf<A>>),
    Or(Vec<Nnf<A>>),
}

impl<A> Nnf<A> {
    pub(crate) fn new<E>(
        f: &Formula,
        positive: bool,
        key: &mut impl FnMut(&Atom) -> Result<A, E>,
    ) -> Result<Self, E> {
        let children = |v: &[Formula], key: &mut _| {
            v.iter()
                .map(|x| Nnf::new(x, positive, key))
                .collect::<Result<Vec<_>, E>>()
        };
        Ok(match f {
            Formula::Atom(a) => Nnf::Lit(Literal {
                atom: key(a)?,
                positive,
            }),
            Formula::Not(x) => Nnf::new(x, !positive, key)?,
            Formula::And(v) if positive => Nnf::And(children(v, key)?),
            Formula::And(v) => Nnf::Or(children(v, key)?),
            Formula::Or(v) if positive => Nnf::Or(children(v, key)?),
            Formula::Or(v) => Nnf::And(children(v, key)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse_formula, to_dnf};

    fn dnf(s: &str) -> Result<Dnf<String>, DnfError> {
        parse_formula(s).unwrap().dnf(DEFAULT_MAX_DNF_TERMS)
    }

    fn shown(s: &str) -> String {
        dnf(s).unwrap().to_string()
    }

    #[test]
    fn contradictions_are_removed() {
        assert!(dnf("A & ~A").unwrap().is_contradiction());
        assert_eq!(shown("A & ~A"), "false");
        assert_eq!(shown("(A & ~A) | B"), "B");
        assert_eq!(shown("(A | B) & ~A & ~B"), "false");
        assert_eq!(shown("A & (B | C) & ~A & (D | E)"), "false");
        assert_eq!(shown("A | ~A"), "A | ~A");
    }

    #[test]
    fn duplicates_and_absorption() {
        assert_eq!(shown("A & A & B & A"), "A & B");
        assert_eq!(shown("A | A | ~~A"), "A");
        assert_eq!(shown("A | (A & B)"), "A");
        assert_eq!(shown("(A & B) | A"), "A");
        assert_eq!(shown("(B & A) | (A & B) | C"), "(A & B) | C");
        assert_eq!(shown("(A & B & C) | D | (B & A)"), "D | (A & B)");
        assert_eq!(shown("(A | B) & (A | C)"), "A | (B & C)");
    }

    #[test]
    fn de_morgan() {
        assert_eq!(shown("~(A & B)"), "~A | ~B");
        assert_eq!(shown("~(A | ~B)"), "~A & B");
        assert_eq!(shown("~~~A"), "~A");
        assert_eq!(
            shown("On_Dessert_Table3 & ~(Active_AC | On_Coffee_Table3)"),
            "~Active(AC) & ~On(Coffee,Table3) & On(Dessert,Table3)"
        );
    }

    #[test]
    fn terms_are_sorted_and_order_is_deterministic() {
        let d = dnf("(Z & ~A & Y) | (B & A)").unwrap();
        let keys: Vec<Vec<(String, bool)>> = d
            .terms
            .iter()
            .map(|t| t.iter().map(|l| (l.atom.clone(), l.positive)).collect())
            .collect();
        let s = |x: &str, p| (x.to_owned(), p);
        assert_eq!(
            keys,
            vec![
                vec![s("A", false), s("Y", true), s("Z", true)],
                vec![s("A", true), s("B", true)]
            ]
        );
    }

    #[test]
    fn cap_is_enforced_during_expansion() {
        let forty = (0..40)
            .map(|i| format!("(a{i} | b{i})"))
            .collect::<Vec<_>>()
            .join(" & ");
        assert_eq!(dnf(&forty), Err(DnfError::TooManyTerms { limit: 4096 }));
        let twelve = (0..12)
            .map(|i| format!("(a{i} | b{i})"))
            .collect::<Vec<_>>()
            .join(" & ");
        assert_eq!(dnf(&twelve).unwrap().terms.len(), 4096);
        let f = parse_formula(&twelve).unwrap();
        assert_eq!(f.dnf(4095), Err(DnfError::TooManyTerms { limit: 4095 }));
        // Disjunctions are checked after simplification.
        let many_same = vec!["A"; 10_000].join(" | ");
        assert_eq!(shown(&many_same), "A");
        let wide = (0..5000)
            .map(|i| format!("a{i}"))
            .collect::<Vec<_>>()
            .join(" | ");
        assert!(dnf(&wide).is_err());
        assert_eq!(
            parse_formula("A").unwrap().dnf(0),
            Err(DnfError::TooManyTerms { limit: 0 })
        );
    }

    #[test]
    fn key_errors_come_first_and_in_source_order() {
        let f = parse_formula("~(a | Bad_x) & (b | Worse)").unwrap();
        let mut seen = Vec::new();
        let r = to_dnf(
            &f,
            |a| {
                seen.push(a.key());
                if a.predicate.starts_with(char::is_uppercase) {
                    Err(a.key())
                } else {
                    Ok(a.key())
                }
            },
            0,
        );
        assert_eq!(r, Err("Bad(x)".to_owned()));
        assert_eq!(seen, ["a", "Bad(x)"]);

        let mut calls = 0;
        let r = to_dnf(
            &parse_formula("a & a & (b | a)").unwrap(),
            |_| {
                calls += 1;
                Ok::<_, ()>(calls)
            },
            10,
        );
        assert_eq!(r.unwrap().unwrap().terms.len(), 2);
        assert_eq!(calls, 4);
    }

    #[test]
    fn eval_and_hand_built_edge_cases() {
        let d = dnf("(a & ~b) | c").unwrap();
        assert_eq!(d.to_string(), "(a & ~b) | c");
        assert!(d.eval(|k| k == "a"));
        assert!(!d.eval(|k| k == "a" || k == "b"));
        let t = to_dnf(&Formula::And(vec![]), |a| Ok::<_, ()>(a.key()), 1);
        let t = t.unwrap().unwrap();
        assert_eq!(t.terms, vec![Vec::<Literal<String>>::new()]);
        assert_eq!(t.to_string(), "true");
        assert!(t.eval(|_| false));
        let f = to_dnf(&Formula::Or(vec![]), |a| Ok::<_, ()>(a.key()), 1);
        assert!(f.unwrap().unwrap().is_contradiction());
    }
}
