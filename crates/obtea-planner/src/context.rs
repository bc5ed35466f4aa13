//! What the search precomputes once per (scenario, start state): which actions achieve which
//! literals, which atoms and atom pairs any reachable state can contain (h¹/h² reachability),
//! and h_max costs for the A* variant. All of it is sound: it only ever rules out conditions no
//! state reachable from the start satisfies, so optimal costs are kept. The per-goal analyses
//! check the call's deadline as they go (a goal with many sub-goals analyses each of them).

use crate::analysis::reach::{h_max, reachability, FastAction, ReachOut};
use crate::bits::{for_atoms, for_ones, ones, set, Achievers, Atoms, BitRows, Words};
use crate::budget::Budget;
use crate::types::Limit;
use obtea_scenario::{ActionId, Scenario, State};

/// The search's view of a problem: only the atoms relevant to the goal (renumbered densely)
/// and the executable actions that achieve them, as word slices, with h¹/h² reachability and
/// h_max from the start over those atoms.
#[derive(Clone, Default)]
pub(crate) struct Projection {
    pub words: usize,
    /// Compact atom → scenario atom (ascending).
    pub atoms: Vec<u32>,
    /// Compact action → scenario action.
    pub action_ids: Vec<ActionId>,
    pub actions: Vec<FastAction>,
    /// Compact actions that add / delete a compact atom.
    pub adders: Achievers,
    pub deleters: Achievers,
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
    /// Built over a whole tiny scenario for a backward search, not over the goal's relevant
    /// atoms and actions: a forward search, which applies every action, must not run on it
    /// (the search re-plans on the relevant projection if it would switch).
    pub whole: bool,
    /// The reachability pass's per-action versions: kept only as a buffer to reuse.
    applied: Vec<u32>,
}

/// A projection for one search: the context's shared one, or one built for the goal, whose
/// buffers go back to a per-thread spare when the search drops it, for the next goal of the
/// thread to fill (unless they grew past [`RETAIN_BYTES`]).
pub(crate) struct ProjectionRef<'a>(Held<'a>);

enum Held<'a> {
    Shared(&'a Projection),
    /// Boxed, and the box is the spare reused: no move of the whole projection either.
    Owned(Box<Projection>),
    Gone,
}

/// Largest projection (bytes) whose buffers a thread keeps for its next analysis.
const RETAIN_BYTES: usize = 256 << 10;

thread_local! {
    static SPARE: std::cell::Cell<Option<Box<Projection>>> = const { std::cell::Cell::new(None) };
}

impl ProjectionRef<'_> {
    /// Bytes held for this search alone (a shared projection outlives the call: 0).
    pub fn owned_bytes(&self) -> usize {
        match &self.0 {
            Held::Owned(p) => p.bytes(),
            _ => 0,
        }
    }

    pub fn into_owned(mut self) -> Projection {
        match std::mem::replace(&mut self.0, Held::Gone) {
            Held::Shared(p) => p.clone(),
            Held::Owned(p) => *p,
            Held::Gone => unreachable!("only taken here and on drop"),
        }
    }
}

impl std::ops::Deref for ProjectionRef<'_> {
    type Target = Projection;
    fn deref(&self) -> &Projection {
        match &self.0 {
            Held::Shared(p) => p,
            Held::Owned(p) => p,
            Held::Gone => unreachable!("only taken on drop"),
        }
    }
}

impl Drop for ProjectionRef<'_> {
    fn drop(&mut self) {
        if let Held::Owned(p) = std::mem::replace(&mut self.0, Held::Gone) {
            if p.bytes() <= RETAIN_BYTES {
                SPARE.set(Some(p));
            }
        }
    }
}

