//! Every Rust error becomes a Python exception here, and only here. Messages are the ones the CLI
//! prints (`obtea plan` / `obtea check`); the structured parts (locations, issues, limits) are set
//! as attributes on the exception instance.

use obtea_planner::{Limit, PlanError as RsPlanError};
use obtea_scenario::{
    GoalError as RsGoalError, GoalIssueKind, Scenario, ScenarioError as RsScenarioError,
};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::subgoal::PySubgoal;

pyo3::create_exception!(
    obtea_rs,
    ObteaError,
    PyException,
    "Base class of every error raised by obtea_rs."
);
pyo3::create_exception!(
    obtea_rs,
    ScenarioError,
    ObteaError,
    "A scenario file cannot be read or is invalid. `.diagnostics` lists every problem with its location; `.path` is set for I/O errors."
);
pyo3::create_exception!(
    obtea_rs,
    PddlError,
    ScenarioError,
    "A PDDL domain or problem cannot be read, is malformed or uses an unsupported construct. `.kind` is 'io', 'syntax', 'unsupported', 'invalid' or 'limit'; `.file`, `.line`, `.column` locate the problem when known (also as the single entry of `.diagnostics`); `.path` is set when a file cannot be read."
);
pyo3::create_exception!(
    obtea_rs,
    TreeImportError,
    ObteaError,
    "A JSON tree document cannot be imported. `.source` names the text; syntax errors set `.line` / `.column`, invalid content sets `.json_path` (e.g. `tree.children[1].name`)."
);
pyo3::create_exception!(
    obtea_rs,
    LlmError,
    ObteaError,
    "The language-model server could not be used: refused, timed out, HTTP 429/5xx or malformed answers after every retry (`.kind == 'transport'`), or a request it rejected (`.kind == 'rejected'`, `.status`). `.url` is the server; `.transcript` what happened before (never the API key)."
);
pyo3::create_exception!(
    obtea_rs,
    NeedsClarification,
    ObteaError,
    "The instruction names something the scenario lacks, or stays ambiguous: no goal was made. `.question` is what to ask the user, `.options` the closest choices the scenario offers, `.reason` one of 'unknown_object', 'missing_argument', 'ambiguous', 'no_goal'. Raised by `interpret`, it also has `.instruction` (what was asked about) and `.answer(text)`: an option's number or words, read by the offline parser; it returns the next Interpretation or raises the next NeedsClarification."
);
pyo3::create_exception!(
    obtea_rs,
    NoValidGoal,
    ObteaError,
    "The model gave no goal the scenario's checker accepts within `max_feedback` feedback rounds. `.rounds`, `.last_answer`, `.last_error`; `.transcript` lists every round."
);
pyo3::create_exception!(
    obtea_rs,
    GoalError,
    ObteaError,
    "A goal cannot be planned for: base of GoalSyntaxError and GoalSemanticError; raised itself for contradictory goals and DNF blow-ups. `.text` is the goal, `.issues` the located problems."
);
pyo3::create_exception!(
    obtea_rs,
    GoalSyntaxError,
    GoalError,
    "The goal text is not a well-formed formula; `.column` / `.offset` point at the problem."
);
pyo3::create_exception!(
    obtea_rs,
    GoalSemanticError,
    GoalError,
    "The goal names predicates or objects the scenario does not have, or uses them with the wrong arity or types."
);
pyo3::create_exception!(
    obtea_rs,
    PlanError,
    ObteaError,
    "Planning failed: base of UnreachableGoal and LimitReached."
);
pyo3::create_exception!(
    obtea_rs,
    UnreachableGoal,
    PlanError,
    "No sub-goal of the goal is reachable from the start state; `.subgoals` has the per-sub-goal reports."
);
pyo3::create_exception!(
    obtea_rs,
    LimitReached,
    PlanError,
    "An expansion or time limit was reached before a tree was found; `.limit` is 'expanded', 'time' or 'memory'."
);

/// A problem in a scenario file, with where it is.
#[pyclass(frozen, module = "obtea_rs", name = "Diagnostic")]
#[derive(Clone)]
pub struct PyDiagnostic {
    #[pyo3(get)]
    pub file: String,
    #[pyo3(get)]
    pub line: usize,
    #[pyo3(get)]
    pub column: usize,
    #[pyo3(get)]
    pub message: String,
}

