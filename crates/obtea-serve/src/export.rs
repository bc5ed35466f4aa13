//! `POST /api/export`: a tree (given, or planned for a goal) as BehaviorTree.CPP XML, a
//! py_trees module, Graphviz dot or SVG, or the `obtea-tree` document; or the scenario and goal
//! as a PDDL domain and problem. The answer lists the files with their names and text.

use crate::error::ApiError;
use crate::request::{self, Bounds, JsonBody};
use crate::state::App;
use axum::extract::State;
use axum::response::{IntoResponse, Response};
use obtea_bt::Node;
use obtea_scenario::{Goal, Scenario};
use serde::Deserialize;
use serde_json::{json, Value};
use std::sync::Arc;

/// The formats `format` accepts.
pub const FORMATS: [&str; 6] = ["btcpp", "py_trees", "dot", "svg", "tree-json", "pddl"];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExportRequest {
    pub scenario: String,
    pub format: String,
    pub goal: Option<String>,
    pub tree: Option<Value>,
}

fn file(name: String, media_type: &str, text: String) -> Value {
    json!({"name": name, "media_type": media_type, "text": text})
}

fn tree_files(sc: &Scenario, tree: &Node, format: &str) -> Result<Vec<Value>, ApiError> {
    let stem = obtea_export::bt_ident(&sc.name);
    Ok(vec![match format {
        "btcpp" => file(
            format!("{stem}.xml"),
            "application/xml",
            obtea_export::to_btcpp_xml(tree, sc, "MainTree"),
        ),
        "py_trees" => file(
            format!("{stem}_tree.py"),
            "text/x-python",
            obtea_export::to_py_trees_module(tree, sc),
        ),
        "dot" => file(
            format!("{stem}.dot"),
            "text/vnd.graphviz",
            obtea_export::to_dot(tree, sc),
        ),
        "svg" => file(
            format!("{stem}.svg"),
            "image/svg+xml",
            obtea_export::render_svg(&obtea_export::to_dot(tree, sc))?,
        ),
        _ => file(
            format!("{stem}.tree.json"),
            "application/json",
            obtea_export::to_json_string(tree, sc),
        ),
    }])
}

fn pddl_files(sc: &Scenario, goal: &Goal) -> Vec<Value> {
    let (domain, problem) = obtea_pddl::scenario_to_pddl(sc, &goal.dnf);
    let stem = obtea_export::bt_ident(&sc.name);
    vec![
        file(format!("{stem}_domain.pddl"), "text/plain", domain),
        file(format!("{stem}_problem.pddl"), "text/plain", problem),
    ]
}

fn export_blocking(sc: &Scenario, req: &ExportRequest, bounds: &Bounds) -> Result<Value, ApiError> {
    if !FORMATS.contains(&req.format.as_str()) {
        return Err(ApiError::InvalidField {
            field: "format".into(),
            message: format!(
                "unknown format `{}` (choose {})",
                req.format,
                FORMATS.join(", ")
            ),
        });
    }
    let goal = match &req.goal {
        Some(g) => Some(request::goal(sc, "goal", g, &bounds.dnf)?),
        None => None,
    };
    let files = match (&req.tree, &goal) {
        (_, Some(g)) if req.format == "pddl" => pddl_files(sc, g),
        (Some(t), _) if req.format != "pddl" => {
            tree_files(sc, &request::tree(sc, t)?, &req.format)?
        }
        (None, Some(g)) if req.format != "pddl" => {
            let r = obtea_planner::plan(
                sc,
                &g.subgoals(sc.n_atoms()),
                &sc.initial_state,
                &bounds.planner_now(),
            )?;
            tree_files(sc, &r.tree, &req.format)?
        }
        _ => {
            return Err(ApiError::InvalidField {
                field: "goal".into(),
                message: if req.format == "pddl" {
                    "the PDDL export needs a goal".into()
                } else {
                    "give a tree or a goal".into()
                },
            })
        }
    };
    Ok(json!({"format": req.format, "files": files}))
}

pub async fn export(
    State(app): State<Arc<App>>,
    JsonBody(req): JsonBody<ExportRequest>,
) -> Result<Response, ApiError> {
    let loaded = app.scenario(&req.scenario)?;
    let bounds = Bounds::new(&app.config, None, None)?;
    let out = app
        .run_blocking(bounds.deadline, move || {
            export_blocking(&loaded.scenario, &req, &bounds)
        })
        .await?;
    Ok(axum::Json(out).into_response())
}
