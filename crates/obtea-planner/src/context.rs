//! What the search precomputes once per (scenario, start state): which actions achieve which
//! literals, which atoms and atom pairs any reachable state can contain (h¹/h² reachability),
//! and h_max costs for the A* variant. All of it is sound: it only ever rules out conditions no
//! state reachable from the start satisfies, so optimal costs are kept. The per-goal analyses
//! check the call's deadline as they go (a goal with many sub-goals analyses each of them).

use crate::bits::{for_atoms, for_ones, get, set, Atoms, BitRows, IdLists, Words};
use crate::budget::Budget;
// The searches and LM-cut import `ones` from here.
pub(crate) use crate::bits::ones;
use crate::Limit;
use obtea_scenario::{ActionId, Scenario, State};

/// A ground action as word slices (pre+, pre−, add, del), for the hot loop.
#[derive(Clone, Debug)]
pub(crate) struct FastAction {
    pub pre_pos: Words,
    pub pre_neg: Words,
    pub add: Words,
    pub del: Words,
    pub cost: u64,
}

/// The search's view of a problem: only the atoms relevant to the goal (renumbered densely)
/// and the executable actions that achieve them, as word slices, with h¹/h² reachability and
/// h_max from the start over those atoms.
#[derive(Clone)]
pub(crate) struct Projection {
    pub words: usize,
    /// Compact atom → scenario atom (ascending).
    pub atoms: Vec<u32>,
    /// Compact action → scenario action.
    pub action_ids: Vec<ActionId>,
    pub actions: Vec<FastAction>,
    /// Compact actions that add / delete a compact atom.
    pub adders: IdLists,
    pub deleters: IdLists,
    /// Atoms true in some reachable state (h¹).
    pub reachable: Vec<u64>,
    /// Row p: atoms never true together with p in a reachable state (h²); `None` when the
    /// projection is too large for a dense pair matrix.
    pub mutex: Option<BitRows>,
    /// h_max from the start (u64::MAX: unreachable); empty when the projection was built
    /// without it (only the A* variant reads it).
    pub hmax: Vec<u64>,
    pub start: Vec<u64>,
    /// The first executable action (scenario id) costing more than `MAX_ACTION_COST`.
    pub too_costly: Option<ActionId>,
}

/// Largest projection for which the dense h² matrix is built (n² bits: 8 MiB at most).
const MAX_MUTEX_ATOMS: usize = 8192;
/// Scenarios up to this many atoms get one shared projection over all atoms.
const MAX_SHARED_ATOMS: usize = 4096;

/// Precomputed per (scenario, start state). Reuse it to plan many goals from the same start.
pub struct PlanningContext {
    n_atoms: usize,
    start: fixedbitset::FixedBitSet,
    /// The projection onto every atom, for scenarios small enough to share one.
    shared: Option<Projection>,
}

impl PlanningContext {
    /// For planning many goals: analyses the whole scenario once (when it has at most 4096
    /// atoms; larger ones are analysed per goal).
    pub fn new(sc: &Scenario, start: &State) -> Self {
        Self::build(sc, start, sc.n_atoms() <= MAX_SHARED_ATOMS)
    }

    /// For planning one goal: analyses only the atoms and actions relevant to each goal, which
    /// is much cheaper than the whole scenario when the goal is small.
    pub fn per_goal(sc: &Scenario, start: &State) -> Self {
        Self::build(sc, start, false)
    }

    fn build(sc: &Scenario, start: &State, shared: bool) -> Self {
        let n = sc.n_atoms();
        let mut ctx = PlanningContext {
            n_atoms: n,
            start: start.0.clone(),
            shared: None,
        };
        if shared {
            let all: Vec<u32> = (0..n as u32).collect();
            let acts: Vec<ActionId> = (0..sc.actions.len() as ActionId).collect();
            let unlimited = Budget::new(None, None);
            ctx.shared = Projection::new(sc, &ctx.start, all, acts, true, &unlimited).ok();
        }
        ctx
    }

    pub fn n_atoms(&self) -> usize {
        self.n_atoms
    }

