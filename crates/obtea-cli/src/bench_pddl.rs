//! `obtea bench pddl DIR…`: every PDDL instance of the directories, each planned in a child
//! process (this binary re-run as `bench pddl --run-one DOMAIN PROBLEM`, which prints a small JSON
//! result), so its peak RSS is measured with `wait4` and a runaway instance is killed at the
//! timeout; the tree's execution from the start state replayed on the PDDL task by
//! [`obtea_pddl::validate_plan`], and, when Fast Downward (`up-fast-downward`) is installed for
//! the `--fd-python` interpreter, FD `seq-opt-lmcut` on the same instance in the same run.
//!
//! The child's planner has no expansion cap: the time limit and the default memory limit bound it.
//! A child's peak RSS includes the size of this (small) parent at the fork: Linux carries the
//! parent's high-water mark into the child.
//!
//! Instances: in each directory, every `*.pddl` whose name does not start with `domain` (nor is `dN`), paired
//! with `domain-NAME.pddl`, `NAME-domain.pddl`, `dN.pddl` for `pN.pddl`, or else `domain.pddl`.

use crate::exit::{CliError, CliResult, Code};
use crate::input::Inputs;
use crate::output::{check_out_names, note, write_outputs, write_stdout, Table};
use clap::Args;
use serde_json::{json, Value};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[derive(Args)]
pub struct BenchPddlArgs {
    /// Directories of PDDL instances (`domain.pddl` + `pN.pddl`, or `domain-pN.pddl` + `pN.pddl`).
    #[arg(required_unless_present = "run_one")]
    pub dirs: Vec<PathBuf>,
    /// Internal: plan one instance and print its result as JSON (what each child runs).
    #[arg(long, hide = true, num_args = 2, value_names = ["DOMAIN", "PROBLEM"])]
    pub run_one: Option<Vec<PathBuf>>,
    /// Seconds per instance and planner; the child is killed 5 s after it.
    #[arg(long, default_value_t = 60.0)]
    pub timeout: f64,
    /// obtea's planner (passed to `obtea plan --planner`) [default: obtea-forward, the default on PDDL input].
    #[arg(long)]
    pub planner: Option<String>,
    /// Python interpreter with `up-fast-downward` installed [default: $OBTEA_VENV/bin/python, else python3].
    #[arg(long, value_name = "PYTHON")]
    pub fd_python: Option<PathBuf>,
    /// Fast Downward driver alias.
    #[arg(long, default_value = "seq-opt-lmcut")]
    pub fd_alias: String,
    /// Do not run Fast Downward.
    #[arg(long)]
    pub no_fd: bool,
    /// Also write the table here: `.csv`, `.json` or `.md` by extension (repeatable).
    #[arg(long)]
    pub out: Vec<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// One instance: its name and files.
struct Instance {
    name: String,
    domain: PathBuf,
    problem: PathBuf,
}

/// What a child process did: exit code (None when killed), stdout, wall time, peak RSS.
struct ChildRun {
    code: Option<i32>,
    stdout: String,
    wall: Duration,
    peak_rss_mib: f64,
}

pub fn run_bench_pddl(a: BenchPddlArgs, inputs: &Inputs) -> CliResult {
    check_out_names(&a.out)?;
    if !(a.timeout.is_finite() && a.timeout > 0.0 && a.timeout < 1e6) {
        return Err(CliError::new(
            Code::Usage,
            "--timeout must be a positive number of seconds",
        ));
    }
    if let Some([domain, problem]) = a.run_one.as_deref() {
        return run_one(domain, problem, &a, inputs);
    }
    // `DIR/*` globs pick up READMEs and the like: files are skipped, not errors.
    for f in a.dirs.iter().filter(|d| d.is_file()) {
        note(format!("skipping {}: not a directory", f.display()));
    }
    let instances = a
        .dirs
        .iter()
        .filter(|d| !d.is_file())
        .map(|d| instances(d))
        .collect::<CliResult<Vec<_>>>()?
        .into_iter()
        .flatten()
        .collect::<Vec<_>>();
    let exe = std::env::current_exe()
        .map_err(|e| CliError::new(Code::Internal, format!("cannot find the obtea binary: {e}")))?;
    let fd = if a.no_fd {
        None
    } else {
        fd_driver(&fd_python(&a))
    };
    if !a.no_fd && fd.is_none() {
        note(format!(
            "Fast Downward not found for {} (pip install up-fast-downward); its columns stay empty",
            fd_python(&a).display()
        ));
    }
    let bar = crate::progress::bar("bench pddl", instances.len(), a.quiet);
    let mut rows = Vec::new();
    for inst in &instances {
        bar.set_message(inst.name.clone());
        let ours = run_ours(&exe, inst, &a, inputs)?;
        let theirs = match &fd {
            Some((py, driver)) => Some(run_fd(py, driver, inst, &a)?),
            None => None,
        };
        rows.push(row(inst, ours, theirs, inputs));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let header = [
        "instance",
        "status",
        "cost",
        "valid",
        "plan_s",
        "wall_s",
        "expanded",
        "peak_mib",
        "bytes_per_state",
        "fd_status",
        "fd_cost",
        "fd_expanded",
        "fd_search_s",
        "fd_wall_s",
        "fd_peak_mib",
        "time_ratio",
    ];
    let cell = |v: &Value| match v {
        Value::Null => "-".to_string(),
        Value::String(s) => s.clone(),
        Value::Number(n) => match n.as_f64() {
            Some(f) if !n.is_u64() && !n.is_i64() => format!("{f:.4}"),
            _ => n.to_string(),
        },
        other => other.to_string(),
    };
    let table = Table {
        header: header.iter().map(|s| s.to_string()).collect(),
        rows: rows
            .iter()
            .map(|r| header.iter().map(|h| cell(&r[*h])).collect())
            .collect(),
    };
    write_stdout(&table.markdown())?;
    let both: Vec<f64> = rows
        .iter()
        .filter_map(|r| r["time_ratio"].as_f64())
        .collect();
    if !both.is_empty() {
        let mut s = both.clone();
        s.sort_by(f64::total_cmp);
        write_stdout(&format!(
            "\n{} instances solved by both; obtea plan time / FD search time: median {:.2}, max {:.2}\n",
            s.len(),
            s[s.len() / 2],
            s[s.len() - 1]
        ))?;
    }
    Ok(write_outputs(
        &a.out,
        &table,
        &json!({ "timeout_s": a.timeout, "fd_alias": a.fd_alias, "instances": rows }),
    )?)
}

/// The instances of one directory, in natural order (`p2` before `p10`).
/// `dN`: the domain file of problem `pN` (the layout of the ipc-adl dataset).
fn is_numbered_domain(stem: &str) -> bool {
    stem.strip_prefix('d')
        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

fn instances(dir: &Path) -> CliResult<Vec<Instance>> {
    let rd = std::fs::read_dir(dir).map_err(|e| {
        CliError::new(
            Code::InvalidInput,
            format!("cannot read {}: {e}", dir.display()),
        )
    })?;
    let mut problems: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "pddl"))
        .filter(|p| {
            p.file_stem().and_then(|s| s.to_str()).is_some_and(|s| {
                !s.starts_with("domain") && !s.ends_with("-domain") && !is_numbered_domain(s)
            })
        })
        .collect();
    let key = |p: &PathBuf| {
        let s = p
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        let digits: String = s.chars().filter(char::is_ascii_digit).collect();
        (
            s.trim_end_matches(|c: char| c.is_ascii_digit()).to_string(),
            digits.parse::<u64>().unwrap_or(0),
            s,
        )
    };
    problems.sort_by_key(key);
    let dir_name = dir.file_name().map_or_else(
        || dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    problems
        .into_iter()
        .map(|p| {
            let stem = p
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default()
                .to_string();
            let numbered = stem.strip_prefix('p').map(|n| format!("d{n}.pddl"));
            let domain = [format!("domain-{stem}.pddl"), format!("{stem}-domain.pddl")]
                .into_iter()
                .chain(numbered)
                .chain(["domain.pddl".to_string()])
                .map(|n| dir.join(n))
                .find(|d| d.is_file())
                .ok_or_else(|| {
                    CliError::new(
                        Code::InvalidInput,
                        format!("no domain file for {}", p.display()),
                    )
                })?;
            Ok(Instance {
                name: format!("{dir_name}/{stem}"),
                domain,
                problem: p,
            })
        })
        .collect()
}

/// Runs `cmd` with its stdout captured; kills it after `limit`. Peak RSS from `wait4`.
fn run_child(mut cmd: Command, limit: Duration) -> CliResult<ChildRun> {
    let t0 = Instant::now();
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| CliError::new(Code::Internal, format!("cannot start {cmd:?}: {e}")))?;
    let mut out = child.stdout.take();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(o) = out.as_mut() {
            let _ = o.read_to_string(&mut s);
        }
        s
    });
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value of this plain C struct.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let mut killed = false;
    loop {
        // SAFETY: `pid` is our own child, not yet reaped; status and usage are valid pointers.
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            break;
        }
        if r < 0 {
            return Err(CliError::new(
                Code::Internal,
                format!("wait4: {}", std::io::Error::last_os_error()),
            ));
        }
        if !killed && t0.elapsed() >= limit {
            let _ = child.kill();
            killed = true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let wall = t0.elapsed();
    let stdout = reader.join().unwrap_or_default();
    let code = (!killed && libc::WIFEXITED(status)).then(|| libc::WEXITSTATUS(status));
    Ok(ChildRun {
        code,
        stdout,
        wall,
        peak_rss_mib: usage.ru_maxrss as f64 / 1024.0,
    })
}

