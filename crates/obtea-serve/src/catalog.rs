//! `GET /api/scenarios`: what the server holds — per scenario its name, description, counts,
//! objects by type, predicates, default goal, atoms and initial state (what the console's
//! goal box and state toggles offer).

use crate::state::App;
use axum::extract::State;
use axum::Json;
use obtea_scenario::Scenario;
use serde_json::{json, Value};
use std::sync::Arc;

fn summary(sc: &Scenario) -> Value {
    let objects: Vec<Value> = sc
        .types
        .iter()
        .map(|t| {
            json!({"type": t.name,
                "objects": t.objects.iter().map(|&o| &sc.objects[o as usize].name).collect::<Vec<_>>()})
        })
        .collect();
    let predicates: Vec<Value> = sc
        .predicates
        .iter()
        .map(|p| {
            json!({"name": p.name,
                "params": p.params.iter().map(|&t| &sc.types[t as usize].name).collect::<Vec<_>>()})
        })
        .collect();
    json!({
        "name": sc.name, "description": sc.description,
        "counts": {"objects": sc.objects.len(), "predicates": sc.predicates.len(),
            "actions": sc.actions.len(), "atoms": sc.n_atoms()},
        "types": objects, "predicates": predicates, "default_goal": sc.default_goal,
        "atoms": sc.atoms.iter().map(|a| &a.name).collect::<Vec<_>>(),
        "initial_state": sc.state_names(&sc.initial_state),
    })
}

pub async fn scenarios(State(app): State<Arc<App>>) -> Json<Value> {
    Json(json!({
        "scenarios": app.scenarios.iter().map(|l| summary(&l.scenario)).collect::<Vec<_>>(),
        "limits": {"workers": app.config.workers, "max_queued": app.config.max_queued,
            "max_body_bytes": app.config.max_body_bytes, "timeout_s": app.config.timeout.as_secs_f64(),
            "max_memory_mib": app.config.max_memory >> 20, "max_steps": app.config.max_steps},
    }))
}
