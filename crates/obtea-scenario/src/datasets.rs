//! Readers for the reference datasets (BTPG benchmark goals, LLM-OBTEA instruction pairs). They
//! take text, not paths, so the crate stays free of I/O; `default_dir` only computes a path.

use std::path::PathBuf;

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
pub fn parse_btpg_goals(text: &str) -> Result<Vec<BenchmarkGoal>, String> {
    let mut out = Vec::new();
    let mut id = None;
    let mut pending: Option<(String, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Ok(n) = line.parse::<usize>() {
            id = Some(n);
        } else if let Some(g) = line.strip_prefix("Goals:") {
            pending = Some((g.trim().to_string(), i + 1));
        } else if let Some(a) = line.strip_prefix("Optimal Actions:") {
            let (goal, gl) = pending
                .take()
                .ok_or_else(|| format!("line {}: `Optimal Actions` without `Goals`", i + 1))?;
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
    if pending.is_some() {
        return Err("last `Goals` entry has no `Optimal Actions`".into());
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
pub fn parse_instruction_pairs(text: &str) -> Result<Vec<InstructionPair>, String> {
    let mut out = Vec::new();
    let mut instr: Option<(String, usize)> = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(s) = line.strip_prefix("Instruction:") {
            instr = Some((s.trim().to_string(), i + 1));
        } else if let Some(g) = line.strip_prefix("Goal:") {
            let (instruction, l) = instr
                .take()
                .ok_or_else(|| format!("line {}: `Goal` without `Instruction`", i + 1))?;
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