/// The child: grounds (deadline: the timeout), plans without an expansion cap, executes the
/// tree from the start state; prints cost, expansions, planning time and the executed actions
/// (a small JSON: the parent must stay small, its high-water mark is every child's floor).
fn run_one(domain: &Path, problem: &Path, a: &BenchPddlArgs, inputs: &Inputs) -> CliResult {
    let timeout = Duration::from_secs_f64(a.timeout);
    let opt = obtea_pddl::GroundOptions {
        deadline: Instant::now().checked_add(timeout),
        ..Default::default()
    };
    let imported = inputs.pddl(domain, problem, &opt)?;
    let (sc, goal) = (imported.scenario, imported.goal);
    // With ground actions kept native, the search happens at import: count it as planning
    // (grounding is not, as for every other task).
    let import_expanded = imported.stats.conditional_expanded.unwrap_or(0);
    let import_time = imported.stats.conditional_search_time.unwrap_or_default();
    let algorithm = match &a.planner {
        Some(p) => p
            .parse()
            .map_err(|e: String| CliError::new(Code::Usage, e))?,
        None => obtea_planner::Algorithm::PDDL_DEFAULT,
    };
    let cfg = obtea_planner::PlannerConfig {
        algorithm,
        max_expanded: None,
        timeout: Some(timeout),
        ..Default::default()
    };
    let sc = &sc;
    let subgoals = goal.subgoals(sc.n_atoms());
    let r = obtea_planner::plan(sc, &subgoals, &sc.initial_state, &cfg)?;
    let sim = obtea_bt::simulate(&r.tree, sc, sc.initial_state.clone(), 1_000_000);
    let actions: Vec<&str> = sim
        .actions
        .iter()
        .map(|&x| sc.actions[x as usize].name.as_str())
        .collect();
    // The search that held the most: its peak bytes (states, nodes, queue, table, landmarks)
    // over the states it stored.
    let bytes_per_state = r
        .subgoals
        .iter()
        .max_by_key(|s| s.peak_bytes)
        .map(|s| s.peak_bytes as f64 / s.explored.max(1) as f64);
    let out = json!({"cost": r.cost, "expanded": r.expanded as u64 + import_expanded,
        "time_s": (r.time + import_time).as_secs_f64(),
        "bytes_per_state": bytes_per_state, "simulated_cost": sim.cost, "actions": actions});
    Ok(write_stdout(&format!("{out}\n"))?)
}

