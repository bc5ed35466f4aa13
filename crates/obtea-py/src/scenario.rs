//! `Scenario`, `Action`, `Predicate`, `Goal`, `parse_goal`.
//!
//! The Python face of one Rust type (`obtea_scenario::Scenario`) and its small companions, each
//! method a conversion; the state conversions are in `state.rs`, the dataset readers in `datasets.rs`.

use std::sync::{Arc, Mutex};

use obtea_planner::PlanningContext;

use obtea_logic::{Dnf, Formula};
use obtea_scenario as sc;
use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFrozenSet};

use crate::errors;
use crate::scenario_document as document;
use crate::state::{state_from_py, state_to_py};

/// A ground condition predicate and its parameter types.
#[pyclass(frozen, module = "obtea_rs", name = "Predicate")]
#[derive(Clone)]
pub struct PyPredicate {
    #[pyo3(get)]
    pub(crate) name: String,
    /// Parameter type names.
    #[pyo3(get)]
    pub(crate) params: Vec<String>,
}

#[pymethods]
impl PyPredicate {
    fn __str__(&self) -> String {
        format!("{}({})", self.name, self.params.join(", "))
    }
    fn __repr__(&self) -> String {
        format!("Predicate({:?}, {:?})", self.name, self.params)
    }
}

/// A ground action: `pre` literals (`~` for negated ones), `add` and `delete` atoms, and cost.
#[pyclass(frozen, module = "obtea_rs", name = "Action")]
#[derive(Clone)]
pub struct PyAction {
    #[pyo3(get)]
    pub(crate) name: String,
    /// The action predicate (schema name), e.g. `PickUp`.
    #[pyo3(get)]
    pub(crate) schema: String,
    #[pyo3(get)]
    pub(crate) args: Vec<String>,
    #[pyo3(get)]
    pub(crate) pre: Vec<String>,
    #[pyo3(get)]
    pub(crate) add: Vec<String>,
    #[pyo3(get)]
    pub(crate) delete: Vec<String>,
    #[pyo3(get)]
    pub(crate) cost: u64,
}

#[pymethods]
impl PyAction {
    fn __str__(&self) -> String {
        self.name.clone()
    }
    fn __repr__(&self) -> String {
        format!(
            "Action({:?}, cost={}, pre={:?}, add={:?}, delete={:?})",
            self.name, self.cost, self.pre, self.add, self.delete
        )
    }
}

fn action_to_py(s: &sc::Scenario, a: &sc::GroundAction) -> PyAction {
    PyAction {
        name: a.name.clone(),
        schema: s.schemas[a.schema].predicate.clone(),
        args: a
            .args
            .iter()
            .map(|&o| s.objects[o as usize].name.clone())
            .collect(),
        pre: s.literal_names(&a.pre),
        add: s.atom_names(&a.add),
        delete: s.atom_names(&a.del),
        cost: a.cost,
    }
}

/// The planning context last built, with the start state it was built for.
type CachedContext = Option<(sc::State, Arc<PlanningContext>)>;

/// A validated, grounded scenario (objects, predicates, ground actions, initial state).
///
/// Immutable and shareable between threads.
#[pyclass(frozen, module = "obtea_rs", name = "Scenario")]
#[derive(Clone)]
pub struct PyScenario {
    pub inner: Arc<sc::Scenario>,
    /// The planner's precomputation for the last start state planned from (shared by clones),
    /// so planning many goals from one state does not redo it on every call.
    context: Arc<Mutex<CachedContext>>,
}

impl PyScenario {
    pub fn new(inner: Arc<sc::Scenario>) -> Self {
        PyScenario {
            inner,
            context: Arc::default(),
        }
    }

    /// The planning context for `start`, cached for the last start state used. Call without
    /// the GIL: building one takes a while on large scenarios.
    pub fn context(&self, start: &sc::State) -> Arc<PlanningContext> {
        let mut slot = self.context.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((s, c)) = slot.as_ref() {
            if s == start {
                return c.clone();
            }
        }
        let c = Arc::new(PlanningContext::new(&self.inner, start));
        *slot = Some((start.clone(), c.clone()));
        c
    }

    pub fn resolve_action(&self, name: &str) -> PyResult<sc::ActionId> {
        self.inner.action_by_any_name(name).ok_or_else(|| {
            let names = self.inner.actions.iter().map(|a| &a.name);
            match sc::closest(name, names) {
                Some(s) => {
                    PyKeyError::new_err(format!("unknown action `{name}` (did you mean `{s}`?)"))
                }
                None => PyKeyError::new_err(format!("unknown action `{name}`")),
            }
        })
    }
}

