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
//! state, a forward A* search with LM-cut (`forward/astar.rs`, `analysis/lmcut.rs`; admissible, with re-opening)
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

mod analysis;
mod backward;
mod bits;
mod budget;
mod compact;
pub mod conditional;
mod context;
mod forward;
mod hashing;
mod heuristic;
mod plan;
#[cfg(test)]
mod random_tasks;
mod reference;
#[cfg(test)]
mod switch_tests;
mod types;
#[cfg(test)]
mod whole_tests;

pub use backward::regress;
pub use compact::compact;
pub use context::PlanningContext;
pub use heuristic::LmCutHeuristic;
pub use plan::{plan, plan_batch, plan_with_context};
pub use reference::{optimal_forward, ForwardOutcome, ForwardResult};
pub use types::{
    Algorithm, Limit, PlanError, PlanResult, PlannerConfig, SubgoalReport, SubgoalStatus,
    DEFAULT_COMPACTION_DEPTH, DEFAULT_MAX_MEMORY,
};
