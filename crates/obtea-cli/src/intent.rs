//! The interpreter modes on the command line (`--interpreter parser|llm|hybrid` of
//! `interpret`, `plan --instruction`, `run --instruction` and `eval-llm`), clarification
//! questions (exit code 9), and the lexicon check of `obtea check`. The work is done by crate
//! obtea-intent; the evaluation table itself is `eval_llm.rs`.

use crate::exit::{CliError, CliResult, Code};
use crate::input::Inputs;
use crate::llm::{client, examples, ConnArgs, LlmGoalArgs};
use crate::output::{note, pretty_json, write_file, write_stdout};
use obtea_intent::Clarification;
use obtea_llm::{ChatBackend, Client, IntentInterpreter, Mode, Outcome, Source};
use obtea_scenario::{Goal, Scenario};
use serde_json::json;
use std::fmt::Write as _;

/// `obtea check`: the `[lexicon]` table must name known objects and slots (exit 3 otherwise).
pub fn check_lexicon(sc: &Scenario) -> CliResult {
    let issues = obtea_intent::check_lexicon(sc);
    if issues.is_empty() {
        return Ok(());
    }
    Err(CliError::new(
        Code::InvalidInput,
        issues
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n"),
    ))
}

/// A client when the mode may need one; in hybrid mode `None` (with a warning) when the server
/// does not answer, so the parser decides. Model discovery stops at `deadline` (by default
/// `--llm-deadline` from now), like every other request.
pub fn backend(
    conn: &ConnArgs,
    mode: Mode,
    grammar: bool,
    warn: bool,
    deadline: Option<obtea_llm::Deadline>,
) -> CliResult<Option<Client>> {
    if mode == Mode::Parser {
        return Ok(None);
    }
    let c = client(conn, grammar.then_some(2048), None)?;
    let deadline = deadline.or_else(|| obtea_llm::Deadline::after(conn.llm_deadline));
    match (c.model_by(deadline), mode) {
        (Ok(_), _) => Ok(Some(c)),
        (Err(e), Mode::Hybrid) => {
            if warn {
                note(format!(
                    "warning: no LLM server answers ({e}); the parser decides alone"
                ));
            }
            Ok(None)
        }
        (Err(e), _) => Err(e.into()),
    }
}

fn interpret_one(
    sc: &Scenario,
    inputs: &Inputs,
    instruction: &str,
    a: &LlmGoalArgs,
) -> CliResult<Outcome> {
    let mode = a.interpreter.mode();
    let examples = examples(sc, inputs, a.examples.as_deref())?;
    // The parser first: hybrid only contacts the server when the parse is incomplete.
    let probe = IntentInterpreter::new(sc, Mode::Parser, None);
    let needs_llm =
        mode == Mode::Llm || (mode == Mode::Hybrid && !probe.parse(instruction).complete);
    // One deadline for the whole interpretation, model discovery included.
    let deadline = obtea_llm::Deadline::after(a.conn.llm_deadline);
    let client = if needs_llm {
        backend(&a.conn, mode, true, true, deadline)?
    } else {
        None
    };
    let mut it = IntentInterpreter::new(sc, mode, client.as_ref().map(|c| c as &dyn ChatBackend));
    it.examples = examples;
    it.shots = a.shots;
    it.max_feedback = a.max_feedback;
    it.grammar = true;
    it.deadline = Some(deadline.map_or(a.conn.llm_deadline, |d| d.remaining()));
    let out = it.interpret(instruction);
    if let (Some(p), Some(t)) = (&a.transcript, out.llm.as_ref()) {
        let v = serde_json::to_value(&t.transcript).unwrap_or_default();
        write_file(p, &(pretty_json(&v) + "\n"))?;
    }
    if let Some(w) = &out.warning {
        note(format!("warning: {}", obtea_logic::echo(w)));
    }
    dialogue(sc, instruction, a, out)
}

/// Questions asked in one dialogue before the last one is reported (exit 9).
const MAX_QUESTIONS: usize = 5;