#[pymethods]
impl PyDiagnostic {
    /// `file:line:col`, as compilers print it.
    #[getter]
    fn location(&self) -> String {
        format!("{}:{}:{}", self.file, self.line, self.column)
    }
    fn __str__(&self) -> String {
        shown(&format!("{}: {}", self.location(), self.message))
    }
    fn __repr__(&self) -> String {
        format!(
            "Diagnostic({:?}, line={}, column={}, message={:?})",
            self.file, self.line, self.column, self.message
        )
    }
}

/// One located problem of a goal text.
#[pyclass(frozen, module = "obtea_rs", name = "GoalIssue")]
#[derive(Clone)]
pub struct PyGoalIssue {
    /// Byte offset into the goal text.
    #[pyo3(get)]
    pub offset: usize,
    /// 1-based character column.
    #[pyo3(get)]
    pub column: usize,
    /// 'syntax', 'unknown_predicate', 'unknown_object', 'wrong_arity', 'wrong_type' or 'other'.
    #[pyo3(get)]
    pub kind: String,
    #[pyo3(get)]
    pub message: String,
    #[pyo3(get)]
    pub suggestion: Option<String>,
}

#[pymethods]
impl PyGoalIssue {
    fn __str__(&self) -> String {
        shown(&format!("column {}: {}", self.column, self.message))
    }
    fn __repr__(&self) -> String {
        format!(
            "GoalIssue(column={}, kind={:?}, message={:?})",
            self.column, self.kind, self.message
        )
    }
}

/// An exception's message: whatever a library message still carries raw (a scenario or type
/// name, model text) is escaped, so printing the exception cannot drive the terminal.
fn shown(message: &str) -> String {
    obtea_logic::visible_lines(message)
}

fn with_attrs(py: Python<'_>, err: PyErr, attrs: &[(&str, Bound<'_, PyAny>)]) -> PyErr {
    let v = err.value(py);
    for (k, x) in attrs {
        if let Err(e) = v.setattr(*k, x) {
            return e;
        }
    }
    err
}

pub fn scenario_error(py: Python<'_>, e: RsScenarioError) -> PyErr {
    let diags: Vec<PyDiagnostic> = e
        .diagnostics()
        .iter()
        .map(|d| PyDiagnostic {
            file: d.location.file.clone(),
            line: d.location.line,
            column: d.location.column,
            message: d.message.clone(),
        })
        .collect();
    let path = match &e {
        RsScenarioError::Read(r) => Some(r.path().to_string()),
        RsScenarioError::Invalid { .. } | RsScenarioError::Limit { .. } => None,
    };
    let err = ScenarioError::new_err(shown(&e.to_string()));
    let build = || -> PyResult<Vec<(&'static str, Bound<'_, PyAny>)>> {
        Ok(vec![
            ("diagnostics", PyList::new(py, diags)?.into_any()),
            ("path", path.into_pyobject(py)?.into_any()),
        ])
    };
    match build() {
        Ok(attrs) => with_attrs(py, err, &attrs),
        Err(e) => e,
    }
}

/// Names refused before building (`Scenario.build`): one line per problem, no file.
pub fn name_errors(problems: &[String]) -> PyErr {
    ScenarioError::new_err(problems.join("\n"))
}

/// `ScenarioBuilder` errors: one message per problem, no file.
pub fn builder_error(e: obtea_scenario::BuildError) -> PyErr {
    ScenarioError::new_err(shown(&e.to_string()))
}

