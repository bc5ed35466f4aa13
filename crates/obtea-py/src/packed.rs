//! The compact wire form of a `PlanResult` (what its pickle carries) and the lazy decoding of
//! its tree and goal after unpickling.
//!
//! A plan result is what batch workers send back by the thousand, and its tree is most of it:
//! a VirtualHome tree has about 1,250 nodes, 285 KB as the `obtea-tree` JSON document, whose
//! writing and name-resolving reading cost ten times the planning itself. So a plan result
//! pickles as its scenario's document plus three postcard blobs (serde, varint ids): the summary
//! (costs, sub-goals, figures), decoded at once; the goal (texts, formulas and checked DNF over
//! atom ids) and the tree (the `Node` over atom and action ids), each decoded on first access
//! and kept. Ids are valid because the receiving process re-grounds the same document, and
//! grounding is deterministic; they are still range-checked on decoding, so a blob meant for
//! another scenario gives a `ValueError`, never a wrong tree or a panic. (A tree pickled on its
//! own keeps travelling as the versioned JSON document, `pickle.rs`.)

use std::sync::{Arc, OnceLock};

use obtea_bt::Node;
use obtea_logic::{Atom, Dnf, Formula, Span};
use obtea_scenario as sc;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use pyo3::PyClass;
use serde::{Deserialize, Serialize};

use crate::scenario::PyGoal;
use crate::subgoal::PySubgoal;
use crate::tree::PyBehaviorTree;

/// A tree or goal kept as its wire bytes until first asked for.
pub struct Lazy<T: PyClass> {
    value: OnceLock<Py<T>>,
    wire: Option<(Arc<sc::Scenario>, Py<PyBytes>)>,
}

impl<T: PyClass> Lazy<T> {
    pub fn ready(value: Py<T>) -> Self {
        Lazy {
            value: OnceLock::from(value),
            wire: None,
        }
    }

    /// The scenario of the wire bytes (None when built ready).
    pub fn wire_scenario(&self) -> Option<&Arc<sc::Scenario>> {
        self.wire.as_ref().map(|(s, _)| s)
    }

    pub fn packed(scenario: Arc<sc::Scenario>, bytes: Py<PyBytes>) -> Self {
        Lazy {
            value: OnceLock::new(),
            wire: Some((scenario, bytes)),
        }
    }

    /// The object, decoded by `decode` from the wire bytes the first time.
    pub fn get_or_decode(
        &self,
        py: Python<'_>,
        decode: impl FnOnce(&Arc<sc::Scenario>, &[u8]) -> PyResult<T>,
    ) -> PyResult<Py<T>>
    where
        T: Into<PyClassInitializer<T>>,
    {
        if let Some(v) = self.value.get() {
            return Ok(v.clone_ref(py));
        }
        let (scen, bytes) = self
            .wire
            .as_ref()
            .ok_or_else(|| PyValueError::new_err("plan result without its tree or goal"))?;
        let obj = Py::new(py, decode(scen, bytes.as_bytes(py))?)?;
        // Another thread may have decoded it meanwhile: keep the first, so `r.tree is r.tree`.
        Ok(self.value.get_or_init(|| obj).clone_ref(py))
    }

    /// The wire bytes: the received ones when never decoded, else `encode` of the object.
    pub fn bytes<'py>(
        &self,
        py: Python<'py>,
        encode: impl FnOnce(&T) -> PyResult<Vec<u8>>,
    ) -> PyResult<Bound<'py, PyBytes>>
    where
        T: PyClass<Frozen = pyo3::pyclass::boolean_struct::True> + Sync,
    {
        match (self.value.get(), &self.wire) {
            (None, Some((_, b))) => Ok(b.bind(py).clone()),
            (Some(v), _) => Ok(PyBytes::new(py, &encode(v.get())?)),
            (None, None) => Err(PyValueError::new_err(
                "plan result without its tree or goal",
            )),
        }
    }
}

fn wire_error(what: &str, e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("bad pickled plan result ({what}): {e}"))
}

pub fn encode<T: Serialize>(what: &str, v: &T) -> PyResult<Vec<u8>> {
    postcard::to_allocvec(v).map_err(|e| wire_error(what, e))
}

pub fn decode<'a, T: Deserialize<'a>>(what: &str, bytes: &'a [u8]) -> PyResult<T> {
    let (v, rest) = postcard::take_from_bytes(bytes).map_err(|e| wire_error(what, e))?;
    // Bytes after the value mean a corrupted or spliced pickle, not a longer encoding.
    if !rest.is_empty() {
        return Err(wire_error(what, format!("{} trailing byte(s)", rest.len())));
    }
    Ok(v)
}

// ---------------------------------------------------------------- goals

#[derive(Serialize, Deserialize)]
enum FormulaWire {
    Atom(String, Vec<String>, usize, usize),
    Not(Box<FormulaWire>),
    And(Vec<FormulaWire>),
    Or(Vec<FormulaWire>),
}