/// On a terminal (and without `--no-input`): puts each clarification question, reads the
/// answer (an option's number or free words, parsed with the same parser) and goes on until a
/// goal comes out, the user answers nothing, or [`MAX_QUESTIONS`] were asked.
fn dialogue(sc: &Scenario, instruction: &str, a: &LlmGoalArgs, out: Outcome) -> CliResult<Outcome> {
    use std::io::{BufRead, IsTerminal, Write};
    if a.no_input || !std::io::stdin().is_terminal() || !std::io::stderr().is_terminal() {
        return Ok(out);
    }
    let parser = obtea_intent::Parser::new(sc);
    let (mut out, mut text) = (out, instruction.to_string());
    for _ in 0..MAX_QUESTIONS {
        let Some(c) = out.clarification.clone() else {
            break;
        };
        let mut ask = format!("{}\n", obtea_logic::echo(&c.question));
        for (i, o) in c.options.iter().enumerate() {
            writeln!(ask, "  {}. {o}", i + 1)?;
        }
        ask += "Answer (a number or words; nothing to stop): ";
        let mut err = std::io::stderr().lock();
        err.write_all(ask.as_bytes())
            .and_then(|_| err.flush())
            .map_err(|e| {
                CliError::new(
                    Code::Internal,
                    format!("cannot write the question to stderr: {e}"),
                )
            })?;
        let mut line = String::new();
        let read = std::io::stdin().lock().read_line(&mut line).map_err(|e| {
            CliError::new(
                Code::Internal,
                format!("cannot read the answer from stdin: {e}"),
            )
        })?;
        if read == 0 || line.trim().is_empty() {
            break;
        }
        match obtea_intent::continue_with_answer(&parser, &text, &c, &line) {
            Err(e) => note(format!("{e}; asked again")),
            Ok(next) => {
                text = next.instruction;
                let p = next.parse;
                out = Outcome {
                    goal: p.goal.clone(),
                    clarification: p.clarification.clone(),
                    source: Source::Parser,
                    parse: p,
                    llm: None,
                    llm_error: None,
                    warning: None,
                    elapsed: out.elapsed,
                };
            }
        }
    }
    Ok(out)
}

fn clarification_error(c: &Clarification) -> CliError {
    CliError::new(
        Code::NeedsClarification,
        format!(
            "the instruction needs clarification: {} (options: {})",
            // The question quotes the instruction: escaped like every echo of user text.
            obtea_logic::echo(&c.question),
            c.options.join(", ")
        ),
    )
}

fn outcome_error(o: Outcome) -> CliError {
    match (o.clarification, o.llm_error) {
        (Some(c), _) => clarification_error(&c),
        (None, Some(e)) => e.into(),
        (None, None) => CliError::new(Code::NoValidGoal, "no goal for this instruction"),
    }
}

/// The goal for `plan --instruction`.
pub fn goal(sc: &Scenario, inputs: &Inputs, instruction: &str, a: &LlmGoalArgs) -> CliResult<Goal> {
    let o = interpret_one(sc, inputs, instruction, a)?;
    match o.goal.clone() {
        Some(g) if o.clarification.is_none() => {
            let rounds = match o.llm {
                Some(_) => format!(", {} feedback round(s)", o.rounds()),
                None => String::new(),
            };
            note(format!(
                "instruction interpreted as `{}` (by the {}{rounds})",
                g.formula,
                source_name(o.source)
            ));
            Ok(g)
        }
        _ => Err(outcome_error(o)),
    }
}

fn source_name(s: Source) -> &'static str {
    match s {
        Source::Parser => "parser",
        Source::Llm => "LLM",
        Source::ParserFallback => "parser (LLM unavailable)",
    }
}