/// Largest projection for which the dense h² matrix is built (n² bits: 8 MiB at most).
const MAX_MUTEX_ATOMS: usize = 8192;
/// Scenarios of at most this many atoms and actions are analysed whole for each goal instead of
/// by relevance: one word per set, and (measured on the random (1,10,20,0) setting: 10 atoms,
/// 20 actions, ~17 of them relevant) relevance cost more than projecting the few actions it
/// leaves out.
const WHOLE_MAX_ATOMS: usize = 64;
const WHOLE_MAX_ACTIONS: usize = 64;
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
    /// `whole_ok`: a tiny scenario may be analysed whole instead (see [`Projection::whole`];
    /// only for a backward search, which reads nothing of the actions the goal cannot use).
    pub(crate) fn projection_for(
        &self,
        sc: &Scenario,
        goal: &obtea_scenario::Condition,
        with_hmax: bool,
        whole_ok: bool,
        budget: &Budget,
    ) -> Result<ProjectionRef<'_>, Limit> {
        if let Some(p) = &self.shared {
            return Ok(ProjectionRef(Held::Shared(p)));
        }
        let mut p = SPARE.take().unwrap_or_default();
        p.whole =
            whole_ok && sc.n_atoms() <= WHOLE_MAX_ATOMS && sc.actions.len() <= WHOLE_MAX_ACTIONS;
        if p.whole {
            // A tiny scenario: analysing all of it costs less than finding what the goal needs.
            // The backward search reads the same: every achiever of an atom a condition
            // requires true (or false) is relevant, as are its preconditions, so the
            // candidates, the h¹/h² and h_max values on those atoms and hence the trees are
            // the same; the other atoms and actions are never read. Only the refusal of a too
            // costly action depends on relevance, so a scenario with one takes that path.
            p.atoms.clear();
            p.atoms.extend(0..sc.n_atoms() as u32);
            p.action_ids.clear();
            p.action_ids.extend(0..sc.actions.len() as ActionId);
            p.analyse(sc, &self.start, with_hmax, budget)?;
            if p.too_costly.is_none() {
                return Ok(ProjectionRef(Held::Owned(p)));
            }
            p.whole = false;
        }
        self.relevant_into(sc, goal, &mut p.atoms, &mut p.action_ids);
        if let Some(limit) = budget.exceeded() {
            return Err(limit);
        }
        p.analyse(sc, &self.start, with_hmax, budget)?;
        Ok(ProjectionRef(Held::Owned(p)))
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
        let (mut atoms, mut acts) = (Vec::new(), Vec::new());
        self.relevant_into(sc, goal, &mut atoms, &mut acts);
        (atoms, acts)
    }

    /// [`PlanningContext::relevant`] into the given (reused) vectors.
    fn relevant_into(
        &self,
        sc: &Scenario,
        goal: &obtea_scenario::Condition,
        atoms: &mut Vec<u32>,
        acts: &mut Vec<ActionId>,
    ) {
        atoms.clear();
        acts.clear();
        let mut marks = MARKS.take();
        let stamp = marks.next_stamp(2 * self.n_atoms, sc.actions.len());
        let Marks {
            lit, act, stack, ..
        } = &mut marks;
        // Literal ids: 2p = "p true", 2p + 1 = "p false". Atoms and actions are listed as first
        // met and sorted at the end: no pass over the whole scenario per goal.
        let mut visit = |l: usize, stack: &mut Vec<usize>| {
            if lit[l] != stamp {
                lit[l] = stamp;
                stack.push(l);
                if lit[l ^ 1] != stamp {
                    atoms.push((l / 2) as u32);
                }
            }
        };
        for_atoms(&goal.pos, |p| visit(2 * p, stack));
        for_atoms(&goal.neg, |p| visit(2 * p + 1, stack));
        while let Some(l) = stack.pop() {
            let p = l / 2;
            let achievers = if l % 2 == 0 {
                sc.adders(p as u32)
            } else {
                sc.deleters(p as u32)
            };
            for &a in achievers {
                if std::mem::replace(&mut act[a as usize], stamp) == stamp {
                    continue;
                }
                acts.push(a);
                let pre = &sc.actions[a as usize].pre;
                for_atoms(&pre.pos, |q| visit(2 * q, stack));
                for_atoms(&pre.neg, |q| visit(2 * q + 1, stack));
            }
        }
        // Sorted: by a scan of the marks when that is cheaper than sorting what was met
        // (small or densely relevant scenarios), else by a sort. Either gives the same list.
        if scan_beats_sort(self.n_atoms, atoms.len()) {
            atoms.clear();
            atoms.extend(
                (0..self.n_atoms as u32)
                    .filter(|&p| lit[2 * p as usize] == stamp || lit[2 * p as usize + 1] == stamp),
            );
        } else {
            atoms.sort_unstable();
        }
        let n_actions = sc.actions.len();
        if scan_beats_sort(n_actions, acts.len()) {
            acts.clear();
            acts.extend((0..n_actions as ActionId).filter(|&a| act[a as usize] == stamp));
        } else {
            acts.sort_unstable();
        }
        MARKS.set(marks);
    }

    /// Ground actions that can ever run from the start, when the scenario is small enough for
    /// a shared projection (else `None`: large scenarios are only analysed per goal).
    pub fn executable_actions(&self) -> Option<usize> {
        self.shared.as_ref().map(|p| p.actions.len())
    }
}

