//! Behavior-tree planners: OBTEA (Chen, Cai et al., IJCAI 2024) — a uniform-cost backward
//! expansion over conditions whose tree is optimal and reactive — and its baseline, BT Expansion
//! (Cai et al., AAAI 2021), the same expansion first-in-first-out and blind to costs.
//!
//! For each DNF sub-goal the search pops the cheapest unexpanded condition `c`, appends
//! `Sequence(c, a)` to `Fallback(goal, …)` (with `a` the action that regressed `c`'s parent to
//! `c`), and stops when `c` holds in the start state. Because conditions are appended in
//! ascending cost-to-goal, the first condition that holds in any state is the cheapest way on,
//! and each executed action reaches a condition earlier in the list, so the tree stays on an
//! optimal path and recovers from disturbances. Compaction then factors shared literals out of
//! adjacent sequences without changing behavior; sub-trees are ordered by cost.
//!
//! **Large tasks: the switch to a forward search.** Classical planning tasks have backward
//! spaces far larger than their forward ones. When a sub-goal's backward expansion (OBTEA or its
//! A* variant) passes 4096 conditions (or 3 million units of work: actions tried plus
//! dominance candidates visited) without one holding in the start
//! state, a forward A* search with LM-cut (`astar.rs`, `lmcut.rs`; admissible, with re-opening)
//! finds the optimal cost C* and a plan `a1…ak`. The tree is then the conditions expanded so far
//! plus the regression chain of that plan (`ci = regress(ci+1, ai)`, `ck+1` = the goal), each
//! labelled with its chain's cost, sorted stably by that label. The invariants still hold:
//! (1) *reactive on each condition*: every condition came from a regression step whose parent
//! is in the list with a label no higher, placed before it (stable sort; within the backward
//! part and within the chain the parent precedes the child), so executing its action where it
//! holds makes an earlier condition hold, and from any state the first holding condition has a
//! label at least the cost actually paid; (2) *optimal from the start*: `c1` holds in the start
//! state with label C*, so the tree pays at most C*, and no plan is cheaper;
//! (3) *ascending cost-to-goal*: the sort. Trees that finish before the switch are exactly the
//! backward ones (every BTPG benchmark goal does).
//!
//! **Forward first: `Algorithm::ObteaForward`.** The same forward search run at once, with the
//! goal as the only backward condition: the tree is the goal plus the optimal plan's regression
//! chain, so (1)–(3) hold as above, with fewer conditions to be reactive on. It skips the backward
//! phase before the switch (up to 4096 conditions), which on ms-scale IPC tasks cost more than
//! the forward search itself; its projection keeps the h² analysis, whose never-executable
//! actions it drops (that makes LM-cut stronger on large tasks). It is the default on PDDL input
//! ([`Algorithm::PDDL_DEFAULT`]); the choice is made from the input kind, not fitted to a domain.
//!
//! **Costs and limits.** An action the search may use costing more than
//! [`obtea_scenario::MAX_ACTION_COST`] is refused ([`PlanError::CostTooLarge`]); all sums
//! saturate and a saturated path cost ends with [`PlanError::CostOverflow`], so a costlier tree
//! is never picked by a wrapped sum. The timeout and the memory bound cover the whole call
//! (`budget.rs`): the sub-goal list, per-goal analyses, every search and the trees kept.

mod arena;
mod astar;
mod bits;
mod budget;
mod compact;
mod context;
mod dominance;
mod forward;
mod hashing;
mod landmarks;
mod lmcut;
mod pool;
mod radix;
#[cfg(test)]
mod random_tasks;
mod reach;
mod search;
#[cfg(test)]
mod switch_tests;
#[cfg(test)]
mod whole_tests;

pub use compact::compact;
pub use context::PlanningContext;
pub use forward::{optimal_forward, ForwardOutcome, ForwardResult};
pub use search::regress;

use budget::Budget;
use search::{search_subgoal, SearchOutcome};

use obtea_bt::Node;
use obtea_scenario::{ActionId, Condition, Scenario, State};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Which expansion order to use.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Uniform-cost order: optimal trees.
    #[default]
    Obtea,
    /// First-in-first-out order, costs ignored (the AAAI 2021 baseline): sound, complete, not optimal.
    BtExpansion,
    /// Cost plus an admissible, consistent heuristic (h_max from the start): the same optimal
    /// cost and a valid reactive tree (conditions re-sorted by cost-to-goal), usually with
    /// fewer expansions.
    ObteaAstar,
    /// Forward A* with LM-cut from the start state straight away (no backward phase and none
    /// of the analyses only it needs); the tree is the optimal plan's regression chain: optimal
    /// from the start and reactive on each of its conditions, with fewer conditions than the
    /// backward planners' trees. The default for PDDL input, whose backward spaces are huge.
    ObteaForward,
}

