//! Exit codes (documented in the README) and the one place where errors become them: every
//! `From<…Error> for CliError` of the binary lives here.

use crate::input::InputError;
use crate::output::OutputError;
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Code {
    /// A bug or an environment failure (e.g. cannot write output, Graphviz missing).
    Internal = 1,
    /// Bad command line (clap uses 2 as well).
    Usage = 2,
    /// The scenario, goal, dataset or other input is malformed or names unknown things.
    InvalidInput = 3,
    /// No sub-goal can be reached from the start state.
    Unreachable = 4,
    /// An expansion, time, memory or simulation-step limit was reached.
    LimitReached = 5,
    /// A planned tree failed in simulation (a planner bug; please report it).
    SimulationFailed = 6,
    /// The LLM server could not be reached or failed (refused, timeout, HTTP errors) after retries.
    LlmUnavailable = 7,
    /// The LLM gave no valid goal within the feedback rounds.
    NoValidGoal = 8,
    /// The instruction names something the scenario lacks or stays ambiguous: a question was
    /// printed instead of a goal.
    NeedsClarification = 9,
    /// The world of `obtea run --world stdio` broke the protocol, closed it, or stopped answering.
    WorldProtocol = 10,
    /// Valid PDDL beyond the supported fragment (STRIPS, ADL and derived predicates are read;
    /// durative actions, numeric fluents, preferences and constraints are not): the construct
    /// is named at `file:line:col`.
    UnsupportedPddl = 11,
}

impl Code {
    /// Every failure code, in numeric order (0, success, is not a `Code`).
    pub const ALL: [Code; 11] = [
        Code::Internal,
        Code::Usage,
        Code::InvalidInput,
        Code::Unreachable,
        Code::LimitReached,
        Code::SimulationFailed,
        Code::LlmUnavailable,
        Code::NoValidGoal,
        Code::NeedsClarification,
        Code::WorldProtocol,
        Code::UnsupportedPddl,
    ];

    /// One line of `obtea --help` (the README's table says more).
    pub fn summary(self) -> &'static str {
        match self {
            Code::Internal => "internal or environment error (e.g. output cannot be written)",
            Code::Usage => "bad command line",
            Code::InvalidInput => "invalid input (scenario, goal, file)",
            Code::Unreachable => "goal unreachable",
            Code::LimitReached => "limit reached",
            Code::SimulationFailed => "simulation failed",
            Code::LlmUnavailable => "LLM server unreachable or failing",
            Code::NoValidGoal => "no valid goal from the LLM within the feedback rounds",
            Code::NeedsClarification => "the instruction needs clarification",
            Code::WorldProtocol => {
                "the world (run --world stdio) broke the protocol or stopped answering"
            }
            Code::UnsupportedPddl => {
                "PDDL beyond the supported fragment (the construct is named at file:line:col)"
            }
        }
    }

    /// The "Exit codes: …" paragraph of `obtea --help`, made from [`Code::ALL`].
    pub fn help_paragraph() -> String {
        let mut s = String::from("Exit codes: 0 ok");
        for c in Code::ALL {
            s.push_str(&format!(", {} {}", c as u8, c.summary()));
        }
        s.push('.');
        s
    }

    /// Rank used when one run has several failures (`plan --goals`): the exit code is the most
    /// severe one. Input the user must fix outranks a limit they may raise, which outranks a
    /// goal that cannot be reached at all; a planner bug or an environment failure outranks all.
    pub fn severity(self) -> u8 {
        match self {
            Code::Unreachable => 1,
            Code::LimitReached => 2,
            Code::InvalidInput => 3,
            Code::UnsupportedPddl => 3,
            Code::NoValidGoal => 4,
            Code::NeedsClarification => 4,
            Code::LlmUnavailable => 5,
            Code::WorldProtocol => 5,
            Code::Usage => 6,
            Code::SimulationFailed => 7,
            Code::Internal => 8,
        }
    }
}

/// A result whose error the binary reports with its exit code.
pub type CliResult<T = ()> = Result<T, CliError>;

/// An error the binary reports: message (possibly several lines) and exit code.
#[derive(Debug)]
pub struct CliError {
    pub code: Code,
    pub message: String,
}

