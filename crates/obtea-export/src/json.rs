//! The `obtea-tree` JSON schema, version 1.
//!
//! ```json
//! {
//!   "schema": "obtea-tree",
//!   "version": 1,
//!   "scenario": "cafe",
//!   "tree": {"type": "fallback", "cost": 20, "children": [
//!       {"type": "condition", "literals": ["On(Coffee,Table1)"]},
//!       {"type": "sequence", "children": [
//!           {"type": "condition", "literals": ["Holding(Coffee)", "~Active(AC)"]},
//!           {"type": "action", "name": "PutDown(Coffee,Table1)"}]}]},
//!   "actions": [{"name": "PutDown(Coffee,Table1)", "id": "PutDown_Coffee_Table1", "cost": 20,
//!                "pre": ["Holding(Coffee)"], "add": ["On(Coffee,Table1)"], "del": ["Holding(Coffee)"]}],
//!   "conditions": {"On_Coffee_Table1": "On(Coffee,Table1)", "Not_Active_AC": "~Active(AC)"},
//!   "initial_state": ["Holding(Nothing)"]
//! }
//! ```
//!
//! * `tree` nodes are tagged by `type`: `condition` (`literals`: atom names, `~` for negation,
//!   evaluated in order; `[]` is true), `action` (`name`: ground action name; an optional `cost`
//!   is informative), `sequence` / `fallback` (`children`, optional `cost`: cost to goal of the
//!   sub-tree), `inverter` (`child`).
//! * `actions` lists the ground actions the tree uses with their BT node `id` (see
//!   [`crate::NodeIds`]), cost, preconditions and effects; `conditions` maps every condition node
//!   ID to its literal; `initial_state` is the scenario's start state. These three are written
//!   for other tools (tests tick exported trees against them) and ignored by the import.
//! * Import accepts `version` 1 only, and checks that every name exists in the scenario; errors
//!   carry the line and column (syntax) or the JSON path (`tree.children[1].name`).

use crate::ids::{used_leaves, NodeIds};
use obtea_bt::Node;
use obtea_scenario::{echo, Literal, Scenario};
use std::collections::BTreeMap;

