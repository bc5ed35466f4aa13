//! `obtea interpret`, `obtea eval-llm` and the `--instruction` path of `obtea plan`: a
//! natural-language instruction becomes a checked goal through an OpenAI-compatible LLM
//! (crate obtea-llm). The planner only ever sees goals that passed the checker.

use crate::exit::{CliError, Code};
use crate::progress::Progress;
use crate::CliResult;
use clap::{Args, ValueEnum};
use obtea_llm::eval::{aggregate, score, RunScore, Table};
use obtea_llm::{parse_examples, Client, Interpreter, LlmConfig, LlmError};
use obtea_scenario::datasets::parse_instruction_pairs;
use obtea_scenario::{Example, Goal, Scenario};
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum LlmFormat {
    Text,
    Json,
}

/// Connection and sampling settings. Environment: OBTEA_LLM_URL, OBTEA_LLM_MODEL, and the API
/// key in OBTEA_API_KEY or OPENAI_API_KEY (there is deliberately no flag for the key).
#[derive(Args, Clone, Debug)]
pub struct ConnArgs {
    /// Base URL of an OpenAI-compatible API, up to /v1 [env OBTEA_LLM_URL; default
    /// http://127.0.0.1:8765/v1, the server of scripts/llm-server.sh].
    #[arg(long, value_name = "URL")]
    pub llm_url: Option<String>,
    /// Model name [env OBTEA_LLM_MODEL; default: the first model the server lists].
    #[arg(long, value_name = "NAME")]
    pub llm_model: Option<String>,
    /// Sampling temperature.
    #[arg(long, default_value_t = 0.0)]
    pub temperature: f64,
    /// Sampling seed (sent when given; eval-llm sends SEED + repeat, from 0 by default).
    #[arg(long, value_name = "SEED")]
    pub llm_seed: Option<u64>,
    /// Maximum tokens per answer (with --grammar raised to the grammar's longest answer).
    #[arg(long, default_value_t = 128)]
    pub max_tokens: u32,
    /// Timeout of one HTTP request, in seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
    pub llm_timeout: f64,
    /// Retries of a request after a transport fault (refused, timeout, 429, 5xx, malformed
    /// answer), with exponential backoff; separate from feedback rounds.
    #[arg(long, default_value_t = 3)]
    pub llm_retries: u32,
}

/// How a goal is obtained from an instruction.
#[derive(Args, Clone, Debug)]
pub struct LlmGoalArgs {
    #[command(flatten)]
    pub conn: ConnArgs,
    /// Feedback rounds after the first answer before giving up (exit code 8).
    #[arg(long, default_value_t = obtea_llm::DEFAULT_MAX_FEEDBACK)]
    pub max_feedback: usize,
    /// Few-shot demonstrations in the prompt.
    #[arg(long, default_value_t = 5)]
    pub shots: usize,
    /// Demonstrations file (`Instruction:`/`Goal:` blocks) instead of the scenario's [[example]]s.
    #[arg(long, value_name = "FILE")]
    pub examples: Option<PathBuf>,
    /// Constrain decoding with a GBNF grammar of the scenario's valid literals (llama.cpp servers).
    #[arg(long)]
    pub grammar: bool,
    /// Write the conversation (every answer, check and feedback) as JSON to FILE.
    #[arg(long, value_name = "FILE")]
    pub transcript: Option<PathBuf>,
    /// Who turns the instruction into a goal: the offline parser, the LLM (candidate-constrained),
    /// or hybrid (the parser when it accounts for the whole instruction, else the LLM; the parser
    /// with a warning when no server answers).
    #[arg(long, value_enum, default_value_t = crate::intent::Interpreter::Hybrid)]
    pub interpreter: crate::intent::Interpreter,
}

impl LlmGoalArgs {
    pub(crate) fn llm_conn(&self) -> ConnArgs {
        self.conn.clone()
    }
}

#[derive(Args)]
pub struct InterpretArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// The instruction, e.g. "Bring a coffee to table 3 and switch the AC off".
    #[arg(long, short)]
    pub instruction: String,
    #[command(flatten)]
    pub llm: LlmGoalArgs,
    #[arg(long, value_enum, default_value_t = LlmFormat::Text)]
    pub format: LlmFormat,
}