fn run_ours(
    exe: &Path,
    inst: &Instance,
    a: &BenchPddlArgs,
    inputs: &Inputs,
) -> CliResult<(ChildRun, Option<Value>)> {
    let mut cmd = Command::new(exe);
    cmd.args(["--max-input-bytes", &inputs.max_bytes.to_string()]);
    cmd.args(["bench", "pddl", "--timeout", &a.timeout.to_string()]);
    if let Some(p) = &a.planner {
        cmd.args(["--planner", p]);
    }
    cmd.arg("--run-one").arg(&inst.domain).arg(&inst.problem);
    let run = run_child(cmd, Duration::from_secs_f64(a.timeout + 5.0))?;
    let parsed = serde_json::from_str(&run.stdout).ok();
    Ok((run, parsed))
}

/// `--fd-python`, else `$OBTEA_VENV/bin/python`, else `python3`.
fn fd_python(a: &BenchPddlArgs) -> PathBuf {
    a.fd_python
        .clone()
        .unwrap_or_else(|| match std::env::var_os("OBTEA_VENV") {
            Some(v) => PathBuf::from(v).join("bin/python"),
            None => PathBuf::from("python3"),
        })
}

/// The FD driver script of `up-fast-downward`, if `python` has it.
fn fd_driver(python: &Path) -> Option<(PathBuf, PathBuf)> {
    let out = Command::new(python)
        .args(["-c", "import os, up_fast_downward as m; print(os.path.join(os.path.dirname(m.__file__), 'downward', 'fast-downward.py'))"])
        .stderr(Stdio::null())
        .output()
        .ok()?;
    let driver = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    // FD runs in its own working directory: a relative interpreter path must not depend on ours.
    let python = if python.components().count() > 1 {
        std::fs::canonicalize(python).ok()?
    } else {
        python.to_path_buf()
    };
    (out.status.success() && driver.is_file()).then_some((python, driver))
}