pub const SCHEMA: &str = "obtea-tree";
pub const VERSION: u32 = 1;

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum TreeNode {
    Condition {
        literals: Vec<String>,
    },
    Action {
        name: String,
        #[serde(skip_serializing_if = "Option::is_none", default)]
        cost: Option<u64>,
    },
    Sequence {
        children: Vec<TreeNode>,
        #[serde(skip_serializing_if = "Option::is_none", default)]
        cost: Option<u64>,
    },
    Fallback {
        children: Vec<TreeNode>,
        #[serde(skip_serializing_if = "Option::is_none", default)]
        cost: Option<u64>,
    },
    Inverter {
        child: Box<TreeNode>,
    },
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ActionDef {
    pub name: String,
    pub id: String,
    pub cost: u64,
    pub pre: Vec<String>,
    pub add: Vec<String>,
    pub del: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct TreeDocument {
    pub schema: String,
    pub version: u32,
    pub scenario: String,
    pub tree: TreeNode,
    #[serde(default)]
    pub actions: Vec<ActionDef>,
    #[serde(default)]
    pub conditions: BTreeMap<String, String>,
    #[serde(default)]
    pub initial_state: Vec<String>,
}

/// The `tree` part of the document alone: what `obtea plan --format json` and the Python
/// binding's `BehaviorTree.to_json` embed. Action nodes carry their cost.
pub fn tree_node(n: &Node, sc: &Scenario) -> TreeNode {
    match n {
        Node::Condition(l) => TreeNode::Condition {
            literals: l.iter().map(|&x| sc.literal_name(x)).collect(),
        },
        Node::Action(a) => {
            let a = &sc.actions[*a as usize];
            TreeNode::Action {
                name: a.name.clone(),
                cost: Some(a.cost),
            }
        }
        Node::Sequence { children, cost } => TreeNode::Sequence {
            children: children.iter().map(|c| tree_node(c, sc)).collect(),
            cost: *cost,
        },
        Node::Fallback { children, cost } => TreeNode::Fallback {
            children: children.iter().map(|c| tree_node(c, sc)).collect(),
            cost: *cost,
        },
        Node::Inverter(c) => TreeNode::Inverter {
            child: Box::new(tree_node(c, sc)),
        },
    }
}

/// The document for `root` (see the module docs).
pub fn to_document(root: &Node, sc: &Scenario) -> TreeDocument {
    let ids = NodeIds::new(sc);
    let (acts, lits) = used_leaves(root);
    let actions = acts
        .iter()
        .map(|&a| {
            let g = &sc.actions[a as usize];
            ActionDef {
                name: g.name.clone(),
                id: ids.action(a).to_string(),
                cost: g.cost,
                pre: sc.literal_names(&g.pre),
                add: sc.atom_names(&g.add),
                del: sc.atom_names(&g.del),
            }
        })
        .collect();
    let conditions = lits
        .iter()
        .map(|&l| (ids.literal(l).to_string(), sc.literal_name(l)))
        .collect();
    TreeDocument {
        schema: SCHEMA.into(),
        version: VERSION,
        scenario: sc.name.clone(),
        tree: tree_node(root, sc),
        actions,
        conditions,
        initial_state: sc.state_names(&sc.initial_state),
    }
}

/// Pretty-printed JSON of [`to_document`].
pub fn to_json_string(root: &Node, sc: &Scenario) -> String {
    serde_json::to_string_pretty(&to_document(root, sc)).unwrap_or_default() + "\n"
}

/// A JSON tree that cannot be imported; the message says where. The file name and message
/// quote the user's text, so they are echoed safely (control characters escaped, capped).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ImportError {
    #[error("{}:{line}:{column}: {}", echo(source_name), echo(message))]
    Syntax {
        source_name: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{}: {path}: {}", echo(source_name), echo(message))]
    Invalid {
        source_name: String,
        path: String,
        message: String,
    },
}

/// Reads a tree document and resolves it against `sc`. `source_name` (a file name) is used in
/// error messages.
pub fn from_json(source_name: &str, text: &str, sc: &Scenario) -> Result<Node, ImportError> {
    let doc: TreeDocument = serde_json::from_str(text).map_err(|e| ImportError::Syntax {
        source_name: source_name.into(),
        line: e.line(),
        column: e.column(),
        message: e
            .to_string()
            .split(" at line ")
            .next()
            .unwrap_or_default()
            .to_string(),
    })?;
    let invalid = |path: &str, message: String| ImportError::Invalid {
        source_name: source_name.into(),
        path: path.into(),
        message,
    };
    if doc.schema != SCHEMA {
        return Err(invalid(
            "schema",
            format!("expected \"{SCHEMA}\", found {:?}", doc.schema),
        ));
    }
    if doc.version != VERSION {
        return Err(invalid(
            "version",
            format!(
                "unsupported version {} (this obtea reads version {VERSION})",
                doc.version
            ),
        ));
    }
    if doc.scenario != sc.name {
        return Err(invalid(
            "scenario",
            format!(
                "the tree is for scenario `{}`, not `{}`",
                doc.scenario, sc.name
            ),
        ));
    }
    resolve(&doc.tree, sc, "tree").map_err(|(p, m)| invalid(&p, m))
}

fn resolve(n: &TreeNode, sc: &Scenario, path: &str) -> Result<Node, (String, String)> {
    let kids = |children: &[TreeNode]| -> Result<Vec<Node>, (String, String)> {
        children
            .iter()
            .enumerate()
            .map(|(i, c)| resolve(c, sc, &format!("{path}.children[{i}]")))
            .collect()
    };
    Ok(match n {
        TreeNode::Condition { literals } => {
            let mut v = Vec::with_capacity(literals.len());
            for (i, l) in literals.iter().enumerate() {
                let (positive, atom) = match l.trim().strip_prefix('~') {
                    Some(a) => (false, a.trim()),
                    None => (true, l.trim()),
                };
                let atom = sc.atom_by_name(atom).ok_or_else(|| {
                    (
                        format!("{path}.literals[{i}]"),
                        format!("unknown atom `{atom}`"),
                    )
                })?;
                v.push(Literal { atom, positive });
            }
            Node::Condition(v)
        }
        TreeNode::Action { name, cost } => {
            let a = sc
                .action_by_name(name)
                .ok_or_else(|| (format!("{path}.name"), format!("unknown action `{name}`")))?;
            if let Some(c) = cost {
                let real = sc.actions[a as usize].cost;
                if *c != real {
                    return Err((
                        format!("{path}.cost"),
                        format!("action `{name}` costs {real} in the scenario, not {c}"),
                    ));
                }
            }
            Node::Action(a)
        }
        TreeNode::Sequence { children, cost } => Node::Sequence {
            children: kids(children)?,
            cost: *cost,
        },
        TreeNode::Fallback { children, cost } => Node::Fallback {
            children: kids(children)?,
            cost: *cost,
        },
        TreeNode::Inverter { child } => {
            Node::Inverter(Box::new(resolve(child, sc, &format!("{path}.child"))?))
        }
    })
}
