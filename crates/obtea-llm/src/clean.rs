//! Answer cleaning: models wrap formulas in code fences, prefix them with `Goal:`, quote them or
//! explain them afterwards. Cleaning removes that packaging and nothing else: it never edits
//! the formula itself, so whatever is left is checked as the model wrote it.

const LABELS: &[&str] = &[
    "goal formula",
    "goal",
    "answer",
    "formula",
    "output",
    "result",
];

/// Separators after which the rest of a line is taken to be an explanation.
const TRAILERS: &[&str] = &[
    ". ",
    " - ",
    " — ",
    " – ",
    " -- ",
    "#",
    "//",
    ";",
    " because ",
    " which ",
    " where ",
    " means ",
    " (this ",
    " (where ",
    " (which ",
    " (i.e",
    " (e.g",
    " to ",
    " for ",
    " so ",
    " as ",
    " is ",
];

/// The formula part of a model's answer.
pub fn clean_answer(raw: &str) -> String {
    let body = fenced_block(raw).unwrap_or(raw);
    let mut candidate = String::new();
    for line in body.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with("```") {
            continue;
        }
        let rest = strip_label(line);
        let rest = strip_wrapping(rest);
        if rest.is_empty() || rest.ends_with(':') {
            // "Here is the goal:" — the formula is on a later line.
            continue;
        }
        candidate = rest.to_string();
        break;
    }
    let mut s = candidate.as_str();
    for t in TRAILERS {
        if let Some(i) = s.find(t) {
            // Only cut where what precedes could be a whole formula.
            if i > 0 {
                s = &s[..i];
            }
        }
    }
    strip_wrapping(s).to_string()
}

/// The content of the first ``` block, if any (the language tag line is dropped).
fn fenced_block(raw: &str) -> Option<&str> {
    let start = raw.find("```")?;
    let after = &raw[start + 3..];
    let after = match after.find('\n') {
        // A tag like ```text or ```logic on the fence line.
        Some(nl)
            if after[..nl]
                .trim()
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') =>
        {
            &after[nl + 1..]
        }
        _ => after,
    };
    Some(match after.find("```") {
        Some(end) => &after[..end],
        None => after,
    })
}

/// Drops a leading (or the first in-line) `Goal:` / `Answer:` / `Goal =` label.
fn strip_label(line: &str) -> &str {
    let lower = line.to_ascii_lowercase();
    // "The goal is: …", "Goal formula: …": a colon after prose that names a label.
    if let Some(i) = lower.find(':') {
        let prefix = &lower[..i];
        let prose = !prefix.contains(['&', '|', '~', '(', ')', '_']);
        let named = prefix
            .split(|c: char| !c.is_ascii_alphanumeric())
            .any(|w| LABELS.contains(&w));
        if prose && named {
            return line[i + 1..].trim();
        }
    }
    for label in LABELS {
        let mut from = 0;
        while let Some(i) = lower[from..].find(label) {
            let at = from + i;
            let after = at + label.len();
            let tail = lower[after..].trim_start();
            // A label only counts at a word boundary and when followed by `:` or `=`.
            let boundary = at == 0 || !lower.as_bytes()[at - 1].is_ascii_alphanumeric();
            if boundary && (tail.starts_with(':') || tail.starts_with('=')) {
                let skip = lower[after..].len() - tail.len() + 1;
                return line[after + skip..].trim();
            }
            from = after;
        }
    }
    line
}

fn strip_wrapping(s: &str) -> &str {
    let mut s = s.trim();
    loop {
        let before = s;
        s = s.trim_start_matches(['-', '*', '>']).trim();
        s = s
            .trim_matches(|c| c == '`' || c == '"' || c == '\'' || c == '$' || c == '“' || c == '”')
            .trim();
        s = s.trim_end_matches(['.', ',', ';']).trim();
        if s == before {
            return s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::clean_answer;

    #[test]
    fn packaging_is_removed() {
        let cases = [
            ("On_Coffee_Table3", "On_Coffee_Table3"),
            (
                "Goal: On_Coffee_Table3 & Active_AC",
                "On_Coffee_Table3 & Active_AC",
            ),
            ("  goal = Active_AC.", "Active_AC"),
            (
                "```\nOn_Coffee_Table3 | ~Active_AC\n```",
                "On_Coffee_Table3 | ~Active_AC",
            ),
            (
                "```text\nGoal: Active_AC\n```\nThis turns on the AC.",
                "Active_AC",
            ),
            (
                "Here is the goal:\n`Active_HallLight & Closed_Curtain`",
                "Active_HallLight & Closed_Curtain",
            ),
            ("Active_AC\n\nExplanation: the AC must be on.", "Active_AC"),
            ("Active_AC. This means the AC is on.", "Active_AC"),
            ("Active_AC because it is hot", "Active_AC"),
            (
                "The goal is: (On_Water_Table2 | On_Coffee_Table2) & ~Active_TubeLight",
                "(On_Water_Table2 | On_Coffee_Table2) & ~Active_TubeLight",
            ),
            (
                "Goal: On(Coffee, Table3) # coffee to table 3",
                "On(Coffee, Table3)",
            ),
            ("", ""),
        ];
        for (raw, want) in cases {
            assert_eq!(clean_answer(raw), want, "{raw:?}");
        }
    }

    #[test]
    fn formula_text_is_kept() {
        // Nothing inside a formula is edited, even when it is wrong.
        assert_eq!(
            clean_answer("On_Coffee_Table3 and Active_AC"),
            "On_Coffee_Table3 and Active_AC"
        );
        assert_eq!(clean_answer("Goalkeeper_Ball"), "Goalkeeper_Ball");
    }
}
