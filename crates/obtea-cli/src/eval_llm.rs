//! `obtea eval-llm`: the LLM stage scored on instruction→goal datasets (GA/IA as in the paper,
//! strict IA by logical equivalence, end-to-end success), one table row per file and shot count.

use crate::exit::{CliError, CliResult, Code};
use crate::input::Inputs;
use crate::llm::{client, examples, ConnArgs};
use crate::output::{json_line, note, pretty_json, write_stdout, OutputError, ReportFormat};
use crate::progress;
use clap::Args;
use obtea_eval::llm::{aggregate, score, RunScore, Table};
use obtea_llm::Interpreter;
use obtea_scenario::Scenario;
use serde_json::json;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;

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
    pub interpreter: Option<crate::llm::Interpreter>,
    /// Write one JSON line per run (scores and full transcript) to FILE.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub conn: ConnArgs,
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    pub format: ReportFormat,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}
struct Row {
    difficulty: String,
    shots: usize,
    table: Table,
    seconds: f64,
    invalid_references: usize,
}

/// The score of a run whose reference goal does not pass the checker: nothing can match it,
/// but the answer, its round and a transport failure are still recorded.
fn unchecked_reference_score(interp: &obtea_llm::Interpretation) -> RunScore {
    let answer = interp.result.as_ref().ok();
    RunScore {
        accepted_round: answer.map(|x| x.rounds),
        answer: answer.map(|x| x.goal.formula.to_string()),
        ia_paper: false,
        ia_strict: Some(false),
        end_to_end: false,
        end_to_end_note: Some("the reference goal does not pass the checker".into()),
        transport_error: interp
            .result
            .as_ref()
            .err()
            .filter(|e| e.is_transport())
            .map(|e| e.to_string()),
    }
}

pub fn run_eval_llm(a: EvalLlmArgs, inputs: &Inputs) -> CliResult {
    let sc = inputs.scenario(&a.scenario)?;
    if let Some(mode) = a.interpreter {
        return run_intent_eval(&sc, inputs, &a, mode);
    }
    if a.repeats == 0 {
        return Err(CliError::new(Code::Usage, "--repeats must be at least 1"));
    }
    let pool = examples(&sc, inputs, a.examples.as_deref())?;
    let mut sets = Vec::new();
    for path in &a.dataset {
        let mut items = inputs.instruction_pairs(path)?;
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
            |source| OutputError::File {
                path: p.clone(),
                source,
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
    let bar = progress::bar("evaluating", total, a.quiet);
    let mut rows = Vec::new();
    let mut backend = String::new();
    let t_all = Instant::now();
    let mut transport = TransportTally::default();
    for (name, file, items) in &sets {
        if transport.server_down() {
            break;
        }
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
                it.deadline = Some(a.conn.llm_deadline);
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
                            unchecked_reference_score(&interp)
                        }
                    };
                    let at = format!("{file}:{}", item.line);
                    let down = transport.record(&at, s.transport_error.as_deref());
                    if let Some(w) = out.as_mut() {
                        let line = json!({
                            "dataset": file, "difficulty": name, "shots": shots, "repeat": rep, "seed": seed,
                            "index": idx, "line": item.line, "instruction": item.instruction, "reference": item.goal,
                            "reference_valid": reference.is_ok(), "score": s, "transcript": interp.transcript,
                        });
                        // One flushed line per run, so an interrupted evaluation leaves usable data.
                        writeln!(w, "{}", json_line(&line))
                            .and_then(|_| w.flush())
                            .map_err(|source| OutputError::File {
                                path: a.out.clone().unwrap_or_default(),
                                source,
                            })?;
                    }
                    scores.push(s);
                    bar.set_message(format!("{name} shots={shots}"));
                    bar.inc(1);
                    if down {
                        break;
                    }
                }
                if transport.server_down() {
                    break;
                }
            }
            rows.push(Row {
                difficulty: name.clone(),
                shots,
                table: aggregate(&scores, &ks),
                seconds: t0.elapsed().as_secs_f64(),
                invalid_references,
            });
            if transport.server_down() {
                break;
            }
        }
    }
    bar.finish_and_clear();
    if let (Some(mut w), Some(path)) = (out, &a.out) {
        w.flush().map_err(|source| OutputError::File {
            path: path.clone(),
            source,
        })?;
    }
    let text = render_rows(&a, &sc, &backend, &ks, &rows, t_all.elapsed().as_secs_f64())?;
    write_stdout(&text)?;
    transport.finish()
}

