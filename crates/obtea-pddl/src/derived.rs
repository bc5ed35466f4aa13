//! Derived predicates compiled away: each ground derived atom becomes a formula over fluent
//! atoms, substituted wherever a condition uses it (preconditions, effect conditions, goal).
//!
//! The rules are stratified (a predicate's definition may use the negation of another derived
//! predicate only if that one does not depend on the first); their meaning is the stratified
//! least fixpoint, negation as failure. A predicate that does not depend on itself is its body,
//! grounded on demand. A recursive group (a strongly connected component of the dependency
//! graph) is solved as a whole by Kleene iteration over its ground atoms, from "all false":
//! round k+1 grounds each body reading round k's formulas. In any one state the iteration makes
//! at least one more atom true each round until it stops, so after as many rounds as the group
//! has ground atoms the formulas are exact in every state; it stops earlier when a round changes
//! no formula (kept as minimal DNF, so a repeated round is recognised). The formulas can grow
//! exponentially (paths in a network); the DNF term limit and the deadline bound them.

use crate::adl::{bind, Binding, Conj, Grounder, G};
use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::objects::ObjId;
use std::collections::HashMap;

type AtomKey = (u32, Vec<ObjId>);

/// The derived predicates of a domain and what has been computed of them.
pub(crate) struct Derived<'a> {
    /// Per predicate id: its rule, if derived.
    rules: Vec<Option<&'a DerivedDef>>,
    /// Per predicate id: its group (strongly connected component), if derived.
    group: Vec<Option<usize>>,
    /// Per group: whether it is recursive (more than one predicate, or one using itself).
    recursive: Vec<bool>,
    solved: Vec<bool>,
    /// The group being solved and the previous round's formulas of its atoms.
    solving: Option<usize>,
    round: HashMap<AtomKey, G>,
    /// The atoms of the group being solved that the body being grounded read.
    reads: Vec<AtomKey>,
    memo: HashMap<AtomKey, G>,
}

/// The predicates a condition mentions, with whether some mention is under a negation.
pub(crate) fn mentions(c: &Cond, pos: bool, out: &mut Vec<(String, bool)>) {
    match c {
        Cond::Atom(a) => out.push((a.predicate.clone(), pos)),
        Cond::Eq(..) => {}
        Cond::Not(x) => mentions(x, !pos, out),
        Cond::And(v) | Cond::Or(v) => v.iter().for_each(|x| mentions(x, pos, out)),
        Cond::Imply(x, y) => {
            mentions(x, !pos, out);
            mentions(y, pos, out);
        }
        Cond::Forall(_, x, _) | Cond::Exists(_, x, _) => mentions(x, pos, out),
    }
}

impl<'a> Derived<'a> {
    /// Checks the rules (declared predicates, one rule each, stratified) and orders them into
    /// groups.
    pub fn new(
        d: &'a Domain,
        pred_ids: &HashMap<&str, u32>,
        n_preds: usize,
    ) -> Result<Derived<'a>, PddlError> {
        let mut rules: Vec<Option<&DerivedDef>> = vec![None; n_preds];
        for r in &d.derived {
            let Some(&p) = pred_ids.get(r.predicate.as_str()) else {
                return Err(PddlError::at(
                    K::Invalid,
                    &d.file,
                    &r.loc,
                    format!(
                        "derived predicate `{}` is not declared in :predicates",
                        r.predicate
                    ),
                ));
            };
            let declared = d.predicates.iter().find(|x| x.name == r.predicate);
            if declared.is_some_and(|x| x.params.len() != r.params.len()) {
                return Err(PddlError::at(
                    K::Invalid,
                    &d.file,
                    &r.loc,
                    format!(
                        "derived predicate `{}`: wrong number of parameters",
                        r.predicate
                    ),
                ));
            }
            if rules[p as usize].is_some() {
                return Err(PddlError::at(
                    K::Unsupported,
                    &d.file,
                    &r.loc,
                    format!(
                        "a second `:derived` rule for `{}` (rules of one predicate are merged at parsing; this one was not)",
                        r.predicate
                    ),
                ));
            }
            for a in &d.actions {
                let writes = |x: &AtomT| x.predicate == r.predicate;
                if a.add.iter().chain(&a.del).any(writes) || effects_write(&a.effects, &r.predicate)
                {
                    return Err(PddlError::at(
                        K::Invalid,
                        &d.file,
                        &a.loc,
                        format!(
                            "action `{}` changes the derived predicate `{}`",
                            a.name, r.predicate
                        ),
                    ));
                }
            }
            rules[p as usize] = Some(r);
        }
        // Dependency edges between derived predicates, with polarity.
        let mut edges: Vec<Vec<(usize, bool)>> = vec![vec![]; n_preds];
        for (p, r) in rules.iter().enumerate() {
            let Some(r) = r else { continue };
            let mut m = vec![];
            mentions(&r.body, true, &mut m);
            for (name, pos) in m {
                if let Some(&q) = pred_ids.get(name.as_str()) {
                    if rules[q as usize].is_some() {
                        edges[p].push((q as usize, pos));
                    }
                }
            }
        }
        let comp = scc(&edges, &rules);
        let n_groups = comp.iter().flatten().max().map_or(0, |m| m + 1);
        let mut recursive = vec![false; n_groups];
        for (p, es) in edges.iter().enumerate() {
            for &(q, pos) in es {
                if comp[p] == comp[q] {
                    let g = comp[p].expect("derived");
                    recursive[g] = true;
                    if !pos {
                        let r = rules[p].expect("derived");
                        return Err(PddlError::at(
                            K::Invalid,
                            &d.file,
                            &r.loc,
                            format!(
                                "the derived predicates are not stratified: `{}` depends on the negation of a predicate that depends on it",
                                r.predicate
                            ),
                        ));
                    }
                }
            }
        }
        Ok(Derived {
            rules,
            group: comp,
            solved: vec![false; n_groups],
            recursive,
            solving: None,
            round: HashMap::new(),
            reads: vec![],
            memo: HashMap::new(),
        })
    }

    pub fn is_derived(&self, pred: u32) -> bool {
        self.rules.get(pred as usize).is_some_and(Option::is_some)
    }
}