impl PyScenario {
    /// Grounds PDDL texts (recorded for pickling) and checks the problem's goal.
    pub(crate) fn pddl(
        py: Python<'_>,
        dn: &str,
        dt: &str,
        pn: &str,
        pt: &str,
        max_terms: usize,
    ) -> PyResult<(Self, PyGoal)> {
        let texts = document::PddlTexts {
            domain_name: dn.to_string(),
            domain: dt.to_string(),
            problem_name: pn.to_string(),
            problem: pt.to_string(),
            max_dnf_terms: max_terms,
        };
        let r = py.detach(|| texts.import());
        let imported = r.map_err(|e| errors::pddl_error(py, e))?;
        let (scen, goal) = (imported.scenario, imported.goal);
        let text = goal.text.clone();
        let scen = Arc::new(scen);
        document::remember(&scen, document::Document::Pddl(texts));
        Ok((
            PyScenario::new(scen.clone()),
            PyGoal {
                text,
                formula: goal.formula.clone(),
                checked: Some((scen, goal)),
                raw_dnf: None,
                max_dnf_terms: max_terms,
            },
        ))
    }
}

/// A `goal` argument: a Goal, formula text, or None for the scenario's default goal.
pub fn goal_arg(
    py: Python<'_>,
    scen: &PyScenario,
    goal: Option<&Bound<'_, PyAny>>,
    max_dnf_terms: usize,
) -> PyResult<PyGoal> {
    match goal {
        Some(g) if !g.is_none() => match g.cast::<PyGoal>() {
            Ok(g) => Ok(g.get().clone()),
            Err(_) => {
                let text: String = g.extract().map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(
                        "goal must be a Goal, a formula string or None",
                    )
                })?;
                PyGoal::checked(py, scen, &text, max_dnf_terms)
            }
        },
        _ => match &scen.inner.default_goal {
            Some(text) => PyGoal::checked(py, scen, text, max_dnf_terms),
            None => Err(errors::GoalError::new_err(format!(
                "no goal: pass one, or give scenario `{}` a [goal] default",
                scen.inner.name
            ))),
        },
    }
}

