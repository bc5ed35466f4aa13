//! `Executor(scenario, goal, observe=…, act=…)`: obtea-exec's executor driven by Python
//! callbacks. The run happens without the GIL (planning included); each callback takes it back
//! for the call. An exception in a callback stops the run and propagates unchanged.

use std::sync::Arc;
use std::time::Duration;

use obtea_exec::{Event, ExecConfig, ExecError, Executor, Finish, LiveWorld};
use obtea_planner::{Algorithm, PlannerConfig};
use obtea_scenario::{self as sc, ActionId, State};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::errors;
use crate::llm::to_py;
use crate::scenario::PyScenario;
use crate::state::state_from_py;
use crate::tree::{status_from_py, PyBehaviorTree};

/// A callback raised: its exception is kept in the world and re-raised by the caller.
#[derive(Debug, thiserror::Error)]
#[error("a Python callback raised")]
struct CallbackRaised;

struct PyCallbacks {
    scenario: Arc<sc::Scenario>,
    observe: Py<PyAny>,
    act: Py<PyAny>,
    error: Option<PyErr>,
}

impl LiveWorld for PyCallbacks {
    type Error = CallbackRaised;

    fn observe(&mut self) -> Result<State, CallbackRaised> {
        let r = Python::attach(|py| {
            let v = self.observe.bind(py).call0()?;
            // `None` means "the initial state" to `plan(start=None)`, but from a live world
            // it is a missing observation (a forgotten `return`): replanning from the
            // initial state would act on a world that is elsewhere.
            if v.is_none() {
                return Err(pyo3::exceptions::PyTypeError::new_err(
                    "observe() returned None: it must return the true atoms (an iterable of atom names)",
                ));
            }
            state_from_py(&self.scenario, Some(&v))
        });
        r.map_err(|e| {
            self.error = Some(e);
            CallbackRaised
        })
    }

    fn act(&mut self, action: ActionId) -> Result<obtea_bt::Status, CallbackRaised> {
        let name = self.scenario.actions[action as usize].name.as_str();
        let r = Python::attach(|py| status_from_py(&self.act.bind(py).call1((name,))?));
        r.map_err(|e| {
            self.error = Some(e);
            CallbackRaised
        })
    }
}

fn finish_name(f: &Finish) -> &'static str {
    f.name()
}

/// Runs a goal against a world given by two callbacks, replanning from the observed state when
/// the tree cannot continue (no condition holds, or an action failed more than `retry_bound`
/// times in a row).
///
/// `observe()` returns the current state (an iterable of atom names: the true atoms);
/// `act(action: str)` starts or continues an action and returns a Status, 'success'/'failure'/
/// 'running', a bool, or None (running). `on_event(event: dict)` sees every event (tick,
/// action_started, action_result, tree_failed, replan with reason and latency, goal_changed,
/// finished); they are also kept in `events`.
#[pyclass(module = "obtea_rs", name = "Executor")]
pub struct PyExecutor {
    scenario: Arc<sc::Scenario>,
    inner: Executor<Arc<sc::Scenario>>,
    world: PyCallbacks,
    on_event: Option<Py<PyAny>>,
    events: Vec<serde_json::Value>,
}

impl PyExecutor {
    /// Runs `f` on the executor without the GIL, then hands the events to Python.
    fn drive<T: Send>(
        &mut self,
        py: Python<'_>,
        f: impl FnOnce(
                &mut Executor<Arc<sc::Scenario>>,
                &mut PyCallbacks,
                &mut dyn FnMut(&Event),
            ) -> Result<T, ExecError>
            + Send,
    ) -> PyResult<T> {
        let scen = self.scenario.clone();
        let on_event = self.on_event.as_ref().map(|c| c.clone_ref(py));
        let (inner, world, events) = (&mut self.inner, &mut self.world, &mut self.events);
        let (result, callback_error) = py.detach(|| {
            let mut callback_error: Option<PyErr> = None;
            let mut log = |e: &Event| {
                let v = e.to_json(&scen);
                if let (Some(cb), None) = (&on_event, &callback_error) {
                    let r = Python::attach(|py| -> PyResult<()> {
                        cb.bind(py).call1((to_py(py, &v)?,))?;
                        Ok(())
                    });
                    callback_error = r.err();
                }
                events.push(v);
            };
            let r = f(inner, world, &mut log);
            (r, callback_error)
        });
        if let Some(e) = self.world.error.take().or(callback_error) {
            return Err(e);
        }
        result.map_err(errors::exec_error)
    }
}

