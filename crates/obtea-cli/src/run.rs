//! `obtea run <scenario> --goal G | --instruction "…" --world stdio`: runs the goal against a
//! world that speaks the JSON-lines protocol of docs/protocol.md on stdin/stdout (obtea-exec's
//! `protocol::Session` checks every message), replanning when the tree cannot continue.
//!
//! stdout carries protocol messages only; events (`--events`) and the summary go to stderr.
//! A world that breaks the protocol, closes the connection or stays silent longer than
//! `--world-timeout` ends the run with exit code 10, after an `error` message to the world.

use crate::args::{parse_positive_seconds, ExecArgs};
use crate::exit::{CliError, CliResult, Code};
use crate::input::{parse_goal, Inputs};
use clap::{Args, ValueEnum};
use obtea_bt::Status;
use obtea_exec::protocol::{ProtocolError, Session, ToWorld};
use obtea_exec::{ExecError, Executor, Finish, LiveWorld};
use obtea_scenario::{ActionId, Scenario, State};
use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::Duration;

/// Default of `--max-message-bytes` (8 MiB: the full state of a scenario with ~300 000 atoms).
pub const DEFAULT_MAX_MESSAGE_BYTES: u64 = 8 << 20;

/// World messages read ahead of the executor at most: the reader thread waits when this many
/// are queued, so a world that floods stdin cannot grow the queue without bound.
const READ_AHEAD: usize = 4;

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum WorldKind {
    /// JSON lines on stdin/stdout (docs/protocol.md).
    Stdio,
}

#[derive(Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Goal formula; defaults to the scenario's [goal] default.
    #[arg(long, short)]
    pub goal: Option<String>,
    /// Natural-language instruction, turned into a checked goal by an LLM first.
    #[arg(long, conflicts_with = "goal")]
    pub instruction: Option<String>,
    #[command(flatten)]
    pub llm: crate::llm::LlmGoalArgs,
    /// Where the world is.
    #[arg(long, value_enum, default_value_t = WorldKind::Stdio)]
    pub world: WorldKind,
    /// Seconds to wait for each world message before giving up (exit 10).
    #[arg(long, default_value = "30", value_name = "SECONDS", value_parser = parse_positive_seconds)]
    pub world_timeout: Duration,
    /// Bytes one world message (one line) may hold at most; a longer one ends the run (exit 10)
    /// instead of growing memory without bound.
    #[arg(long, default_value_t = DEFAULT_MAX_MESSAGE_BYTES, value_name = "BYTES")]
    pub max_message_bytes: u64,
    #[command(flatten)]
    pub exec: ExecArgs,
    /// Wall-clock bound of the whole run in seconds (exit 5 when reached).
    #[arg(long, value_name = "SECONDS", value_parser = parse_positive_seconds)]
    pub timeout: Option<Duration>,
    /// Print every executor event to stderr as a JSON line.
    #[arg(long)]
    pub events: bool,
    /// The start state to assume when the world's `ready` carries no `state` (instead of the
    /// scenario's initial one): a file with a JSON array of atom names, `{"state": [...]}`, or
    /// names one per line. Not `-`: stdin carries the world's messages.
    #[arg(long, value_name = "FILE")]
    pub state: Option<PathBuf>,
}

/// One line of `r` (without `\n` or `\r\n`), `None` at the end of input. Reads at most
/// `max + 1` bytes, so a line longer than `max` bytes is an error before it fills memory.
fn read_message(r: &mut impl BufRead, max: u64) -> std::io::Result<Option<String>> {
    use std::io::{Error, ErrorKind, Read};
    let mut buf = Vec::new();
    if r.by_ref()
        .take(max.saturating_add(1))
        .read_until(b'\n', &mut buf)?
        == 0
    {
        return Ok(None);
    }
    if buf.last() == Some(&b'\n') {
        buf.pop();
        if buf.last() == Some(&b'\r') {
            buf.pop();
        }
    }
    if buf.len() as u64 > max {
        return Err(Error::new(
            ErrorKind::InvalidData,
            format!(
                "a world message is longer than {max} bytes (raise it with --max-message-bytes)"
            ),
        ));
    }
    String::from_utf8(buf).map(Some).map_err(|e| {
        Error::new(
            ErrorKind::InvalidData,
            format!("a world message is not UTF-8 ({e})"),
        )
    })
}

/// The world at the other end of stdin/stdout. Lines are read on a thread so that a silent
/// world times out instead of blocking the run.
struct StdioWorld<'s> {
    session: Session<'s>,
    lines: Receiver<std::io::Result<String>>,
    timeout: Duration,
    /// A goal the world sent with its last result.
    new_goal: Option<String>,
    /// A running action the executor preempted: named in the next `act` (or in `done`).
    halt: Option<ActionId>,
}