#[derive(Args)]
pub struct EvalLlmArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Dataset file(s) of `Instruction:`/`Goal:` blocks (e.g. ../shared/datasets/llm-obtea/hard.txt);
    /// one table row per file and shot count, named after the file.
    #[arg(long, required = true, value_name = "FILE")]
    pub dataset: Vec<PathBuf>,
    /// Few-shot counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0,5")]
    pub shots: Vec<usize>,
    /// Feedback rounds; the table shows GA/IA after 0, 1 and this many.
    #[arg(long, default_value_t = obtea_llm::DEFAULT_MAX_FEEDBACK)]
    pub max_feedback: usize,
    /// Runs per instruction (seed + repeat each).
    #[arg(long, default_value_t = 1)]
    pub repeats: usize,
    /// Only the first N instructions of each file.
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
    /// Demonstrations file instead of the scenario's [[example]]s (the evaluated item is always
    /// left out).
    #[arg(long, value_name = "FILE")]
    pub examples: Option<PathBuf>,
    #[arg(long)]
    pub grammar: bool,
    /// Evaluate an interpreter mode (parser, llm, hybrid; see `interpret --interpreter`) instead
    /// of the plain LLM loop: GA, IA, IA≡, E2E, clarification rate and latency per file.
    #[arg(long, value_enum)]
    pub interpreter: Option<crate::intent::Interpreter>,
    /// Write one JSON line per run (scores and full transcript) to FILE.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub conn: ConnArgs,
    #[arg(long, value_enum, default_value_t = LlmFormat::Text)]
    pub format: LlmFormat,
}

pub(crate) fn client(conn: &ConnArgs, grammar_chars: Option<usize>, seed: Option<u64>) -> CliResult<Client> {
    let mut cfg = LlmConfig::from_env();
    if let Some(u) = &conn.llm_url {
        cfg.base_url = u.clone();
    }
    if let Some(m) = &conn.llm_model {
        cfg.model = Some(m.clone());
    }
    if !(conn.llm_timeout.is_finite() && conn.llm_timeout > 0.0) {
        return Err(CliError::new(
            Code::Usage,
            format!(
                "--llm-timeout must be a positive number of seconds, not {}",
                conn.llm_timeout
            ),
        ));
    }
    cfg.temperature = conn.temperature;
    cfg.seed = seed.or(conn.llm_seed);
    cfg.max_tokens = match grammar_chars {
        Some(c) => conn.max_tokens.max(u32::try_from(c).unwrap_or(u32::MAX)),
        None => conn.max_tokens,
    };
    cfg.timeout = Duration::from_secs_f64(conn.llm_timeout);
    cfg.retries = conn.llm_retries;
    Client::new(cfg).map_err(llm_error)
}

/// Exit codes: 7 for failures to talk to the server, 8 when no valid goal came back.
pub fn llm_error(e: LlmError) -> CliError {
    let code = match &e {
        LlmError::Transport { .. } | LlmError::Rejected { .. } => Code::LlmUnavailable,
        LlmError::NoValidGoal { .. } => Code::NoValidGoal,
        LlmError::Config(_) => Code::Usage,
    };
    let hint = match &e {
        LlmError::Transport { .. } => "\n  (start the local server with `scripts/llm-server.sh start`, or set OBTEA_LLM_URL / --llm-url)",
        _ => "",
    };
    CliError::new(code, format!("{e}{hint}"))
}

pub(crate) fn read_examples(sc: &Scenario, file: &Option<PathBuf>) -> CliResult<Vec<Example>> {
    match file {
        None => Ok(sc.examples.clone()),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| {
                CliError::new(
                    Code::InvalidInput,
                    format!("cannot read {}: {e}", p.display()),
                )
            })?;
            parse_examples(&text)
                .map_err(|e| CliError::new(Code::InvalidInput, format!("{}: {e}", p.display())))
        }
    }
}

pub(crate) fn write_json(path: &Path, v: &impl serde::Serialize) -> CliResult {
    let text = serde_json::to_string_pretty(v)
        .map_err(|e| CliError::new(Code::Internal, e.to_string()))?;
    std::fs::write(path, text + "\n").map_err(|e| {
        CliError::new(
            Code::Internal,
            format!("cannot write {}: {e}", path.display()),
        )
    })
}

/// The goal for `plan --instruction`: interpreted (see `--interpreter`) and checked, or exit
/// 7/8/9.
pub fn goal_from_instruction(sc: &Scenario, instruction: &str, a: &LlmGoalArgs) -> CliResult<Goal> {
    crate::intent::goal(sc, instruction, a)
}

