//! The robot-side protocol of `obtea run --world stdio`, version [`VERSION`]: JSON lines, one
//! message per line, documented in docs/protocol.md (schema: docs/protocol.schema.json).
//!
//! obtea sends `hello`, then one `act` per tick; the world answers `hello` with `ready` (its
//! observed state) and each `act` with a `result` (the action's status and the observed state,
//! in full or as changes; optionally a new goal). obtea ends with `done`, or with `error` when
//! the world broke the protocol. [`Session`] holds the conversation's state and checks every
//! message; it does no I/O, so the binary and the tests drive it the same way.

use obtea_bt::Status;
use obtea_scenario::{ActionId, Scenario, State};
use serde::{Deserialize, Serialize};

/// The protocol version this build speaks.
pub const VERSION: u32 = 1;
/// The protocol's name, sent in `hello`.
pub const PROTOCOL: &str = "obtea-world";

/// Messages obtea sends.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ToWorld {
    Hello {
        protocol: &'static str,
        version: u32,
        obtea: String,
        scenario: String,
        goal: String,
    },
    Act {
        seq: u64,
        action: String,
        /// The action the world last reported running, which this tick preempts: stop it
        /// before starting `action` (absent when nothing is preempted).
        #[serde(skip_serializing_if = "Option::is_none")]
        halt: Option<String>,
    },
    Done {
        outcome: String,
        /// `act` messages sent (the last tick, which found the goal holding, sends none).
        ticks: u64,
        replans: u32,
        /// Actions the world reported done, and the sum of their costs.
        actions_done: u64,
        cost: u64,
        /// The action still running when the run ended, which the world should stop.
        #[serde(skip_serializing_if = "Option::is_none")]
        halt: Option<String>,
    },
    Error {
        message: String,
    },
}