pub fn goal_error(py: Python<'_>, text: &str, e: &RsGoalError) -> PyErr {
    // The same report as `obtea plan --goal`, with `goal` as the source name.
    let msg = shown(&e.report("goal", text));
    let semantic: &[obtea_scenario::GoalIssue] = match e {
        RsGoalError::Semantic(v) => v,
        _ => &[],
    };
    let issues: Vec<PyGoalIssue> = e
        .located()
        .into_iter()
        .enumerate()
        .map(|(k, l)| {
            let issue = semantic.get(k);
            let kind = match (e, issue.map(|i| &i.kind)) {
                (RsGoalError::Syntax(_), _) => "syntax",
                (_, Some(GoalIssueKind::UnknownPredicate { .. })) => "unknown_predicate",
                (_, Some(GoalIssueKind::UnknownObject { .. })) => "unknown_object",
                (_, Some(GoalIssueKind::WrongArity { .. })) => "wrong_arity",
                (_, Some(GoalIssueKind::WrongType { .. })) => "wrong_type",
                _ => "other",
            };
            PyGoalIssue {
                offset: l.offset,
                column: l.column,
                kind: kind.to_string(),
                message: l.message,
                suggestion: issue.and_then(|i| i.suggestion.clone()),
            }
        })
        .collect();
    let (column, offset) = issues.first().map_or((1, 0), |i| (i.column, i.offset));
    let err = match e {
        RsGoalError::Syntax(_) => GoalSyntaxError::new_err(msg),
        RsGoalError::Semantic(_) => GoalSemanticError::new_err(msg),
        RsGoalError::Contradiction
        | RsGoalError::NeverTrue(_)
        | RsGoalError::TooManyTerms(_)
        | RsGoalError::LimitReached(_) => GoalError::new_err(msg),
    };
    let build = || -> PyResult<Vec<(&'static str, Bound<'_, PyAny>)>> {
        Ok(vec![
            ("text", text.into_pyobject(py)?.into_any()),
            ("issues", PyList::new(py, issues)?.into_any()),
            ("column", column.into_pyobject(py)?.into_any()),
            ("offset", offset.into_pyobject(py)?.into_any()),
        ])
    };
    match build() {
        Ok(attrs) => with_attrs(py, err, &attrs),
        Err(e) => e,
    }
}

pub fn plan_error(py: Python<'_>, sc: &Scenario, e: RsPlanError) -> PyErr {
    let msg = shown(&e.to_string());
    let build = || -> PyResult<PyErr> {
        Ok(match e {
            RsPlanError::Unreachable { subgoals } => {
                let reports: Vec<PySubgoal> =
                    subgoals.iter().map(|s| PySubgoal::new(sc, s)).collect();
                with_attrs(
                    py,
                    UnreachableGoal::new_err(msg),
                    &[("subgoals", PyList::new(py, reports)?.into_any())],
                )
            }
            RsPlanError::LimitReached {
                limit,
                subgoal,
                expanded,
                explored,
                elapsed,
            } => {
                let limit = match limit {
                    Limit::Expanded => "expanded",
                    Limit::Time => "time",
                    Limit::Memory => "memory",
                };
                with_attrs(
                    py,
                    LimitReached::new_err(msg),
                    &[
                        ("limit", limit.into_pyobject(py)?.into_any()),
                        ("subgoal", subgoal.into_pyobject(py)?.into_any()),
                        ("expanded", expanded.into_pyobject(py)?.into_any()),
                        ("explored", explored.into_pyobject(py)?.into_any()),
                        (
                            "elapsed",
                            elapsed.as_secs_f64().into_pyobject(py)?.into_any(),
                        ),
                    ],
                )
            }
            RsPlanError::EmptyGoal => GoalError::new_err(msg),
            RsPlanError::CostTooLarge { .. } | RsPlanError::CostOverflow { .. } => {
                PlanError::new_err(msg)
            }
        })
    };
    build().unwrap_or_else(|e| e)
}

/// The `kind` attribute of a PddlError: obtea-pddl's kind, named as in Rust (snake case).
/// Exhaustive, so a new kind cannot reach Python without a name.
fn pddl_kind(kind: obtea_pddl::PddlErrorKind) -> &'static str {
    use obtea_pddl::PddlErrorKind as K;
    match kind {
        K::Io => "io",
        K::Syntax => "syntax",
        K::Unsupported => "unsupported",
        K::Invalid => "invalid",
        K::Limit => "limit",
    }
}