pub fn run_interpret(a: InterpretArgs) -> CliResult {
    let sc = crate::plan::load(&a.scenario)?;
    crate::intent::run_interpret(&sc, &a.instruction, &a.llm, a.format == LlmFormat::Json)
}

struct Row {
    difficulty: String,
    shots: usize,
    table: Table,
    seconds: f64,
    invalid_references: usize,
}

pub fn run_eval_llm(a: EvalLlmArgs) -> CliResult {
    let sc = crate::plan::load(&a.scenario)?;
    if let Some(mode) = a.interpreter {
        return crate::intent::run_eval(&sc, &a, mode);
    }
    if a.repeats == 0 {
        return Err(CliError::new(Code::Usage, "--repeats must be at least 1"));
    }
    let pool = read_examples(&sc, &a.examples)?;
    let mut sets = Vec::new();
    for path in &a.dataset {
        let text = std::fs::read_to_string(path).map_err(|e| {
            CliError::new(
                Code::InvalidInput,
                format!("cannot read {}: {e}", path.display()),
            )
        })?;
        let mut items = parse_instruction_pairs(&text)
            .map_err(|e| CliError::new(Code::InvalidInput, format!("{}: {e}", path.display())))?;
        if let Some(n) = a.limit {
            items.truncate(n);
        }
        let name = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        sets.push((name, path.display().to_string(), items));
    }
    for &k in &a.shots {
        let available = pool.len().saturating_sub(usize::from(a.examples.is_some()));
        if k > available {
            return Err(CliError::new(Code::Usage, format!("--shots {k}: only {available} demonstration(s) available (add [[example]]s or pass --examples)")));
        }
    }
    let grammar = a.grammar.then(|| {
        obtea_llm::gbnf(
            &sc,
            obtea_llm::Syntax::for_scenario(&sc),
            Default::default(),
        )
    });
    let mut out = match &a.out {
        Some(p) => Some(std::io::BufWriter::new(std::fs::File::create(p).map_err(
            |e| {
                CliError::new(
                    Code::Internal,
                    format!("cannot create {}: {e}", p.display()),
                )
            },
        )?)),
        None => None,
    };
    let ks: Vec<usize> = {
        let mut v = vec![0, 1, a.max_feedback];
        v.retain(|&k| k <= a.max_feedback);
        v.dedup();
        v
    };
    let total = sets.iter().map(|s| s.2.len()).sum::<usize>() * a.shots.len() * a.repeats;
    let mut progress = Progress::new("evaluating", total, false);
    let mut rows = Vec::new();
    let mut backend = String::new();
    let t_all = Instant::now();
    for (name, file, items) in &sets {
        for &shots in &a.shots {
            let t0 = Instant::now();
            let mut scores: Vec<RunScore> = Vec::new();
            let mut invalid_references = 0;
            for rep in 0..a.repeats {
                let seed = a.conn.llm_seed.unwrap_or(0) + rep as u64;
                let client = client(&a.conn, grammar.as_ref().map(|g| g.max_chars), Some(seed))?;
                let mut it = Interpreter::new(&sc, &client);
                it.examples = pool.clone();
                it.shots = shots;
                it.max_feedback = a.max_feedback;
                it.grammar = grammar.clone();
                for (idx, item) in items.iter().enumerate() {
                    let reference = sc.parse_goal(&item.goal);
                    let interp = it.interpret(&item.instruction);
                    if backend.is_empty() {
                        backend = obtea_llm::ChatBackend::describe(&client);
                    }
                    let s = match &reference {
                        Ok(r) => score(&sc, r, &interp),
                        Err(_) => {
                            invalid_references += 1;
                            RunScore {
                                accepted_round: interp.result.as_ref().ok().map(|x| x.rounds),
                                answer: interp
                                    .result
                                    .as_ref()
                                    .ok()
                                    .map(|x| x.goal.formula.to_string()),
                                ia_paper: false,
                                ia_strict: Some(false),
                                end_to_end: false,
                                end_to_end_note: Some(
                                    "the reference goal does not pass the checker".into(),
                                ),
                                transport_error: interp
                                    .result
                                    .as_ref()
                                    .err()
                                    .filter(|e| e.is_transport())
                                    .map(|e| e.to_string()),
                            }
                        }
                    };
                    if let Some(e) = &s.transport_error {
                        // A dead server makes the rest of the evaluation meaningless: stop, exit 7.
                        return Err(CliError::new(
                            Code::LlmUnavailable,
                            format!("{file}:{}: {e}", item.line),
                        ));
                    }
                    if let Some(w) = out.as_mut() {
                        let line = json!({
                            "dataset": file, "difficulty": name, "shots": shots, "repeat": rep, "seed": seed,
                            "index": idx, "line": item.line, "instruction": item.instruction, "reference": item.goal,
                            "reference_valid": reference.is_ok(), "score": s, "transcript": interp.transcript,
                        });
                        // One flushed line per run, so an interrupted evaluation leaves usable data.
                        writeln!(w, "{line}").and_then(|_| w.flush()).map_err(|e| {
                            CliError::new(
                                Code::Internal,
                                format!("cannot write the transcript: {e}"),
                            )
                        })?;
                    }
                    scores.push(s);
                    progress.tick(&format!("{name} shots={shots}"));
                }
            }
            rows.push(Row {
                difficulty: name.clone(),
                shots,
                table: aggregate(&scores, &ks),
                seconds: t0.elapsed().as_secs_f64(),
                invalid_references,
            });
        }
    }
    if let Some(mut w) = out {
        w.flush()
            .map_err(|e| CliError::new(Code::Internal, e.to_string()))?;
    }
    print_rows(&a, &sc, &backend, &ks, &rows, t_all.elapsed().as_secs_f64());
    Ok(())
}