    /// The projection a search for `goal` uses: the shared one, or one over the atoms relevant
    /// to `goal`. Conditions the search builds never contain other atoms, so nothing is lost.
    /// Errs with the limit the call's `budget` hit while the projection was being analysed.
    /// A per-goal projection gets h_max only `with_hmax` (the shared one always has it).
    pub(crate) fn projection_for(
        &self,
        sc: &Scenario,
        goal: &obtea_scenario::Condition,
        with_hmax: bool,
        budget: &Budget,
    ) -> Result<std::borrow::Cow<'_, Projection>, Limit> {
        if let Some(p) = &self.shared {
            return Ok(std::borrow::Cow::Borrowed(p));
        }
        let (atoms, acts) = self.relevant(sc, goal);
        if let Some(limit) = budget.exceeded() {
            return Err(limit);
        }
        Projection::new(sc, &self.start, atoms, acts, with_hmax, budget)
            .map(std::borrow::Cow::Owned)
    }

    /// Backward relevance, by polarity: an atom the goal needs true is achieved only by actions
    /// that add it, one it needs false only by actions that delete it; a relevant action makes
    /// its preconditions relevant (positive ones as true, negative ones as false), to a
    /// fixpoint. The search regresses only through such actions and only ever builds
    /// conditions over these atoms. Returns relevant atoms and actions, sorted.
    pub fn relevant(
        &self,
        sc: &Scenario,
        goal: &obtea_scenario::Condition,
    ) -> (Vec<u32>, Vec<ActionId>) {
        // Literal ids: 2p = "p true", 2p + 1 = "p false".
        let mut seen_lit = vec![false; 2 * self.n_atoms];
        let mut act_seen = vec![false; sc.actions.len()];
        let mut stack: Vec<usize> = Vec::with_capacity(2 * self.n_atoms.min(64));
        let mut n_lits = 0;
        let mut visit = |l: usize, stack: &mut Vec<usize>| {
            if !std::mem::replace(&mut seen_lit[l], true) {
                stack.push(l);
                n_lits += 1;
            }
        };
        for_atoms(&goal.pos, |p| visit(2 * p, &mut stack));
        for_atoms(&goal.neg, |p| visit(2 * p + 1, &mut stack));
        let mut n_acts = 0;
        while let Some(l) = stack.pop() {
            let p = l / 2;
            let achievers = if l % 2 == 0 {
                sc.adders(p as u32)
            } else {
                sc.deleters(p as u32)
            };
            for &a in achievers {
                if std::mem::replace(&mut act_seen[a as usize], true) {
                    continue;
                }
                n_acts += 1;
                let act = &sc.actions[a as usize];
                for_atoms(&act.pre.pos, |q| visit(2 * q, &mut stack));
                for_atoms(&act.pre.neg, |q| visit(2 * q + 1, &mut stack));
            }
        }
        let mut atoms = Vec::with_capacity(self.n_atoms.min(n_lits));
        atoms.extend(
            (0..self.n_atoms as u32)
                .filter(|&p| seen_lit[2 * p as usize] || seen_lit[2 * p as usize + 1]),
        );
        let mut acts = Vec::with_capacity(n_acts);
        acts.extend((0..sc.actions.len() as ActionId).filter(|&a| act_seen[a as usize]));
        (atoms, acts)
    }

    /// Ground actions that can ever run from the start, when the scenario is small enough for
    /// a shared projection (else `None`: large scenarios are only analysed per goal).
    pub fn executable_actions(&self) -> Option<usize> {
        self.shared.as_ref().map(|p| p.actions.len())
    }
}

