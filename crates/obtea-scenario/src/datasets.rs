//! Readers for the reference datasets (BTPG benchmark goals, LLM-OBTEA instruction pairs). The
//! parsers take text; `default_dir` and `btpg_goal_file` compute paths, and `btpg_goals` reads
//! the goal files the tests and benchmarks share.

use std::path::{Path, PathBuf};

/// What is wrong in a dataset file, and on which line (1-based).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DatasetError {
    #[error("line {line}: `Optimal Actions` without `Goals`")]
    ActionsWithoutGoal { line: usize },
    #[error("line {line}: this `Goals` entry has no `Optimal Actions`")]
    GoalWithoutActions { line: usize },
    #[error("line {line}: `Goal` without `Instruction`")]
    GoalWithoutInstruction { line: usize },
    #[error("{}: cannot read it: {kind}", path.display())]
    Unreadable {
        path: PathBuf,
        kind: std::io::ErrorKind,
    },
    /// An error in the file at `path`.
    #[error("{}: {error}", path.display())]
    InFile {
        path: PathBuf,
        error: Box<DatasetError>,
    },
}

impl DatasetError {
    /// The 1-based line the error is about (0 for a file that could not be read).
    pub fn line(&self) -> usize {
        match self {
            DatasetError::ActionsWithoutGoal { line }
            | DatasetError::GoalWithoutActions { line }
            | DatasetError::GoalWithoutInstruction { line } => *line,
            DatasetError::Unreadable { .. } => 0,
            DatasetError::InFile { error, .. } => error.line(),
        }
    }
}

/// One BTPG benchmark item: a goal and an optimal action sequence that reaches it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct BenchmarkGoal {
    /// The item number in its file.
    pub id: usize,
    pub goal: String,
    /// Ground action names in the dataset form (`PickUp_Coffee`).
    pub optimal_actions: Vec<String>,
    /// Line of the `Goals:` entry (1-based), for error messages.
    pub line: usize,
}

/// Parses a `*_processed_data.txt` file of BTPG. Errors name the line.
pub fn parse_btpg_goals(text: &str) -> Result<Vec<BenchmarkGoal>, DatasetError> {
    let mut out = Vec::new();
    let mut id = None;
    let mut pending: Option<(String, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Ok(n) = line.parse::<usize>() {
            id = Some(n);
        } else if let Some(g) = line.strip_prefix("Goals:") {
            if let Some((_, line)) = pending {
                return Err(DatasetError::GoalWithoutActions { line });
            }
            pending = Some((g.trim().to_string(), i + 1));
        } else if let Some(a) = line.strip_prefix("Optimal Actions:") {
            let (goal, gl) = pending
                .take()
                .ok_or(DatasetError::ActionsWithoutGoal { line: i + 1 })?;
            let actions = a
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            out.push(BenchmarkGoal {
                id: id.unwrap_or(out.len() + 1),
                goal,
                optimal_actions: actions,
                line: gl,
            });
        }
    }
    if let Some((_, line)) = pending {
        return Err(DatasetError::GoalWithoutActions { line });
    }
    Ok(out)
}

/// An instruction and its reference goal (LLM-OBTEA `easy/medium/hard.txt`).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct InstructionPair {
    pub instruction: String,
    pub goal: String,
    pub line: usize,
}

/// Parses blocks of `Instruction: …` / `Goal: …` separated by blank lines.
pub fn parse_instruction_pairs(text: &str) -> Result<Vec<InstructionPair>, DatasetError> {
    let mut out = Vec::new();
    let mut instr: Option<(String, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(s) = line.strip_prefix("Instruction:") {
            instr = Some((s.trim().to_string(), i + 1));
        } else if let Some(g) = line.strip_prefix("Goal:") {
            let (instruction, l) = instr
                .take()
                .ok_or(DatasetError::GoalWithoutInstruction { line: i + 1 })?;
            out.push(InstructionPair {
                instruction,
                goal: g.trim().to_string(),
                line: l,
            });
        }
    }
    Ok(out)
}

