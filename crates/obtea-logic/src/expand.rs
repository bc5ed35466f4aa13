//! The DNF expansion itself: distributing conjunctions over disjunctions with duplicate,
//! contradiction and absorption removal, inside the caller's [`DnfLimits`]. Work is counted in
//! literals touched and the deadline is read every [`CHECK_EVERY`] of them, so a blow-up stops
//! within a few milliseconds of it, even in the middle of a product, a sort or an absorption
//! pass.

use crate::dnf::{Dnf, DnfError, DnfLimits, Literal, Nnf};
use crate::formula::{Atom, Formula};
use std::cell::Cell;
use std::cmp::Ordering;
use std::collections::BTreeMap;
use std::time::Instant;

type Term<A> = Vec<Literal<A>>;

/// Literals of work between two readings of the clock (a reading costs tens of nanoseconds,
/// this much work a few dozen microseconds).
const CHECK_EVERY: usize = 1 << 14;

/// The limits and the work done since the clock was last read.
struct Budget<'l> {
    limits: &'l DnfLimits,
    work: Cell<usize>,
    expired: Cell<bool>,
}

impl Budget<'_> {
    /// Counts `n` units of work; true once the deadline has passed (checked every
    /// `CHECK_EVERY` units, and remembered).
    fn spend(&self, n: usize) -> bool {
        if self.expired.get() {
            return true;
        }
        let w = self.work.get() + n;
        if w < CHECK_EVERY {
            self.work.set(w);
            return false;
        }
        self.work.set(0);
        let late = self.limits.deadline.is_some_and(|d| Instant::now() >= d);
        self.expired.set(late);
        late
    }

    fn tick(&self, n: usize) -> Result<(), DnfError> {
        if self.spend(n) {
            Err(DnfError::DeadlineReached)
        } else {
            Ok(())
        }
    }

    fn check_terms(&self, n: usize) -> Result<(), DnfError> {
        if n > self.limits.max_terms {
            Err(DnfError::TooManyTerms {
                limit: self.limits.max_terms,
            })
        } else {
            Ok(())
        }
    }

    fn check_literals(&self, n: usize) -> Result<(), DnfError> {
        if n > self.limits.max_literals {
            Err(DnfError::TooManyLiterals {
                limit: self.limits.max_literals,
            })
        } else {
            Ok(())
        }
    }
}

fn literal_count<A>(terms: &[Term<A>]) -> usize {
    terms.iter().map(Vec::len).sum()
}

/// The simplified terms of `f` (see [`crate::Dnf`] for their invariants).
pub(crate) fn expand<A: Ord + Clone>(
    f: &Nnf<A>,
    limits: &DnfLimits,
) -> Result<Vec<Term<A>>, DnfError> {
    if limits.deadline.is_some_and(|d| Instant::now() >= d) {
        return Err(DnfError::DeadlineReached);
    }
    let budget = Budget {
        limits,
        work: Cell::new(0),
        expired: Cell::new(false),
    };
    expand_node(f, &budget)
}

fn expand_node<A: Ord + Clone>(f: &Nnf<A>, b: &Budget) -> Result<Vec<Term<A>>, DnfError> {
    let max = b.limits.max_terms;
    let terms = match f {
        Nnf::Lit(l) => vec![vec![l.clone()]],
        Nnf::Or(children) => {
            // Simplify whenever the raw list doubles, so `a | a | …` stays cheap and the
            // list never holds more than about 3 × max terms.
            let mut acc = Vec::new();
            let mut acc_literals = 0;
            let mut simplified_len = 0;
            for c in children {
                let part = expand_node(c, b)?;
                acc_literals += literal_count(&part);
                b.check_literals(acc_literals)?;
                acc.extend(part);
                if acc.len() > 2 * simplified_len.max(max) {
                    acc = simplify(acc, b)?;
                    simplified_len = acc.len();
                    acc_literals = literal_count(&acc);
                    b.check_terms(simplified_len)?;
                }
            }
            simplify(acc, b)?
        }
        Nnf::And(children) => {
            let mut acc: Vec<Term<A>> = vec![Vec::new()];
            for c in children {
                let right = expand_node(c, b)?;
                b.check_terms(acc.len().saturating_mul(right.len()))?;
                // Every product term is at most the two factors' lengths together.
                let bound = literal_count(&acc)
                    .saturating_mul(right.len())
                    .saturating_add(literal_count(&right).saturating_mul(acc.len()));
                b.check_literals(bound)?;
                let mut product = Vec::with_capacity(acc.len() * right.len());
                for x in &acc {
                    for y in &right {
                        b.tick(x.len() + y.len())?;
                        if let Some(t) = conjoin(x, y) {
                            product.push(t);
                        }
                    }
                }
                acc = simplify(product, b)?;
                if acc.is_empty() {
                    // Contradiction: the remaining conjuncts cannot revive it.
                    break;
                }
            }
            acc
        }
    };
    b.check_terms(terms.len())?;
    Ok(terms)
}