impl<'s> StdioWorld<'s> {
    fn new(sc: &'s Scenario, timeout: Duration, max_message_bytes: u64) -> Self {
        let (tx, rx) = mpsc::sync_channel(READ_AHEAD);
        std::thread::spawn(move || {
            let mut stdin = std::io::stdin().lock();
            loop {
                let line = match read_message(&mut stdin, max_message_bytes) {
                    Ok(None) => return,
                    Ok(Some(l)) => Ok(l),
                    Err(e) => Err(e),
                };
                // After a bad message the run ends: read no further.
                let stop = line.is_err();
                if tx.send(line).is_err() || stop {
                    return;
                }
            }
        });
        StdioWorld {
            session: Session::new(sc),
            lines: rx,
            timeout,
            new_goal: None,
            halt: None,
        }
    }

    fn send(&mut self, m: &ToWorld) -> Result<(), ProtocolError> {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{}", m.to_line())
            .and_then(|_| out.flush())
            .map_err(|e| ProtocolError::Io(e.to_string()))
    }

    fn receive(&mut self) -> Result<String, ProtocolError> {
        let expected = self.session.expected();
        match self.lines.recv_timeout(self.timeout) {
            Ok(Ok(line)) => Ok(line),
            Ok(Err(e)) => Err(ProtocolError::Io(e.to_string())),
            Err(RecvTimeoutError::Timeout) => Err(ProtocolError::Timeout {
                seconds: self.timeout.as_secs_f64(),
                expected,
            }),
            Err(RecvTimeoutError::Disconnected) => Err(ProtocolError::Closed { expected }),
        }
    }

    fn start(&mut self, goal: &str) -> Result<(), ProtocolError> {
        let hello = self.session.hello(goal);
        self.send(&hello)?;
        let line = self.receive()?;
        self.session.on_ready(&line)
    }
}

impl LiveWorld for StdioWorld<'_> {
    type Error = ProtocolError;

    fn observe(&mut self) -> Result<State, ProtocolError> {
        Ok(self.session.state().clone())
    }

    fn act(&mut self, action: ActionId) -> Result<Status, ProtocolError> {
        let m = self.session.act(action, self.halt.take());
        self.send(&m)?;
        let line = self.receive()?;
        let outcome = self.session.on_result(&line)?;
        if outcome.goal.is_some() {
            self.new_goal = outcome.goal;
        }
        Ok(outcome.status)
    }

    fn halt(&mut self, action: ActionId) -> Result<(), ProtocolError> {
        self.halt = Some(action);
        Ok(())
    }
}

fn protocol_error(world: &mut StdioWorld, e: ProtocolError) -> CliError {
    // Tell the world why, if it still listens; the exit code says it either way.
    let _ = world.send(&ToWorld::Error {
        message: e.to_string(),
    });
    CliError::new(Code::WorldProtocol, format!("world protocol: {e}"))
}