fn effects_write(effects: &[Effect], pred: &str) -> bool {
    effects.iter().any(|e| match e {
        Effect::Add(a) | Effect::Del(a) => a.predicate == pred,
        Effect::Forall(_, v, _) | Effect::When(_, v, _) => effects_write(v, pred),
    })
}

/// Tarjan's strongly connected components over the derived predicates (iterative).
fn scc(edges: &[Vec<(usize, bool)>], rules: &[Option<&DerivedDef>]) -> Vec<Option<usize>> {
    let n = edges.len();
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = vec![];
    let mut comp = vec![None; n];
    let (mut next, mut n_comp) = (0, 0);
    for root in (0..n).filter(|&p| rules[p].is_some()) {
        if index[root] != usize::MAX {
            continue;
        }
        let mut work: Vec<(usize, usize)> = vec![(root, 0)];
        while let Some(&mut (v, ref mut i)) = work.last_mut() {
            if *i == 0 && index[v] == usize::MAX {
                index[v] = next;
                low[v] = next;
                next += 1;
                stack.push(v);
                on_stack[v] = true;
            }
            if let Some(&(w, _)) = edges[v].get(*i) {
                *i += 1;
                if index[w] == usize::MAX {
                    work.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            work.pop();
            if let Some(&(u, _)) = work.last() {
                low[u] = low[u].min(low[v]);
            }
            if low[v] == index[v] {
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    comp[w] = Some(n_comp);
                    if w == v {
                        break;
                    }
                }
                n_comp += 1;
            }
        }
    }
    comp
}

fn from_dnf(terms: &[Conj]) -> G {
    G::or(
        terms
            .iter()
            .map(|t| G::and(t.iter().map(|&(a, p)| G::Lit(p, a)).collect()))
            .collect(),
    )
}

impl Grounder<'_> {
    /// The formula of ground derived atom `pred(args)` (see the module doc).
    pub(crate) fn derived_atom(
        &mut self,
        pred: u32,
        args: &[ObjId],
        at: &AtomT,
    ) -> Result<G, PddlError> {
        let key: AtomKey = (pred, args.to_vec());
        if let Some(g) = self.derived.memo.get(&key) {
            return Ok(g.clone());
        }
        let group = self.derived.group[pred as usize].expect("a derived predicate");
        if self.derived.solving == Some(group) {
            self.derived.reads.push(key.clone());
            return Ok(self
                .derived
                .round
                .get(&key)
                .cloned()
                .unwrap_or(G::Const(false)));
        }
        if !self.derived.recursive[group] {
            let g = self.body(pred, args)?;
            let g =
                from_dnf(&self.dnf(&g, &at.loc, &format!("derived atom `{}`", at.predicate))?);
            self.derived.memo.insert(key, g.clone());
            return Ok(g);
        }
        if !self.derived.solved[group] {
            self.solve(group, at)?;
        }
        Ok(self
            .derived
            .memo
            .get(&key)
            .cloned()
            .unwrap_or(G::Const(false)))
    }

    /// The body of `pred`'s rule with its parameters bound to `args`.
    fn body(&mut self, pred: u32, args: &[ObjId]) -> Result<G, PddlError> {
        let r = self.derived.rules[pred as usize].expect("a derived predicate");
        let mut b = bind(&r.params, args);
        self.ground(&r.body, true, &mut b)
    }

    /// Kleene iteration over every ground atom of a recursive group (see the module doc).
    fn solve(&mut self, group: usize, at: &AtomT) -> Result<(), PddlError> {
        if self.derived.solving.is_some() {
            // Stratification makes this impossible: a group only reads lower groups, which
            // are solved before this one starts.
            return Err(PddlError::at(
                K::Invalid,
                self.file,
                &at.loc,
                "derived predicates: a recursive group reads another one being solved",
            ));
        }
        let preds: Vec<u32> = (0..self.derived.rules.len() as u32)
            .filter(|&p| self.derived.group[p as usize] == Some(group))
            .collect();
        let mut atoms: Vec<AtomKey> = Vec::new();
        for &p in &preds {
            let r = self.derived.rules[p as usize].expect("derived");
            let domains = self.domains(&r.params, &r.loc)?;
            let mut b = Binding::new();
            crate::adl::for_each_binding(&domains, &r.params, &mut b, &mut |b| {
                atoms.push((p, b.iter().map(|&(_, o)| o).collect()));
                Ok(true)
            })?;
        }
        // Lower groups first, so that none is solved while this one is.
        self.prime_lower_groups(&preds, at)?;
        self.derived.solving = Some(group);
        let result = self.rounds(&atoms);
        self.derived.solving = None;
        let round = result?;
        for key in atoms {
            let g = round.get(&key).cloned().unwrap_or(G::Const(false));
            self.derived.memo.insert(key, g);
        }
        self.derived.solved[group] = true;
        Ok(())
    }

    /// The Kleene rounds over a group's ground atoms (Jacobi: each round reads the previous
    /// round's formulas). After the first round only the atoms that read a formula the last
    /// round changed are grounded again: an atom's formula depends only on those it read.
    fn rounds(&mut self, atoms: &[AtomKey]) -> Result<HashMap<AtomKey, G>, PddlError> {
        let index: HashMap<&AtomKey, usize> =
            atoms.iter().enumerate().map(|(i, k)| (k, i)).collect();
        let mut readers: Vec<Vec<usize>> = vec![vec![]; atoms.len()];
        let mut dirty: Vec<usize> = (0..atoms.len()).collect();
        self.derived.round.clear();
        for _ in 0..=atoms.len() {
            if dirty.is_empty() {
                break;
            }
            let mut updates = Vec::new();
            for &i in &dirty {
                let key = &atoms[i];
                self.derived.reads.clear();
                let g = self.body(key.0, &key.1)?;
                let r = self.derived.rules[key.0 as usize].expect("derived");
                let what = format!("derived atom `{}`", r.predicate);
                let g = from_dnf(&self.dnf(&g, &r.loc, &what)?);
                for read in std::mem::take(&mut self.derived.reads) {
                    if let Some(&j) = index.get(&read) {
                        if !readers[j].contains(&i) {
                            readers[j].push(i);
                        }
                    }
                }
                if *self.derived.round.get(key).unwrap_or(&G::Const(false)) != g {
                    updates.push((i, g));
                }
            }
            let mut next = vec![false; atoms.len()];
            for (i, g) in updates {
                readers[i].iter().for_each(|&r| next[r] = true);
                self.derived.round.insert(atoms[i].clone(), g);
            }
            dirty = (0..atoms.len()).filter(|&i| next[i]).collect();
        }
        Ok(std::mem::take(&mut self.derived.round))
    }

    /// Solves the recursive groups that `preds`' rules read (directly or not), lower first.
    fn prime_lower_groups(&mut self, preds: &[u32], at: &AtomT) -> Result<(), PddlError> {
        let group = self.derived.group[preds[0] as usize];
        let mut m = vec![];
        for &p in preds {
            let r = self.derived.rules[p as usize].expect("derived");
            mentions(&r.body, true, &mut m);
        }
        for (name, _) in m {
            let Some(&q) = self.pred_ids.get(name.as_str()) else {
                continue;
            };
            let Some(g) = self.derived.group.get(q as usize).copied().flatten() else {
                continue;
            };
            if Some(g) == group || self.derived.solved[g] {
                continue;
            }
            let rq: Vec<u32> = (0..self.derived.rules.len() as u32)
                .filter(|&p| self.derived.group[p as usize] == Some(g))
                .collect();
            self.prime_lower_groups(&rq, at)?;
            if self.derived.recursive[g] {
                self.solve(g, at)?;
            }
        }
        Ok(())
    }
}
