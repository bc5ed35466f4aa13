//! `--state FILE|-` of `obtea plan` and `obtea run`: a start state given by the user, read
//! through the one bounded reader (or from stdin, with the same cap), as a JSON array of atom
//! names, a JSON object with a `state` array (what `obtea run`'s world protocol and Python's
//! `State` write), or text: atom names separated by line breaks or commas, `#` comments. Every
//! name is checked against the scenario, and an unknown one is reported at `file:line:col`.

use crate::input::{InputError, Inputs};
use obtea_scenario::{Scenario, State};
use std::io::Read;
use std::path::{Path, PathBuf};

/// The state `spec` names: a file, or `-` for standard input.
pub fn read_state(inputs: &Inputs, sc: &Scenario, spec: &Path) -> Result<State, InputError> {
    let text = if spec == Path::new("-") {
        let mut buf = Vec::new();
        std::io::stdin()
            .lock()
            .take(inputs.max_bytes.saturating_add(1))
            .read_to_end(&mut buf)
            .map_err(|e| malformed(spec, format!("cannot read standard input: {e}")))?;
        if buf.len() as u64 > inputs.max_bytes {
            return Err(malformed(
                spec,
                format!(
                    "the state on standard input is over {} bytes (raise it with --max-input-bytes)",
                    inputs.max_bytes
                ),
            ));
        }
        let mut text = String::from_utf8(buf)
            .map_err(|e| malformed(spec, format!("the state is not UTF-8 ({e})")))?;
        if text.starts_with('\u{feff}') {
            text.drain(..'\u{feff}'.len_utf8());
        }
        text
    } else {
        inputs.read(spec)?
    };
    parse_state(sc, &text, spec)
}

fn malformed(path: &Path, message: String) -> InputError {
    InputError::Malformed {
        path: PathBuf::from(path),
        message,
    }
}

/// 1-based line and character column of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The state `text` describes (see the module doc); `path` names it in errors.
pub fn parse_state(sc: &Scenario, text: &str, path: &Path) -> Result<State, InputError> {
    let trimmed = text.trim_start();
    // (name, byte offset of the name in `text`)
    let names: Vec<(String, usize)> = if trimmed.starts_with('[') || trimmed.starts_with('{') {
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            malformed(
                path,
                format!("{}:{}: not valid JSON: {e}", e.line(), e.column()),
            )
        })?;
        let list = match &v {
            serde_json::Value::Array(a) => a,
            serde_json::Value::Object(o) => match o.get("state") {
                Some(serde_json::Value::Array(a)) => a,
                _ => return Err(not_a_json_state(path)),
            },
            _ => return Err(not_a_json_state(path)),
        };
        let mut from = 0;
        let mut out = Vec::new();
        for (i, x) in list.iter().enumerate() {
            let Some(name) = x.as_str() else {
                return Err(malformed(
                    path,
                    format!("entry {} of the state is not a string", i + 1),
                ));
            };
            // Locate the name in the text for the message (the first occurrence after the
            // previous entry's; escapes in JSON strings are rare in atom names).
            let at = text[from..].find(name).map_or(0, |k| from + k);
            from = at + name.len().min(text.len() - at);
            out.push((name.to_string(), at));
        }
        out
    } else {
        let mut out = Vec::new();
        let mut offset = 0;
        for line in text.split_inclusive('\n') {
            let content = line.split('#').next().unwrap_or("");
            let mut col = 0;
            for piece in content.split(',') {
                let name = piece.trim();
                if !name.is_empty() {
                    let lead = piece.len() - piece.trim_start().len();
                    out.push((name.to_string(), offset + col + lead));
                }
                col += piece.len() + 1;
            }
            offset += line.len();
        }
        out
    };
    sc.state_from_names(names.iter().map(|(n, _)| n.as_str()))
        .map_err(|e| {
            // The first name that fails, with its place in the text.
            let at = names
                .iter()
                .find(|(n, _)| sc.state_from_names([n.as_str()]).is_err())
                .map_or(0, |(_, at)| *at);
            let (line, col) = line_col(text, at);
            malformed(path, format!("{line}:{col}: {e}"))
        })
}

fn not_a_json_state(path: &Path) -> InputError {
    malformed(
        path,
        "a JSON state is an array of atom names or an object with a `state` array".into(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cafe() -> Scenario {
        Scenario::from_file(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/cafe.toml"
        ))
        .unwrap()
    }

    #[test]
    fn json_object_array_and_text_give_the_same_state() {
        let sc = cafe();
        let p = Path::new("s");
        let a = parse_state(&sc, r#"["Holding(Nothing)", "RobotNear(Bar)"]"#, p).unwrap();
        let b = parse_state(
            &sc,
            r#"{"state": ["RobotNear(Bar)", "Holding(Nothing)"]}"#,
            p,
        )
        .unwrap();
        let c = parse_state(&sc, "# start\nHolding(Nothing), RobotNear(Bar)\n\n", p).unwrap();
        assert!(a == b && b == c);
        assert_eq!(a.atoms().count(), 2);
    }

    #[test]
    fn an_unknown_atom_is_located() {
        let sc = cafe();
        let e = parse_state(
            &sc,
            "Holding(Nothing)\n  RobotNear(Bra)\n",
            Path::new("s.txt"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("s.txt: 2:3:") && e.contains("RobotNear(Bra)"),
            "{e}"
        );
        let e = parse_state(&sc, "[\"Holding(Nothing)\",\n 7]", Path::new("s.json"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("entry 2"), "{e}");
        let e = parse_state(&sc, "[\"a\"", Path::new("s.json"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not valid JSON"), "{e}");
    }
}