impl Algorithm {
    /// The default on PDDL input (classical planning tasks): forward-first, the fastest of the
    /// optimal planners on the IPC benchmark (docs/performance.md), whose backward spaces
    /// explode. Other input (scenarios, household goals) defaults to [`Algorithm::Obtea`].
    pub const PDDL_DEFAULT: Algorithm = Algorithm::ObteaForward;
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "obtea" => Ok(Algorithm::Obtea),
            "bt-expansion" => Ok(Algorithm::BtExpansion),
            "obtea-astar" => Ok(Algorithm::ObteaAstar),
            "obtea-forward" => Ok(Algorithm::ObteaForward),
            _ => Err(format!(
                "unknown planner `{s}` (choose obtea, obtea-astar, obtea-forward or bt-expansion)"
            )),
        }
    }
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Algorithm::Obtea => "obtea",
            Algorithm::BtExpansion => "bt-expansion",
            Algorithm::ObteaAstar => "obtea-astar",
            Algorithm::ObteaForward => "obtea-forward",
        })
    }
}

/// Default bound on how many successive merges compaction may nest.
pub const DEFAULT_COMPACTION_DEPTH: usize = 4;

/// Default memory bound of one planning call: 4 GiB.
pub const DEFAULT_MAX_MEMORY: usize = 4 << 30;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlannerConfig {
    pub algorithm: Algorithm,
    /// 0 disables compaction.
    pub compaction_depth: usize,
    /// Per sub-goal bound on expanded conditions.
    pub max_expanded: Option<usize>,
    /// Bound on the whole call's wall-clock time.
    pub timeout: Option<Duration>,
    /// Bound on the bytes the whole call may hold: the sub-goal list, every search, the
    /// analyses and the trees kept (approximate, checked every 64 expansions).
    pub max_memory: Option<usize>,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            algorithm: Algorithm::Obtea,
            compaction_depth: DEFAULT_COMPACTION_DEPTH,
            max_expanded: Some(1_000_000),
            timeout: None,
            max_memory: Some(DEFAULT_MAX_MEMORY),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SubgoalStatus {
    /// Already true in the start state: the tree is the goal condition alone.
    AlreadyTrue,
    Planned,
    /// No sequence of actions reaches it from the start state.
    Unreachable,
}

/// What planning one DNF term gave.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SubgoalReport {
    /// Index of the term in the goal's DNF (from 0; messages number sub-goals from 1).
    pub index: usize,
    pub goal: Condition,
    pub status: SubgoalStatus,
    /// Cost of the tree's path from the start state (optimal for OBTEA).
    pub cost: Option<u64>,
    /// The actions that path takes from the start state.
    pub path: Vec<ActionId>,
    pub expanded: usize,
    pub explored: usize,
    /// Approximate peak bytes the search held.
    pub peak_bytes: usize,
    #[serde(serialize_with = "ser_duration")]
    pub time: Duration,
}

/// A planned behavior tree and how it was found.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlanResult {
    /// The planned sub-goals' trees: the one tree when one sub-goal was planned, else a
    /// Fallback over them by cost ([`PlanResult::subgoal_tree`] finds each). Moved here from
    /// the searches, never copied.
    #[serde(skip)]
    pub tree: Node,
    /// The cheapest reachable sub-goal's cost: what executing the tree from the start costs.
    pub cost: u64,
    /// In DNF order.
    pub subgoals: Vec<SubgoalReport>,
    pub expanded: usize,
    pub explored: usize,
    #[serde(serialize_with = "ser_duration")]
    pub time: Duration,
}