impl ToWorld {
    /// One line of JSON, without the newline.
    pub fn to_line(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// Atom names that became true and false.
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Changes {
    #[serde(default)]
    pub add: Vec<String>,
    #[serde(default)]
    pub del: Vec<String>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum WireStatus {
    Running,
    Success,
    Failure,
}

/// Messages the world sends, as parsed.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum FromWorld {
    Ready {
        version: u32,
        #[serde(default)]
        state: Option<Vec<String>>,
    },
    Result {
        seq: u64,
        status: WireStatus,
        #[serde(default)]
        state: Option<Vec<String>>,
        #[serde(default)]
        changes: Option<Changes>,
        #[serde(default)]
        goal: Option<String>,
    },
}

/// What a `result` message said.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Outcome {
    pub status: Status,
    /// A new goal that preempts the running one.
    pub goal: Option<String>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProtocolError {
    #[error("world message {line}: not valid JSON at column {column}: {message}")]
    Json {
        line: usize,
        column: usize,
        message: String,
    },
    #[error("world message {line}: {message}")]
    Invalid { line: usize, message: String },
    #[error("world message {line}: expected `{expected}`, got `{got}`")]
    OutOfOrder {
        line: usize,
        expected: &'static str,
        got: String,
    },
    #[error(
        "world message {line}: `result` for seq {got}, but the action sent has seq {expected}"
    )]
    Seq {
        line: usize,
        expected: u64,
        got: u64,
    },
    #[error("world message {line}: the world speaks protocol version {got}; this obtea speaks {VERSION}")]
    Version { line: usize, got: u32 },
    // The name is the world's text: shown escaped and cut like every echo of input.
    #[error("world message {line}: unknown atom `{}`{}", obtea_logic::echo(name), suggestion.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default())]
    UnknownAtom {
        line: usize,
        name: String,
        suggestion: Option<String>,
    },
    #[error("the world did not answer within {seconds} s (waiting for `{expected}`)")]
    Timeout {
        seconds: f64,
        expected: &'static str,
    },
    #[error("the world closed the connection (waiting for `{expected}`)")]
    Closed { expected: &'static str },
    #[error("cannot talk to the world: {0}")]
    Io(String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Expect {
    Ready,
    Result(u64),
    Nothing,
}

/// One conversation with a world: what obtea sent, what it expects next, and the last observed
/// state.
pub struct Session<'s> {
    sc: &'s Scenario,
    expect: Expect,
    seq: u64,
    line: usize,
    state: State,
}

impl<'s> Session<'s> {
    pub fn new(sc: &'s Scenario) -> Self {
        Session {
            sc,
            expect: Expect::Nothing,
            seq: 0,
            line: 0,
            state: sc.initial_state.clone(),
        }
    }

    /// The state assumed until the world reports one (its `ready` may omit `state`): the
    /// scenario's initial state unless the caller knows better (`obtea run --state`).
    pub fn assume_state(&mut self, state: State) {
        self.state = state;
    }

    /// The last observed state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// How many world messages were read (the number error messages cite).
    pub fn messages_read(&self) -> usize {
        self.line
    }

    /// The message the session waits for, by its `type` (for timeout messages).
    pub fn expected(&self) -> &'static str {
        match self.expect {
            Expect::Ready => "ready",
            Expect::Result(_) => "result",
            Expect::Nothing => "nothing",
        }
    }

    /// The `hello` to send first; the session then waits for `ready`.
    pub fn hello(&mut self, goal: &str) -> ToWorld {
        self.expect = Expect::Ready;
        ToWorld::Hello {
            protocol: PROTOCOL,
            version: VERSION,
            obtea: env!("CARGO_PKG_VERSION").to_string(),
            scenario: self.sc.name.clone(),
            goal: goal.to_string(),
        }
    }

    /// The `act` message for `action`, preempting `halt` if given; the session then waits for
    /// its `result`.
    pub fn act(&mut self, action: ActionId, halt: Option<ActionId>) -> ToWorld {
        self.seq += 1;
        self.expect = Expect::Result(self.seq);
        ToWorld::Act {
            seq: self.seq,
            action: self.sc.actions[action as usize].name.clone(),
            halt: halt.map(|h| self.sc.actions[h as usize].name.clone()),
        }
    }

    /// Reads the `ready` line.
    pub fn on_ready(&mut self, text: &str) -> Result<(), ProtocolError> {
        match self.parse(text)? {
            FromWorld::Ready { version, state } => {
                if self.expect != Expect::Ready {
                    return Err(self.out_of_order("ready"));
                }
                if version != VERSION {
                    return Err(ProtocolError::Version {
                        line: self.line,
                        got: version,
                    });
                }
                if let Some(s) = state {
                    self.state = self.state_from(&s)?;
                }
                self.expect = Expect::Nothing;
                Ok(())
            }
            FromWorld::Result { .. } => Err(self.out_of_order("result")),
        }
    }

    /// Reads a `result` line: updates the observed state, returns the action's status.
    pub fn on_result(&mut self, text: &str) -> Result<Outcome, ProtocolError> {
        match self.parse(text)? {
            FromWorld::Result {
                seq,
                status,
                state,
                changes,
                goal,
            } => {
                let Expect::Result(expected) = self.expect else {
                    return Err(self.out_of_order("result"));
                };
                if seq != expected {
                    return Err(ProtocolError::Seq {
                        line: self.line,
                        expected,
                        got: seq,
                    });
                }
                let new_state = match (state, changes) {
                    (Some(_), Some(_)) => {
                        return Err(self.invalid("give `state` or `changes`, not both"))
                    }
                    (Some(s), None) => self.state_from(&s)?,
                    (None, Some(c)) => {
                        let mut s = self.state.clone();
                        for name in &c.del {
                            s.0.set(self.atom(name)? as usize, false);
                        }
                        for name in &c.add {
                            s.0.insert(self.atom(name)? as usize);
                        }
                        s
                    }
                    (None, None) => self.state.clone(),
                };
                if goal.as_deref().is_some_and(|g| g.trim().is_empty()) {
                    return Err(self.invalid("`goal` is empty"));
                }
                self.state = new_state;
                self.expect = Expect::Nothing;
                Ok(Outcome {
                    status: match status {
                        WireStatus::Running => Status::Running,
                        WireStatus::Success => Status::Success,
                        WireStatus::Failure => Status::Failure,
                    },
                    goal,
                })
            }
            FromWorld::Ready { .. } => Err(self.out_of_order("ready")),
        }
    }

    fn parse(&mut self, text: &str) -> Result<FromWorld, ProtocolError> {
        self.line += 1;
        let line = self.line;
        // Two passes: JSON syntax first (with its column), then the message's shape.
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| ProtocolError::Json {
                line,
                column: e.column(),
                message: e.to_string(),
            })?;
        if !value.is_object() {
            return Err(self.invalid("a message is a JSON object"));
        }
        match value.get("type").and_then(|t| t.as_str()) {
            Some("ready" | "result") => {}
            Some(t) => {
                return Err(self.invalid(&format!(
                    "unknown message type `{}` (a world sends `ready` or `result`)",
                    obtea_logic::echo(t)
                )))
            }
            None => return Err(self.invalid("missing string field `type`")),
        }
        // serde quotes unknown variants and fields as the world wrote them: escape and cut.
        serde_json::from_value(value).map_err(|e| self.invalid(&obtea_logic::echo(&e.to_string())))
    }

    fn state_from(&self, names: &[String]) -> Result<State, ProtocolError> {
        let mut s = fixedbitset::FixedBitSet::with_capacity(self.sc.n_atoms());
        for n in names {
            s.insert(self.atom(n)? as usize);
        }
        Ok(State(s))
    }

    fn atom(&self, name: &str) -> Result<u32, ProtocolError> {
        self.sc
            .atom_by_name(name)
            .ok_or_else(|| ProtocolError::UnknownAtom {
                line: self.line,
                name: name.to_string(),
                suggestion: obtea_scenario::closest(name, self.sc.atoms.iter().map(|a| &a.name))
                    .map(|s| s.to_string()),
            })
    }

    fn invalid(&self, message: &str) -> ProtocolError {
        ProtocolError::Invalid {
            line: self.line,
            message: message.to_string(),
        }
    }

    fn out_of_order(&self, got: &str) -> ProtocolError {
        ProtocolError::OutOfOrder {
            line: self.line,
            expected: self.expected(),
            got: got.to_string(),
        }
    }
}