impl Projection {
    /// The projection onto `atoms` (ascending) and `acts`, with h_max only when `with_hmax`.
    fn new(
        sc: &Scenario,
        start: &fixedbitset::FixedBitSet,
        atoms: Vec<u32>,
        acts: Vec<ActionId>,
        with_hmax: bool,
        budget: &Budget,
    ) -> Result<Self, Limit> {
        let m = atoms.len();
        let words = m.div_ceil(64).max(1);
        let mut index = vec![u32::MAX; sc.n_atoms()];
        for (c, &p) in atoms.iter().enumerate() {
            index[p as usize] = c as u32;
        }
        // The scenario's atoms `bits` (a state's bitset or an action's list) over the projection.
        fn project_on(bits: &impl Atoms, index: &[u32], words: usize) -> Words {
            let mut v = Words::from_elem(0, words);
            for_atoms(bits, |p| {
                let c = index[p];
                if c != u32::MAX {
                    set(&mut v, c as usize);
                }
            });
            v
        }
        let project = |atoms: &obtea_scenario::AtomSet| project_on(atoms, &index, words);
        let start_w = project_on(start, &index, words).into_vec();
        let all: Vec<FastAction> = acts
            .iter()
            .map(|&a| {
                let a = &sc.actions[a as usize];
                FastAction {
                    pre_pos: project(&a.pre.pos),
                    pre_neg: project(&a.pre.neg),
                    add: project(&a.add),
                    del: project(&a.del),
                    cost: a.cost,
                }
            })
            .collect();
        drop(index);
        let (reachable, mutex, executable) =
            reachability(&all, &start_w, m, words, m <= MAX_MUTEX_ATOMS, budget)?;
        let hmax = if with_hmax {
            h_max(&all, &start_w, m, budget)?
        } else {
            Vec::new()
        };
        // Keep executable actions only: the others' preconditions never hold together.
        let kept = executable.iter().filter(|&&ok| ok).count();
        let mut action_ids = Vec::with_capacity(kept);
        let mut actions = Vec::with_capacity(kept);
        for ((a, fast), ok) in acts.iter().zip(all).zip(&executable) {
            if *ok {
                action_ids.push(*a);
                actions.push(fast);
            }
        }
        let too_costly = action_ids
            .iter()
            .zip(&actions)
            .find(|(_, a)| a.cost > obtea_scenario::MAX_ACTION_COST)
            .map(|(&id, _)| id);
        let adders = IdLists::inverse(m, actions.iter().map(|a| &a.add[..]));
        let deleters = IdLists::inverse(m, actions.iter().map(|a| &a.del[..]));
        Ok(Projection {
            words,
            atoms,
            action_ids,
            actions,
            adders,
            deleters,
            reachable,
            mutex,
            hmax,
            start: start_w,
            too_costly,
        })
    }

    /// Approximate bytes held.
    pub fn bytes(&self) -> usize {
        self.atoms.capacity() * 4
            + self.action_ids.capacity() * 4
            + self.actions.len() * (4 * (24 + self.words * 8) + 8)
            + self.adders.bytes()
            + self.deleters.bytes()
            + self.mutex.as_ref().map_or(0, |m| m.data.capacity() * 8)
            + self.hmax.capacity() * 8
            + (self.reachable.capacity() + self.start.capacity()) * 8
    }

    /// Compact word form (required-true words, then required-false words) of a scenario
    /// condition, or `None` if it uses an atom outside the projection.
    pub fn project(&self, c: &obtea_scenario::Condition) -> Option<Vec<u64>> {
        let w = self.words;
        let mut out = vec![0u64; 2 * w];
        for (half, bits) in [(0, &c.pos), (w, &c.neg)] {
            for p in bits.ones() {
                let k = self.atoms.binary_search(&(p as u32)).ok()?;
                out[half + k / 64] |= 1 << (k % 64);
            }
        }
        Some(out)
    }

    /// Whether some reachable state could satisfy the positive part `pos` (h¹, h² tests).
    #[inline]
    pub fn pos_possible(&self, pos: &[u64]) -> bool {
        for (w, &x) in pos.iter().enumerate() {
            if x & !self.reachable[w] != 0 {
                return false;
            }
        }
        if let Some(mutex) = &self.mutex {
            for p in ones(pos) {
                let row = mutex.row(p);
                if row.iter().zip(pos).any(|(m, x)| m & x != 0) {
                    return false;
                }
            }
        }
        true
    }