#[pymethods]
impl PyScenario {
    /// Reads and validates a scenario TOML file (see docs/scenario-format.md).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        // Read here rather than by `Scenario::from_file` so the text is kept for pickling,
        // through the CLI's reader: only a regular file of at most 64 MiB, checked before it
        // is opened, so a FIFO, `/dev/zero` or a huge sparse file is refused at once.
        let read = py.detach(|| sc::read_file_capped(&path, sc::DEFAULT_MAX_FILE_BYTES));
        match read {
            Ok(text) => Self::from_toml(py, text, path.display().to_string()),
            Err(e) => Err(errors::scenario_error(py, sc::ScenarioError::Read(e))),
        }
    }

    /// Validates a scenario given as TOML text; `name` is the file name used in locations.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>".to_string()))]
    fn from_toml(py: Python<'_>, text: String, name: String) -> PyResult<Self> {
        let r = py.detach(|| sc::Scenario::from_toml(&name, &text));
        let scen = Arc::new(r.map_err(|e| errors::scenario_error(py, e))?);
        document::remember(&scen, document::Document::Toml { name, text });
        Ok(PyScenario::new(scen))
    }

    /// Builds a scenario in code: `types` maps type names to object names, `predicates` maps
    /// predicate names to parameter type names, `actions` lists `(name, pre, add, delete, cost)`
    /// with literals written as atom names (`On(A,B)`, `~On(A,B)` in `pre`).
    #[staticmethod]
    #[pyo3(signature = (name, types, predicates, actions, initial = Vec::new(), default_goal = None))]
    fn build(
        name: String,
        types: Vec<(String, Vec<String>)>,
        predicates: Vec<(String, Vec<String>)>,
        actions: Vec<sc::ActionSpec>,
        initial: Vec<String>,
        default_goal: Option<String>,
    ) -> PyResult<Self> {
        fn refs(v: &[String]) -> Vec<&str> {
            v.iter().map(String::as_str).collect()
        }
        crate::build_names::check_build_names(&types, &predicates, &actions)?;
        let mut b = sc::ScenarioBuilder::new(&name);
        for (t, objs) in &types {
            b.add_type(t, &refs(objs));
        }
        for (p, params) in &predicates {
            b.add_predicate(p, &refs(params));
        }
        for (n, pre, add, del, cost) in &actions {
            b.add_action(n, &refs(pre), &refs(add), &refs(del), *cost);
        }
        b.initial(&refs(&initial));
        if let Some(g) = &default_goal {
            b.default_goal(g);
        }
        // Pickled, the scenario travels as `ScenarioBuilder::of` of it, which rebuilds it.
        b.finish()
            .map(|s| PyScenario::new(Arc::new(s)))
            .map_err(errors::builder_error)
    }

    /// Reads a PDDL domain and problem (STRIPS, typing, negative preconditions, equality,
    /// action costs; see the obtea-pddl docs) and grounds them. Returns `(scenario, goal)`: the
    /// problem's goal, checked against the scenario. The scenario's `default_goal` is the goal's
    /// text (so `plan(scenario)` plans for it), set by obtea-pddl. Raises PddlError with
    /// `file`, `line`, `column`. When ground actions have too many cases of conditional effects
    /// to compile, the task is planned at import and the scenario holds only the steps of that
    /// plan (its `description` says so): plan it for the problem's goal from its initial state.
    #[staticmethod]
    #[pyo3(signature = (domain, problem, *, max_dnf_terms = obtea_logic::DEFAULT_MAX_DNF_TERMS))]
    fn from_pddl(
        py: Python<'_>,
        domain: std::path::PathBuf,
        problem: std::path::PathBuf,
        max_dnf_terms: usize,
    ) -> PyResult<(Self, PyGoal)> {
        let (dn, pn) = (domain.display().to_string(), problem.display().to_string());
        // The CLI's reader (see `from_file`): a FIFO or a device is refused, never read.
        let read = |p: &std::path::Path| {
            sc::read_file_capped(p, sc::DEFAULT_MAX_FILE_BYTES).map_err(|e| {
                let kind = if e.is_limit() {
                    obtea_pddl::PddlErrorKind::Limit
                } else {
                    obtea_pddl::PddlErrorKind::Io
                };
                let file = p.display().to_string();
                errors::pddl_error(
                    py,
                    obtea_pddl::PddlError::in_file(kind, &file, e.to_string()),
                )
            })
        };
        let (dt, pt) = (read(&domain)?, read(&problem)?);
        Self::pddl(py, &dn, &dt, &pn, &pt, max_dnf_terms)
    }

    /// `from_pddl` for texts; `domain_name` / `problem_name` are used in error locations.
    #[staticmethod]
    #[pyo3(signature = (domain, problem, *, domain_name = "domain.pddl".to_string(), problem_name = "problem.pddl".to_string(), max_dnf_terms = obtea_logic::DEFAULT_MAX_DNF_TERMS))]
    fn from_pddl_text(
        py: Python<'_>,
        domain: &str,
        problem: &str,
        domain_name: String,
        problem_name: String,
        max_dnf_terms: usize,
    ) -> PyResult<(Self, PyGoal)> {
        Self::pddl(
            py,
            &domain_name,
            domain,
            &problem_name,
            problem,
            max_dnf_terms,
        )
    }

    /// The scenario as PDDL `(domain_text, problem_text)`: one parameterless action per ground
    /// action, and a problem with the initial state and `goal` (a Goal or formula text; default:
    /// the scenario's default goal) in DNF. Fast Downward and other planners read it.
    #[pyo3(signature = (goal = None, *, max_dnf_terms = obtea_logic::DEFAULT_MAX_DNF_TERMS))]
    fn to_pddl(
        &self,
        py: Python<'_>,
        goal: Option<&Bound<'_, PyAny>>,
        max_dnf_terms: usize,
    ) -> PyResult<(String, String)> {
        let g = goal_arg(py, self, goal, max_dnf_terms)?.for_scenario(py, self)?;
        Ok(obtea_pddl::scenario_to_pddl(&self.inner, &g.dnf))
    }

    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }
    #[getter]
    fn source(&self) -> &str {
        &self.inner.source
    }
    #[getter]
    fn default_goal(&self) -> Option<String> {
        self.inner.default_goal.clone()
    }
    /// Object names, in declaration order.
    #[getter]
    fn objects(&self) -> Vec<String> {
        self.inner.objects.iter().map(|o| o.name.clone()).collect()
    }
    /// Type name → its objects (supertypes included).
    #[getter]
    fn types<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for t in &self.inner.types {
            let objs: Vec<&str> = t
                .objects
                .iter()
                .map(|&o| self.inner.objects[o as usize].name.as_str())
                .collect();
            d.set_item(&t.name, objs)?;
        }
        Ok(d)
    }
    #[getter]
    fn predicates(&self) -> Vec<PyPredicate> {
        self.inner
            .predicates
            .iter()
            .map(|p| PyPredicate {
                name: p.name.clone(),
                params: p
                    .params
                    .iter()
                    .map(|&t| self.inner.types[t as usize].name.clone())
                    .collect(),
            })
            .collect()
    }
    /// Ground atom names in id order, e.g. `On(Coffee,Table3)`.
    #[getter]
    fn atoms(&self) -> Vec<String> {
        self.inner.atoms.iter().map(|a| a.name.clone()).collect()
    }
    /// Ground actions in id order.
    #[getter]
    fn actions(&self) -> Vec<PyAction> {
        self.inner
            .actions
            .iter()
            .map(|a| action_to_py(&self.inner, a))
            .collect()
    }
    /// `(signature, cost)` of each declared action schema.
    #[getter]
    fn action_schemas(&self) -> Vec<(String, u64)> {
        self.inner
            .schemas
            .iter()
            .map(|s| (s.signature.clone(), s.cost))
            .collect()
    }
    #[getter]
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyFrozenSet>> {
        state_to_py(py, &self.inner, &self.inner.initial_state)
    }
    /// Alias → object name.
    #[getter]
    fn aliases(&self) -> Vec<(String, String)> {
        self.inner
            .aliases
            .iter()
            .map(|(a, o)| (a.clone(), self.inner.objects[*o as usize].name.clone()))
            .collect()
    }
    /// `(instruction, goal)` few-shot examples.
    #[getter]
    fn examples(&self) -> Vec<(String, String)> {
        self.inner
            .examples
            .iter()
            .map(|e| (e.instruction.clone(), e.goal.clone()))
            .collect()
    }

    /// The ground action named `PickUp(Coffee)` or, in the dataset form, `PickUp_Coffee`.
    fn action(&self, name: &str) -> PyResult<PyAction> {
        let id = self.resolve_action(name)?;
        Ok(action_to_py(&self.inner, &self.inner.actions[id as usize]))
    }

    /// Validates a state (iterable of atom names, either syntax) and returns it as a frozenset.
    fn state<'py>(
        &self,
        py: Python<'py>,
        atoms: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyFrozenSet>> {
        let s = state_from_py(&self.inner, Some(atoms))?;
        state_to_py(py, &self.inner, &s)
    }

    /// Parses and checks a goal against this scenario (same as `parse_goal(text, scenario)`).
    #[pyo3(signature = (text, *, max_dnf_terms = obtea_logic::DEFAULT_MAX_DNF_TERMS))]
    fn parse_goal(slf: &Bound<'_, Self>, text: &str, max_dnf_terms: usize) -> PyResult<PyGoal> {
        PyGoal::checked(slf.py(), slf.get(), text, max_dnf_terms)
    }

    /// Runs a sequence of actions (either name form) from `state` (default: initial state).
    /// Returns `(total cost, final state)`; raises ValueError at the first inapplicable action.
    #[pyo3(signature = (actions, state = None))]
    fn execute<'py>(
        &self,
        py: Python<'py>,
        actions: Vec<String>,
        state: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(u64, Bound<'py, PyFrozenSet>)> {
        let mut s = state_from_py(&self.inner, state)?;
        let ids = actions
            .iter()
            .map(|a| self.resolve_action(a))
            .collect::<PyResult<Vec<_>>>()?;
        match self.inner.execute_plan(&mut s, &ids) {
            Ok(cost) => Ok((cost, state_to_py(py, &self.inner, &s)?)),
            Err(a) => {
                let i = ids.iter().position(|&x| x == a).unwrap_or(0);
                Err(PyValueError::new_err(format!(
                    "action {} (`{}`) is not applicable: its preconditions {} do not hold",
                    i + 1,
                    self.inner.actions[a as usize].name,
                    self.inner
                        .condition_text(&self.inner.actions[a as usize].pre)
                )))
            }
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "<Scenario {:?}: {} objects, {} predicates, {} atoms, {} ground actions>",
            self.inner.name,
            self.inner.objects.len(),
            self.inner.predicates.len(),
            self.inner.n_atoms(),
            self.inner.actions.len()
        )
    }
}

