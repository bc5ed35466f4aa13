//! `BehaviorTree`'s exports: JSON, BehaviorTree.CPP XML (with the goal-checking root by
//! default), Graphviz, the `obtea-tree` document and py_trees.

use std::sync::Arc;

use obtea_scenario::{self as sc, Literal};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::scenario::PyScenario;
use crate::tree::PyBehaviorTree;

impl PyBehaviorTree {
    /// The goal's DNF terms as literal names (`~` for negated ones): how a pickle keeps them.
    pub(crate) fn goal_names(&self) -> Option<Vec<Vec<String>>> {
        let s = &self.scenario;
        let goal = self.goal.as_ref()?;
        Some(
            goal.iter()
                .map(|t| t.iter().map(|&l| s.literal_name(l)).collect())
                .collect(),
        )
    }
}

impl PyBehaviorTree {
    /// A tree of `scenario` with the goal of [`PyBehaviorTree::goal_names`] (an unpickled one).
    pub(crate) fn with_goal_names(
        scenario: Arc<sc::Scenario>,
        root: obtea_bt::Node,
        names: Option<Vec<Vec<String>>>,
    ) -> PyResult<Self> {
        let goal = goal_from_names(&scenario, names)?;
        Ok(PyBehaviorTree {
            scenario,
            root: Arc::new(root),
            goal,
        })
    }
}

/// The goal terms of [`PyBehaviorTree::goal_names`] back over `scen`'s atoms.
fn goal_from_names(
    scen: &sc::Scenario,
    names: Option<Vec<Vec<String>>>,
) -> PyResult<Option<Arc<[Vec<Literal>]>>> {
    let Some(terms) = names else {
        return Ok(None);
    };
    let literal = |name: &str| {
        let (positive, atom) = match name.strip_prefix('~') {
            Some(a) => (false, a),
            None => (true, name),
        };
        let atom = scen.atom_by_name(atom).ok_or_else(|| {
            PyValueError::new_err(format!(
                "a pickled tree's goal names `{}`, which scenario `{}` does not hold",
                obtea_logic::echo(atom),
                obtea_logic::visible(&scen.name)
            ))
        })?;
        Ok(Literal { atom, positive })
    };
    let terms: PyResult<Vec<Vec<Literal>>> = terms
        .iter()
        .map(|t| t.iter().map(|n| literal(n)).collect())
        .collect();
    Ok(Some(terms?.into()))
}

#[pymethods]
impl PyBehaviorTree {
    /// The tree as JSON text, with scenario names (`{"type": "fallback", "children": [...]}`).
    #[pyo3(signature = (*, indent = None))]
    pub(crate) fn to_json(&self, indent: Option<usize>) -> PyResult<String> {
        let j = obtea_export::tree_node(&self.root, &self.scenario);
        let r = match indent {
            None => serde_json::to_string(&j),
            Some(n) => {
                let ind = " ".repeat(n);
                let mut buf = Vec::new();
                let mut ser = serde_json::Serializer::with_formatter(
                    &mut buf,
                    serde_json::ser::PrettyFormatter::with_indent(ind.as_bytes()),
                );
                serde::Serialize::serialize(&j, &mut ser)
                    .map(|_| String::from_utf8(buf).unwrap_or_default())
            }
        };
        r.map_err(crate::errors::json_error)
    }

