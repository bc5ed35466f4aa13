//! Disjunctive normal form of goal formulas: literals, the `Dnf` type and its invariants, and the
//! bounded expansion (`to_dnf`) with contradiction, duplicate and absorption removal.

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

/// The DNF would be too large to plan for.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DnfError {
    #[error("goal formula expands to more than {limit} DNF terms; simplify it or raise the limit")]
    TooManyTerms { limit: usize },
}

/// Converts `f` to DNF, mapping every atom to a key with `key`.
///
/// `key` is called exactly once per atom occurrence, in source order, before any expansion, so
/// a key error (unknown predicate, unknown object, …) is reported as the outer `Err` even when
/// the formula would also be too large. The inner result is the expansion itself.
///
/// Negations are first pushed to the atoms (De Morgan, double negation). `max_terms` bounds
/// every intermediate step, not only the result: the size of each conjunction's product is
/// checked before it is built, and each disjunction fails as soon as its simplified term list
/// exceeds the cap. So `(a|b) & (c|d) & …` with 30 conjuncts fails after a few thousand terms
/// instead of allocating 2^30 of them; a formula whose raw product exceeds the cap is rejected
/// even if most of that product would then simplify away.
pub fn to_dnf<A, E>(
    f: &Formula,
    mut key: impl FnMut(&Atom) -> Result<A, E>,
    max_terms: usize,
) -> Result<Result<Dnf<A>, DnfError>, E>
where
    A: Ord + Clone,
{
    let nnf = Nnf::new(f, true, &mut key)?;
    Ok(expand(&nnf, max_terms).map(|terms| Dnf { terms }))
}

impl Formula {
    /// DNF keyed by [`Atom::key`] strings, for callers without an atom table of their own.
    pub fn dnf(&self, max_terms: usize) -> Result<Dnf<String>, DnfError> {
        match to_dnf(
            self,
            |a| Ok::<_, std::convert::Infallible>(a.key()),
            max_terms,
        ) {
            Ok(r) => r,
            Err(never) => match never {},
        }
    }
}

/// Negation normal form with keys already resolved.
enum Nnf<A> {
    Lit(Literal<A>),
    And(Vec<Nnf<A>>),
    Or(Vec<Nnf<A>>),
}

impl<A> Nnf<A> {
    fn new<E>(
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

type Term<A> = Vec<Literal<A>>;

fn expand<A: Ord + Clone>(f: &Nnf<A>, max: usize) -> Result<Vec<Term<A>>, DnfError> {
    let too_many = DnfError::TooManyTerms { limit: max };
    let terms = match f {
        Nnf::Lit(l) => vec![vec![l.clone()]],
        Nnf::Or(children) => {
            // Simplify whenever the raw list doubles, so `a | a | …` stays cheap and the
            // list never holds more than about 3 × max terms.
            let mut acc = Vec::new();
            let mut simplified_len = 0;
            for c in children {
                acc.extend(expand(c, max)?);
                if acc.len() > 2 * simplified_len.max(max) {
                    acc = simplify(acc);
                    simplified_len = acc.len();
                    if simplified_len > max {
                        return Err(too_many);
                    }
                }
            }
            simplify(acc)
        }
        Nnf::And(children) => {
            let mut acc: Vec<Term<A>> = vec![Vec::new()];
            for c in children {
                let right = expand(c, max)?;
                if acc.len().saturating_mul(right.len()) > max {
                    return Err(too_many);
                }
                let product = acc
                    .iter()
                    .flat_map(|a| right.iter().filter_map(move |b| conjoin(a, b)))
                    .collect();
                acc = simplify(product);
                if acc.is_empty() {
                    // Contradiction: the remaining conjuncts cannot revive it.
                    break;
                }
            }
            acc
        }
    };
    if terms.len() > max {
        return Err(too_many);
    }
    Ok(terms)
}

/// Removes duplicate and absorbed terms (those containing another term), keeping the
/// survivors in order of first appearance.
fn simplify<A: Ord>(terms: Vec<Term<A>>) -> Vec<Term<A>> {
    // Visit terms by length so a term can only be absorbed by one already kept; equal terms
    // end up adjacent, earliest first.
    let mut order: Vec<usize> = (0..terms.len()).collect();
    order.sort_by(|&i, &j| (terms[i].len(), &terms[i], i).cmp(&(terms[j].len(), &terms[j], j)));
    order.dedup_by(|later, earlier| terms[*later] == terms[*earlier]);
    let mut kept: Vec<usize> = Vec::with_capacity(order.len());
    for i in order {
        let t = &terms[i];
        let absorbed = kept
            .iter()
            .take_while(|&&k| terms[k].len() < t.len())
            .any(|&k| is_subset(&terms[k], t));
        if !absorbed {
            kept.push(i);
        }
    }
    kept.sort_unstable();
    let mut slots: Vec<Option<Term<A>>> = terms.into_iter().map(Some).collect();
    kept.into_iter().filter_map(|i| slots[i].take()).collect()
}

/// `a ⊆ b` for sorted, duplicate-free terms.
fn is_subset<A: Ord>(a: &[Literal<A>], b: &[Literal<A>]) -> bool {
    if a.len() > b.len() {
        return false;
    }
    let mut rest = b.iter();
    'outer: for x in a {
        for y in rest.by_ref() {
            match y.cmp(x) {
                std::cmp::Ordering::Less => continue,
                std::cmp::Ordering::Equal => continue 'outer,
                std::cmp::Ordering::Greater => return false,
            }
        }
        return false;
    }
    true
}

/// Sorted merge of two sorted terms; `None` if the result would contain `p` and `~p`.
fn conjoin<A: Ord + Clone>(a: &[Literal<A>], b: &[Literal<A>]) -> Option<Term<A>> {
    let mut out: Term<A> = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let next = match (a.get(i), b.get(j)) {
            (Some(x), Some(y)) if y < x => {
                j += 1;
                y
            }
            (Some(x), _) => {
                i += 1;
                x
            }
            (None, Some(y)) => {
                j += 1;
                y
            }
            (None, None) => break,
        };
        match out.last() {
            Some(last) if *last == *next => {}
            Some(last) if last.atom == next.atom => return None,
            _ => out.push(next.clone()),
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_formula;
    use std::time::{Duration, Instant};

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
        let start = Instant::now();
        assert_eq!(dnf(&forty), Err(DnfError::TooManyTerms { limit: 4096 }));
        assert!(start.elapsed() < Duration::from_secs(5));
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

    #[test]
    fn subset_and_conjoin() {
        let l = |a: u8, positive| Literal { atom: a, positive };
        assert!(is_subset(&[l(1, true)], &[l(0, true), l(1, true)]));
        assert!(!is_subset(&[l(1, false)], &[l(0, true), l(1, true)]));
        assert!(is_subset::<u8>(&[], &[]));
        assert_eq!(
            conjoin(&[l(0, true), l(2, true)], &[l(1, false), l(2, true)]),
            Some(vec![l(0, true), l(1, false), l(2, true)])
        );
        assert_eq!(conjoin(&[l(0, true)], &[l(0, false)]), None);
        assert_eq!(conjoin(&[l(0, false)], &[l(0, true)]), None);
    }
}
