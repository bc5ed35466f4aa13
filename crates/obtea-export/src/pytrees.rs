//! A py_trees module with `create_root()`.

use crate::ids::{used_leaves, NodeIds};
use obtea_bt::Node;
use obtea_scenario::Scenario;
use std::fmt::Write as _;

/// A Python string literal (JSON string syntax is valid Python for the characters it escapes).
fn py_str(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// The tree as a Python module for py_trees ≥ 2.2:
///
/// * `create_root(check=None, act=None)` returns the root behaviour; `check(atom_name) -> bool`
///   answers conditions, `act(action_name) -> py_trees.common.Status` executes an action
///   (return `RUNNING` while it runs, `SUCCESS` when done, `FAILURE` if it cannot). Without
///   callbacks (as `py-trees-render module.create_root` calls it) conditions fail and actions
///   return `RUNNING`.
/// * `ACTIONS` maps each action node ID to its ground name; `CONDITIONS` maps each condition node
///   ID to `(atom, positive)`.
///
/// Every composite has `memory=False` (obtea's semantics: re-tick from the first child); a
/// condition over several literals is a `Sequence(memory=False)` of one-literal conditions.
/// The tree is built in flat statements (children before parents), so deep trees do not hit
/// Python's nesting limits.
pub fn to_py_trees_module(root: &Node, sc: &Scenario) -> String {
    let ids = NodeIds::new(sc);
    let (acts, lits) = used_leaves(root);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\"\"\"Behavior tree for scenario {} exported by obtea (py_trees).",
        py_str(&obtea_logic::visible(&sc.name)).trim_matches('"')
    );
    o.push_str(
        "\nUsage: `root = create_root(check, act)`; then `root.tick_once()` until the root's status\n\
is SUCCESS or FAILURE. `py-trees-render <module>.create_root` draws it.\n\
Composites use memory=False: like obtea's trees they re-tick from the first child.\n\"\"\"\n\n\
import py_trees\n\n",
    );
    o.push_str("ACTIONS = {\n");
    for a in &acts {
        let _ = writeln!(
            o,
            "    {}: {},",
            py_str(ids.action(*a)),
            py_str(&sc.actions[*a as usize].name)
        );
    }
    o.push_str("}\n\nCONDITIONS = {\n");
    for l in &lits {
        let _ = writeln!(
            o,
            "    {}: ({}, {}),",
            py_str(ids.literal(*l)),
            py_str(sc.atom_name(l.atom)),
            if l.positive { "True" } else { "False" }
        );
    }
    o.push_str(
        r#"}


class Condition(py_trees.behaviour.Behaviour):
    """One literal: SUCCESS when `check(atom)` equals `positive`, else FAILURE."""

    def __init__(self, node_id, name, check):
        super().__init__(name=name)
        self.node_id = node_id
        self.atom, self.positive = CONDITIONS[node_id]
        self.check = check

    def update(self):
        if bool(self.check(self.atom)) == self.positive:
            return py_trees.common.Status.SUCCESS
        return py_trees.common.Status.FAILURE


class Action(py_trees.behaviour.Behaviour):
    """One ground action: returns what `act(action)` returns."""

    def __init__(self, node_id, name, act):
        super().__init__(name=name)
        self.node_id = node_id
        self.action = ACTIONS[node_id]
        self.act = act

    def update(self):
        return self.act(self.action)


def _no_check(atom):
    return False


def _no_act(action):
    return py_trees.common.Status.RUNNING


def create_root(check=None, act=None):
    """Builds the tree; see the module docstring for the callbacks."""
    check = check or _no_check
    act = act or _no_act
"#,
    );
    let mut k = 0usize;
    let r = emit(root, sc, &ids, &mut k, &mut o);
    let _ = writeln!(o, "    return {r}");
    o
}

fn fresh(k: &mut usize) -> String {
    *k += 1;
    format!("n{}", *k)
}

fn emit(n: &Node, sc: &Scenario, ids: &NodeIds, k: &mut usize, o: &mut String) -> String {
    let cost_name = |kind: &str, c: &Option<u64>| match c {
        Some(c) => format!("{kind} (cost to goal {c})"),
        None => kind.to_string(),
    };
    let leaf = |l, k: &mut usize, o: &mut String| {
        let v = fresh(k);
        let _ = writeln!(
            o,
            "    {v} = Condition({}, {}, check)",
            py_str(ids.literal(l)),
            py_str(&sc.literal_name(l))
        );
        v
    };
    let composite =
        |class: &str, name: String, kids: Vec<String>, k: &mut usize, o: &mut String| {
            let v = fresh(k);
            let _ = writeln!(
                o,
                "    {v} = py_trees.composites.{class}(name={}, memory=False, children=[{}])",
                py_str(&name),
                kids.join(", ")
            );
            v
        };
    match n {
        Node::Condition(lits) if lits.is_empty() => {
            let v = fresh(k);
            let _ = writeln!(o, "    {v} = py_trees.behaviours.Success(name=\"True\")");
            v
        }
        Node::Condition(lits) if lits.len() == 1 => leaf(lits[0], k, o),
        Node::Condition(lits) => {
            let kids: Vec<String> = lits.iter().map(|&l| leaf(l, k, o)).collect();
            let text = lits
                .iter()
                .map(|&l| sc.literal_name(l))
                .collect::<Vec<_>>()
                .join(" & ");
            composite("Sequence", text, kids, k, o)
        }
        Node::Action(a) => {
            let v = fresh(k);
            let _ = writeln!(
                o,
                "    {v} = Action({}, {}, act)",
                py_str(ids.action(*a)),
                py_str(&sc.actions[*a as usize].name)
            );
            v
        }
        Node::Sequence { children, cost } => {
            let kids = children.iter().map(|c| emit(c, sc, ids, k, o)).collect();
            composite("Sequence", cost_name("Sequence", cost), kids, k, o)
        }
        Node::Fallback { children, cost } => {
            let kids = children.iter().map(|c| emit(c, sc, ids, k, o)).collect();
            composite("Selector", cost_name("Fallback", cost), kids, k, o)
        }
        Node::Inverter(c) => {
            let ch = emit(c, sc, ids, k, o);
            let v = fresh(k);
            let _ = writeln!(
                o,
                "    {v} = py_trees.decorators.Inverter(name=\"Inverter\", child={ch})"
            );
            v
        }
    }
}