pub fn run_run(a: RunArgs, inputs: &Inputs) -> CliResult {
    let world_timeout = a.world_timeout;
    let time_limit = a.timeout;
    let sc = inputs.scenario(&a.scenario)?;
    let limits = obtea_logic::DnfLimits::default();
    let source = a.scenario.display().to_string();
    let goal =
        match (&a.goal, &a.instruction) {
            (Some(g), _) => parse_goal(&sc, g, "--goal", &limits)?,
            (None, Some(i)) => crate::intent::goal(&sc, inputs, i, &a.llm)?,
            (None, None) => match &sc.default_goal {
                Some(g) => parse_goal(&sc, g, &source, &limits)?,
                None => return Err(CliError::new(
                    Code::Usage,
                    "no goal: give --goal or --instruction (the scenario has no [goal] default)",
                )),
            },
        };
    let start = match &a.state {
        Some(p) if p.as_os_str() == "-" => {
            return Err(CliError::new(
                Code::Usage,
                "--state -: stdin carries the world's messages; give the state in a file (or in the world's `ready`)",
            ))
        }
        Some(p) => Some(crate::state_input::read_state(inputs, &sc, p)?),
        None => None,
    };
    let cfg = a.exec.config(time_limit);
    let mut world = StdioWorld::new(&sc, world_timeout, a.max_message_bytes);
    if let Some(s) = start {
        world.session.assume_state(s);
    }
    if let Err(e) = world.start(&goal.formula.to_string()) {
        return Err(protocol_error(&mut world, e));
    }
    let mut ex = Executor::new(&sc, &goal, cfg);
    let log = a.events;
    let mut warned_no_change = false;
    let mut on_event = |e: &obtea_exec::Event| {
        if log {
            crate::output::note(e.to_json(&sc));
        }
        if let obtea_exec::Event::NoChange { action, .. } = e {
            // Once per run: the events (with --events) show every occurrence.
            if !std::mem::replace(&mut warned_no_change, true) {
                crate::output::note(format!(
                    "warning: the world reported `{}` done but nothing changed in the observed state",
                    sc.actions[*action as usize].name
                ));
            }
        }
    };
    let finish = loop {
        let step = ex.step(&mut world, &mut on_event);
        let finished = match step {
            Ok(f) => f,
            Err(ExecError::World(e)) => {
                let e = match e.downcast::<ProtocolError>() {
                    Ok(p) => *p,
                    Err(e) => ProtocolError::Io(e.to_string()),
                };
                return Err(protocol_error(&mut world, e));
            }
            Err(e) => return Err(CliError::new(Code::Internal, e.to_string())),
        };
        if let Some(text) = world.new_goal.take() {
            match sc.parse_goal(&text) {
                Ok(g) => ex.set_goal(&g),
                Err(e) => {
                    let msg = ProtocolError::Invalid {
                        line: world.session.messages_read(),
                        message: format!("bad `goal`: {}", e.report("goal", &text)),
                    };
                    return Err(protocol_error(&mut world, msg));
                }
            }
            continue;
        }
        if let Some(f) = finished {
            break f;
        }
    };
    let r = ex.report();
    let outcome = finish.name();
    let still_running = world.halt.take().or(ex.running_action());
    let done = ToWorld::Done {
        outcome: outcome.to_string(),
        ticks: r.actions_sent,
        replans: r.replans,
        actions_done: r.actions_done,
        cost: r.cost_executed,
        halt: still_running.map(|a| sc.actions[a as usize].name.clone()),
    };
    if let Err(e) = world.send(&done) {
        return Err(protocol_error(&mut world, e));
    }
    crate::output::note(format!(
        "{outcome}: {} action request(s), {} action(s) done at cost {}, {} failure(s), {} replan(s), {} goal change(s)",
        r.actions_sent, r.actions_done, r.cost_executed, r.action_failures, r.replans, r.goal_changes
    ));
    match finish {
        Finish::Success => Ok(()),
        Finish::Unreachable => Err(CliError::new(
            Code::Unreachable,
            format!(
                "goal `{}` is unreachable from the observed state",
                ex.goal()
            ),
        )),
        Finish::PlanLimit { message } => Err(CliError::new(Code::LimitReached, message)),
        Finish::NoEffect { action, times } => Err(CliError::new(
            Code::LimitReached,
            format!(
                "the world reported `{}` done {times} times in a row without any change to the \
                 state: report its effects in the result's `state` or `changes`",
                sc.actions[action as usize].name
            ),
        )),
        _ => Err(CliError::new(
            Code::LimitReached,
            format!("the run reached its bound ({outcome})"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::read_message;
    use std::io::BufReader;

    #[test]
    fn messages_are_lines_without_their_ending() {
        let mut r = BufReader::new(&b"{\"a\":1}\r\n{}\nlast"[..]);
        assert_eq!(
            read_message(&mut r, 64).unwrap().as_deref(),
            Some("{\"a\":1}")
        );
        assert_eq!(read_message(&mut r, 64).unwrap().as_deref(), Some("{}"));
        assert_eq!(read_message(&mut r, 64).unwrap().as_deref(), Some("last"));
        assert_eq!(read_message(&mut r, 64).unwrap(), None);
    }

    #[test]
    fn a_message_over_the_cap_is_refused_after_reading_only_the_cap() {
        // Exactly the cap is fine, with or without its newline.
        let mut r = BufReader::new(&b"12345678\n12345678"[..]);
        assert_eq!(
            read_message(&mut r, 8).unwrap().as_deref(),
            Some("12345678")
        );
        assert_eq!(
            read_message(&mut r, 8).unwrap().as_deref(),
            Some("12345678")
        );
        // One byte more is an error, and the reader has not consumed past cap + 1 bytes.
        let long = vec![b'x'; 1000];
        let mut r = BufReader::new(&long[..]);
        let e = read_message(&mut r, 8).unwrap_err();
        assert!(e.to_string().contains("longer than 8 bytes"), "{e}");
        let mut rest = Vec::new();
        std::io::Read::read_to_end(&mut r, &mut rest).unwrap();
        assert_eq!(rest.len(), 1000 - 9);
    }

    #[test]
    fn a_message_that_is_not_utf8_is_an_error() {
        let mut r = BufReader::new(&b"\xff\xfe\n"[..]);
        assert!(read_message(&mut r, 64)
            .unwrap_err()
            .to_string()
            .contains("not UTF-8"));
    }
}
