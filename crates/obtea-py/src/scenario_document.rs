//! What a pickled scenario is re-grounded from, and the per-process registry behind it.
//!
//! A scenario travels as its source document, never as grounded tables: the TOML text (or the
//! PDDL domain and problem texts) it was read from, recorded by the loaders through
//! [`remember`], or, for one made by `Scenario.build` or the random generator, the builder
//! document that rebuilds it (`ScenarioBuilder::of`, written by `ScenarioBuilder::to_json`). [`ground`] turns a document into a scenario
//! once per process: an alive scenario grounded from the same document is reused (so results
//! sent back to the process that loaded the scenario refer to the very same scenario), and the
//! last few re-grounded ones are kept alive so a stream of results does not re-ground per item.

use std::collections::{HashMap, VecDeque};
use std::sync::{Arc, Mutex, Weak};

use obtea_scenario as sc;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors;

/// What a scenario is re-grounded from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Document {
    /// Scenario TOML and the name used in its locations (the file path for `from_file`).
    Toml {
        name: String,
        text: String,
    },
    Pddl(PddlTexts),
    /// A `ScenarioBuilder` document (`ScenarioBuilder::to_json`).
    Built(String),
}

/// A PDDL domain and problem as read, with the names used in their locations and the DNF
/// bound they were grounded with.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct PddlTexts {
    pub domain_name: String,
    pub domain: String,
    pub problem_name: String,
    pub problem: String,
    pub max_dnf_terms: usize,
}

impl PddlTexts {
    /// Parses and grounds the texts (`Scenario.from_pddl*` and unpickling both call this).
    pub fn import(&self) -> Result<obtea_pddl::Imported, obtea_pddl::PddlError> {
        let opt = obtea_pddl::GroundOptions {
            max_dnf_terms: self.max_dnf_terms,
            ..Default::default()
        };
        let d = obtea_pddl::parse_domain(&self.domain_name, &self.domain)?;
        let p = obtea_pddl::parse_problem(&self.problem_name, &self.problem)?;
        obtea_pddl::to_scenario_with(&d, &p, &opt)
    }
}

/// How many re-grounded scenarios are kept alive when nothing else holds them.
const KEEP_ALIVE: usize = 4;

struct Entry {
    scenario: Weak<sc::Scenario>,
    document: Arc<Document>,
    /// The document as the Python tuple `__reduce__` returns, made once per scenario so one
    /// pickle holding several objects of the scenario stores the text once (pickle's memo).
    tuple: Option<Py<PyTuple>>,
}

#[derive(Default)]
struct Registry {
    /// Keyed by the scenario's address; `scenario` tells whether it is still that scenario.
    by_address: HashMap<usize, Entry>,
    by_document: HashMap<Arc<Document>, Weak<sc::Scenario>>,
    recent: VecDeque<Arc<sc::Scenario>>,
}

impl Registry {
    fn prune(&mut self) {
        self.by_address.retain(|_, e| e.scenario.strong_count() > 0);
        self.by_document.retain(|_, w| w.strong_count() > 0);
    }
    fn insert(&mut self, scen: &Arc<sc::Scenario>, document: Arc<Document>) {
        self.prune();
        self.by_document
            .insert(document.clone(), Arc::downgrade(scen));
        self.by_address.insert(
            Arc::as_ptr(scen) as usize,
            Entry {
                scenario: Arc::downgrade(scen),
                document,
                tuple: None,
            },
        );
    }
    fn entry(&mut self, scen: &Arc<sc::Scenario>) -> Option<&mut Entry> {
        self.by_address
            .get_mut(&(Arc::as_ptr(scen) as usize))
            .filter(|e| e.scenario.upgrade().is_some_and(|s| Arc::ptr_eq(&s, scen)))
    }
}

static REGISTRY: Mutex<Option<Registry>> = Mutex::new(None);

fn with_registry<T>(f: impl FnOnce(&mut Registry) -> T) -> T {
    let mut guard = REGISTRY.lock().unwrap_or_else(|e| e.into_inner());
    f(guard.get_or_insert_with(Registry::default))
}

/// Records the document `scen` was grounded from (the loaders call this).
pub fn remember(scen: &Arc<sc::Scenario>, document: Document) {
    with_registry(|r| r.insert(scen, Arc::new(document)));
}

