//! Readers for the reference datasets (BTPG benchmark goals, LLM-OBTEA instruction pairs). They
//! take text, not paths, so the crate stays free of I/O; `default_dir` only computes a path.

use std::path::PathBuf;

/// What is wrong in a dataset file, and on which line (1-based).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DatasetError {
    #[error("line {line}: `Optimal Actions` without `Goals`")]
    ActionsWithoutGoal { line: usize },
    #[error("line {line}: this `Goals` entry has no `Optimal Actions`")]
    GoalWithoutActions { line: usize },
    #[error("line {line}: `Goal` without `Instruction`")]
    GoalWithoutInstruction { line: usize },
}

impl DatasetError {
    /// The 1-based line the error is about.
    pub fn line(&self) -> usize {
        match self {
            DatasetError::ActionsWithoutGoal { line }
            | DatasetError::GoalWithoutActions { line }
            | DatasetError::GoalWithoutInstruction { line } => *line,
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

#[cfg(test)]
mod tests {
    use super::*;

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
