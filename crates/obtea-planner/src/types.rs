//! The planner's vocabulary: which planner, its limits, what a call returns and how it fails.

use obtea_bt::Node;
use obtea_scenario::{ActionId, Condition};
use std::time::Duration;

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

    /// The planners whose trees are optimal: every one but BT Expansion.
    pub const OPTIMAL: [Algorithm; 3] = [
        Algorithm::Obtea,
        Algorithm::ObteaAstar,
        Algorithm::ObteaForward,
    ];

    /// Every planner: the optimal ones, then BT Expansion.
    pub const ALL: [Algorithm; 4] = [
        Algorithm::Obtea,
        Algorithm::ObteaAstar,
        Algorithm::ObteaForward,
        Algorithm::BtExpansion,
    ];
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

fn ser_duration<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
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