impl PlanResult {
    /// The tree of the sub-goal whose report is `subgoals[i]`, if it was planned: part of
    /// [`PlanResult::tree`] (the whole of it when only one sub-goal was planned).
    pub fn subgoal_tree(&self, i: usize) -> Option<&Node> {
        self.subgoals.get(i)?.cost?;
        // The planned sub-goals in the order `plan_subgoals` gives their trees: a stable sort
        // by cost.
        let mut order: Vec<usize> = (0..self.subgoals.len())
            .filter(|&j| self.subgoals[j].cost.is_some())
            .collect();
        order.sort_by_key(|&j| self.subgoals[j].cost);
        let rank = order.iter().position(|&j| j == i)?;
        match &self.tree {
            _ if order.len() == 1 => Some(&self.tree),
            Node::Fallback { children, .. } => children.get(rank),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    Expanded,
    Time,
    Memory,
}

#[derive(Clone, Debug, thiserror::Error)]
pub enum PlanError {
    #[error("no sub-goal is reachable from the start state ({} sub-goal(s) tried)", .subgoals.len())]
    Unreachable { subgoals: Vec<SubgoalReport> },
    #[error("{} limit reached while planning sub-goal {} ({expanded} conditions expanded, {explored} explored, {:.3} s)",
        match limit { Limit::Expanded => "expansion", Limit::Time => "time", Limit::Memory => "memory" }, .subgoal + 1, elapsed.as_secs_f64())]
    LimitReached {
        limit: Limit,
        /// Index (from 0) of the first sub-goal, in DNF order, whose search hit the limit.
        subgoal: usize,
        expanded: usize,
        explored: usize,
        elapsed: Duration,
    },
    #[error("the goal has no sub-goals")]
    EmptyGoal,
    /// An action the search could use costs more than [`obtea_scenario::MAX_ACTION_COST`]:
    /// sums of such costs could overflow, so the planner refuses instead of guessing.
    #[error("action `{action}` costs {cost}, more than the largest action cost the planner accepts ({})", obtea_scenario::MAX_ACTION_COST)]
    CostTooLarge { action: String, cost: u64 },
    /// A path cost of sub-goal `subgoal` (index from 0) reached `u64::MAX`.
    #[error("a path cost of sub-goal {} exceeds {}: the costs are too large to compare", .subgoal + 1, u64::MAX)]
    CostOverflow { subgoal: usize },
}

/// Approximate bytes of a condition (two bitsets).
fn condition_bytes(c: &Condition) -> usize {
    std::mem::size_of::<Condition>() + (c.pos.len() + c.neg.len()).div_ceil(8)
}

/// Charges a found tree to the call's budget: it is kept until the call returns.
fn keep_tree(s: search::SubgoalSearch, budget: &Budget) -> search::SubgoalSearch {
    if let SearchOutcome::Found { tree_bytes, .. } = &s.outcome {
        budget.charge(*tree_bytes);
    }
    s
}

fn ser_duration<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

/// Plans a tree for the disjunction of `subgoals` from `start`.
///
/// Each sub-goal is planned on its own; unreachable ones are reported and left out; the
/// reachable ones' trees are ordered by cost under one Fallback. Errors if none is reachable or
/// a limit is hit (then no tree is returned: a partial search proves nothing about optimality).
pub fn plan(
    sc: &Scenario,
    subgoals: &[Condition],
    start: &State,
    cfg: &PlannerConfig,
) -> Result<PlanResult, PlanError> {
    // The reported time and the timeout cover the whole call, the per-goal analysis included.
    let t0 = Instant::now();
    let ctx = PlanningContext::per_goal(sc, start);
    plan_from(sc, &ctx, subgoals, cfg, search::FORWARD_SWITCH, t0)
}

/// `plan` with a precomputed context, for planning many goals from the same start state.
pub fn plan_with_context(
    sc: &Scenario,
    ctx: &PlanningContext,
    subgoals: &[Condition],
    cfg: &PlannerConfig,
) -> Result<PlanResult, PlanError> {
    plan_subgoals(sc, ctx, subgoals, cfg, search::FORWARD_SWITCH)
}

/// `plan_with_context`, with the forward search taking over after `forward_after` backward
/// expansions (tests force it early to check the combined trees).
pub(crate) fn plan_subgoals(
    sc: &Scenario,
    ctx: &PlanningContext,
    subgoals: &[Condition],
    cfg: &PlannerConfig,
    forward_after: usize,
) -> Result<PlanResult, PlanError> {
    plan_from(sc, ctx, subgoals, cfg, forward_after, Instant::now())
}