    /// The tree as a BehaviorTree.CPP v4 XML document (loads in BT.CPP, `behaviortreepy`,
    /// Groot2). Sequences and Fallbacks become `ReactiveSequence` / `ReactiveFallback`, a
    /// condition over several literals a `ReactiveSequence` of one-literal Conditions; leaf IDs
    /// are mangled ground names (`PickUp_Coffee`), declared in `TreeNodesModel`. The behaviour
    /// tree's ID is `tree_id` (default: the scenario name), mangled to an identifier.
    ///
    /// An OBTEA tree returns SUCCESS after each action it runs and is ticked again until its
    /// goal holds (README, "Tick contract"). So by default, as `obtea plan --format btcpp`, the
    /// tree is put under a root that returns SUCCESS only once the goal holds and RUNNING
    /// otherwise, `ReactiveFallback(goal, KeepRunningUntilFailure(tree))`: BT.CPP's usual
    /// `tick_while_running()` with synchronous actions then runs it to the goal. The goal is the
    /// one the tree was planned for, or `goal` (a Goal or a formula; a tree read by
    /// `from_json_document` knows none). `bare_tree=True` writes the tree alone, for a runtime
    /// that re-ticks on SUCCESS itself (`--bare-tree`).
    #[pyo3(signature = (tree_id = None, *, goal = None, bare_tree = false))]
    fn to_btcpp(
        &self,
        py: Python<'_>,
        tree_id: Option<&str>,
        goal: Option<&Bound<'_, PyAny>>,
        bare_tree: bool,
    ) -> PyResult<String> {
        let id = tree_id.unwrap_or(&self.scenario.name);
        let goal = goal.filter(|g| !g.is_none());
        if bare_tree {
            if goal.is_some() {
                return Err(PyValueError::new_err(
                    "to_btcpp: goal= is for the goal-checking root, which bare_tree=True leaves out",
                ));
            }
            return Ok(obtea_export::to_btcpp_xml(&self.root, &self.scenario, id));
        }
        let terms: Arc<[Vec<Literal>]> = match (goal, &self.goal) {
            (Some(g), _) => {
                let scen = PyScenario::new(self.scenario.clone());
                let max = obtea_logic::DEFAULT_MAX_DNF_TERMS;
                let g = crate::scenario::goal_arg(py, &scen, Some(g), max)?;
                g.for_scenario(py, &scen)?.dnf.terms.into()
            }
            (None, Some(t)) => t.clone(),
            (None, None) => {
                return Err(PyValueError::new_err(
                    "to_btcpp: this tree does not know its goal (it was read from a JSON \
                     document): pass goal=... for the root that returns SUCCESS once the goal \
                     holds, or bare_tree=True for the tree alone",
                ))
            }
        };
        Ok(obtea_export::to_btcpp_xml_until_goal(
            &self.root,
            &self.scenario,
            id,
            &terms,
        ))
    }

    /// The tree as Graphviz `dot` text, in the usual behavior-tree shapes.
    fn to_dot(&self) -> String {
        obtea_export::to_dot(&self.root, &self.scenario)
    }

    /// The versioned `obtea-tree` JSON document (schema, version, scenario name, the tree, the
    /// actions and conditions it uses, the initial state), as `obtea plan --format tree-json`
    /// writes it. `BehaviorTree.from_json_document` reads it back.
    fn to_json_document(&self) -> String {
        obtea_export::to_json_string(&self.root, &self.scenario)
    }

    /// Reads an `obtea-tree` JSON document written for `scenario` (see `to_json_document`).
    /// Raises TreeImportError with the location (`source:line:col`, or the JSON path of the
    /// bad node) when the text is malformed or does not fit the scenario.
    #[staticmethod]
    #[pyo3(signature = (scenario, text, *, source = "<string>".to_string()))]
    fn from_json_document(
        py: Python<'_>,
        scenario: &Bound<'_, PyScenario>,
        text: &str,
        source: String,
    ) -> PyResult<Self> {
        let scen = scenario.get().inner.clone();
        let root = obtea_export::from_json(&source, text, &scen)
            .map_err(|e| crate::errors::tree_import_error(py, e))?;
        Ok(PyBehaviorTree {
            scenario: scen,
            root: Arc::new(root),
            goal: None,
        })
    }

    /// The tree as a Python module for py_trees 2.x: `create_root(check, act)` builds it
    /// (composites with `memory=False`, one Condition leaf per literal). Save it as a file for
    /// `py-trees-render module.create_root`; `to_py_trees` builds the live tree directly.
    fn to_py_trees_module(&self) -> String {
        obtea_export::to_py_trees_module(&self.root, &self.scenario)
    }

    /// A live py_trees root behaviour (py_trees 2.x must be installed), built from
    /// `to_py_trees_module()`: `condition_fn(atom: str) -> bool` answers the conditions,
    /// `action_fn(action: str)` runs an action and returns what `tick_with` accepts (a Status,
    /// 'success'/'failure'/'running', a bool, None for RUNNING, or a py_trees Status). Tick it
    /// with `root.tick_once()` until `root.status` is SUCCESS or FAILURE.
    fn to_py_trees<'py>(
        slf: &Bound<'py, Self>,
        condition_fn: &Bound<'py, PyAny>,
        action_fn: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("obtea_rs._py_trees")?
            .call_method1("build", (slf, condition_fn, action_fn))
    }

    /// The tree as nested dicts and lists (what `json.loads(tree.to_json())` gives).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.to_json(None)?;
        py.import("json")?.call_method1("loads", (text,))
    }
}
