//! Behavior-tree node IDs: ground names mangled into identifiers every export target accepts,
//! unique over a scenario, with reserved BT.CPP names avoided.

use obtea_scenario::{ActionId, AtomId, Literal, Scenario};
use std::collections::HashMap;

/// Node names of BT.CPP's built-in nodes (and a few more reserved words): a mangled ground name
/// equal to one of them gets a suffix so that it cannot shadow the built-in.
const RESERVED: &[&str] = &[
    "Sequence",
    "ReactiveSequence",
    "SequenceWithMemory",
    "Fallback",
    "ReactiveFallback",
    "Parallel",
    "ParallelAll",
    "Inverter",
    "AlwaysSuccess",
    "AlwaysFailure",
    "ForceSuccess",
    "ForceFailure",
    "Repeat",
    "RetryUntilSuccessful",
    "KeepRunningUntilFailure",
    "Delay",
    "Timeout",
    "RunOnce",
    "SubTree",
    "Script",
    "ScriptCondition",
    "SetBlackboard",
    "Sleep",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
    "IfThenElse",
    "WhileDoElse",
    "Precondition",
    "TestNode",
    "WasEntryUpdated",
    "SkipUnlessUpdated",
    "WaitValueUpdate",
    "LoopInt",
    "LoopBool",
    "LoopDouble",
    "LoopString",
    "EntryUpdated",
    "UnsetBlackboard",
    "PopFromQueue",
    "QueueSize",
    "ManualSelector",
    "Root",
    "BehaviorTree",
    "TreeNodesModel",
    "Action",
    "Condition",
    "Decorator",
    "Control",
    "None",
    "True",
    "False",
];

/// Mangles a ground name into an identifier BT.CPP accepts (and that is also a Python and dot
/// identifier): every run of characters outside `[A-Za-z0-9_]` becomes one `_`, trailing `_` are
/// dropped, and a leading digit gets an `N` prefix. `PickUp(Coffee)` → `PickUp_Coffee`,
/// `Turn(AC,On)` → `Turn_AC_On`, `pick-up(b1)` → `pick_up_b1`.
pub fn bt_ident(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut sep = false;
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            if sep && !out.is_empty() {
                out.push('_');
            }
            sep = false;
            out.push(c);
        } else {
            sep = true;
        }
    }
    if out.is_empty() {
        out.push_str("Node");
    }
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'N');
    }
    out
}

/// The BT identifiers of every ground action and literal of a scenario.
///
/// Actions get `bt_ident(name)`, positive literals `bt_ident(atom)`, negative literals
/// `Not_` + `bt_ident(atom)`. If two different ground names mangle to the same identifier (or one
/// equals a BT.CPP built-in), the later one in scenario order gets `_2`, `_3`, …; the assignment
/// depends only on the scenario, never on the tree, so every tree of a scenario uses the same IDs.
#[derive(Clone, Debug)]
pub struct NodeIds {
    actions: Vec<String>,
    pos: Vec<String>,
    neg: Vec<String>,
}

impl NodeIds {
    pub fn new(sc: &Scenario) -> NodeIds {
        let mut used: HashMap<String, ()> = RESERVED.iter().map(|s| (s.to_string(), ())).collect();
        let mut take = |base: String| -> String {
            let mut id = base.clone();
            let mut k = 2;
            while used.contains_key(&id) {
                id = format!("{base}_{k}");
                k += 1;
            }
            used.insert(id.clone(), ());
            id
        };
        let actions = sc.actions.iter().map(|a| take(bt_ident(&a.name))).collect();
        let pos = sc.atoms.iter().map(|a| take(bt_ident(&a.name))).collect();
        let neg = sc
            .atoms
            .iter()
            .map(|a| take(format!("Not_{}", bt_ident(&a.name))))
            .collect();
        NodeIds { actions, pos, neg }
    }

    pub fn action(&self, a: ActionId) -> &str {
        &self.actions[a as usize]
    }

    pub fn literal(&self, l: Literal) -> &str {
        self.atom(l.atom, l.positive)
    }

    pub fn atom(&self, atom: AtomId, positive: bool) -> &str {
        if positive {
            &self.pos[atom as usize]
        } else {
            &self.neg[atom as usize]
        }
    }
}

/// The actions and literals a tree uses, each once, in pre-order of first use.
pub(crate) fn used_leaves(root: &obtea_bt::Node) -> (Vec<ActionId>, Vec<Literal>) {
    let (mut acts, mut lits) = (Vec::new(), Vec::new());
    root.walk(&mut |n, _| match n {
        obtea_bt::Node::Action(a) if !acts.contains(a) => acts.push(*a),
        obtea_bt::Node::Condition(ls) => {
            for l in ls {
                if !lits.contains(l) {
                    lits.push(*l);
                }
            }
        }
        _ => {}
    });
    (acts, lits)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn mangling() {
        assert_eq!(bt_ident("PickUp(Coffee)"), "PickUp_Coffee");
        assert_eq!(bt_ident("Turn(AC,On)"), "Turn_AC_On");
        assert_eq!(bt_ident("On(Coffee, Table1)"), "On_Coffee_Table1");
        assert_eq!(bt_ident("pick-up(b1)"), "pick_up_b1");
        assert_eq!(bt_ident("1x.y"), "N1x_y");
        assert_eq!(bt_ident("()"), "Node");
    }
}