/// A PDDL import error, built from its fields: `kind`, `diagnostics` (one, when it has a
/// position), `file`, `line`, `column`, and `path` for a file that could not be read.
pub fn pddl_error(py: Python<'_>, e: obtea_pddl::PddlError) -> PyErr {
    let diags: Vec<PyDiagnostic> = match (e.line, e.column) {
        (Some(line), Some(column)) => vec![PyDiagnostic {
            file: e.file.clone(),
            line,
            column,
            message: e.message.clone(),
        }],
        _ => vec![],
    };
    let path = (e.kind == obtea_pddl::PddlErrorKind::Io).then(|| std::path::PathBuf::from(&e.file));
    let err = PddlError::new_err(shown(&e.to_string()));
    let build = || -> PyResult<Vec<(&'static str, Bound<'_, PyAny>)>> {
        Ok(vec![
            ("kind", pddl_kind(e.kind).into_pyobject(py)?.into_any()),
            ("diagnostics", PyList::new(py, diags)?.into_any()),
            ("path", path.clone().into_pyobject(py)?.into_any()),
            ("file", Some(e.file.clone()).into_pyobject(py)?.into_any()),
            ("line", e.line.into_pyobject(py)?.into_any()),
            ("column", e.column.into_pyobject(py)?.into_any()),
        ])
    };
    match build() {
        Ok(attrs) => with_attrs(py, err, &attrs),
        Err(e) => e,
    }
}

pub fn tree_import_error(py: Python<'_>, e: obtea_export::ImportError) -> PyErr {
    use obtea_export::ImportError as E;
    let msg = shown(&e.to_string());
    let (source, line, column, json_path) = match e {
        E::Syntax {
            source_name,
            line,
            column,
            ..
        } => (source_name, Some(line), Some(column), None),
        E::Invalid {
            source_name, path, ..
        } => (source_name, None, None, Some(path)),
    };
    let build = || -> PyResult<Vec<(&'static str, Bound<'_, PyAny>)>> {
        Ok(vec![
            ("source", source.into_pyobject(py)?.into_any()),
            ("line", line.into_pyobject(py)?.into_any()),
            ("column", column.into_pyobject(py)?.into_any()),
            ("json_path", json_path.into_pyobject(py)?.into_any()),
        ])
    };
    match build() {
        Ok(attrs) => with_attrs(py, TreeImportError::new_err(msg), &attrs),
        Err(e) => e,
    }
}

/// The interpretation loop's failures. `transcript` (the rounds, as dicts) is attached to the
/// exception. Configuration errors (bad URL, temperature) are `ValueError`s.
pub fn llm_error(py: Python<'_>, e: obtea_llm::LlmError, transcript: Bound<'_, PyAny>) -> PyErr {
    use obtea_llm::LlmError as E;
    let msg = shown(&e.to_string());
    let build = || -> PyResult<PyErr> {
        let none = || py.None().into_bound(py);
        Ok(match e {
            E::Transport {
                url,
                attempts,
                last: _,
            } => with_attrs(
                py,
                LlmError::new_err(format!(
                    "{msg}\n  (start a server, e.g. `scripts/llm-server.sh start`, or pass url= / set OBTEA_LLM_URL)"
                )),
                &[
                    ("kind", "transport".into_pyobject(py)?.into_any()),
                    ("url", url.into_pyobject(py)?.into_any()),
                    ("attempts", attempts.into_pyobject(py)?.into_any()),
                    ("status", none()),
                    ("transcript", transcript),
                ],
            ),
            E::Rejected { url, status, .. } => with_attrs(
                py,
                LlmError::new_err(msg),
                &[
                    ("kind", "rejected".into_pyobject(py)?.into_any()),
                    ("url", url.into_pyobject(py)?.into_any()),
                    ("attempts", 1u32.into_pyobject(py)?.into_any()),
                    ("status", status.into_pyobject(py)?.into_any()),
                    ("transcript", transcript),
                ],
            ),
            E::NoValidGoal {
                rounds,
                last_answer,
                last_error,
            } => with_attrs(
                py,
                NoValidGoal::new_err(msg),
                &[
                    ("rounds", rounds.into_pyobject(py)?.into_any()),
                    ("last_answer", last_answer.into_pyobject(py)?.into_any()),
                    ("last_error", last_error.into_pyobject(py)?.into_any()),
                    ("transcript", transcript),
                ],
            ),
            E::Config(m) => pyo3::exceptions::PyValueError::new_err(shown(&m)),
        })
    };
    build().unwrap_or_else(|e| e)
}

