//! `obtea serve`: the web console and JSON API (crate obtea-serve) on a local address, over the
//! scenarios named on the command line (grounded once), or the repository's three, which are
//! built into the binary so the command works from any directory.

use crate::args::LimitArgs;
use crate::exit::{CliError, CliResult, Code};
use crate::input::Inputs;
use crate::output::write_stdout;
use clap::Args;
use obtea_scenario::Scenario;
use obtea_serve::{App, ServeConfig};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

/// The scenarios served when none is named: the repository's `scenarios/*.toml`.
const BUILT_IN: [(&str, &str); 3] = [
    (
        "scenarios/cafe.toml",
        include_str!("../../../scenarios/cafe.toml"),
    ),
    (
        "scenarios/virtualhome.toml",
        include_str!("../../../scenarios/virtualhome.toml"),
    ),
    (
        "scenarios/robothow_small.toml",
        include_str!("../../../scenarios/robothow_small.toml"),
    ),
];

/// `--timeout` when none is given: a server bounds every plan.
const DEFAULT_PLAN_TIMEOUT: Duration = Duration::from_secs(10);

#[derive(Args)]
pub struct ServeArgs {
    /// Scenario files (TOML) to serve [default: the repository's cafe, virtualhome and
    /// robothow_small, built in].
    pub scenarios: Vec<PathBuf>,
    /// Address to listen on (port 0 picks a free port; the URL printed says which).
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    /// Plans (and other planner work) run at once [default: the number of cores].
    #[arg(long)]
    pub workers: Option<usize>,
    /// Requests that may wait for a worker; more are answered 503.
    #[arg(long, default_value_t = 64)]
    pub max_queued: usize,
    /// Largest request body, in bytes (larger: 413).
    #[arg(long, value_name = "BYTES", default_value_t = 1 << 20)]
    pub max_body_bytes: usize,
    /// Seconds a client has to send a request's headers (from the connection's opening or the
    /// previous answer), and again its body: a slower client's connection is closed (headers)
    /// or answered 408 (body), so it cannot hold the connection open.
    #[arg(long, value_name = "SECONDS", default_value = "10", value_parser = crate::args::parse_positive_seconds)]
    pub read_timeout: Duration,
    /// Limits of one plan (a request may ask for less, never more); --timeout defaults to 10 s
    /// here and counts from the request's arrival.
    #[command(flatten)]
    pub limits: LimitArgs,
}

fn load(a: &ServeArgs, inputs: &Inputs) -> CliResult<Vec<Scenario>> {
    let mut scenarios: Vec<Scenario> = Vec::new();
    if a.scenarios.is_empty() {
        for (name, text) in BUILT_IN {
            scenarios.push(Scenario::from_toml(name, text)?);
        }
    }
    for path in &a.scenarios {
        let sc = inputs.scenario(path)?;
        if scenarios.iter().any(|s| s.name == sc.name) {
            return Err(CliError::new(
                Code::InvalidInput,
                format!(
                    "{}: a scenario named `{}` is already served; each needs its own name",
                    path.display(),
                    sc.name
                ),
            ));
        }
        scenarios.push(sc);
    }
    Ok(scenarios)
}

pub fn run_serve(a: ServeArgs, inputs: &Inputs) -> CliResult {
    let scenarios = load(&a, inputs)?;
    let names: Vec<String> = scenarios.iter().map(|s| s.name.clone()).collect();
    let defaults = ServeConfig::default();
    let config = ServeConfig {
        workers: a.workers.unwrap_or(defaults.workers),
        max_queued: a.max_queued,
        max_body_bytes: a.max_body_bytes,
        read_timeout: a.read_timeout,
        timeout: a.limits.timeout.unwrap_or(DEFAULT_PLAN_TIMEOUT),
        max_memory: a.limits.max_memory_mib.saturating_mul(1 << 20),
        max_expanded: a.limits.max_expanded,
        max_dnf_terms: a.limits.max_dnf_terms,
        ..defaults
    };
    let mut announced = Ok(());
    let served = obtea_serve::run(a.bind, App::new(scenarios, config), |addr| {
        announced = write_stdout(&format!(
            "obtea console: open http://{addr}/ (scenarios: {}; API: http://{addr}/api/openapi.json). Ctrl-C stops it.\n",
            names.join(", ")
        ));
    });
    announced?;
    served.map_err(|e| CliError::new(Code::Internal, format!("cannot serve on {}: {e}", a.bind)))
}
