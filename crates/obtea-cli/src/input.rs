//! Everything the CLI reads: one bounded file reader (regular files only, size-capped, checked
//! before opening so a FIFO or a device never blocks or floods memory) and, on top of it, the
//! loaders for scenarios, PDDL, goal files, demonstrations and datasets, and goal parsing with
//! located reports. Errors are [`InputError`]s; `exit.rs` maps them to exit code 3.

use obtea_logic::DnfLimits;
use obtea_scenario::{datasets, Goal, GoalError, Scenario};
use std::path::{Path, PathBuf};

/// Default of `--max-input-bytes`: no input file may be larger than this (64 MiB).
pub const DEFAULT_MAX_INPUT_BYTES: u64 = 64 << 20;

#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// Missing, unreadable, not a regular file, not UTF-8, or over `--max-input-bytes`.
    #[error("{source}{}", if source.is_limit() { " (raise it with --max-input-bytes)" } else { "" })]
    Read {
        #[from]
        source: obtea_scenario::ReadError,
    },
    #[error("{0}")]
    Scenario(#[from] obtea_scenario::ScenarioError),
    #[error("{0}")]
    Pddl(#[from] obtea_pddl::PddlError),
    /// A goal report, already located (`source:line:col: …`); `limit` when a DNF limit
    /// (deadline, memory) stopped it rather than a defect of the goal.
    #[error("{report}")]
    Goal { report: String, limit: bool },
    /// A dataset, demonstrations or goal file whose structure is wrong.
    #[error("{path}: {message}")]
    Malformed { path: PathBuf, message: String },
    /// A dataset file whose blocks are out of order, at a line of the file.
    #[error("{}: {source}", path.display())]
    Dataset {
        path: PathBuf,
        source: datasets::DatasetError,
    },
}

/// The reader every command uses for its input files.
#[derive(Clone, Copy, Debug)]
pub struct Inputs {
    /// Largest file accepted, in bytes.
    pub max_bytes: u64,
}

/// One goal of a goal file.
#[derive(Clone, Debug)]
pub struct GoalFileEntry {
    /// 1-based line and character column of the goal text in the file.
    pub line: usize,
    pub column: usize,
    pub goal: String,
    /// The listed optimal action sequence (BTPG files only).
    pub optimal_actions: Option<Vec<String>>,
}

impl Inputs {
    /// The text of `path`, which must be a regular file of at most `max_bytes` bytes. The file
    /// type and size are checked on its metadata before it is opened (opening a FIFO with no
    /// writer would block), and the read itself stops after `max_bytes + 1` bytes in case the
    /// file grows meanwhile. A UTF-8 byte-order mark at the start (editors on Windows write one)
    /// is not part of the text: without this, a goal file's line 1 was a syntax error, while the
    /// TOML and PDDL readers accepted it.
    pub fn read(&self, path: &Path) -> Result<String, InputError> {
        let mut text = obtea_scenario::read_file_capped(path, self.max_bytes)?;
        if text.starts_with('\u{feff}') {
            text.drain(..'\u{feff}'.len_utf8());
        }
        Ok(text)
    }

    /// A scenario file (TOML), validated.
    pub fn scenario(&self, path: &Path) -> Result<Scenario, InputError> {
        self.scenario_within(path, &obtea_scenario::GroundingLimits::default())
    }

    /// A scenario file (TOML), validated and grounded within `limits` (e.g. the call's
    /// deadline).
    pub fn scenario_within(
        &self,
        path: &Path,
        limits: &obtea_scenario::GroundingLimits,
    ) -> Result<Scenario, InputError> {
        let text = self.read(path)?;
        Ok(Scenario::from_toml_with(
            &path.display().to_string(),
            &text,
            limits,
        )?)
    }

    /// A scenario read from a PDDL domain and problem, with the problem's goal.
    pub fn pddl(
        &self,
        domain: &Path,
        problem: &Path,
        opt: &obtea_pddl::GroundOptions,
    ) -> Result<obtea_pddl::Imported, InputError> {
        let (dt, pt) = (self.read(domain)?, self.read(problem)?);
        let d = obtea_pddl::parse_domain(&domain.display().to_string(), &dt)?;
        let p = obtea_pddl::parse_problem(&problem.display().to_string(), &pt)?;
        Ok(obtea_pddl::to_scenario_with(&d, &p, opt)?)
    }

    /// The goals of a goal file. A file with a line starting with `Goals:` is a BTPG
    /// `*_processed_data.txt` file (goals with their optimal action sequences); any other file
    /// has one formula per line, blank lines and `#` comments skipped.
    pub fn goal_file(&self, path: &Path) -> Result<Vec<GoalFileEntry>, InputError> {
        let text = self.read(path)?;
        let lines: Vec<&str> = text.lines().collect();
        if !lines.iter().any(|l| l.trim_start().starts_with("Goals:")) {
            return Ok(lines
                .iter()
                .enumerate()
                .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
                .map(|(i, l)| GoalFileEntry {
                    line: i + 1,
                    column: leading_chars(l, l.trim_start()),
                    goal: l.trim().to_string(),
                    optimal_actions: None,
                })
                .collect());
        }
        let goals = datasets::parse_btpg_goals(&text).map_err(|source| InputError::Dataset {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(goals
            .into_iter()
            .map(|g| {
                let raw = lines.get(g.line - 1).copied().unwrap_or_default();
                let after_key = raw.trim_start().strip_prefix("Goals:").unwrap_or(raw);
                GoalFileEntry {
                    line: g.line,
                    column: leading_chars(raw, after_key.trim_start()),
                    goal: g.goal,
                    optimal_actions: Some(g.optimal_actions),
                }
            })
            .collect())
    }

    /// Demonstrations (`Instruction:`/`Goal:` blocks) for the LLM prompt.
    pub fn examples(&self, path: &Path) -> Result<Vec<obtea_scenario::Example>, InputError> {
        let text = self.read(path)?;
        obtea_llm::parse_examples(&text).map_err(|message| InputError::Malformed {
            path: path.to_path_buf(),
            message,
        })
    }

    /// An instruction→goal dataset (`Instruction:`/`Goal:` blocks).
    pub fn instruction_pairs(
        &self,
        path: &Path,
    ) -> Result<Vec<datasets::InstructionPair>, InputError> {
        let text = self.read(path)?;
        datasets::parse_instruction_pairs(&text).map_err(|source| InputError::Dataset {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// 1-based character column where `rest` (a suffix of `line`) starts.
fn leading_chars(line: &str, rest: &str) -> usize {
    line[..line.len() - rest.len()].chars().count() + 1
}

/// A goal given as one piece of text (`--goal`, a default goal); errors are reported as
/// `source:1:COL`.
pub fn parse_goal(
    sc: &Scenario,
    text: &str,
    source: &str,
    limits: &DnfLimits,
) -> Result<Goal, InputError> {
    sc.parse_goal_with_limits(text, limits)
        .map_err(|e| goal_error(&e, e.report(source, text)))
}

/// The error for a goal that did not check, with its report.
pub fn goal_error(e: &GoalError, report: String) -> InputError {
    InputError::Goal {
        report,
        limit: e.is_limit(),
    }
}

/// A goal of a goal file; every problem is reported as `FILE:LINE:COL: message` over the line.
pub fn parse_goal_entry(
    sc: &Scenario,
    file: &Path,
    entry: &GoalFileEntry,
    limits: &DnfLimits,
) -> Result<Goal, InputError> {
    sc.parse_goal_with_limits(&entry.goal, limits)
        .map_err(|e| goal_error(&e, located_in_file(&e, file, entry)))
}

fn located_in_file(e: &GoalError, file: &Path, entry: &GoalFileEntry) -> String {
    let mut report = Vec::new();
    for l in e.located() {
        let column = entry.column + l.column.saturating_sub(1);
        // The quoted line is escaped and cut like every echo of user text.
        let shown = obtea_logic::excerpt(&entry.goal, l.column, obtea_logic::MAX_ECHO_CHARS);
        let pad = " ".repeat(shown.caret.saturating_sub(1));
        report.push(format!(
            "{}:{}:{column}: {}\n    {}\n    {pad}^",
            obtea_logic::echo(&file.display().to_string()),
            entry.line,
            l.message,
            shown.text
        ));
    }
    report.join("\n")
}