/// Removes duplicate and absorbed terms (those containing another term), keeping the
/// survivors in order of first appearance.
///
/// Terms are visited by length, so a term can only be absorbed by one already kept, and kept
/// terms are indexed by their smallest literal: a term `t` is only compared with kept terms
/// whose smallest literal occurs in `t`, which is what `k ⊆ t` needs. The worst case (every
/// kept term sharing one smallest literal) is still quadratic, so every comparison counts
/// against the deadline.
fn simplify<A: Ord>(terms: Vec<Term<A>>, b: &Budget) -> Result<Vec<Term<A>>, DnfError> {
    b.tick(terms.len())?;
    let mut order: Vec<usize> = (0..terms.len()).collect();
    // The comparator counts its work but always answers the true order: a comparator that
    // changed its answers once the deadline passed (as this one did, answering `Equal`) is no
    // total order, and the standard sort panics when it notices one. The sort itself is
    // bounded by the term cap (n log n comparisons); the deadline is checked right after it.
    order.sort_by(|&i, &j| {
        b.spend(terms[i].len().min(terms[j].len()) + 1);
        (terms[i].len(), &terms[i], i).cmp(&(terms[j].len(), &terms[j], j))
    });
    b.tick(0)?;
    if b.expired.get() {
        return Err(DnfError::DeadlineReached);
    }
    // Equal terms are adjacent now, earliest first.
    order.dedup_by(|later, earlier| {
        b.spend(terms[*later].len() + 1);
        terms[*later] == terms[*earlier]
    });
    b.tick(0)?;
    let mut kept: Vec<usize> = Vec::with_capacity(order.len());
    let mut by_smallest: BTreeMap<&Literal<A>, Vec<usize>> = BTreeMap::new();
    let mut kept_empty = false;
    for i in order {
        let t = &terms[i];
        b.tick(t.len() + 1)?;
        let mut absorbed = kept_empty;
        'search: for l in t {
            if absorbed {
                break;
            }
            let Some(candidates) = by_smallest.get(l) else {
                continue;
            };
            for &k in candidates {
                let shorter = &terms[k];
                if shorter.len() >= t.len() {
                    // Buckets are in visiting order, so by length: the rest are no shorter,
                    // and a term of equal length that is not a duplicate is no subset.
                    break;
                }
                b.tick(shorter.len() + 1)?;
                if is_subset(shorter, t) {
                    absorbed = true;
                    break 'search;
                }
            }
        }
        if !absorbed {
            match t.first() {
                Some(first) => by_smallest.entry(first).or_default().push(i),
                None => kept_empty = true,
            }
            kept.push(i);
        }
    }
    drop(by_smallest);
    kept.sort_unstable();
    let mut slots: Vec<Option<Term<A>>> = terms.into_iter().map(Some).collect();
    Ok(kept.into_iter().filter_map(|i| slots[i].take()).collect())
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
                Ordering::Less => continue,
                Ordering::Equal => continue 'outer,
                Ordering::Greater => return false,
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

/// Converts `f` to DNF, mapping every atom to a key with `key`, with a term cap only: see
/// [`to_dnf_limited`].
pub fn to_dnf<A, E>(
    f: &Formula,
    key: impl FnMut(&Atom) -> Result<A, E>,
    max_terms: usize,
) -> Result<Result<Dnf<A>, DnfError>, E>
where
    A: Ord + Clone,
{
    to_dnf_limited(f, key, &DnfLimits::terms(max_terms))
}