/// A goal formula. Parsed with a scenario it is checked (known names, arity, types) and its DNF
/// is over the scenario's atoms; parsed without one it is syntax only.
#[pyclass(frozen, module = "obtea_rs", name = "Goal")]
#[derive(Clone)]
pub struct PyGoal {
    pub text: String,
    pub formula: Formula,
    /// Set when checked against a scenario.
    pub checked: Option<(Arc<sc::Scenario>, sc::Goal)>,
    /// Syntax-only DNF (when no scenario).
    pub raw_dnf: Option<Dnf<String>>,
    pub max_dnf_terms: usize,
}

impl PyGoal {
    pub fn checked(
        py: Python<'_>,
        scen: &PyScenario,
        text: &str,
        max_terms: usize,
    ) -> PyResult<Self> {
        let g = scen
            .inner
            .parse_goal_with_cap(text, max_terms)
            .map_err(|e| errors::goal_error(py, text, &e))?;
        Ok(PyGoal {
            text: text.to_string(),
            formula: g.formula.clone(),
            checked: Some((scen.inner.clone(), g)),
            raw_dnf: None,
            max_dnf_terms: max_terms,
        })
    }

    pub(crate) fn unchecked(py: Python<'_>, text: &str, max_terms: usize) -> PyResult<Self> {
        let formula = obtea_logic::parse_formula(text)
            .map_err(|e| errors::goal_error(py, text, &sc::GoalError::Syntax(e)))?;
        let dnf = formula.dnf(max_terms).map_err(|e| {
            errors::goal_error(py, text, &sc::GoalError::TooManyTerms(e.to_string()))
        })?;
        if dnf.is_contradiction() {
            return Err(errors::goal_error(py, text, &sc::GoalError::Contradiction));
        }
        Ok(PyGoal {
            text: text.to_string(),
            formula,
            checked: None,
            raw_dnf: Some(dnf),
            max_dnf_terms: max_terms,
        })
    }