impl CliError {
    pub fn new(code: Code, message: impl Into<String>) -> Self {
        CliError {
            code,
            message: message.into(),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<InputError> for CliError {
    /// Unreadable, refused or malformed input is invalid input (3); an input stopped by a
    /// limit (file size cap, DNF deadline or memory, grounding bound) is a limit (5); PDDL
    /// errors keep their own codes (`From<PddlError>`: 11 for what is beyond the fragment).
    fn from(e: InputError) -> Self {
        if let InputError::Pddl(p) = e {
            return p.into();
        }
        let limit = match &e {
            InputError::Read { source } => source.is_limit(),
            InputError::Scenario(s) => s.is_limit(),
            InputError::Goal { limit, .. } => *limit,
            _ => false,
        };
        let code = if limit {
            Code::LimitReached
        } else {
            Code::InvalidInput
        };
        CliError::new(code, e.to_string())
    }
}

impl From<OutputError> for CliError {
    /// A malformed `--out` name is a usage error; every failure to write is an environment one.
    fn from(e: OutputError) -> Self {
        let code = match e {
            OutputError::BadOutName(_) => Code::Usage,
            _ => Code::Internal,
        };
        CliError::new(code, e.to_string())
    }
}

impl From<std::fmt::Error> for CliError {
    /// Formatting into a `String` cannot fail; this exists so rendering can use `?`.
    fn from(e: std::fmt::Error) -> Self {
        CliError::new(Code::Internal, format!("cannot format output: {e}"))
    }
}

impl From<obtea_scenario::ScenarioError> for CliError {
    /// An unreadable file and an invalid one are both invalid input; a file over the size cap
    /// or a grounding limit is a limit.
    fn from(e: obtea_scenario::ScenarioError) -> Self {
        let code = if e.is_limit() {
            Code::LimitReached
        } else {
            Code::InvalidInput
        };
        CliError::new(code, e.to_string())
    }
}

impl From<obtea_pddl::PddlError> for CliError {
    /// A grounding limit is a limit; a construct beyond the supported fragment has its own
    /// code (11), so a caller can tell "not supported" from "wrong"; every other PDDL problem
    /// (unreadable, malformed, invalid) is invalid input.
    fn from(e: obtea_pddl::PddlError) -> Self {
        let code = match e.kind {
            obtea_pddl::PddlErrorKind::Limit => Code::LimitReached,
            obtea_pddl::PddlErrorKind::Unsupported => Code::UnsupportedPddl,
            _ => Code::InvalidInput,
        };
        CliError::new(code, e.to_string())
    }
}

impl From<obtea_planner::PlanError> for CliError {
    fn from(e: obtea_planner::PlanError) -> Self {
        CliError::new(plan_error_code(&e), e.to_string())
    }
}

/// The exit code of one planning failure (also used per goal by `plan --goals`).
pub fn plan_error_code(e: &obtea_planner::PlanError) -> Code {
    match e {
        obtea_planner::PlanError::Unreachable { .. } => Code::Unreachable,
        obtea_planner::PlanError::LimitReached { .. } => Code::LimitReached,
        obtea_planner::PlanError::EmptyGoal
        | obtea_planner::PlanError::CostTooLarge { .. }
        | obtea_planner::PlanError::CostOverflow { .. } => Code::InvalidInput,
    }
}

impl From<obtea_export::ExportError> for CliError {
    /// A missing or failing Graphviz is an environment failure (README: exit 1), not bad usage.
    fn from(e: obtea_export::ExportError) -> Self {
        CliError::new(Code::Internal, e.to_string())
    }
}

impl From<obtea_llm::LlmError> for CliError {
    /// 7 for failures to talk to the server, 8 when no valid goal came back.
    fn from(e: obtea_llm::LlmError) -> Self {
        use obtea_llm::LlmError;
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
}

#[cfg(test)]
mod tests {
    use super::Code;

    /// The README's exit-code table lists exactly 0 and the codes of [`Code::ALL`], in order.
    #[test]
    fn the_readme_table_lists_every_exit_code() {
        let readme = include_str!("../../../README.md");
        let table = readme
            .split("## Exit codes")
            .nth(1)
            .expect("README has an Exit codes section");
        let codes: Vec<u8> = table
            .lines()
            .skip_while(|l| !l.starts_with('|'))
            .take_while(|l| l.starts_with('|'))
            .filter_map(|l| {
                l.trim_start_matches('|')
                    .split('|')
                    .next()?
                    .trim()
                    .parse()
                    .ok()
            })
            .collect();
        let mut expected = vec![0u8];
        expected.extend(Code::ALL.iter().map(|&c| c as u8));
        assert_eq!(
            codes, expected,
            "README's exit-code table and exit.rs disagree"
        );
    }

    #[test]
    fn codes_are_numbered_one_to_eleven_in_order() {
        for (i, c) in Code::ALL.iter().enumerate() {
            assert_eq!(*c as usize, i + 1);
        }
        assert!(Code::help_paragraph().contains("11 PDDL beyond"));
    }
}