/// Whether listing `k` marked items of `n` by a scan over all `n` marks is cheaper than
/// sorting the `k` (about `k log₂ k` comparisons, each a few times a mark test).
fn scan_beats_sort(n: usize, k: usize) -> bool {
    n <= 4 * k * (usize::BITS - k.leading_zeros()) as usize
}

/// The scenario's atoms `bits` (a state's bitset or an action's list) over a projection whose
/// `index` maps scenario atoms to compact ones (`u32::MAX`: not in it). Built in a local
/// buffer for one or two words: no heap and no per-bit bounds checks through the vector.
#[inline(always)]
fn project_on(bits: &impl Atoms, index: impl Fn(usize) -> u32, words: usize) -> Words {
    if words == 1 {
        // `c < 64` also rules out `u32::MAX`: a one-word projection has fewer atoms.
        let mut x = 0u64;
        for_atoms(bits, |p| {
            let c = index(p);
            if c < 64 {
                x |= 1 << c;
            }
        });
        return Words::from_buf_and_len([x, 0], 1);
    }
    if words == 2 {
        let mut buf = [0u64; 2];
        for_atoms(bits, |p| {
            let c = index(p);
            if c < 128 {
                buf[(c / 64) as usize & 1] |= 1 << (c % 64);
            }
        });
        return Words::from_buf_and_len(buf, 2);
    }
    let mut v = Words::from_elem(0, words);
    for_atoms(bits, |p| {
        let c = index(p);
        if c != u32::MAX {
            set(&mut v, c as usize);
        }
    });
    v
}

/// Per-thread marks reused by every analysis of the thread: the relevance stamps (so no
/// per-goal vector over all literals and actions is zeroed) and the scenario → projection atom
/// index (kept all `u32::MAX` between uses). Taken out for the analysis and put back, so a
/// nested use only finds an empty one.
#[derive(Default)]
struct Marks {
    lit: Vec<u32>,
    act: Vec<u32>,
    stamp: u32,
    stack: Vec<usize>,
    index: Vec<u32>,
}

thread_local! {
    static MARKS: std::cell::Cell<Marks> = std::cell::Cell::new(Marks::default());
}