/// Items whose request failed on the transport (deadline, server fault, connection). Each is
/// that item's failure — it counts against GA/IA — and the evaluation goes on; only
/// [`SERVER_DOWN_AFTER`] such items in a row stop it (the server is gone: the table so far is
/// printed, then exit 7).
#[derive(Default)]
struct TransportTally {
    in_a_row: usize,
    total: usize,
    last: Option<String>,
}

/// Consecutive transport failures after which the server counts as down.
const SERVER_DOWN_AFTER: usize = 3;

impl TransportTally {
    /// Records one item's outcome (`error`: its transport error); says whether the server
    /// now counts as down.
    fn record(&mut self, at: &str, error: Option<&str>) -> bool {
        match error {
            Some(e) => {
                self.in_a_row += 1;
                self.total += 1;
                let m = format!("{at}: {e}");
                note(format!("warning: {m} (counted as a failure of this item)"));
                self.last = Some(m);
            }
            None => self.in_a_row = 0,
        }
        self.server_down()
    }

    fn server_down(&self) -> bool {
        self.in_a_row >= SERVER_DOWN_AFTER
    }

    /// The call's result once the table is printed.
    fn finish(self) -> CliResult {
        if self.server_down() {
            return Err(CliError::new(
                Code::LlmUnavailable,
                format!(
                    "stopped after {SERVER_DOWN_AFTER} items in a row failed to reach the server (last: {}); the table covers the items before",
                    self.last.unwrap_or_default()
                ),
            ));
        }
        if self.total > 0 {
            note(format!(
                "{} item(s) failed to reach the server and are counted as failures",
                self.total
            ));
        }
        Ok(())
    }
}

fn render_rows(
    a: &EvalLlmArgs,
    sc: &Scenario,
    backend: &str,
    ks: &[usize],
    rows: &[Row],
    seconds: f64,
) -> Result<String, std::fmt::Error> {
    if a.format == ReportFormat::Json {
        let v: Vec<_> = rows
            .iter()
            .map(|r| json!({"difficulty": r.difficulty, "shots": r.shots, "seconds": r.seconds, "invalid_references": r.invalid_references, "table": r.table}))
            .collect();
        let doc = json!({"scenario": sc.name, "backend": backend, "grammar": a.grammar, "max_feedback": a.max_feedback,
            "repeats": a.repeats, "seconds": seconds, "rows": v});
        return Ok(pretty_json(&doc) + "\n");
    }
    let mut o = String::new();
    writeln!(
        o,
        "LLM intent understanding on scenario `{}`: {backend}; grammar {}; max feedback {}; {} repeat(s); {:.0} s in all",
        sc.name,
        if a.grammar { "on" } else { "off" },
        a.max_feedback,
        a.repeats,
        seconds
    )?;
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
    writeln!(o, "| {} |", head.join(" | "))?;
    writeln!(
        o,
        "|{}|",
        head.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    )?;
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
        writeln!(o, "| {} |", cells.join(" | "))?;
    }
    writeln!(
        o,
        "GA-kF: answers passing the checker within k feedback rounds. IA-kF: the paper's test (reference DNF literals ⊆ answer \
         literals). IA≡-kF: logical equivalence with the reference. E2E: the answer's planned tree, simulated from the initial \
         state, satisfies the reference goal. rounds: mean feedback rounds of accepted answers. All in % of runs."
    )?;
    let bad: usize = rows.iter().map(|r| r.invalid_references).sum();
    if bad > 0 {
        writeln!(o, "{bad} run(s) had a reference goal that does not pass the checker (scored as failures).")?;
    }
    Ok(o)
}