/// The DNF on one line, each term parenthesised when there are several of more than one literal.
fn dnf_line(sc: &Scenario, g: &Goal) -> String {
    let terms: Vec<Vec<String>> = g
        .dnf
        .terms
        .iter()
        .map(|t| t.iter().map(|&l| sc.literal_name(l)).collect())
        .collect();
    terms
        .iter()
        .map(|lits| {
            if terms.len() > 1 && lits.len() > 1 {
                format!("({})", lits.join(" & "))
            } else {
                lits.join(" & ")
            }
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

/// `obtea interpret`.
pub fn run_interpret(
    sc: &Scenario,
    inputs: &Inputs,
    instruction: &str,
    a: &LlmGoalArgs,
    as_json: bool,
    explain: bool,
) -> CliResult {
    let o = interpret_one(sc, inputs, instruction, a)?;
    // The parser is deterministic: parsing again under the recorder shows the parse it made.
    let scans =
        explain.then(|| obtea_intent::explain_parse(&obtea_intent::Parser::new(sc), instruction).1);
    // The resources are loaded only for a parse that needed them: say then what lacks.
    if !o.parse.complete {
        for m in &obtea_intent::knowledge::resources().missing {
            note(format!(
                "note: without {m}, unknown words are not read by spelling or WordNet"
            ));
        }
    }
    let shown = obtea_logic::echo(instruction);
    let readings: Vec<String> = o.parse.readings.iter().map(|r| r.to_string()).collect();
    let unaccounted: Vec<&str> = o
        .parse
        .unaccounted
        .iter()
        .filter_map(|r| instruction.get(r.clone()))
        .collect();
    if as_json {
        let v = json!({
            "instruction": instruction, "interpreter": a.interpreter.mode(), "source": o.source,
            "goal": o.goal.as_ref().map(|g| g.formula.to_string()),
            "dnf": o.goal.as_ref().map(|g| g.dnf.terms.iter().map(|t| t.iter().map(|&l| sc.literal_name(l)).collect::<Vec<_>>()).collect::<Vec<_>>()),
            "clarification": o.clarification, "confidence": o.parse.confidence, "unaccounted": unaccounted,
            "not_understood": o.parse.not_understood.iter().filter_map(|r| instruction.get(r.clone())).collect::<Vec<_>>(),
            "rounds": o.rounds(), "warning": o.warning, "readings": readings, "error": o.llm_error.as_ref().map(ToString::to_string),
        });
        let mut v = v;
        if let Some(s) = &scans {
            v["explain"] = json!(s);
        }
        write_stdout(&(pretty_json(&v) + "\n"))?;
    } else {
        let mut t = scans.as_deref().map(explanation).unwrap_or_default();
        writeln!(t, "Instruction: {shown}")?;
        writeln!(
            t,
            "Interpreter: {:?}, answered by the {}",
            a.interpreter,
            source_name(o.source)
        )?;
        match (&o.goal, &o.clarification) {
            (Some(g), None) => {
                writeln!(t, "Goal: {}", g.formula)?;
                writeln!(t, "DNF: {}", dnf_line(sc, g))?;
                for r in &readings {
                    writeln!(t, "Read: {}", obtea_logic::echo(r))?;
                }
                if let Some(acc) = o.llm.as_ref().and_then(|i| i.result.as_ref().ok()) {
                    writeln!(t, "Answer: {}", obtea_logic::echo(&acc.answer))?;
                    writeln!(
                        t,
                        "Rounds: {} feedback round(s), {} answer(s)",
                        acc.rounds,
                        acc.rounds + 1
                    )?;
                }
            }
            (_, Some(c)) => {
                writeln!(t, "Clarification: {}", obtea_logic::echo(&c.question))?;
                writeln!(t, "Options: {}", c.options.join(", "))?;
            }
            _ => {}
        }
        // The parts of the instruction the goal does not cover, a phrase per clause.
        let not_understood = o
            .parse
            .not_understood
            .iter()
            .filter_map(|r| instruction.get(r.clone()))
            .map(obtea_logic::echo)
            .collect::<Vec<_>>();
        writeln!(
            t,
            "Confidence: {:.2}{}",
            o.parse.confidence,
            if not_understood.is_empty() {
                String::new()
            } else {
                format!("; not understood: {}", not_understood.join(", "))
            }
        )?;
        write_stdout(&t)?;
    }
    if o.goal.is_some() && o.clarification.is_none() {
        Ok(())
    } else {
        Err(outcome_error(o))
    }
}

/// `interpret --explain`'s text: per scan of the parse, its words, the items the longest match
/// made of them, and each pass that changed them (where, items before → after).
fn explanation(scans: &[obtea_intent::ScanTrace]) -> String {
    let mut t = String::new();
    for (k, s) in scans.iter().enumerate() {
        let _ = writeln!(
            t,
            "Scan {} of {}: {}",
            k + 1,
            scans.len(),
            obtea_logic::visible(&s.words)
        );
        let _ = writeln!(t, "  items: {}", obtea_logic::visible(&s.scanned.join(" ")));
        for c in &s.changes {
            let side = |v: &[String]| {
                if v.is_empty() {
                    "(nothing)".to_string()
                } else {
                    obtea_logic::visible(&v.join(" "))
                }
            };
            let _ = writeln!(
                t,
                "  {} at item {} ({} → {} items): {} → {}",
                c.pass,
                c.at + 1,
                c.items_before,
                c.items_after,
                side(&c.before),
                side(&c.after)
            );
        }
        if s.changes.is_empty() {
            let _ = writeln!(t, "  no pass changed anything");
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::clarification_error;
    use obtea_intent::{Clarification, ClarifyReason};

    #[test]
    fn a_question_quoting_control_characters_is_shown_escaped() {
        // The parser's question quotes the instruction as typed (found by the intent_parse
        // fuzz target: "Bring`\x8c\x97\0\x14t\x9akie bar."); the terminal must not receive it raw.
        let c = Clarification {
            reason: ClarifyReason::MissingArgument,
            question: "Part of the request (\"Bring\0\u{1b}[2J bar\") lacks an object. Which one?"
                .into(),
            options: vec!["Bar".into()],
            span: None,
        };
        let e = clarification_error(&c);
        assert!(!e.message.chars().any(char::is_control), "{:?}", e.message);
        assert!(e.message.contains("\\u{1b}"), "{}", e.message);
    }
}
