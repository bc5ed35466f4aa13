//! What a pickled scenario is re-grounded from, and the per-process registry behind it.
//!
//! A scenario travels as its source document, never as grounded tables: the TOML text (or the
//! PDDL domain and problem texts) it was read from, recorded by the loaders through
//! [`remember`], or, for one made by `Scenario.build` or the random generator, a
//! `ScenarioBuilder` JSON document derived from it. [`ground`] turns a document into a scenario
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
    Toml { name: String, text: String },
    Pddl {
        domain_name: String,
        domain: String,
        problem_name: String,
        problem: String,
        max_dnf_terms: usize,
    },
    /// A `BuiltScenario` as JSON.
    Built(String),
}

/// A scenario as `ScenarioBuilder` input: what `Scenario.build` takes, plus description and
/// aliases. The builder grounds it to the same atoms and actions, in the same order, as the
/// scenario it was derived from when that one was built by the builder too.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct BuiltScenario {
    schema: String,
    version: u32,
    name: String,
    description: String,
    types: Vec<(String, Vec<String>)>,
    predicates: Vec<(String, Vec<String>)>,
    actions: Vec<ActionSpec>,
    initial: Vec<String>,
    default_goal: Option<String>,
    aliases: Vec<(String, String)>,
}

/// A ground action as `Scenario.build` takes it: name, preconditions, adds, deletes, cost.
pub type ActionSpec = (String, Vec<String>, Vec<String>, Vec<String>, u64);

const BUILT_SCHEMA: &str = "obtea-built-scenario";

impl BuiltScenario {
    /// What `Scenario.build` was given.
    pub fn new(
        name: String,
        types: Vec<(String, Vec<String>)>,
        predicates: Vec<(String, Vec<String>)>,
        actions: Vec<ActionSpec>,
        initial: Vec<String>,
        default_goal: Option<String>,
    ) -> Self {
        BuiltScenario {
            schema: BUILT_SCHEMA.into(),
            version: 1,
            name,
            description: String::new(),
            types,
            predicates,
            actions,
            initial,
            default_goal,
            aliases: vec![],
        }
    }

    fn of(s: &sc::Scenario) -> Self {
        let object = |o: &sc::ObjectId| s.objects[*o as usize].name.clone();
        BuiltScenario {
            schema: BUILT_SCHEMA.into(),
            version: 1,
            name: s.name.clone(),
            description: s.description.clone(),
            types: s
                .types
                .iter()
                .map(|t| (t.name.clone(), t.objects.iter().map(object).collect()))
                .collect(),
            predicates: s
                .predicates
                .iter()
                .map(|p| {
                    let params = p.params.iter().map(|&t| s.types[t as usize].name.clone());
                    (p.name.clone(), params.collect())
                })
                .collect(),
            actions: s
                .actions
                .iter()
                .map(|a| {
                    (
                        a.name.clone(),
                        s.literal_names(&a.pre),
                        s.atom_names(&a.add),
                        s.atom_names(&a.del),
                        a.cost,
                    )
                })
                .collect(),
            initial: s.state_names(&s.initial_state),
            default_goal: s.default_goal.clone(),
            aliases: s
                .aliases
                .iter()
                .map(|(a, o)| (a.clone(), object(o)))
                .collect(),
        }
    }

    /// Grounds the document with `ScenarioBuilder`; every problem is one message.
    pub fn build(&self) -> Result<sc::Scenario, sc::BuildError> {
        fn refs(v: &[String]) -> Vec<&str> {
            v.iter().map(String::as_str).collect()
        }
        let mut b = sc::ScenarioBuilder::new(&self.name);
        b.description(&self.description);
        for (t, objs) in &self.types {
            b.add_type(t, &refs(objs));
        }
        for (p, params) in &self.predicates {
            b.add_predicate(p, &refs(params));
        }
        for (n, pre, add, del, cost) in &self.actions {
            b.add_action(n, &refs(pre), &refs(add), &refs(del), *cost);
        }
        b.initial(&refs(&self.initial));
        if let Some(g) = &self.default_goal {
            b.default_goal(g);
        }
        for (alias, object) in &self.aliases {
            b.alias(alias, object);
        }
        b.finish()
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

fn document_tuple<'py>(py: Python<'py>, d: &Document) -> PyResult<Bound<'py, PyTuple>> {
    match d {
        Document::Toml { name, text } => ("toml", name, text).into_pyobject(py),
        Document::Pddl {
            domain_name,
            domain,
            problem_name,
            problem,
            max_dnf_terms,
        } => (
            "pddl",
            domain_name,
            domain,
            problem_name,
            problem,
            *max_dnf_terms,
        )
            .into_pyobject(py),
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
            let json = serde_json::to_string(&BuiltScenario::of(scen))
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let d = Arc::new(Document::Built(json));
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
            let (_, domain_name, domain, problem_name, problem, max_dnf_terms) =
                state.extract::<(String, String, String, String, String, usize)>()?;
            Document::Pddl {
                domain_name,
                domain,
                problem_name,
                problem,
                max_dnf_terms,
            }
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
        Document::Pddl {
            domain_name,
            domain,
            problem_name,
            problem,
            max_dnf_terms,
        } => {
            let opt = obtea_pddl::GroundOptions {
                max_dnf_terms: *max_dnf_terms,
                ..Default::default()
            };
            let imported = py
                .detach(|| {
                    let d = obtea_pddl::parse_domain(domain_name, domain)?;
                    let p = obtea_pddl::parse_problem(problem_name, problem)?;
                    obtea_pddl::to_scenario_with(&d, &p, &opt)
                })
                .map_err(|e| errors::pddl_error(py, e))?;
            Arc::new(imported.scenario)
        }
        Document::Built(json) => {
            let built: BuiltScenario = serde_json::from_str(json)
                .map_err(|e| PyValueError::new_err(format!("bad scenario document: {e}")))?;
            if built.schema != BUILT_SCHEMA || built.version != 1 {
                return Err(PyValueError::new_err(format!(
                    "unsupported scenario document {:?} version {}",
                    built.schema, built.version
                )));
            }
            Arc::new(built.build().map_err(errors::builder_error)?)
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