/// `obtea eval-llm --interpreter MODE`: per file GA, IA, IA≡, E2E, clarification rate, latency.
fn run_intent_eval(
    sc: &Scenario,
    inputs: &Inputs,
    a: &EvalLlmArgs,
    interp: crate::llm::Interpreter,
) -> CliResult {
    let mode = interp.mode();
    let client = crate::intent::backend(&a.conn, mode, true, true, None)?;
    let pool = examples(sc, inputs, a.examples.as_deref())?;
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
    let mut rows = Vec::new();
    let mut transport = TransportTally::default();
    let mut fallback_noted = false;
    for path in &a.dataset {
        if transport.server_down() {
            break;
        }
        let mut items = inputs.instruction_pairs(path)?;
        if let Some(n) = a.limit {
            items.truncate(n);
        }
        let mut it = obtea_llm::IntentInterpreter::new(
            sc,
            mode,
            client.as_ref().map(|c| c as &dyn obtea_llm::ChatBackend),
        );
        it.examples = pool.clone();
        it.shots = a.shots.first().copied().unwrap_or(5);
        it.max_feedback = a.max_feedback;
        it.deadline = Some(a.conn.llm_deadline);
        let mut scores: Vec<obtea_eval::intent::IntentScore> = Vec::new();
        for item in &items {
            if transport.server_down() {
                break;
            }
            let reference = sc.parse_goal(&item.goal).ok();
            let o = it.interpret(&item.instruction);
            let error = o
                .llm_error
                .as_ref()
                .filter(|e| e.is_transport())
                .map(|e| e.to_string());
            let at = format!("{}:{}", path.display(), item.line);
            match (&error, mode) {
                // Hybrid answers with the parser then: not the item's failure, said once.
                (Some(e), obtea_llm::Mode::Hybrid) => {
                    if !std::mem::replace(&mut fallback_noted, true) {
                        note(format!(
                            "warning: {at}: LLM unavailable ({e}); hybrid uses the parser's reading (said once)"
                        ));
                    }
                }
                _ => {
                    transport.record(&at, error.as_deref());
                }
            }
            let s = obtea_eval::intent::score(sc, reference.as_ref(), &o);
            if let Some(w) = out.as_mut() {
                let line = json!({"dataset": path.display().to_string(), "line": item.line, "instruction": item.instruction,
                    "reference": item.goal, "score": s, "clarification": o.clarification});
                writeln!(w, "{}", json_line(&line))
                    .and_then(|_| w.flush())
                    .map_err(|e| CliError::new(Code::Internal, format!("cannot write: {e}")))?;
            }
            scores.push(s);
        }
        let name = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        rows.push((name, obtea_eval::intent::aggregate(&scores)));
    }
    let backend = client
        .as_ref()
        .map_or_else(|| "none".to_string(), obtea_llm::ChatBackend::describe);
    if a.format == ReportFormat::Json {
        let v: Vec<_> = rows
            .iter()
            .map(|(n, t)| json!({"file": n, "table": t}))
            .collect();
        write_stdout(
            &(pretty_json(
                &json!({"scenario": sc.name, "interpreter": mode, "backend": backend, "rows": v}),
            ) + "\n"),
        )?;
        return transport.finish();
    }
    let mut s = String::new();
    writeln!(
        s,
        "Intent understanding on scenario `{}`: interpreter {:?}; LLM {backend}",
        sc.name, interp
    )?;
    writeln!(
        s,
        "| file | runs | GA | IA | IA≡ | E2E | clarified | by LLM | mean ms | max ms |"
    )?;
    writeln!(s, "|---|---|---|---|---|---|---|---|---|---|")?;
    for (n, t) in &rows {
        writeln!(
            s,
            "| {n} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {:.2} | {:.1} |",
            t.runs,
            t.ga,
            t.ia_paper,
            t.ia_strict,
            t.end_to_end,
            t.clarification,
            t.by_llm,
            t.mean_ms,
            t.max_ms
        )?;
    }
    writeln!(s, "GA: a checked goal came out. IA: the paper's test (reference literals ⊆ answer literals). IA≡: logically equivalent to the reference. E2E: the planned tree reaches the reference goal. clarified: a question instead of a goal. All in % of runs; latency per instruction.")?;
    write_stdout(&s)?;
    transport.finish()
}
