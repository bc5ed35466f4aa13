//! The reachability analyses from the start state over a projection's actions: h¹ (atoms
//! reachable ignoring deletes), h² (atom pairs reachable together, Haslum & Geffner; its
//! complement is the mutex rows) and h_max costs for the A* variant. Sound over-approximations
//! of what the start can reach, so pruning by them never loses a reachable condition. A
//! projection of at most 64 atoms takes a one-word h² path that computes the same fixpoint.

use crate::bits::{for_ones, get, ones, set, BitRows, Words};
use crate::budget::Budget;
use crate::types::Limit;

/// A ground action as word slices (pre+, pre−, add, del), for the hot loop.
#[derive(Clone, Debug)]
pub(crate) struct FastAction {
    pub pre_pos: Words,
    pub pre_neg: Words,
    pub add: Words,
    pub del: Words,
    pub cost: u64,
}

/// Where the analyses write: buffers a projection keeps and the next analysis of the thread
/// reuses (so a tiny task's analysis allocates almost nothing).
pub(crate) struct ReachOut<'a> {
    /// Atoms true in some reachable state (h¹).
    pub reach: &'a mut Vec<u64>,
    /// Row p: atoms never true together with p (h²); `None` without pairs.
    pub mutex: &'a mut Option<BitRows>,
    /// Per action, when the fixpoint last applied it (0: never, so it cannot execute).
    pub applied: &'a mut Vec<u32>,
}