#[pymethods]
impl PyExecutor {
    #[new]
    #[pyo3(signature = (
        scenario, goal = None, *, observe, act, on_event = None, retry_bound = 2,
        max_ticks = 10_000, max_replans = 100, timeout = None, planner = "obtea",
        max_expanded = Some(1_000_000)
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyScenario>,
        goal: Option<&Bound<'_, PyAny>>,
        observe: Py<PyAny>,
        act: Py<PyAny>,
        on_event: Option<Py<PyAny>>,
        retry_bound: u32,
        max_ticks: u64,
        max_replans: u32,
        timeout: Option<f64>,
        planner: &str,
        max_expanded: Option<usize>,
    ) -> PyResult<Self> {
        if !observe.bind(py).is_callable() || !act.bind(py).is_callable() {
            return Err(PyTypeError::new_err(
                "observe and act must be callables: observe() -> atoms, act(action) -> status",
            ));
        }
        if let Some(cb) = &on_event {
            if !cb.bind(py).is_callable() {
                return Err(PyTypeError::new_err("on_event must be a callable or None"));
            }
        }
        let time_limit = timeout
            .map(|t| crate::seconds::seconds("timeout", t, false))
            .transpose()?;
        let algorithm: Algorithm = planner.parse().map_err(errors::unknown_name)?;
        let scen = scenario.get();
        let goal = crate::scenario::goal_arg(py, scen, goal, obtea_logic::DEFAULT_MAX_DNF_TERMS)?
            .for_scenario(py, scen)?;
        let cfg = ExecConfig {
            planner: PlannerConfig {
                algorithm,
                max_expanded,
                ..Default::default()
            },
            retry_bound,
            max_ticks,
            max_replans,
            time_limit,
            ..Default::default()
        };
        let s = scen.inner.clone();
        Ok(PyExecutor {
            inner: Executor::new(s.clone(), &goal, cfg),
            world: PyCallbacks {
                scenario: s.clone(),
                observe,
                act,
                error: None,
            },
            scenario: s,
            on_event,
            events: Vec::new(),
        })
    }

    /// Runs until the goal holds, it is unreachable, or a bound is reached; returns the report
    /// (a dict: finish, ticks, plans, replans, goal_changes, actions_done, action_failures,
    /// plan_latencies and replan_latencies in seconds). The GIL is released meanwhile.
    fn run<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.drive(py, |ex, world, log| ex.run(world, log))?;
        self.report(py)
    }

    /// One tick (observe, replan if needed, tick, act). Returns None while the run goes on,
    /// else how it finished: 'success', 'unreachable', 'tick_limit', 'replan_limit',
    /// 'time_limit' or 'plan_limit'.
    fn step(&mut self, py: Python<'_>) -> PyResult<Option<&'static str>> {
        let f = self.drive(py, |ex, world, log| ex.step(world, &mut |e| log(e)))?;
        Ok(f.as_ref().map(finish_name))
    }

    /// Preempts the running goal (a Goal or a formula); the next step plans for it from the
    /// observed state. A finished executor can go on this way.
    fn set_goal(&mut self, py: Python<'_>, goal: &Bound<'_, PyAny>) -> PyResult<()> {
        let scen = PyScenario::new(self.scenario.clone());
        let g =
            crate::scenario::goal_arg(py, &scen, Some(goal), obtea_logic::DEFAULT_MAX_DNF_TERMS)?
                .for_scenario(py, &scen)?;
        self.inner.set_goal(&g);
        Ok(())
    }

    /// The tree being run (None before the first step or after a failed plan).
    #[getter]
    fn tree(&self) -> Option<PyBehaviorTree> {
        let goal = self.inner.subgoals().iter().map(|c| c.literals()).collect();
        self.inner.tree().map(|t| PyBehaviorTree {
            scenario: self.scenario.clone(),
            root: Arc::new(t.clone()),
            goal: Some(goal),
        })
    }

    #[getter]
    fn goal(&self) -> String {
        self.inner.goal().to_string()
    }

    /// Every event so far, as dicts (what `on_event` received).
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.events)
    }

    /// The totals so far (see `run`).
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = self.inner.report();
        let secs = |v: &[Duration]| v.iter().map(|d| d.as_secs_f64()).collect::<Vec<_>>();
        let doc = serde_json::json!({
            "finish": r.finish.as_ref().map(finish_name),
            "ticks": r.ticks,
            "plans": r.plans,
            "replans": r.replans,
            "goal_changes": r.goal_changes,
            "actions_done": r.actions_done,
            "action_failures": r.action_failures,
            "plan_latencies": secs(&r.plan_latencies),
            "replan_latencies": secs(&r.replan_latencies),
        });
        to_py(py, &doc)
    }

    fn __repr__(&self) -> String {
        let r = self.inner.report();
        format!(
            "<Executor goal={:?} ticks={} replans={} finish={}>",
            self.inner.goal(),
            r.ticks,
            r.replans,
            r.finish.as_ref().map_or("None", finish_name)
        )
    }
}
