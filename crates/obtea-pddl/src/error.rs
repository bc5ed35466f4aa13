//! The one error type of PDDL import: what went wrong (a kind), where (file, line, column) and
//! a message, kept as fields so callers (CLI, Python) never re-parse the text.

use std::fmt;

/// A 1-based position in a PDDL file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Loc {
    pub line: usize,
    pub col: usize,
}

/// What kind of problem a [`PddlError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PddlErrorKind {
    /// A file could not be read.
    Io,
    /// Malformed S-expressions or sections (`(` never closed, `expected …`).
    Syntax,
    /// Valid PDDL outside the supported STRIPS fragment (conditional effects, quantifiers, …).
    Unsupported,
    /// Well-formed but wrong: undeclared names, type errors, declared twice, bad costs.
    Invalid,
    /// Grounding stopped at a limit (ground actions, atoms, deadline).
    Limit,
}

/// A PDDL import error. `line`/`column` are 1-based and absent only when the problem concerns
/// a whole file (unreadable, or no `:goal`).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct PddlError {
    pub kind: PddlErrorKind,
    pub file: String,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub message: String,
}

impl PddlError {
    /// An error at `loc` of `file`.
    pub fn at(kind: PddlErrorKind, file: &str, loc: &Loc, message: impl Into<String>) -> Self {
        PddlError {
            kind,
            file: file.to_string(),
            line: Some(loc.line),
            column: Some(loc.col),
            message: quoted_safely(&message.into()),
        }
    }

    /// An error about `file` as a whole.
    pub fn in_file(kind: PddlErrorKind, file: &str, message: impl Into<String>) -> Self {
        PddlError {
            kind,
            file: file.to_string(),
            line: None,
            column: None,
            message: quoted_safely(&message.into()),
        }
    }

    /// `path` could not be read.
    pub fn io(path: &std::path::Path, e: &std::io::Error) -> Self {
        PddlError::in_file(
            PddlErrorKind::Io,
            &path.display().to_string(),
            format!("cannot read {}: {e}", path.display()),
        )
    }
}

/// `message` with its user text made safe to print: this crate's messages quote every name,
/// symbol and number from the input in backquotes, so each quoted piece goes through
/// `obtea_logic::echo` (control and bidi characters escaped, cut to `MAX_ECHO_CHARS`: a
/// 5 000-digit cost was quoted whole) and the rest through `obtea_logic::visible`. Applied
/// where an error is made, so no message site can forget it.
fn quoted_safely(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(1024));
    for (i, piece) in message.split('`').enumerate() {
        if i > 0 {
            out.push('`');
        }
        if i % 2 == 1 {
            out.push_str(&obtea_logic::echo(piece));
        } else {
            out.push_str(&obtea_logic::visible(piece));
        }
    }
    out
}

impl fmt::Display for PddlError {
    /// `file:line:col: message`, or `file: message` without a position; an I/O message names
    /// its file itself.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.kind, self.line, self.column) {
            (PddlErrorKind::Io, _, _) => f.write_str(&self.message),
            (_, Some(l), Some(c)) => write!(f, "{}:{l}:{c}: {}", self.file, self.message),
            _ => write!(f, "{}: {}", self.file, self.message),
        }
    }
}