/// [`plan_subgoals`] for a call that started at `t0` (its time and timeout count from there).
fn plan_from(
    sc: &Scenario,
    ctx: &PlanningContext,
    subgoals: &[Condition],
    cfg: &PlannerConfig,
    forward_after: usize,
    t0: Instant,
) -> Result<PlanResult, PlanError> {
    if subgoals.is_empty() {
        return Err(PlanError::EmptyGoal);
    }
    // `checked_add`: a timeout too large to add to the clock is no deadline at all.
    let deadline = cfg.timeout.and_then(|t| t0.checked_add(t));
    let budget = Budget::new(deadline, cfg.max_memory);
    // The sub-goal list and the reports' copies of it count against the memory bound.
    let list_bytes: usize = subgoals.iter().map(condition_bytes).sum();
    budget.charge(2 * list_bytes + subgoals.len() * std::mem::size_of::<SubgoalReport>());
    let searches: Vec<search::SubgoalSearch> = if budget.over_memory() {
        Vec::new()
    } else if subgoals.len() > 1 {
        // Sub-goals are independent searches: run them on rayon's pool, keep DNF order.
        subgoals
            .par_iter()
            .map(|g| {
                keep_tree(
                    search_subgoal(sc, ctx, g, cfg, &budget, forward_after),
                    &budget,
                )
            })
            .collect()
    } else {
        subgoals
            .iter()
            .map(|g| {
                keep_tree(
                    search_subgoal(sc, ctx, g, cfg, &budget, forward_after),
                    &budget,
                )
            })
            .collect()
    };
    let limit_error = |limit, subgoal, expanded, explored| PlanError::LimitReached {
        limit,
        subgoal,
        expanded,
        explored,
        elapsed: t0.elapsed(),
    };
    if searches.is_empty() {
        return Err(limit_error(Limit::Memory, 0, 0, 0));
    }
    // The first sub-goal (DNF order) that hit a limit decides the error: a tree found for
    // another one proves nothing about optimality while this one is unfinished.
    // (A search stops early only after another one hit a limit, so `Stopped` alone never
    // decides; it is matched for completeness.)
    let first_limit = searches
        .iter()
        .enumerate()
        .find_map(|(i, s)| match s.outcome {
            SearchOutcome::LimitReached(l) => Some((i, l)),
            _ => None,
        })
        .or_else(|| {
            searches
                .iter()
                .position(|s| matches!(s.outcome, SearchOutcome::Stopped))
                .map(|i| (i, Limit::Time))
        });
    // Trees kept by the last searches may have pushed the call over its memory bound.
    let first_limit = first_limit.or_else(|| {
        budget
            .over_memory()
            .then(|| (subgoals.len() - 1, Limit::Memory))
    });
    if let Some((i, limit)) = first_limit {
        let expanded = searches.iter().map(|s| s.expanded).sum();
        let explored = searches.iter().map(|s| s.explored).sum();
        return Err(limit_error(limit, i, expanded, explored));
    }
    let mut reports = Vec::with_capacity(subgoals.len());
    // (cost, tree) of each planned sub-goal, moved out of its search: one inline.
    let mut trees: smallvec::SmallVec<[(u64, Node); 1]> = smallvec::SmallVec::new();
    for (i, (g, s)) in subgoals.iter().zip(searches).enumerate() {
        let (status, cost, path) = match s.outcome {
            SearchOutcome::Found {
                cost, path, tree, ..
            } => {
                let status = if path.is_empty() {
                    SubgoalStatus::AlreadyTrue
                } else {
                    SubgoalStatus::Planned
                };
                trees.push((cost, tree));
                (status, Some(cost), path)
            }
            SearchOutcome::Unreachable => (SubgoalStatus::Unreachable, None, vec![]),
            SearchOutcome::CostTooLarge(a) => {
                let act = &sc.actions[a as usize];
                return Err(PlanError::CostTooLarge {
                    action: act.name.clone(),
                    cost: act.cost,
                });
            }
            SearchOutcome::CostOverflow => return Err(PlanError::CostOverflow { subgoal: i }),
            // Reported above.
            SearchOutcome::LimitReached(_) | SearchOutcome::Stopped => continue,
        };
        reports.push(SubgoalReport {
            index: i,
            goal: g.clone(),
            status,
            cost,
            path,
            expanded: s.expanded,
            explored: s.explored,
            peak_bytes: s.peak_bytes,
            time: s.time,
        });
    }
    if trees.is_empty() {
        return Err(PlanError::Unreachable { subgoals: reports });
    }
    trees.sort_by_key(|t| t.0); // stable: ties keep DNF order
    let cost = trees[0].0;
    let tree = if trees.len() == 1 {
        trees.pop().expect("one tree").1
    } else {
        Node::Fallback {
            children: trees.into_iter().map(|t| t.1).collect(),
            cost: Some(cost),
        }
    };
    Ok(PlanResult {
        tree,
        cost,
        expanded: reports.iter().map(|r| r.expanded).sum(),
        explored: reports.iter().map(|r| r.explored).sum(),
        subgoals: reports,
        time: t0.elapsed(),
    })
}

