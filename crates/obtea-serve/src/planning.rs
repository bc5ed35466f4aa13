//! `POST /api/plan` and `POST /api/simulate`: the planner and the traced simulation, each run
//! on a planning slot within the request's bounds.

use crate::error::ApiError;
use crate::request::{self, Bounds, JsonBody, RequestLimits};
use crate::state::App;
use crate::trace::{self, Visit};
use axum::extract::State;
use axum::response::{IntoResponse, Response};
use obtea_planner::PlanResult;
use obtea_scenario::{Goal, Scenario};
use serde::Deserialize;
use serde_json::{json, Value};
use std::sync::Arc;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    pub scenario: String,
    pub goal: String,
    pub planner: Option<String>,
    pub limits: Option<RequestLimits>,
    /// Start state as atom names (default: the scenario's initial state).
    pub state: Option<Vec<String>>,
}

/// The DNF of a goal as literal names, one list per sub-goal.
pub fn dnf_names(sc: &Scenario, g: &Goal) -> Vec<Vec<String>> {
    g.dnf
        .terms
        .iter()
        .map(|t| t.iter().map(|&l| sc.literal_name(l)).collect())
        .collect()
}

fn plan_json(sc: &Scenario, goal: &Goal, planner: &str, r: &PlanResult) -> Value {
    let subgoals: Vec<Value> = r
        .subgoals
        .iter()
        .map(|s| {
            json!({"goal": sc.condition_text(&s.goal), "status": s.status, "cost": s.cost,
                "path": s.path.iter().map(|&a| &sc.actions[a as usize].name).collect::<Vec<_>>(),
                "expanded": s.expanded, "explored": s.explored, "time_s": s.time.as_secs_f64()})
        })
        .collect();
    json!({
        "scenario": sc.name, "goal": goal.formula.to_string(), "dnf": dnf_names(sc, goal),
        "planner": planner, "cost": r.cost, "subgoals": subgoals, "expanded": r.expanded,
        "explored": r.explored, "time_s": r.time.as_secs_f64(), "tree_size": r.tree.counts(),
        "tree": obtea_export::tree_node(&r.tree, sc),
    })
}

pub async fn plan(
    State(app): State<Arc<App>>,
    JsonBody(req): JsonBody<PlanRequest>,
) -> Result<Response, ApiError> {
    let loaded = app.scenario(&req.scenario)?;
    let bounds = Bounds::new(&app.config, req.planner.as_deref(), req.limits.as_ref())?;
    let deadline = bounds.deadline;
    let out = app
        .run_blocking(deadline, move || {
            let sc = &loaded.scenario;
            let goal = request::goal(sc, "goal", &req.goal, &bounds.dnf)?;
            let start = request::state(sc, req.state.as_deref())?;
            let cfg = bounds.planner_now();
            let r = obtea_planner::plan(sc, &goal.subgoals(sc.n_atoms()), &start, &cfg)?;
            Ok(plan_json(sc, &goal, &cfg.algorithm.to_string(), &r))
        })
        .await?;
    Ok(axum::Json(out).into_response())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateRequest {
    pub scenario: String,
    /// The goal: planned for when no tree is given, replanned for where the tree fails, and
    /// what success means.
    pub goal: Option<String>,
    /// A tree (an `obtea-tree` document, or its `tree` node) to run instead of planning one.
    pub tree: Option<Value>,
    /// Start state as atom names (default: the scenario's initial state).
    pub state: Option<Vec<String>>,
    /// Ticks to run (default 1).
    pub steps: Option<usize>,
    pub planner: Option<String>,
    pub limits: Option<RequestLimits>,
}

fn visits_json(path: &[Visit]) -> Vec<Value> {
    path.iter()
        .map(|v| json!({"node": v.node, "status": v.status}))
        .collect()
}

fn simulate_blocking(
    sc: &Scenario,
    req: SimulateRequest,
    bounds: &Bounds,
    max_steps: usize,
) -> Result<Value, ApiError> {
    let steps = req.steps.unwrap_or(1);
    if steps > max_steps {
        return Err(ApiError::OverLimit {
            what: format!("steps {steps}"),
            limit: "max_steps",
            limit_value: max_steps as u64,
        });
    }
    let goal = match &req.goal {
        Some(g) => Some(request::goal(sc, "goal", g, &bounds.dnf)?),
        None => None,
    };
    let start = request::state(sc, req.state.as_deref())?;
    let (tree, planned) = match (&req.tree, &goal) {
        (Some(t), _) => (request::tree(sc, t)?, None),
        (None, Some(g)) => {
            let r =
                obtea_planner::plan(sc, &g.subgoals(sc.n_atoms()), &start, &bounds.planner_now())?;
            (r.tree.clone(), Some(r))
        }
        (None, None) => {
            return Err(ApiError::InvalidField {
                field: "goal".into(),
                message: "give a goal, a tree, or both".into(),
            })
        }
    };
    let sim = trace::simulate(
        sc,
        tree.clone(),
        goal.as_ref(),
        start,
        steps,
        &bounds.planner_now(),
    )?;
    let ticks: Vec<Value> = sim
        .ticks
        .iter()
        .map(|t| {
            let mut v = json!({"status": t.status, "path": visits_json(&t.path),
                "action": t.action.map(|a| &sc.actions[a as usize].name),
                "state": sc.state_names(&t.state)});
            if let Some(r) = &t.replanned {
                v["replanned"] =
                    json!({"cost": r.cost, "tree": obtea_export::tree_node(&r.tree, sc)});
            }
            v
        })
        .collect();
    let mut out = json!({"outcome": sim.outcome, "cost": sim.cost, "ticks": ticks});
    if let Some(r) = planned {
        out["tree"] = json!(obtea_export::tree_node(&tree, sc));
        out["planned_cost"] = json!(r.cost);
    }
    Ok(out)
}

pub async fn simulate(
    State(app): State<Arc<App>>,
    JsonBody(req): JsonBody<SimulateRequest>,
) -> Result<Response, ApiError> {
    let loaded = app.scenario(&req.scenario)?;
    let bounds = Bounds::new(&app.config, req.planner.as_deref(), req.limits.as_ref())?;
    let max_steps = app.config.max_steps;
    let out = app
        .run_blocking(bounds.deadline, move || {
            simulate_blocking(&loaded.scenario, req, &bounds, max_steps)
        })
        .await?;
    Ok(axum::Json(out).into_response())
}