impl Marks {
    /// A fresh stamp, with room for `lits` literals and `acts` actions.
    fn next_stamp(&mut self, lits: usize, acts: usize) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            // Wrapped: old marks could equal new stamps.
            self.lit.fill(0);
            self.act.fill(0);
            self.stamp = 1;
        }
        if self.lit.len() < lits {
            self.lit.resize(lits, 0);
        }
        if self.act.len() < acts {
            self.act.resize(acts, 0);
        }
        self.stack.clear();
        self.stamp
    }

    /// The index with `atoms[c] ↦ c`, over `n` scenario atoms.
    fn index_of(&mut self, n: usize, atoms: &[u32]) -> &[u32] {
        if self.index.len() < n {
            self.index.resize(n, u32::MAX);
        }
        for (c, &p) in atoms.iter().enumerate() {
            self.index[p as usize] = c as u32;
        }
        &self.index[..n]
    }

    fn clear_index(&mut self, atoms: &[u32]) {
        for &p in atoms {
            self.index[p as usize] = u32::MAX;
        }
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
        let mut p = Projection {
            atoms,
            action_ids: acts,
            ..Default::default()
        };
        p.analyse(sc, start, with_hmax, budget)?;
        Ok(p)
    }

    /// Fills the projection onto `self.atoms` (ascending) and `self.action_ids` in the buffers
    /// it has, with h_max only when `with_hmax`; drops the actions that can never execute.
    fn analyse(
        &mut self,
        sc: &Scenario,
        start: &fixedbitset::FixedBitSet,
        with_hmax: bool,
        budget: &Budget,
    ) -> Result<(), Limit> {
        let m = self.atoms.len();
        let words = m.div_ceil(64).max(1);
        self.words = words;
        self.start.clear();
        self.actions.clear();
        if m == sc.n_atoms() {
            // Every atom is relevant: compact atoms are scenario atoms.
            self.fill_actions(sc, start, |p| p as u32);
        } else {
            let mut marks = MARKS.take();
            let index = marks.index_of(sc.n_atoms(), &self.atoms);
            self.fill_actions(sc, start, |p| index[p]);
            marks.clear_index(&self.atoms);
            MARKS.set(marks);
        }
        let out = ReachOut {
            reach: &mut self.reachable,
            mutex: &mut self.mutex,
            applied: &mut self.applied,
        };
        let pairs = m <= MAX_MUTEX_ATOMS;
        reachability(&self.actions, &self.start, m, words, pairs, budget, out)?;
        if with_hmax {
            h_max(&self.actions, &self.start, m, budget, &mut self.hmax)?;
        } else {
            self.hmax.clear();
        }
        // Keep executable actions only: the others' preconditions never hold together.
        let mut ok = self.applied.iter().map(|&e| e != 0);
        self.action_ids.retain(|_| ok.next() == Some(true));
        let mut ok = self.applied.iter().map(|&e| e != 0);
        self.actions.retain(|_| ok.next() == Some(true));
        self.too_costly = self
            .action_ids
            .iter()
            .zip(&self.actions)
            .find(|(_, a)| a.cost > obtea_scenario::MAX_ACTION_COST)
            .map(|(&id, _)| id);
        let actions = &self.actions;
        self.adders
            .fill(m, words, actions.len(), actions.iter().map(|a| &a.add[..]));
        self.deleters
            .fill(m, words, actions.len(), actions.iter().map(|a| &a.del[..]));
        Ok(())
    }

    /// The start state and the actions over the projection, `index` mapping scenario atoms to
    /// compact ones (`u32::MAX`: not in it).
    fn fill_actions(
        &mut self,
        sc: &Scenario,
        start: &fixedbitset::FixedBitSet,
        index: impl Fn(usize) -> u32 + Copy,
    ) {
        let words = self.words;
        self.start
            .extend_from_slice(&project_on(start, index, words));
        if words == 1 {
            // One word: `project_on` inlined with the word count known, each set a scalar.
            self.push_actions(sc, |atoms| project_on(atoms, index, 1));
        } else {
            self.push_actions(sc, |atoms| project_on(atoms, index, words));
        }
    }

    /// The projection's actions, each set projected by `project`.
    #[inline(always)]
    fn push_actions(&mut self, sc: &Scenario, project: impl Fn(&obtea_scenario::AtomSet) -> Words) {
        self.actions.extend(self.action_ids.iter().map(|&a| {
            let a = &sc.actions[a as usize];
            FastAction {
                pre_pos: project(&a.pre.pos),
                pre_neg: project(&a.pre.neg),
                add: project(&a.add),
                del: project(&a.del),
                cost: a.cost,
            }
        }));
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
        // Atoms 0..m ascending and distinct, the last m - 1: compact atoms are scenario atoms.
        let m = self.atoms.len();
        let all = m > 0 && self.atoms[m - 1] as usize == m - 1;
        for (half, bits) in [(0, &c.pos), (w, &c.neg)] {
            for p in bits.ones() {
                let k = if all {
                    (p < m).then_some(p)?
                } else {
                    self.atoms.binary_search(&(p as u32)).ok()?
                };
                out[half + k / 64] |= 1 << (k % 64);
            }
        }
        Some(out)
    }

    /// Whether some reachable state could satisfy the positive part `pos` (h¹, h² tests).
    #[inline]
    pub fn pos_possible(&self, pos: &[u64]) -> bool {
        if let ([x], [r], Some(mutex)) = (pos, &self.reachable[..], &self.mutex) {
            // One word: scalar tests, each mutex row one word.
            let x = *x;
            let mut ok = x & !r == 0;
            for_ones(&[x], |p| ok &= mutex.data[p] & x == 0);
            return ok;
        }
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