/// h¹ and h² reachability (Haslum & Geffner), ignoring negative preconditions, which only
/// over-approximates what is reachable and so keeps every conclusion sound. Returns the
/// reachable atoms, the mutex rows, and which actions can ever execute.
#[inline(never)]
pub(crate) fn reachability(
    actions: &[FastAction],
    start: &[u64],
    n: usize,
    words: usize,
    pairs: bool,
    budget: &Budget,
    out: ReachOut<'_>,
) -> Result<(), Limit> {
    out.reach.clear();
    out.reach.extend_from_slice(start);
    out.applied.clear();
    out.applied.resize(actions.len(), 0);
    if !pairs {
        *out.mutex = None;
        reach_h1(actions, out.reach, out.applied);
        return Ok(());
    }
    let mut pair = out.mutex.take().unwrap_or_default();
    pair.reset(n, words);
    if words == 1 {
        let r = reachability_one_word(actions, start[0], budget, &mut pair.data, out.applied);
        out.reach[0] = r?;
        *out.mutex = Some(pair);
        return Ok(());
    }
    let (reach, applied) = (out.reach, out.applied);
    for p in ones(start) {
        pair.row_mut(p).copy_from_slice(start);
    }
    let mut q = vec![0u64; words];
    let mut fresh = vec![0u64; words];
    // Versions, so that a pass skips an action none of whose inputs (the reachable atoms and
    // the pair rows of its preconditions) changed since it was last applied: applying it again
    // could write nothing new. The fixpoint is the same; the last passes get cheap.
    let mut version = 0u32;
    let mut reach_version = 0u32;
    let mut row_version = vec![0u32; n];
    loop {
        if let Some(limit) = budget.exceeded() {
            return Err(limit);
        }
        let mut changed = false;
        for (i, a) in actions.iter().enumerate() {
            // Plain slices: one look at where each set lives, then word loops.
            let (pre, add, del) = (a.pre_pos.as_slice(), a.add.as_slice(), a.del.as_slice());
            if applied[i] != 0 && reach_version < applied[i] && {
                let mut stale = true;
                for_ones(pre, |p| stale &= row_version[p] < applied[i]);
                stale
            } {
                continue;
            }
            // Applicable in the relaxation: every precondition atom and pair reachable.
            if (0..words).any(|k| pre[k] & !reach[k] != 0) {
                continue;
            }
            let mut pairs_ok = true;
            for_ones(pre, |p| {
                let row = pair.row(p);
                pairs_ok &= (0..words).all(|k| pre[k] & !row[k] == 0);
            });
            if !pairs_ok {
                continue;
            }
            version += 1;
            applied[i] = version;
            // Atoms that can still hold after the action: reachable together with all of pre,
            // and neither deleted nor added by it.
            q.copy_from_slice(reach);
            for_ones(pre, |p| {
                let row = pair.row(p);
                for k in 0..words {
                    q[k] &= row[k];
                }
            });
            for k in 0..words {
                q[k] = (q[k] & !del[k] & !add[k]) | add[k];
            }
            for p in ones(add) {
                if !get(reach, p) {
                    set(reach, p);
                    reach_version = version;
                    changed = true;
                }
                // Only pairs not known yet are written, both ways: total work ~ number of pairs.
                let row = pair.row_mut(p);
                let mut any = false;
                for k in 0..words {
                    fresh[k] = q[k] & !row[k];
                    row[k] |= q[k];
                    any |= fresh[k] != 0;
                }
                if any {
                    changed = true;
                    row_version[p] = version;
                    for r in ones(&fresh) {
                        set(pair.row_mut(r), p);
                        row_version[r] = version;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    // Mutex: reachable atoms p, q never reachable together (p with itself is fine when p is
    // reachable). Row by row in place: row p of the pair matrix becomes row p of the mutexes.
    let mut mutex = pair;
    for p in 0..n {
        let reachable = get(reach, p);
        let row = mutex.row_mut(p);
        if !reachable {
            row.fill(0);
            continue;
        }
        for (rw, &r) in row.iter_mut().zip(reach.iter()) {
            *rw = r & !*rw;
        }
        row[p / 64] &= !(1 << (p % 64));
    }
    *out.mutex = Some(mutex);
    Ok(())
}

/// [`reachability`] with pairs over at most 64 atoms (one word): the same passes in the same
/// order, so the same fixpoint, with every set a scalar and the pair rows on the stack; an
/// action already applied is skipped when the atoms reachable with all its preconditions are
/// those it was last applied with (instead of the word loop's versions). On tiny tasks this analysis is most of a `plan()` call.
/// Writes the mutex rows into `mutex` (one word per atom, zeroed) and returns the reachable
/// atoms.
fn reachability_one_word(
    actions: &[FastAction],
    start: u64,
    budget: &Budget,
    mutex: &mut [u64],
    applied: &mut [u32],
) -> Result<u64, Limit> {
    debug_assert!(mutex.len() <= 64);
    // Per action the three words each pass reads (pre+, add, del), gathered once, and the
    // q it was last applied with: on the stack for up to 64 actions, so the passes read
    // scalars instead of three small vectors.
    let mut few = [[0u64; 4]; 64];
    let mut many: Vec<[u64; 4]>;
    let sets: &mut [[u64; 4]] = if actions.len() <= few.len() {
        for (s, a) in few.iter_mut().zip(actions) {
            *s = [a.pre_pos[0], a.add[0], a.del[0], 0];
        }
        &mut few[..actions.len()]
    } else {
        many = actions
            .iter()
            .map(|a| [a.pre_pos[0], a.add[0], a.del[0], 0])
            .collect();
        &mut many
    };
    let mut reach = start;
    let mut pair = [0u64; 64];
    for_ones(&[start], |p| pair[p] = start);
    let rows = &mut pair[..mutex.len()];
    let few_atoms = rows.len() <= BRANCHLESS_ATOMS;
    let mut version = 0u32;
    loop {
        if let Some(limit) = budget.exceeded() {
            return Err(limit);
        }
        let mut changed = false;
        for (i, set) in sets.iter_mut().enumerate() {
            let [pre, add, del, last_q] = *set;
            if pre & !reach != 0 {
                continue;
            }
            // q: the reachable atoms reachable together with every precondition. Applicable if
            // every precondition pair is reachable, that is (pre ⊆ reach) if pre ⊆ q.
            let mut q = reach;
            if few_atoms {
                for (p, &row) in rows.iter().enumerate() {
                    q &= row | !0u64.wrapping_sub(pre >> p & 1);
                }
            } else {
                for_ones(&[pre], |p| q &= rows[p]);
            }
            // Everything applying it writes follows from q, and rows only grow: with the q
            // of its last application it would write nothing new (the word loop's version
            // test, without versions to keep).
            if applied[i] != 0 && q == last_q {
                continue;
            }
            if pre & !q != 0 {
                continue;
            }
            version += 1;
            applied[i] = version;
            set[3] = q;
            // What can still hold after the action.
            q = (q & !del & !add) | add;
            if add & !reach != 0 {
                reach |= add;
                changed = true;
            }
            // Row p gets q for every p it adds, and (the matrix being symmetric) row r gets
            // add for every r in q.
            if few_atoms {
                // Every row visited, without a test: loops over the ones of add and of each
                // row's new bits end at a different length each time, a mispredicted branch,
                // which on a tiny task cost more time than visiting the few rows.
                let mut grew = 0u64;
                for (r, row) in rows.iter_mut().enumerate() {
                    let upd = (add & 0u64.wrapping_sub(q >> r & 1))
                        | (q & 0u64.wrapping_sub(add >> r & 1));
                    grew |= upd & !*row;
                    *row |= upd;
                }
                changed |= grew != 0;
            } else {
                for_ones(&[add], |p| {
                    let fresh = q & !rows[p];
                    rows[p] |= q;
                    if fresh != 0 {
                        changed = true;
                        for_ones(&[fresh], |r| rows[r] |= 1 << p);
                    }
                });
            }
        }
        if !changed {
            break;
        }
    }
    for (p, (row, &pairs)) in mutex.iter_mut().zip(rows.iter()).enumerate() {
        // Unreachable atoms keep their zero row.
        *row = reach & !pairs & !(1 << p) & 0u64.wrapping_sub(reach >> p & 1);
    }
    Ok(reach)
}

/// Atoms up to which the one-word h² updates every pair row per applied action instead of
/// walking the added atoms and new pairs.
const BRANCHLESS_ATOMS: usize = 32;

/// h¹ alone: atoms reachable ignoring deletes and negative preconditions.
#[inline(never)]
/// `reach` starts as the start state; `executable` all zero.
fn reach_h1(actions: &[FastAction], reach: &mut [u64], executable: &mut [u32]) {
    loop {
        let mut changed = false;
        for (i, a) in actions.iter().enumerate() {
            if executable[i] != 0 || a.pre_pos.iter().zip(reach.iter()).any(|(p, r)| p & !r != 0) {
                continue;
            }
            executable[i] = 1;
            for (r, x) in reach.iter_mut().zip(&a.add) {
                changed |= x & !*r != 0;
                *r |= x;
            }
        }
        if !changed {
            return;
        }
    }
}

/// h_max from the start: cost of an atom = cheapest action adding it plus the costliest of that
/// action's preconditions. Admissible and consistent for the backward search.
/// Sums are clipped below `u64::MAX` (which means "unreachable"); a clipped value is below the
/// true cost, so the estimate stays admissible.
#[inline(never)]
pub(crate) fn h_max(
    actions: &[FastAction],
    start: &[u64],
    n: usize,
    budget: &Budget,
    h: &mut Vec<u64>,
) -> Result<(), Limit> {
    h.clear();
    h.resize(n, u64::MAX);
    for p in ones(start) {
        h[p] = 0;
    }
    loop {
        if let Some(limit) = budget.exceeded() {
            return Err(limit);
        }
        let mut changed = false;
        for a in actions {
            let mut base = 0u64;
            let mut ok = true;
            for p in ones(&a.pre_pos) {
                if h[p] == u64::MAX {
                    ok = false;
                    break;
                }
                base = base.max(h[p]);
            }
            if !ok {
                continue;
            }
            let c = base.saturating_add(a.cost).min(u64::MAX - 1);
            for p in ones(&a.add) {
                if c < h[p] {
                    h[p] = c;
                    changed = true;
                }
            }
        }
        if !changed {
            return Ok(());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The action with its sets written in `words` words (atoms < 64, so only word 0 is used).
    fn action(pre: u64, add: u64, del: u64, words: usize) -> FastAction {
        let w = |x: u64| {
            let mut v: Words = smallvec::smallvec![0; words];
            v[0] = x;
            v
        };
        FastAction {
            pre_pos: w(pre),
            pre_neg: w(0),
            add: w(add),
            del: w(del),
            cost: 1,
        }
    }

    /// The one-word path computes the general word loop's fixpoint: the same reachable atoms,
    /// mutex rows and applied-or-not actions, on random tasks of up to 64 atoms.
    #[test]
    fn the_one_word_path_agrees_with_the_word_loop() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let budget = Budget::new(None, None);
        for _ in 0..300 {
            let n = rng.gen_range(1..=64usize);
            let mask = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
            let sparse = |rng: &mut ChaCha8Rng| {
                rng.gen::<u64>() & rng.gen::<u64>() & rng.gen::<u64>() & mask
            };
            let start = sparse(&mut rng);
            let specs: Vec<(u64, u64, u64)> = (0..rng.gen_range(0..40))
                .map(|_| (sparse(&mut rng), sparse(&mut rng), sparse(&mut rng)))
                .collect();
            let run = |words: usize| {
                let actions: Vec<FastAction> = specs
                    .iter()
                    .map(|&(p, a, d)| action(p, a, d, words))
                    .collect();
                let mut start_words = vec![0u64; words];
                start_words[0] = start;
                let (mut reach, mut mutex, mut applied) = (Vec::new(), None, Vec::new());
                let out = ReachOut {
                    reach: &mut reach,
                    mutex: &mut mutex,
                    applied: &mut applied,
                };
                reachability(&actions, &start_words, n, words, true, &budget, out).unwrap();
                let mutex = mutex.expect("pairs were asked for");
                let rows: Vec<u64> = (0..n).map(|p| mutex.row(p)[0]).collect();
                let ran: Vec<bool> = applied.iter().map(|&v| v != 0).collect();
                (reach[0], rows, ran)
            };
            assert_eq!(
                run(1),
                run(2),
                "n = {n}, start = {start:#x}, actions = {specs:?}"
            );
        }
    }
}