    /// This goal checked against `scen` (re-checked if it was parsed without it or for another).
    pub fn for_scenario(&self, py: Python<'_>, scen: &PyScenario) -> PyResult<sc::Goal> {
        if let Some((s, g)) = &self.checked {
            if Arc::ptr_eq(s, &scen.inner) {
                return Ok(g.clone());
            }
        }
        scen.inner
            .goal_from_formula(&self.text, self.formula.clone(), self.max_dnf_terms)
            .map_err(|e| errors::goal_error(py, &self.text, &e))
    }
}

#[pymethods]
impl PyGoal {
    /// The text as given.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }
    #[getter]
    fn scenario(&self) -> Option<PyScenario> {
        self.checked
            .as_ref()
            .map(|(s, _)| PyScenario::new(s.clone()))
    }
    /// The disjunctive normal form: a list of terms (sub-goals), each a list of literals such
    /// as `On(Coffee,Table3)` or `~Active(AC)`.
    fn dnf(&self) -> Vec<Vec<String>> {
        match (&self.checked, &self.raw_dnf) {
            (Some((s, g)), _) => g
                .dnf
                .terms
                .iter()
                .map(|t| t.iter().map(|&l| s.literal_name(l)).collect())
                .collect(),
            (None, Some(d)) => d
                .terms
                .iter()
                .map(|t| t.iter().map(|l| l.to_string()).collect())
                .collect(),
            (None, None) => vec![],
        }
    }
    /// The atoms the formula mentions, in source order (canonical names).
    fn atoms(&self) -> Vec<String> {
        self.formula.atoms().iter().map(|a| a.key()).collect()
    }
    /// Whether the goal holds in `state` (an iterable of atom names).
    fn holds(&self, state: &Bound<'_, PyAny>) -> PyResult<bool> {
        match &self.checked {
            Some((s, g)) => {
                let st = state_from_py(s, Some(state))?;
                Ok(g.dnf.eval(|&a| st.contains(a)))
            }
            None => {
                let mut names = std::collections::HashSet::new();
                for item in state.try_iter()? {
                    let n: String = item?.extract()?;
                    let key = match obtea_logic::parse_formula(&n) {
                        Ok(Formula::Atom(a)) => a.key(),
                        _ => n,
                    };
                    names.insert(key);
                }
                Ok(self.formula.eval(&mut |a| names.contains(&a.key())))
            }
        }
    }
    fn __str__(&self) -> String {
        self.formula.to_string()
    }
    fn __repr__(&self) -> String {
        format!("Goal({:?})", self.formula.to_string())
    }
}

/// Parses a goal formula (`On(Coffee,Table3) & ~Active(AC)`, or the dataset form
/// `On_Coffee_Table3 & ~Active_AC`). With `scenario`, the names are checked against it.
#[pyfunction]
#[pyo3(signature = (text, scenario = None, *, max_dnf_terms = obtea_logic::DEFAULT_MAX_DNF_TERMS))]
pub fn parse_goal(
    py: Python<'_>,
    text: &str,
    scenario: Option<&Bound<'_, PyScenario>>,
    max_dnf_terms: usize,
) -> PyResult<PyGoal> {
    match scenario {
        Some(s) => PyGoal::checked(py, s.get(), text, max_dnf_terms),
        None => PyGoal::unchecked(py, text, max_dnf_terms),
    }
}
