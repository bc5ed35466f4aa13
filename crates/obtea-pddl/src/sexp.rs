//! S-expressions with locations: the PDDL surface syntax. Symbols end at whitespace, `(`, `)`,
//! `;` (a comment to the end of the line) and before a `?` (a variable glued to a name).

pub use crate::error::Loc;
use crate::error::{PddlError, PddlErrorKind};

#[derive(Clone, Debug)]
pub enum Sexp {
    /// A symbol, lower-cased (PDDL is case-insensitive).
    Sym(String, Loc),
    List(Vec<Sexp>, Loc),
}

impl Sexp {
    pub fn loc(&self) -> &Loc {
        match self {
            Sexp::Sym(_, l) | Sexp::List(_, l) => l,
        }
    }
    pub fn sym(&self) -> Option<&str> {
        match self {
            Sexp::Sym(s, _) => Some(s),
            _ => None,
        }
    }
    pub fn list(&self) -> Option<&[Sexp]> {
        match self {
            Sexp::List(v, _) => Some(v),
            _ => None,
        }
    }
    /// The head symbol of a list.
    pub fn head(&self) -> Option<&str> {
        self.list().and_then(|v| v.first()).and_then(Sexp::sym)
    }
    pub fn describe(&self) -> String {
        match self {
            Sexp::Sym(s, _) => format!("`{s}`"),
            Sexp::List(v, _) => match v.first().and_then(Sexp::sym) {
                Some(h) => format!("`({h} …)`"),
                None => "a list".into(),
            },
        }
    }
}

const MAX_DEPTH: usize = 256;

/// Parses exactly one top-level expression (comments `;` to end of line).
pub fn parse(file: &str, text: &str) -> Result<Sexp, PddlError> {
    let mut stack: Vec<(Vec<Sexp>, Loc)> = Vec::new();
    let mut top: Option<Sexp> = None;
    let (mut line, mut col) = (1usize, 1usize);
    // A UTF-8 byte-order mark (files saved by some Windows editors) is not part of the text.
    let mut chars = text
        .strip_prefix('\u{feff}')
        .unwrap_or(text)
        .chars()
        .peekable();
    let err =
        |line, col, m: String| PddlError::at(PddlErrorKind::Syntax, file, &Loc { line, col }, m);
    while let Some(&c) = chars.peek() {
        let here = Loc { line, col };
        match c {
            '\n' => {
                chars.next();
                line += 1;
                col = 1;
            }
            c if c.is_whitespace() => {
                chars.next();
                col += 1;
            }
            ';' => {
                while let Some(&c) = chars.peek() {
                    if c == '\n' {
                        break;
                    }
                    chars.next();
                }
            }
            '(' => {
                chars.next();
                col += 1;
                if top.is_some() {
                    return Err(err(
                        here.line,
                        here.col,
                        "text after the end of the definition".into(),
                    ));
                }
                if stack.len() >= MAX_DEPTH {
                    return Err(err(
                        here.line,
                        here.col,
                        format!("nesting deeper than {MAX_DEPTH}"),
                    ));
                }
                stack.push((Vec::new(), here));
            }
            ')' => {
                chars.next();
                col += 1;
                let (items, loc) = stack
                    .pop()
                    .ok_or_else(|| err(here.line, here.col, "unbalanced `)`".into()))?;
                let e = Sexp::List(items, loc);
                match stack.last_mut() {
                    Some((v, _)) => v.push(e),
                    None => top = Some(e),
                }
            }
            _ => {
                let mut s = String::new();
                while let Some(&c) = chars.peek() {
                    // `?` starts a variable even without a space before it: IPC files write
                    // `(aircraft?a)`, read as `(aircraft ?a)` by Fast Downward's parser too
                    // (names never contain `?`).
                    if c.is_whitespace()
                        || c == '('
                        || c == ')'
                        || c == ';'
                        || (c == '?' && !s.is_empty())
                    {
                        break;
                    }
                    s.push(c.to_ascii_lowercase());
                    chars.next();
                    col += 1;
                }
                match stack.last_mut() {
                    Some((v, _)) => v.push(Sexp::Sym(s, here)),
                    None => {
                        return Err(err(
                            here.line,
                            here.col,
                            format!("expected `(`, found `{s}`"),
                        ))
                    }
                }
            }
        }
    }
    if let Some((_, loc)) = stack.last() {
        return Err(PddlError::at(
            PddlErrorKind::Syntax,
            file,
            loc,
            "this `(` is never closed",
        ));
    }
    top.ok_or_else(|| err(line, col, "empty input: expected `(define …)`".into()))
}
