//! Golden answers of the parser: every instruction of the repository's wording sets with the
//! exact goal or question it gets, in `tests/golden/<set>.expect`. Any change of any line fails;
//! `UPDATE_EXPECT=1 cargo test --release -p obtea-intent --test golden` rewrites the files, so
//! the change is reviewed as a diff in the commit (`scripts/intent-golden-diff.sh` shows it).
//! The newcomer, lexical and clause sets (written for issue #22 before rules for them) are also
//! scored against their reference: IA≡, asked back, and confident wrong goals, printed with `--nocapture`.

use obtea_intent::{parse, Lexicon, Parse};
use obtea_scenario::datasets::parse_instruction_pairs;
use obtea_scenario::{Goal, Scenario};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The wording sets: dataset file (under `datasets/`) and its scenario.
const SETS: &[(&str, &str)] = &[
    ("cafe-wordings.txt", "cafe.toml"),
    ("cafe-heldout.txt", "cafe.toml"),
    ("cafe-newcomers.txt", "cafe.toml"),
    ("cafe-lexical.txt", "cafe.toml"),
    ("cafe-clauses.txt", "cafe.toml"),
    ("cafe-unseen.txt", "cafe.toml"),
    ("cafe-blind1.txt", "cafe.toml"),
    ("cafe-blind2.txt", "cafe.toml"),
    ("cafe-blind3.txt", "cafe.toml"),
    ("cafe-blind4.txt", "cafe.toml"),
    ("virtualhome-instructions.txt", "virtualhome.toml"),
    ("virtualhome-wordings.txt", "virtualhome.toml"),
    ("virtualhome-newcomers.txt", "virtualhome.toml"),
    ("virtualhome-lexical.txt", "virtualhome.toml"),
    ("virtualhome-clauses.txt", "virtualhome.toml"),
    ("virtualhome-unseen.txt", "virtualhome.toml"),
    ("virtualhome-blind1.txt", "virtualhome.toml"),
    ("virtualhome-blind2.txt", "virtualhome.toml"),
    ("virtualhome-blind3.txt", "virtualhome.toml"),
    ("virtualhome-blind4.txt", "virtualhome.toml"),
    ("robothow-small-wordings.txt", "robothow_small.toml"),
    ("robothow-small-newcomers.txt", "robothow_small.toml"),
    ("robothow-small-lexical.txt", "robothow_small.toml"),
    ("robothow-small-clauses.txt", "robothow_small.toml"),
    ("robothow-small-unseen.txt", "robothow_small.toml"),
    ("robothow-small-blind1.txt", "robothow_small.toml"),
    ("robothow-small-blind2.txt", "robothow_small.toml"),
    ("robothow-small-blind3.txt", "robothow_small.toml"),
    ("robothow-small-blind4.txt", "robothow_small.toml"),
];

/// One instruction's answer as one line: the goal, or the question with its options.
fn answer_line(text: &str, p: &Parse) -> String {
    let answer = match (&p.clarification, &p.goal_text) {
        (Some(c), _) => format!(
            "ask {:?}: {} [{}]",
            c.reason,
            c.question,
            c.options.join(" | ")
        ),
        (None, Some(g)) => format!("goal {g}"),
        (None, None) => "nothing".to_string(),
    };
    let mut line = answer;
    if !p.readings.is_empty() {
        let readings: Vec<String> = p.readings.iter().map(|r| r.to_string()).collect();
        line = format!("{line}\t(read: {})", readings.join("; "));
    }
    if p.goal.is_some() && !p.not_understood.is_empty() {
        let parts: Vec<&str> = p.not_understood.iter().map(|r| &text[r.clone()]).collect();
        line = format!("{line}\t(not understood: {})", parts.join("; "));
    }
    line
}

/// Instructions of a set: the `Instruction:` lines of a pair file, or the instruction column
/// of the tab-separated "not in scenario" list (with its scenario).
fn instructions(file: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join("datasets").join(file))
        .unwrap_or_else(|e| panic!("{file}: {e}"));
    parse_instruction_pairs(&text)
        .expect("dataset parses")
        .into_iter()
        .map(|p| p.instruction)
        .collect()
}

fn check_golden(name: &str, lines: Vec<String>) -> Option<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.expect"));
    let actual = lines.join("\n") + "\n";
    if std::env::var_os("UPDATE_EXPECT").is_some() {
        std::fs::write(&path, &actual).expect("write golden file");
        return None;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_default();
    if expected == actual {
        return None;
    }
    let exp: Vec<&str> = expected.lines().collect();
    let act: Vec<&str> = actual.lines().collect();
    let mut report = format!("{}: differs from the golden file\n", path.display());
    for i in 0..exp.len().max(act.len()) {
        let (e, a) = (exp.get(i).copied(), act.get(i).copied());
        if e != a {
            report += &format!(
                "  line {}\n   - {}\n   + {}\n",
                i + 1,
                e.unwrap_or(""),
                a.unwrap_or("")
            );
        }
    }
    Some(report)
}