impl From<&Formula> for FormulaWire {
    fn from(f: &Formula) -> Self {
        match f {
            Formula::Atom(a) => FormulaWire::Atom(
                a.predicate.clone(),
                a.args.clone(),
                a.span.start,
                a.span.end,
            ),
            Formula::Not(x) => FormulaWire::Not(Box::new(x.as_ref().into())),
            Formula::And(v) => FormulaWire::And(v.iter().map(Into::into).collect()),
            Formula::Or(v) => FormulaWire::Or(v.iter().map(Into::into).collect()),
        }
    }
}

impl From<FormulaWire> for Formula {
    fn from(f: FormulaWire) -> Self {
        match f {
            FormulaWire::Atom(predicate, args, start, end) => Formula::Atom(Atom {
                predicate,
                args,
                span: Span { start, end },
            }),
            FormulaWire::Not(x) => Formula::Not(Box::new((*x).into())),
            FormulaWire::And(v) => Formula::And(v.into_iter().map(Into::into).collect()),
            FormulaWire::Or(v) => Formula::Or(v.into_iter().map(Into::into).collect()),
        }
    }
}

/// A checked goal: as written (text, formula, DNF cap) and as checked (aliases resolved, DNF).
#[derive(Serialize, Deserialize)]
struct GoalWire {
    text: String,
    formula: FormulaWire,
    max_dnf_terms: usize,
    resolved: FormulaWire,
    dnf: Dnf<sc::AtomId>,
}

pub fn encode_goal(g: &PyGoal) -> PyResult<Vec<u8>> {
    let (_, checked) = g
        .checked
        .as_ref()
        .ok_or_else(|| PyValueError::new_err("a plan result's goal is always checked"))?;
    let wire = GoalWire {
        text: g.text.clone(),
        formula: (&g.formula).into(),
        max_dnf_terms: g.max_dnf_terms,
        resolved: (&checked.formula).into(),
        dnf: checked.dnf.clone(),
    };
    encode("goal", &wire)
}

pub fn decode_goal(scen: &Arc<sc::Scenario>, bytes: &[u8]) -> PyResult<PyGoal> {
    let w: GoalWire = decode("goal", bytes)?;
    let n = scen.n_atoms();
    if let Some(l) = w.dnf.terms.iter().flatten().find(|l| l.atom as usize >= n) {
        return Err(wire_error("goal", format!("atom {} of {n}", l.atom)));
    }
    let checked = sc::Goal {
        text: w.text.clone(),
        formula: w.resolved.into(),
        dnf: w.dnf,
    };
    Ok(PyGoal {
        text: w.text,
        formula: w.formula.into(),
        checked: Some((scen.clone(), checked)),
        raw_dnf: None,
        max_dnf_terms: w.max_dnf_terms,
    })
}

// ---------------------------------------------------------------- trees

pub fn decode_tree(scen: &Arc<sc::Scenario>, bytes: &[u8]) -> PyResult<PyBehaviorTree> {
    let root: Node = decode("tree", bytes)?;
    let (atoms, actions) = (scen.n_atoms(), scen.actions.len());
    let mut bad = None;
    root.walk(&mut |node, _| match node {
        Node::Condition(ls) => {
            if let Some(l) = ls.iter().find(|l| l.atom as usize >= atoms) {
                bad.get_or_insert(format!("atom {} of {atoms}", l.atom));
            }
        }
        Node::Action(a) if *a as usize >= actions => {
            bad.get_or_insert(format!("action {a} of {actions}"));
        }
        _ => {}
    });
    if let Some(b) = bad {
        return Err(wire_error("tree", b));
    }
    Ok(PyBehaviorTree {
        scenario: scen.clone(),
        root: Arc::new(root),
        goal: None,
    })
}

// ---------------------------------------------------------------- the summary

#[derive(Serialize, Deserialize)]
pub struct SubgoalWire {
    index: usize,
    literals: Vec<String>,
    status: String,
    cost: Option<u64>,
    path: Vec<String>,
    expanded: usize,
    explored: usize,
    time: f64,
}

impl From<&PySubgoal> for SubgoalWire {
    fn from(s: &PySubgoal) -> Self {
        SubgoalWire {
            index: s.index,
            literals: s.literals.clone(),
            status: s.status.to_string(),
            cost: s.cost,
            path: s.path.clone(),
            expanded: s.expanded,
            explored: s.explored,
            time: s.time,
        }
    }
}

impl TryFrom<SubgoalWire> for PySubgoal {
    type Error = PyErr;
    fn try_from(w: SubgoalWire) -> PyResult<Self> {
        let status = ["already_true", "planned", "unreachable"]
            .into_iter()
            .find(|x| *x == w.status)
            .ok_or_else(|| wire_error("summary", format!("sub-goal status {:?}", w.status)))?;
        Ok(PySubgoal {
            index: w.index,
            literals: w.literals,
            status,
            cost: w.cost,
            path: w.path,
            expanded: w.expanded,
            explored: w.explored,
            time: w.time,
        })
    }
}

/// Everything but the tree and the goal.
#[derive(Serialize, Deserialize)]
pub struct SummaryWire {
    pub cost: u64,
    pub costs: Vec<Option<u64>>,
    pub subgoals: Vec<SubgoalWire>,
    pub planner: String,
    pub compaction_depth: usize,
    pub expanded: usize,
    pub explored: usize,
    pub time: f64,
    /// nodes, conditions, literals, actions, depth.
    pub counts: [usize; 5],
}