fn print_rows(
    a: &EvalLlmArgs,
    sc: &Scenario,
    backend: &str,
    ks: &[usize],
    rows: &[Row],
    seconds: f64,
) {
    if a.format == LlmFormat::Json {
        let v: Vec<_> = rows
            .iter()
            .map(|r| json!({"difficulty": r.difficulty, "shots": r.shots, "seconds": r.seconds, "invalid_references": r.invalid_references, "table": r.table}))
            .collect();
        let doc = json!({"scenario": sc.name, "backend": backend, "grammar": a.grammar, "max_feedback": a.max_feedback,
            "repeats": a.repeats, "seconds": seconds, "rows": v});
        println!("{}", serde_json::to_string_pretty(&doc).unwrap_or_default());
        return;
    }
    println!(
        "LLM intent understanding on scenario `{}`: {backend}; grammar {}; max feedback {}; {} repeat(s); {:.0} s in all",
        sc.name,
        if a.grammar { "on" } else { "off" },
        a.max_feedback,
        a.repeats,
        seconds
    );
    let kcols = |prefix: &str| {
        ks.iter()
            .map(|k| format!("{prefix}-{k}F"))
            .collect::<Vec<_>>()
    };
    let mut head = vec!["difficulty".to_string(), "shots".into(), "runs".into()];
    head.extend(kcols("GA"));
    head.extend(kcols("IA"));
    head.extend(ks.iter().map(|k| format!("IA≡-{k}F")));
    head.extend(["E2E".to_string(), "rounds".into(), "time s".into()]);
    println!("| {} |", head.join(" | "));
    println!(
        "|{}|",
        head.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    );
    for r in rows {
        let t = &r.table;
        let mut cells = vec![
            r.difficulty.clone(),
            r.shots.to_string(),
            t.runs.to_string(),
        ];
        cells.extend(t.ga.iter().map(|x| format!("{x:.1}")));
        cells.extend(t.ia_paper.iter().map(|x| format!("{x:.1}")));
        cells.extend(t.ia_strict.iter().map(|x| format!("{x:.1}")));
        cells.push(format!("{:.1}", t.end_to_end));
        cells.push(format!("{:.2}", t.mean_rounds));
        cells.push(format!("{:.0}", r.seconds));
        println!("| {} |", cells.join(" | "));
    }
    println!(
        "GA-kF: answers passing the checker within k feedback rounds. IA-kF: the paper's test (reference DNF literals ⊆ answer \
         literals). IA≡-kF: logical equivalence with the reference. E2E: the answer's planned tree, simulated from the initial \
         state, satisfies the reference goal. rounds: mean feedback rounds of accepted answers. All in % of runs."
    );
    let bad: usize = rows.iter().map(|r| r.invalid_references).sum();
    if bad > 0 {
        println!("{bad} run(s) had a reference goal that does not pass the checker (scored as failures).");
    }
}