fn run_fd(python: &Path, driver: &Path, inst: &Instance, a: &BenchPddlArgs) -> CliResult<FdRun> {
    // FD writes `sas_plan` and `output.sas` into its working directory: one of our own.
    let work = std::env::temp_dir().join(format!("obtea-bench-pddl-{}", std::process::id()));
    std::fs::create_dir_all(&work).map_err(|e| {
        CliError::new(
            Code::Internal,
            format!("cannot create {}: {e}", work.display()),
        )
    })?;
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let mut cmd = Command::new(python);
    cmd.current_dir(&work).arg(driver).args([
        "--alias",
        &a.fd_alias,
        "--search-time-limit",
        &format!("{}s", a.timeout.ceil()),
    ]);
    cmd.arg(abs(&inst.domain)).arg(abs(&inst.problem));
    let run = run_child(cmd, Duration::from_secs_f64(a.timeout + 30.0))?;
    let _ = std::fs::remove_dir_all(&work);
    let cost = log_value(&run.stdout, "Plan cost: ").and_then(|s| s.parse().ok());
    let search = log_value(&run.stdout, "] Search time: ")
        .and_then(|s| s.trim_end_matches('s').parse().ok());
    // The last "Expanded N state(s)." (not the "Expanded until last jump: N" after it).
    let expanded = run.stdout.lines().rev().find_map(|l| {
        let (_, v) = l.split_once("] Expanded ")?;
        v.split_whitespace().next()?.parse().ok()
    });
    Ok(FdRun {
        run,
        cost,
        search,
        expanded,
    })
}

/// One Fast Downward call: the process, and what its log says (`Plan cost`, `Search time`,
/// `Expanded N state(s)`).
struct FdRun {
    run: ChildRun,
    cost: Option<u64>,
    search: Option<f64>,
    expanded: Option<u64>,
}

