//! Exports of obtea behavior trees to other tools, and a versioned JSON form that imports back.
//!
//! * [`to_btcpp_xml`] — BehaviorTree.CPP v4 XML (loads in BT.CPP, `behaviortreepy` and Groot2);
//!   [`to_btcpp_xml_until_goal`] adds the root that returns SUCCESS only once the goal holds
//!   (what `obtea plan --format btcpp` writes by default).
//! * [`to_py_trees_module`] — a Python module with `create_root()` building live py_trees
//!   behaviours (the convention `py-trees-render module.create_root` expects).
//! * [`to_dot`] / [`render_svg`] — Graphviz, in the usual behavior-tree shapes.
//! * [`to_document`] / [`from_json`] — the `obtea-tree` JSON schema, version 1, which round-trips.
//!
//! # Design choices shared by the exports
//!
//! **Reactive composites.** obtea's Sequence and Fallback restart from their first child on every
//! tick (no memory); OBTEA's optimality and reactivity rest on that. BT.CPP's `Sequence` and
//! `Fallback` resume at the running child, so the XML uses `ReactiveSequence` and
//! `ReactiveFallback`; py_trees composites get `memory=False`.
//!
//! **Condition splitting.** A condition node of obtea is a conjunction of literals evaluated in
//! order, stopping at the first false one. The exports make it a (reactive) Sequence of
//! single-literal conditions in the same order, so the number of leaf-condition ticks in the
//! exported tree equals obtea's `condition_ticks` (literals evaluated). A single-literal condition
//! is exported as the leaf alone, and the empty condition as `AlwaysSuccess` / `Success`.
//!
//! **Identifiers.** See [`NodeIds`]: ground names are mangled into `[A-Za-z_][A-Za-z0-9_]*`
//! (`PickUp(Coffee)` → `PickUp_Coffee`, `~Active(AC)` → `Not_Active_AC`), made unique over the
//! whole scenario, and the readable ground name is kept as the node's `name`.

mod btcpp;
mod dot;
mod ids;
mod json;
mod pytrees;

pub use btcpp::{to_btcpp_xml, to_btcpp_xml_until_goal};
pub use dot::{render_svg, to_dot};
pub use ids::{bt_ident, NodeIds};
pub use json::{
    from_json, to_document, to_json_string, tree_node, ActionDef, ImportError, TreeDocument,
    TreeNode, SCHEMA, VERSION,
};
pub use pytrees::to_py_trees_module;

/// An export that could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("the Graphviz `dot` program was not found on PATH: install Graphviz (e.g. `apt-get install graphviz`) or use `--format dot` and render it elsewhere")]
    DotNotFound,
    #[error("Graphviz `dot` failed: {0}")]
    DotFailed(String),
}