#[test]
fn every_wording_parses_as_the_golden_file_says() {
    // The golden answers are those with the lexical resources (scripts/test.sh installs them).
    let missing = &obtea_intent::knowledge::resources().missing;
    assert!(missing.is_empty(), "lexical resources missing: {missing:?}");
    let mut failures = Vec::new();
    for (file, scenario) in SETS {
        let sc = Scenario::from_file(root().join("scenarios").join(scenario)).expect("scenario");
        let (lex, _) = Lexicon::build(&sc);
        let lines = instructions(file)
            .iter()
            .map(|t| format!("{t}\t=> {}", answer_line(t, &parse(&sc, &lex, t))))
            .collect();
        failures.extend(check_golden(file.trim_end_matches(".txt"), lines));
    }
    let text = std::fs::read_to_string(root().join("datasets/not-in-scenario.txt")).unwrap();
    let mut lines = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let (file, t) = line.split_once('\t').expect("scenario<TAB>instruction");
        let sc = Scenario::from_file(root().join("scenarios").join(file)).expect("scenario");
        let (lex, _) = Lexicon::build(&sc);
        lines.push(format!(
            "{file}\t{t}\t=> {}",
            answer_line(t, &parse(&sc, &lex, t))
        ));
    }
    failures.extend(check_golden("not-in-scenario", lines));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A goal as a set of conjunctions of literals: equal sets are the same goal.
fn clauses(g: &Goal) -> BTreeSet<BTreeSet<String>> {
    g.dnf
        .terms
        .iter()
        .map(|t| t.iter().map(|l| format!("{l:?}")).collect())
        .collect()
}

/// Counts of one newcomer set: (items, right goal, asked back, confident wrong goal, lacking
/// items asked back, lacking items).
fn score(file: &str, scenario: &str) -> [usize; 6] {
    let sc = Scenario::from_file(root().join("scenarios").join(scenario)).expect("scenario");
    let (lex, _) = Lexicon::build(&sc);
    let text = std::fs::read_to_string(root().join("datasets").join(file)).unwrap();
    let mut n = [0usize; 6];
    for pair in parse_instruction_pairs(&text).expect("dataset parses") {
        let p = parse(&sc, &lex, &pair.instruction);
        let asked = p.clarification.is_some();
        n[0] += 1;
        // Right and confident wrong: an `ask` item is right when asked, wrong with a goal.
        let (right, wrong) = if pair.goal == "ask" {
            n[5] += 1;
            n[4] += asked as usize;
            (asked, !asked && p.goal.is_some())
        } else {
            let reference = sc.parse_goal(&pair.goal).expect("reference goal checks");
            let right = !asked && p.goal.as_ref().map(clauses) == Some(clauses(&reference));
            (right, !asked && !right)
        };
        n[1] += right as usize;
        n[2] += asked as usize;
        n[3] += wrong as usize;
        if !right {
            println!(
                "MISS {file}:{}: {}\n     {}",
                pair.line,
                pair.instruction,
                answer_line(&pair.instruction, &p)
            );
        }
    }
    n
}

/// Prints the figures of the sets whose file name contains `kind`; returns the number of
/// confident wrong goals.
fn figures(kind: &str) -> usize {
    let mut wrong = 0;
    for (file, scenario) in SETS.iter().filter(|(f, _)| f.contains(kind)) {
        let [n, right, asked, bad, lack_asked, lack] = score(file, scenario);
        println!(
            "{file}: {n} items, IA≡ {:.1} % ({right}), asked back {asked}, confident wrong {bad}, lacking asked {lack_asked}/{lack}",
            100.0 * right as f64 / n as f64
        );
        wrong += bad;
    }
    wrong
}

/// Prints the figures of the sets of each kind and asserts that their confident wrong goals
/// have not grown past `max`, the count last measured: the golden files pin every answer, this
/// keeps a regression from being written into them unnoticed.
fn assert_figures(kinds: &[&str], max: usize) {
    let wrong: usize = kinds.iter().map(|k| figures(k)).sum();
    assert!(wrong <= max, "{wrong} confident wrong goals on {kinds:?}");
}

/// The newcomer and lexical sets (issue #22, written before rules for them).
#[test]
fn newcomer_sets_figures() {
    assert_figures(&["newcomers", "lexical"], 1);
}

/// The clause-structure sets (issue #22 item 3, written before rules for them).
#[test]
fn newcomer_clause_sets_figures() {
    assert_figures(&["clauses"], 0);
}

/// The sets written by someone who did not write the rules, kept out of the repository until
/// their first contact was measured.
#[test]
fn unseen_sets_figures() {
    assert_figures(&["unseen"], 0);
}

/// The blind sets: written by writers who never saw the parser or its rules, measured before
/// they joined the repository (docs/results.md, "Blind sets").
#[test]
fn blind_sets_figures() {
    assert_figures(&["blind"], 2);
}
