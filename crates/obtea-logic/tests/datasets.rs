//! Every goal of the bundled datasets parses, and its DNF is equivalent to it.
//!
//! The datasets live outside the repository, in `shared/` beside its checkout (or where
//! `$OBTEA_DATASETS` says, as for every other crate); a missing folder fails the test rather
//! than silently testing nothing.

use std::collections::BTreeSet;
use std::path::PathBuf;

use obtea_logic::{parse_formula, DEFAULT_MAX_DNF_TERMS};

fn datasets() -> PathBuf {
    // obtea-scenario's `datasets::default_dir` is the same rule; this crate sits below it.
    let dir = match std::env::var_os("OBTEA_DATASETS") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/datasets"),
    };
    assert!(
        dir.is_dir(),
        "dataset folder {} not found: the tests expect `shared/datasets` beside the repository \
         checkout, or $OBTEA_DATASETS",
        dir.display()
    );
    dir
}

/// `(file name, line number, goal)` for each line starting with `prefix`.
fn goals(files: &[PathBuf], prefix: &str) -> Vec<(String, usize, String)> {
    let mut out = Vec::new();
    for path in files {
        let text = std::fs::read_to_string(path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        for (i, line) in text.lines().enumerate() {
            if let Some(goal) = line.strip_prefix(prefix) {
                out.push((name.clone(), i + 1, goal.to_owned()));
            }
        }
    }
    out
}

fn check_all(goals: &[(String, usize, String)]) {
    let mut failures = Vec::new();
    for (file, line, goal) in goals {
        let f = match parse_formula(goal) {
            Ok(f) => f,
            Err(e) => {
                failures.push(format!("{file}:{line}: {goal:?}: {e}"));
                continue;
            }
        };
        let round = parse_formula(&f.to_string()).expect("display re-parses");
        assert_eq!(round.to_string(), f.to_string(), "{file}:{line}");
        let d = f.dnf(DEFAULT_MAX_DNF_TERMS).expect("small goal");
        let keys: Vec<String> = f
            .atoms()
            .iter()
            .map(|a| a.key())
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        if keys.len() > 16 {
            continue;
        }
        for bits in 0u32..1 << keys.len() {
            let on = |k: &str| bits >> keys.iter().position(|x| x == k).unwrap() & 1 == 1;
            let expected = f.eval(&mut |a| on(&a.key()));
            assert_eq!(d.eval(|k| on(k)), expected, "{file}:{line}: {goal} vs {d}");
        }
    }
    assert!(
        failures.is_empty(),
        "unparsable goals:\n{}",
        failures.join("\n")
    );
}

#[test]
fn llm_obtea_goals() {
    let dir = datasets().join("llm-obtea");
    let files: Vec<PathBuf> = ["easy.txt", "medium.txt", "hard.txt"]
        .iter()
        .map(|f| dir.join(f))
        .collect();
    let goals = goals(&files, "Goal: ");
    assert_eq!(goals.len(), 100, "30 easy + 30 medium + 40 hard goals");
    check_all(&goals);
}

#[test]
fn btpg_goals() {
    let dir = datasets().join("btpg");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with("_processed_data.txt"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 12, "four domains × single/multi/mix");
    let goals = goals(&files, "Goals: ");
    assert!(goals.len() >= 1000, "only {} goals found", goals.len());
    check_all(&goals);
}