/// `../shared/datasets` next to the repository (as CI lays it out), or `$OBTEA_DATASETS`.
pub fn default_dir() -> PathBuf {
    match std::env::var_os("OBTEA_DATASETS") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/datasets"),
    }
}

/// The three BTPG goal sets of each scenario, in the order the tests and benchmarks use.
pub const BTPG_SETS: [&str; 3] = ["single", "multi", "mix"];

/// BTPG's goal file of scenario `prefix` (`RW`, `VH`, `RHS`, …) and set `set` under `dir`.
pub fn btpg_goal_file(dir: &Path, prefix: &str, set: &str) -> PathBuf {
    dir.join("btpg")
        .join(format!("{prefix}_{set}_100_processed_data.txt"))
}

/// The goals of scenario `prefix`'s set `set` under `dir`. Errors name the file.
pub fn read_btpg_set(
    dir: &Path,
    prefix: &str,
    set: &str,
) -> Result<Vec<BenchmarkGoal>, DatasetError> {
    let path = btpg_goal_file(dir, prefix, set);
    let text = std::fs::read_to_string(&path).map_err(|e| DatasetError::Unreadable {
        path: path.clone(),
        kind: e.kind(),
    })?;
    parse_btpg_goals(&text).map_err(|error| DatasetError::InFile {
        path,
        error: Box::new(error),
    })
}

/// Every goal of scenario `prefix`'s three sets under `dir`, in [`BTPG_SETS`] order, each named
/// `<prefix>_<set>#<id>`. Errors name the file.
pub fn btpg_goals(dir: &Path, prefix: &str) -> Result<Vec<(String, BenchmarkGoal)>, DatasetError> {
    let mut all = Vec::new();
    for set in BTPG_SETS {
        let goals = read_btpg_set(dir, prefix, set)?;
        all.extend(
            goals
                .into_iter()
                .map(|g| (format!("{prefix}_{set}#{}", g.id), g)),
        );
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_errors_name_the_file() {
        let dir = std::env::temp_dir().join(format!("obtea-datasets-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("btpg")).unwrap();
        let e = read_btpg_set(&dir, "XX", "single").unwrap_err();
        let want = btpg_goal_file(&dir, "XX", "single");
        assert!(
            matches!(&e, DatasetError::Unreadable { path, .. } if *path == want),
            "{e}"
        );
        std::fs::write(&want, "1\nGoals: A\n2\nGoals: B\nOptimal Actions: X\n").unwrap();
        let e = btpg_goals(&dir, "XX").unwrap_err();
        assert_eq!(e.line(), 2);
        assert!(
            e.to_string()
                .starts_with(&format!("{}: line 2:", want.display())),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn errors_name_their_line() {
        let e = parse_btpg_goals("1\nGoals: A\nOptimal Actions: X\n\nOptimal Actions: Y\n");
        assert_eq!(e, Err(DatasetError::ActionsWithoutGoal { line: 5 }));
        let e = parse_btpg_goals("1\nGoals: A\n2\nGoals: B\nOptimal Actions: X\n");
        assert_eq!(e, Err(DatasetError::GoalWithoutActions { line: 2 }));
        let e = parse_btpg_goals("Goals: A\nOptimal Actions: X\nGoals: B\n").unwrap_err();
        assert_eq!((e.line(), e.to_string().starts_with("line 3:")), (3, true));
        let e = parse_instruction_pairs("Instruction: a\nGoal: A\n\nGoal: B\n");
        assert_eq!(e, Err(DatasetError::GoalWithoutInstruction { line: 4 }));
        let ok = parse_btpg_goals("7\nGoals: A\nOptimal Actions: X, Y\n").unwrap();
        assert_eq!(
            (ok[0].id, ok[0].line, ok[0].optimal_actions.len()),
            (7, 2, 2)
        );
    }
}
