//! LM-cut on its own, for benchmarks and tests of the heuristic.

use crate::analysis::lmcut::LmCut;
use crate::budget::Budget;
use crate::context::{PlanningContext, Projection};
use obtea_scenario::{Condition, Scenario, State};

/// The LM-cut estimate towards one goal, over the same projection a search for it uses (the
/// goal's relevant atoms and the actions executable from `start`): admissible for every state
/// reachable from `start`. For benchmarks and tests of the heuristic; the planner uses it
/// internally.
pub struct LmCutHeuristic {
    proj: Projection,
    lmcut: LmCut,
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
        let lmcut = LmCut::new(
            &proj.actions,
            proj.atoms.len(),
            &goal_words[..proj.words],
            &goal_words[proj.words..],
        );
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