/// Executor errors other than a failing callback (whose own exception propagates unchanged).
pub fn exec_error(e: obtea_exec::ExecError) -> PyErr {
    match e {
        obtea_exec::ExecError::StateSize { .. } => {
            pyo3::exceptions::PyValueError::new_err(shown(&e.to_string()))
        }
        _ => pyo3::exceptions::PyRuntimeError::new_err(shown(&e.to_string())),
    }
}

/// A clarification question of obtea-intent as a `NeedsClarification` exception, with `extra`
/// attributes besides `.question`, `.options` and `.reason` (`dialogue.rs` adds `.instruction`
/// and `.answer`).
pub fn clarification(
    py: Python<'_>,
    c: &obtea_intent::Clarification,
    extra: &[(&str, Bound<'_, PyAny>)],
) -> PyErr {
    let reason = crate::dialogue::reason_name(c.reason);
    let build = || -> PyResult<PyErr> {
        let mut attrs = vec![
            ("question", c.question.clone().into_pyobject(py)?.into_any()),
            ("options", c.options.clone().into_pyobject(py)?.into_any()),
            ("reason", reason.into_pyobject(py)?.into_any()),
        ];
        attrs.extend(extra.iter().cloned());
        Ok(with_attrs(
            py,
            NeedsClarification::new_err(shown(&format!(
                "{} (options: {})",
                c.question,
                c.options.join(", ")
            ))),
            &attrs,
        ))
    };
    build().unwrap_or_else(|e| e)
}

/// An answer to a clarification that cannot be used (empty, or a number no option has).
pub fn answer_error(e: obtea_intent::AnswerError) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(shown(&e.to_string()))
}

/// An interpretation that ends with neither a goal nor a question.
pub fn no_goal(py: Python<'_>) -> PyErr {
    llm_error(
        py,
        obtea_llm::LlmError::Config("no goal for this instruction".into()),
        py.None().into_bound(py),
    )
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ObteaError", py.get_type::<ObteaError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("PddlError", py.get_type::<PddlError>())?;
    m.add("TreeImportError", py.get_type::<TreeImportError>())?;
    m.add("LlmError", py.get_type::<LlmError>())?;
    m.add("NoValidGoal", py.get_type::<NoValidGoal>())?;
    m.add("NeedsClarification", py.get_type::<NeedsClarification>())?;
    m.add("GoalError", py.get_type::<GoalError>())?;
    m.add("GoalSyntaxError", py.get_type::<GoalSyntaxError>())?;
    m.add("GoalSemanticError", py.get_type::<GoalSemanticError>())?;
    m.add("PlanError", py.get_type::<PlanError>())?;
    m.add("UnreachableGoal", py.get_type::<UnreachableGoal>())?;
    m.add("LimitReached", py.get_type::<LimitReached>())?;
    m.add_class::<PyDiagnostic>()?;
    m.add_class::<PyGoalIssue>()?;
    Ok(())
}

/// A name that names no planner or interpreter mode (their `FromStr` says which are known).
pub(crate) fn unknown_name(message: String) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(message)
}

/// A value that does not serialise to JSON (a tree, a transcript).
pub(crate) fn json_error(e: serde_json::Error) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(format!("cannot write JSON: {e}"))
}

/// A random-problem setting that is out of range, with the setting it was.
pub(crate) fn setting_error(
    setting: &impl std::fmt::Display,
    e: obtea_random::SettingError,
) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(format!("invalid random setting {setting}: {e}"))
}

/// A BTPG or LLM-OBTEA dataset text that does not parse (the message has the line).
pub(crate) fn dataset_error(e: obtea_scenario::datasets::DatasetError) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(e.to_string())
}

/// A builder document (a pickled built scenario) that is not a valid document.
pub(crate) fn spec_error(e: obtea_scenario::SpecError) -> PyErr {
    pyo3::exceptions::PyValueError::new_err(e.to_string())
}