/// The LM-cut estimate towards one goal, over the same projection a search for it uses (the
/// goal's relevant atoms and the actions executable from `start`): admissible for every state
/// reachable from `start`. For benchmarks and tests of the heuristic; the planner uses it
/// internally.
pub struct LmCutHeuristic {
    proj: context::Projection,
    lmcut: lmcut::LmCut,
}

impl LmCutHeuristic {
    pub fn new(sc: &Scenario, start: &State, goal: &Condition) -> Self {
        let ctx = PlanningContext::per_goal(sc, start);
        let unlimited = Budget::new(None, None);
        let proj = ctx
            .projection_for(sc, goal, false, false, &unlimited)
            .expect("no limit to hit")
            .into_owned();
        let goal_words = proj
            .project(goal)
            .expect("the projection holds the goal's atoms");
        let lmcut = lmcut::LmCut::new(&proj.actions, proj.atoms.len(), &goal_words[..proj.words]);
        LmCutHeuristic { proj, lmcut }
    }

    /// The estimate from `state`; `None` when the goal is unreachable from it even ignoring
    /// deletes.
    pub fn estimate(&mut self, state: &State) -> Option<u64> {
        let mut words = vec![0u64; self.proj.words];
        for (k, &p) in self.proj.atoms.iter().enumerate() {
            if state.contains(p) {
                words[k / 64] |= 1 << (k % 64);
            }
        }
        self.lmcut.estimate(&words)
    }
}

/// Plans many goals (each a list of sub-goals) from the context's start state, in parallel on
/// rayon's pool; results come back in input order.
pub fn plan_batch(
    sc: &Scenario,
    ctx: &PlanningContext,
    goals: &[Vec<Condition>],
    cfg: &PlannerConfig,
) -> Vec<Result<PlanResult, PlanError>> {
    goals
        .par_iter()
        .map(|g| plan_with_context(sc, ctx, g, cfg))
        .collect()
}

#[cfg(test)]
mod subgoal_tree_tests {
    use super::*;

    fn report(index: usize, cost: Option<u64>) -> SubgoalReport {
        SubgoalReport {
            index,
            goal: Condition::empty(1),
            status: if cost.is_some() {
                SubgoalStatus::Planned
            } else {
                SubgoalStatus::Unreachable
            },
            cost,
            path: vec![],
            expanded: 0,
            explored: 0,
            peak_bytes: 0,
            time: Duration::ZERO,
        }
    }

    /// Each sub-goal finds its own child of the Fallback, whose children are sorted stably by
    /// cost (ties in DNF order), and an unplanned one finds none.
    #[test]
    fn each_subgoal_finds_its_own_tree() {
        let costs = [Some(5), None, Some(3), Some(5)];
        // Sorted by cost: sub-goal 2 (3), then 0 and 3 (5, in DNF order); action ids name them.
        let tree = Node::Fallback {
            children: [2, 0, 3].map(Node::Action).to_vec(),
            cost: Some(3),
        };
        let r = PlanResult {
            tree,
            cost: 3,
            subgoals: costs
                .iter()
                .enumerate()
                .map(|(i, &c)| report(i, c))
                .collect(),
            expanded: 0,
            explored: 0,
            time: Duration::ZERO,
        };
        for (i, want) in [(0, Some(0)), (1, None), (2, Some(2)), (3, Some(3))] {
            assert_eq!(
                r.subgoal_tree(i),
                want.map(Node::Action).as_ref(),
                "sub-goal {i}"
            );
        }
        // One planned sub-goal: the whole tree is its tree.
        let one = PlanResult {
            tree: Node::Action(7),
            cost: 1,
            subgoals: vec![report(0, None), report(1, Some(1))],
            expanded: 0,
            explored: 0,
            time: Duration::ZERO,
        };
        assert_eq!(one.subgoal_tree(1), Some(&Node::Action(7)));
        assert_eq!(one.subgoal_tree(0), None);
    }
}