    /// h_max of a condition: the costliest of its positive atoms to reach from the start
    /// (the projection must have been built with h_max).
    #[inline]
    pub fn h(&self, pos: &[u64]) -> u64 {
        ones(pos).map(|p| self.hmax[p]).max().unwrap_or(0)
    }
}

/// Reachable atoms, mutex rows (`None` without h²) and which actions can ever execute.
type Reachability = (Vec<u64>, Option<BitRows>, Vec<bool>);

/// h¹ and h² reachability (Haslum & Geffner), ignoring negative preconditions, which only
/// over-approximates what is reachable and so keeps every conclusion sound. Returns the
/// reachable atoms, the mutex rows, and which actions can ever execute.
#[inline(never)]
fn reachability(
    actions: &[FastAction],
    start: &[u64],
    n: usize,
    words: usize,
    pairs: bool,
    budget: &Budget,
) -> Result<Reachability, Limit> {
    if !pairs {
        let (reach, executable) = reach_h1(actions, start);
        return Ok((reach, None, executable));
    }
    let mut reach = start.to_vec();
    let mut pair = BitRows::new(n, words);
    for p in ones(start) {
        pair.row_mut(p).copy_from_slice(start);
    }
    let mut executable = vec![false; actions.len()];
    let mut q = vec![0u64; words];
    let mut fresh = vec![0u64; words];
    // Versions, so that a pass skips an action none of whose inputs (the reachable atoms and
    // the pair rows of its preconditions) changed since it was last applied: applying it again
    // could write nothing new. The fixpoint is the same; the last passes get cheap.
    let mut version = 0u32;
    let mut reach_version = 0u32;
    let mut row_version = vec![0u32; n];
    let mut applied = vec![0u32; actions.len()];
    loop {
        if let Some(limit) = budget.exceeded() {
            return Err(limit);
        }
        let mut changed = false;
        for (i, a) in actions.iter().enumerate() {
            // Plain slices: one look at where each set lives, then word loops.
            let (pre, add, del) = (a.pre_pos.as_slice(), a.add.as_slice(), a.del.as_slice());
            if executable[i] && reach_version < applied[i] && {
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
            executable[i] = true;
            version += 1;
            applied[i] = version;
            // Atoms that can still hold after the action: reachable together with all of pre,
            // and neither deleted nor added by it.
            q.copy_from_slice(&reach);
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
                if !get(&reach, p) {
                    set(&mut reach, p);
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
        let reachable = get(&reach, p);
        let row = mutex.row_mut(p);
        if !reachable {
            row.fill(0);
            continue;
        }
        for (rw, &r) in row.iter_mut().zip(&reach) {
            *rw = r & !*rw;
        }
        row[p / 64] &= !(1 << (p % 64));
    }
    Ok((reach, Some(mutex), executable))
}

/// h¹ alone: atoms reachable ignoring deletes and negative preconditions.
#[inline(never)]
fn reach_h1(actions: &[FastAction], start: &[u64]) -> (Vec<u64>, Vec<bool>) {
    let mut reach = start.to_vec();
    let mut executable = vec![false; actions.len()];
    loop {
        let mut changed = false;
        for (i, a) in actions.iter().enumerate() {
            if executable[i] || a.pre_pos.iter().zip(&reach).any(|(p, r)| p & !r != 0) {
                continue;
            }
            executable[i] = true;
            for (r, x) in reach.iter_mut().zip(&a.add) {
                changed |= x & !*r != 0;
                *r |= x;
            }
        }
        if !changed {
            return (reach, executable);
        }
    }
}

/// h_max from the start: cost of an atom = cheapest action adding it plus the costliest of that
/// action's preconditions. Admissible and consistent for the backward search.
/// Sums are clipped below `u64::MAX` (which means "unreachable"); a clipped value is below the
/// true cost, so the estimate stays admissible.
#[inline(never)]
fn h_max(
    actions: &[FastAction],
    start: &[u64],
    n: usize,
    budget: &Budget,
) -> Result<Vec<u64>, Limit> {
    let mut h = vec![u64::MAX; n];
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
            return Ok(h);
        }
    }
}