/// The text after `key` on the last log line that has it.
fn log_value<'a>(log: &'a str, key: &str) -> Option<&'a str> {
    log.lines().rev().find_map(|l| {
        l.split_once(key)
            .map(|(_, v)| v.split_whitespace().next().unwrap_or(""))
    })
}

fn status(code: Option<i32>) -> String {
    match code {
        None => "killed".into(),
        Some(0) => "solved".into(),
        Some(4) => "unreachable".into(),
        Some(5) => "limit".into(),
        Some(11) => "unsupported".into(),
        Some(c) => format!("exit {c}"),
    }
}

/// One result row: obtea's figures, the plan's validation, FD's figures and the time ratio.
fn row(
    inst: &Instance,
    ours: (ChildRun, Option<Value>),
    fd: Option<FdRun>,
    inputs: &Inputs,
) -> Value {
    let (run, out) = ours;
    let out = out.unwrap_or(Value::Null);
    let plan_s = out["time_s"].as_f64();
    let actions: Vec<String> = out["actions"]
        .as_array()
        .map(|v| {
            v.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let valid =
        (run.code == Some(0)).then(|| validate(inst, &actions, out["cost"].as_u64(), inputs));
    let mut r = json!({
        "instance": inst.name, "status": status(run.code), "cost": out["cost"], "valid": valid,
        "plan_s": plan_s, "wall_s": run.wall.as_secs_f64(), "expanded": out["expanded"],
        "peak_mib": run.peak_rss_mib, "bytes_per_state": out["bytes_per_state"],
        "fd_status": null, "fd_cost": null, "fd_expanded": null, "fd_search_s": null,
        "fd_wall_s": null, "fd_peak_mib": null, "time_ratio": null,
    });
    if let Some(FdRun {
        run: fr,
        cost,
        search,
        expanded,
    }) = fd
    {
        let solved = cost.is_some();
        // Fast Downward's exit codes: 10/11 proved unsolvable, 20–24 out of memory and/or
        // time, 34 a feature its search does not support (e.g. conditional effects in LM-cut).
        r["fd_status"] = json!(match fr.code {
            _ if solved => "solved".to_string(),
            Some(10 | 11) => "unreachable".to_string(),
            Some(20..=24) => "limit".to_string(),
            Some(34) => "unsupported".to_string(),
            code => status(code.filter(|&c| c != 0)),
        });
        r["fd_cost"] = json!(cost);
        r["fd_expanded"] = json!(expanded);
        r["fd_search_s"] = json!(search);
        r["fd_wall_s"] = json!(fr.wall.as_secs_f64());
        r["fd_peak_mib"] = json!(fr.peak_rss_mib);
        if let (Some(p), Some(s), Some(0)) = (plan_s, search, run.code) {
            // FD reports search times to the millisecond; 1 ms is its resolution.
            r["time_ratio"] = json!(p / s.max(0.001));
        }
    }
    r
}

/// "ok" when the executed actions reach the goal on the PDDL task at the reported cost.
fn validate(inst: &Instance, actions: &[String], cost: Option<u64>, inputs: &Inputs) -> String {
    let check = || -> Result<u64, String> {
        let read = |p: &Path| inputs.read(p).map_err(|e| e.to_string());
        let d = obtea_pddl::parse_domain(&inst.domain.display().to_string(), &read(&inst.domain)?)
            .map_err(|e| e.to_string())?;
        let p =
            obtea_pddl::parse_problem(&inst.problem.display().to_string(), &read(&inst.problem)?)
                .map_err(|e| e.to_string())?;
        obtea_pddl::validate_plan(&d, &p, actions).map_err(|e| e.to_string())
    };
    match check() {
        Ok(c) if Some(c) == cost => "ok".into(),
        Ok(c) => format!("cost {c} differs"),
        Err(e) => format!("invalid: {e}"),
    }
}