/// Converts `f` to DNF, mapping every atom to a key with `key`, within `limits`.
///
/// `key` is called exactly once per atom occurrence, in source order, before any expansion, so
/// a key error (unknown predicate, unknown object, …) is reported as the outer `Err` even when
/// the formula would also be too large. The inner result is the expansion itself.
///
/// Negations are first pushed to the atoms (De Morgan, double negation). The limits bound
/// every intermediate step, not only the result: the size of each conjunction's product is
/// checked before it is built, and each disjunction fails as soon as its simplified term list
/// exceeds the cap. So `(a|b) & (c|d) & …` with 30 conjuncts fails after a few thousand terms
/// instead of allocating 2^30 of them; a formula whose raw product exceeds the cap is rejected
/// even if most of that product would then simplify away.
pub fn to_dnf_limited<A, E>(
    f: &Formula,
    mut key: impl FnMut(&Atom) -> Result<A, E>,
    limits: &DnfLimits,
) -> Result<Result<Dnf<A>, DnfError>, E>
where
    A: Ord + Clone,
{
    let nnf = Nnf::new(f, true, &mut key)?;
    Ok(expand(&nnf, limits).map(|terms| Dnf { terms }))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse_formula, to_dnf_limited, DnfLimits};
    use std::time::Duration;

    fn limited(text: &str, limits: DnfLimits) -> Result<usize, DnfError> {
        let f = parse_formula(text).unwrap();
        to_dnf_limited(&f, |a| Ok::<_, ()>(a.key()), &limits)
            .unwrap()
            .map(|d| d.terms.len())
    }

    /// `n` items, each wanted at one of `k` places: k^n DNF terms of n literals.
    fn blow_up(n: usize, k: usize) -> String {
        (0..n)
            .map(|i| {
                let alts: Vec<String> = (0..k).map(|j| format!("At(i{i},p{j})")).collect();
                format!("({})", alts.join(" | "))
            })
            .collect::<Vec<_>>()
            .join(" & ")
    }

    #[test]
    fn a_deadline_stops_huge_expansions() {
        // Without the deadline these take seconds and gigabytes (3^14 and 2^20 terms).
        for text in [blow_up(14, 3), blow_up(20, 2)] {
            let limits = DnfLimits {
                max_terms: usize::MAX,
                max_literals: usize::MAX,
                deadline: Some(Instant::now() + Duration::from_millis(20)),
            };
            assert_eq!(limited(&text, limits), Err(DnfError::DeadlineReached));
        }
        let past = DnfLimits {
            deadline: Some(Instant::now()),
            ..DnfLimits::terms(10)
        };
        assert_eq!(limited("a", past), Err(DnfError::DeadlineReached));
        let future = DnfLimits {
            deadline: Some(Instant::now() + Duration::from_secs(3600)),
            ..DnfLimits::terms(10)
        };
        assert_eq!(limited("(a | b) & c", future), Ok(2));
    }

    #[test]
    fn the_literal_bound_is_checked_before_building() {
        let limits = DnfLimits {
            max_terms: usize::MAX,
            max_literals: 1 << 16,
            deadline: None,
        };
        // 2^20 terms of 20 literals would be 20 M literals.
        assert_eq!(
            limited(&blow_up(20, 2), limits),
            Err(DnfError::TooManyLiterals { limit: 1 << 16 })
        );
        assert_eq!(limited(&blow_up(3, 2), limits), Ok(8));
        let wide = (0..100).map(|i| format!("a{i}")).collect::<Vec<_>>();
        let tiny = DnfLimits {
            max_literals: 50,
            ..DnfLimits::terms(1000)
        };
        assert_eq!(
            limited(&wide.join(" | "), tiny),
            Err(DnfError::TooManyLiterals { limit: 50 })
        );
        assert_eq!(limited(&wide[..50].join(" | "), tiny), Ok(50));
    }

    #[test]
    fn absorption_uses_the_smallest_literal_index() {
        let t = |v: &[u8]| {
            v.iter()
                .map(|&a| Literal {
                    atom: a,
                    positive: true,
                })
                .collect()
        };
        let terms: Vec<Term<u8>> = vec![
            t(&[1, 2, 3]),
            t(&[2, 3]),
            t(&[1, 2, 3]),
            t(&[4]),
            t(&[3, 4]),
        ];
        let limits = DnfLimits::terms(100);
        let b = Budget {
            limits: &limits,
            work: Cell::new(0),
            expired: Cell::new(false),
        };
        assert_eq!(simplify(terms, &b).unwrap(), vec![t(&[2, 3]), t(&[4])]);
        let with_empty: Vec<Term<u8>> = vec![t(&[1]), t(&[]), t(&[2, 1])];
        assert_eq!(simplify(with_empty, &b).unwrap(), vec![t(&[])]);
    }

    #[test]
    fn a_deadline_read_during_the_sort_is_an_error() {
        // Many distinct terms, and a deadline already past that the budget first reads in the
        // sort's first comparison (its work counter starts one unit under a check after the
        // tick for the terms). (The old comparator's panic depended on the sort's inputs and
        // did not show here; this pins that the deadline still ends the call.)
        let terms: Vec<Term<u16>> = (0..5_000u16)
            .map(|i| {
                vec![
                    Literal {
                        atom: i % 97,
                        positive: true,
                    },
                    Literal {
                        atom: 100 + i % 89,
                        positive: i % 3 == 0,
                    },
                    Literal {
                        atom: 200 + i,
                        positive: true,
                    },
                ]
            })
            .collect();
        let limits = DnfLimits {
            deadline: Some(std::time::Instant::now()),
            ..DnfLimits::terms(100_000)
        };
        let b = Budget {
            limits: &limits,
            work: Cell::new(CHECK_EVERY - 5_000 - 1),
            expired: Cell::new(false),
        };
        assert!(matches!(
            simplify(terms, &b),
            Err(DnfError::DeadlineReached)
        ));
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