/// Whether `scen` was grounded from a PDDL domain and problem (read, or re-grounded after
/// unpickling): `plan` picks its default planner by this, as the CLI does by its input.
pub fn is_pddl(scen: &Arc<sc::Scenario>) -> bool {
    with_registry(|r| {
        r.entry(scen)
            .is_some_and(|e| matches!(*e.document, Document::Pddl(_)))
    })
}

fn document_tuple<'py>(py: Python<'py>, d: &Document) -> PyResult<Bound<'py, PyTuple>> {
    match d {
        Document::Toml { name, text } => ("toml", name, text).into_pyobject(py),
        Document::Pddl(p) => {
            let (dn, dt, pn, pt) = (&p.domain_name, &p.domain, &p.problem_name, &p.problem);
            ("pddl", dn, dt, pn, pt, p.max_dnf_terms).into_pyobject(py)
        }
        Document::Built(json) => ("built", json).into_pyobject(py),
    }
}

/// The source document of `scen`, as the tuple pickles store.
pub fn scenario_state(py: Python<'_>, scen: &Arc<sc::Scenario>) -> PyResult<Py<PyTuple>> {
    if let Some(t) = with_registry(|r| {
        r.entry(scen)
            .and_then(|e| e.tuple.as_ref().map(|t| t.clone_ref(py)))
    }) {
        return Ok(t);
    }
    let document = match with_registry(|r| r.entry(scen).map(|e| e.document.clone())) {
        Some(d) => d,
        None => {
            let d = Arc::new(Document::Built(sc::ScenarioBuilder::of(scen).to_json()));
            with_registry(|r| r.insert(scen, d.clone()));
            d
        }
    };
    let tuple = document_tuple(py, &document)?.unbind();
    with_registry(|r| {
        if let Some(e) = r.entry(scen) {
            e.tuple = Some(tuple.clone_ref(py));
        }
    });
    Ok(tuple)
}

fn document_from(state: &Bound<'_, PyAny>) -> PyResult<Document> {
    let kind: String = state.get_item(0)?.extract()?;
    Ok(match kind.as_str() {
        "toml" => {
            let (_, name, text): (String, String, String) = state.extract()?;
            Document::Toml { name, text }
        }
        "pddl" => {
            let (_, dn, dt, pn, pt, terms) =
                state.extract::<(String, String, String, String, String, usize)>()?;
            Document::Pddl(PddlTexts {
                domain_name: dn,
                domain: dt,
                problem_name: pn,
                problem: pt,
                max_dnf_terms: terms,
            })
        }
        "built" => Document::Built(state.get_item(1)?.extract()?),
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown scenario document kind {other:?}"
            )))
        }
    })
}

/// The scenario of a document: one already grounded from it in this process, or a new one.
fn ground(py: Python<'_>, document: Document) -> PyResult<Arc<sc::Scenario>> {
    let alive = with_registry(|r| r.by_document.get(&document).and_then(Weak::upgrade));
    if let Some(s) = alive {
        return Ok(s);
    }
    let scen = match &document {
        Document::Toml { name, text } => Arc::new(
            py.detach(|| sc::Scenario::from_toml(name, text))
                .map_err(|e| errors::scenario_error(py, e))?,
        ),
        Document::Pddl(texts) => {
            let imported = py
                .detach(|| texts.import())
                .map_err(|e| errors::pddl_error(py, e))?;
            Arc::new(imported.scenario)
        }
        Document::Built(json) => {
            let builder = sc::ScenarioBuilder::from_json(json).map_err(errors::spec_error)?;
            Arc::new(
                py.detach(|| builder.finish())
                    .map_err(errors::builder_error)?,
            )
        }
    };
    with_registry(|r| {
        r.insert(&scen, Arc::new(document));
        r.recent.push_back(scen.clone());
        if r.recent.len() > KEEP_ALIVE {
            r.recent.pop_front();
        }
    });
    Ok(scen)
}

pub fn scenario_of(state: &Bound<'_, PyAny>) -> PyResult<Arc<sc::Scenario>> {
    ground(state.py(), document_from(state)?)
}
