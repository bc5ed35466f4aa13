//! Hand-written recursive-descent parser.
//!
//! Grammar (whitespace allowed between any two tokens):
//!
//! ```text
//! formula := and ('|' and)*
//! and     := unary ('&' unary)*
//! unary   := ('~' | '!') unary | '(' formula ')' | literal
//! literal := IDENT '(' WORD (',' WORD)* ')'      Pred(a, b)    arguments kept verbatim
//!          | IDENT '(' ')'                       Busy()        0-ary, as in scenario files
//!          | IDENT                               Pred_a_b      split on `_`; `Foo` is 0-ary
//! IDENT   := ASCII letter, then ASCII letters, digits, `_` or `-`
//! WORD    := an ASCII letter, digit or `_`, then ASCII letters, digits, `_` or `-`
//! ```
//!
//! `-` inside a name (`Ice-Cream`, `Table-1`, PDDL's `pick-up`) is part of it, as in scenario
//! files and PDDL; it is no operator (negation is `~` or `!`), so it never starts a token and
//! `a -b` is still an error at the `-`. In the underscore form a segment may not start with `-`.

use crate::formula::{Atom, Formula, Span};

/// Deepest nesting of `(` and `~` accepted. Bounds the recursion of the parser and of every
/// later recursive pass (eval, DNF, drop), so hostile input cannot overflow the stack.
pub const MAX_NESTING: usize = 256;

const EXPECT_OPERAND: &str = "a literal, `~` or `(`";

/// Why a goal text was rejected, located precisely enough to underline it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("column {column}: expected {expected}, found {found}")]
pub struct ParseError {
    /// Byte offset into the source.
    pub offset: usize,
    /// 1-based character column of `offset`.
    pub column: usize,
    /// Human-readable description of what would have been accepted.
    pub expected: String,
    /// Human-readable description of what was there instead.
    pub found: String,
}

/// Parses a goal formula in either literal syntax (`On(Coffee,Table3)` or `On_Coffee_Table3`)
/// with `~` (or its synonym `!`), `&`, `|` and parentheses; `~` binds tighter than `&`, which
/// binds tighter than `|`. Chains of `&` / `|` (also through redundant parentheses) become one
/// n-ary node, so equal texts give equal trees regardless of grouping.
pub fn parse_formula(text: &str) -> Result<Formula, ParseError> {
    let mut p = Parser {
        src: text,
        pos: 0,
        depth: 0,
    };
    let f = p.formula()?;
    let t = p.peek();
    if t.kind != Kind::End {
        return Err(p.unexpected(t, "`&`, `|` or end of input"));
    }
    Ok(f)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Word,
    And,
    Or,
    Not,
    LParen,
    RParen,
    Comma,
    End,
    Other(char),
}

#[derive(Clone, Copy, Debug)]
struct Tok {
    kind: Kind,
    start: usize,
    end: usize,
}

struct Parser<'a> {
    src: &'a str,
    /// Always on a char boundary: only whole chars or ASCII bytes are skipped.
    pos: usize,
    depth: usize,
}

impl Parser<'_> {
    fn char_at(&self, i: usize) -> Option<char> {
        self.src.get(i..).and_then(|s| s.chars().next())
    }

    /// Lexes the token starting at or after `from` (skipping whitespace) without consuming it.
    fn lex(&self, from: usize) -> Tok {
        let mut i = from;
        while let Some(c) = self.char_at(i).filter(|c| c.is_whitespace()) {
            i += c.len_utf8();
        }
        let Some(c) = self.char_at(i) else {
            return Tok {
                kind: Kind::End,
                start: i,
                end: i,
            };
        };
        let kind = match c {
            '&' => Kind::And,
            '|' => Kind::Or,
            '~' | '!' => Kind::Not,
            '(' => Kind::LParen,
            ')' => Kind::RParen,
            ',' => Kind::Comma,
            c if is_word_start(c) => {
                let len = self.src.as_bytes()[i..]
                    .iter()
                    .take_while(|&&b| is_word_char(b as char))
                    .count();
                return Tok {
                    kind: Kind::Word,
                    start: i,
                    end: i + len,
                };
            }
            c => Kind::Other(c),
        };
        Tok {
            kind,
            start: i,
            end: i + c.len_utf8(),
        }
    }

    fn peek(&self) -> Tok {
        self.lex(self.pos)
    }

    fn bump(&mut self, t: Tok) {
        self.pos = t.end;
    }

    fn text(&self, t: Tok) -> &str {
        self.src.get(t.start..t.end).unwrap_or("")
    }

    fn describe(&self, t: Tok) -> String {
        match t.kind {
            Kind::End => "end of input".to_owned(),
            Kind::Other(c) => format!("`{}`", crate::echo(&c.to_string())),
            _ => format!("`{}`", crate::echo(self.text(t))),
        }
    }

    fn error(&self, offset: usize, expected: &str, found: String) -> ParseError {
        ParseError {
            offset,
            column: Span {
                start: offset,
                end: offset,
            }
            .column(self.src),
            expected: expected.to_owned(),
            found,
        }
    }

    fn unexpected(&self, t: Tok, expected: &str) -> ParseError {
        self.error(t.start, expected, self.describe(t))
    }

    fn formula(&mut self) -> Result<Formula, ParseError> {
        self.chain(Kind::Or)
    }

    /// `op`-separated chain of operands, flattened into one n-ary node.
    fn chain(&mut self, op: Kind) -> Result<Formula, ParseError> {
        let operand = |p: &mut Self| {
            if op == Kind::Or {
                p.chain(Kind::And)
            } else {
                p.unary()
            }
        };
        let first = operand(self)?;
        if self.peek().kind != op {
            return Ok(first);
        }
        let mut items = Vec::new();
        let mut push = |f: Formula| match (op, f) {
            (Kind::Or, Formula::Or(v)) | (Kind::And, Formula::And(v)) => items.extend(v),
            (_, f) => items.push(f),
        };
        push(first);
        loop {
            let t = self.peek();
            if t.kind != op {
                break;
            }
            self.bump(t);
            push(operand(self)?);
        }
        Ok(if op == Kind::Or {
            Formula::Or(items)
        } else {
            Formula::And(items)
        })
    }

    fn enter(&mut self, t: Tok) -> Result<(), ParseError> {
        if self.depth >= MAX_NESTING {
            return Err(self.error(
                t.start,
                &format!("at most {MAX_NESTING} nested `(` or `~`"),
                format!("nesting deeper than {MAX_NESTING}"),
            ));
        }
        self.depth += 1;
        self.bump(t);
        Ok(())
    }

    fn unary(&mut self) -> Result<Formula, ParseError> {
        let t = self.peek();
        match t.kind {
            Kind::Not => {
                self.enter(t)?;
                let inner = self.unary()?;
                self.depth -= 1;
                Ok(Formula::Not(Box::new(inner)))
            }
            Kind::LParen => {
                self.enter(t)?;
                let inner = self.formula()?;
                let close = self.peek();
                if close.kind != Kind::RParen {
                    return Err(self.unexpected(close, "`&`, `|` or `)`"));
                }
                self.bump(close);
                self.depth -= 1;
                Ok(inner)
            }
            Kind::Word if self.text(t).starts_with(|c: char| c.is_ascii_alphabetic()) => {
                self.bump(t);
                self.literal(t).map(Formula::Atom)
            }
            _ => Err(self.unexpected(t, EXPECT_OPERAND)),
        }
    }

    /// The literal whose name is `name` (already consumed).
    fn literal(&mut self, name: Tok) -> Result<Atom, ParseError> {
        let open = self.peek();
        if open.kind == Kind::LParen {
            self.bump(open);
            let close = self.peek();
            if close.kind == Kind::RParen {
                // `Busy()`: a 0-ary literal written with parentheses.
                self.bump(close);
                return Ok(Atom {
                    predicate: self.text(name).to_owned(),
                    args: Vec::new(),
                    span: Span {
                        start: name.start,
                        end: close.end,
                    },
                });
            }
            let mut args = Vec::new();
            loop {
                let arg = self.peek();
                if arg.kind != Kind::Word {
                    return Err(self.unexpected(arg, "an argument"));
                }
                self.bump(arg);
                args.push(self.text(arg).to_owned());
                let sep = self.peek();
                self.bump(sep);
                match sep.kind {
                    Kind::Comma => {}
                    Kind::RParen => {
                        return Ok(Atom {
                            predicate: self.text(name).to_owned(),
                            args,
                            span: Span {
                                start: name.start,
                                end: sep.end,
                            },
                        })
                    }
                    _ => return Err(self.unexpected(sep, "`,` or `)`")),
                }
            }
        }
        // Underscore form: `On_Coffee_Table3` is On(Coffee, Table3).
        let mut segments = Vec::new();
        let mut seg_start = name.start;
        for seg in self.text(name).split('_') {
            if seg.is_empty() || seg.starts_with('-') {
                // Only a segment after a `_` can be empty or start with `-`: names start with
                // a letter.
                let found = match seg.chars().next() {
                    Some(c) => format!("`{c}`"),
                    None if seg_start < name.end => "`_`".to_owned(),
                    None => self.describe(self.lex(seg_start)),
                };
                return Err(self.error(seg_start, "a name after `_`", found));
            }
            segments.push(seg.to_owned());
            seg_start += seg.len() + 1;
        }
        let predicate = segments.remove(0);
        Ok(Atom {
            predicate,
            args: segments,
            span: Span {
                start: name.start,
                end: name.end,
            },
        })
    }
}

/// What may start a name or argument: not `-`, so `-` can never be read as an operator.
fn is_word_start(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

fn is_word_char(c: char) -> bool {
    is_word_start(c) || c == '-'
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> (usize, String, String) {
        let e = parse_formula(text).expect_err(text);
        (e.column, e.expected, e.found)
    }

    fn e(col: usize, expected: &str, found: &str) -> (usize, String, String) {
        (col, expected.to_owned(), found.to_owned())
    }

    #[test]
    fn both_literal_forms_give_the_same_atom() {
        let a = parse_formula("On_Coffee_Table3").unwrap();
        let b = parse_formula(" On ( Coffee ,\tTable3 )\n").unwrap();
        let (Formula::Atom(a), Formula::Atom(b)) = (a, b) else {
            panic!("not atoms")
        };
        assert_eq!(a.key(), "On(Coffee,Table3)");
        assert_eq!(a.key(), b.key());
        assert_eq!(a.span, Span { start: 0, end: 16 });
        assert_eq!(b.span, Span { start: 1, end: 23 });
    }

    #[test]
    fn literal_details() {
        let atom = |s: &str| match parse_formula(s).unwrap() {
            Formula::Atom(a) => (a.predicate, a.args),
            f => panic!("{f:?}"),
        };
        let v = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(atom("Active_AC"), ("Active".into(), v(&["AC"])));
        assert_eq!(atom("Foo"), ("Foo".into(), v(&[])));
        assert_eq!(
            atom("IsNear(self,kitchen_table)"),
            ("IsNear".into(), v(&["self", "kitchen_table"]))
        );
        assert_eq!(atom("Is_On(a,1)"), ("Is_On".into(), v(&["a", "1"])));
        assert_eq!(atom("On_X_1"), ("On".into(), v(&["X", "1"])));
    }

    #[test]
    fn hyphenated_names_and_empty_parentheses() {
        let atom = |s: &str| match parse_formula(s).unwrap() {
            Formula::Atom(a) => (a.predicate, a.args, a.span),
            f => panic!("{f:?}"),
        };
        let v = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let (p, args, _) = atom("On(Ice-Cream,Table-1)");
        assert_eq!((p.as_str(), args), ("On", v(&["Ice-Cream", "Table-1"])));
        assert_eq!(atom("at-robot(room-a)").0, "at-robot");
        assert_eq!(atom("On_Ice-Cream_Table-1").1, v(&["Ice-Cream", "Table-1"]));
        assert_eq!(
            atom("Busy()"),
            ("Busy".into(), vec![], Span { start: 0, end: 6 })
        );
        assert_eq!(atom(" Busy ( ) ").2, Span { start: 1, end: 9 });
        let f = parse_formula("~Busy() & On(a-1,b) | !x-y").unwrap();
        assert_eq!(f.to_string(), "~Busy & On(a-1,b) | ~x-y");
        assert_eq!(
            parse_formula(&f.to_string()).unwrap().to_string(),
            f.to_string()
        );
        // `-` never starts a token, so it is no operator.
        assert_eq!(err("a -b"), e(3, "`&`, `|` or end of input", "`-`"));
        assert_eq!(err("-a"), e(1, EXPECT_OPERAND, "`-`"));
        assert_eq!(err("On(-a)"), e(4, "an argument", "`-`"));
        assert_eq!(err("On_-a"), e(4, "a name after `_`", "`-`"));
        assert_eq!(err("On(,)"), e(4, "an argument", "`,`"));
    }

    #[test]
    fn echoed_text_is_escaped_and_capped() {
        let e1 = parse_formula("a & \u{1b}[2J").unwrap_err();
        assert_eq!(e1.found, "`\\u{1b}`");
        let long = format!("a b{}", "c".repeat(100_000));
        let e2 = parse_formula(&long).unwrap_err();
        assert!(e2.found.chars().count() < 300, "{}", e2.found.len());
        assert!(e2.found.ends_with("…`"));
    }

    #[test]
    fn precedence_and_flattening() {
        let f = parse_formula("a | b & ~c | d").unwrap();
        let Formula::Or(v) = &f else { panic!() };
        assert_eq!(v.len(), 3);
        assert!(
            matches!(&v[1], Formula::And(w) if w.len() == 2 && matches!(w[1], Formula::Not(_)))
        );
        assert_eq!(f.to_string(), "a | b & ~c | d");
        let g = parse_formula("((a & b) & (c & d)) & e").unwrap();
        assert!(matches!(&g, Formula::And(v) if v.len() == 5));
        assert_eq!(
            parse_formula("!(a | b) & ~~c").unwrap().to_string(),
            "~(a | b) & ~~c"
        );
        assert_eq!(parse_formula("((a))").unwrap().to_string(), "a");
    }

    #[test]
    fn error_kinds() {
        let operand = EXPECT_OPERAND;
        assert_eq!(err(""), e(1, operand, "end of input"));
        assert_eq!(err("   "), e(4, operand, "end of input"));
        assert_eq!(err("a &"), e(4, operand, "end of input"));
        assert_eq!(err("| a"), e(1, operand, "`|`"));
        assert_eq!(err("a && b"), e(4, operand, "`&`"));
        assert_eq!(err("a # b"), e(3, "`&`, `|` or end of input", "`#`"));
        assert_eq!(err("a b"), e(3, "`&`, `|` or end of input", "`b`"));
        assert_eq!(err("a)"), e(2, "`&`, `|` or end of input", "`)`"));
        assert_eq!(err("(a | b"), e(7, "`&`, `|` or `)`", "end of input"));
        assert_eq!(err("(a b)"), e(4, "`&`, `|` or `)`", "`b`"));
        assert_eq!(err("On(a b)"), e(6, "`,` or `)`", "`b`"));
        assert_eq!(err("On(a,"), e(6, "an argument", "end of input"));
        assert_eq!(err("On(a,)"), e(6, "an argument", "`)`"));
        assert_eq!(err("3x"), e(1, operand, "`3x`"));
        assert_eq!(err("_x"), e(1, operand, "`_x`"));
        assert_eq!(err("On__X"), e(4, "a name after `_`", "`_`"));
        assert_eq!(err("On_ & b"), e(4, "a name after `_`", "`&`"));
        assert_eq!(err("a & On_"), e(8, "a name after `_`", "end of input"));
        assert_eq!(err("a\0"), e(2, "`&`, `|` or end of input", "`\\0`"));
        let msg = parse_formula("a # b").unwrap_err().to_string();
        assert_eq!(
            msg,
            "column 3: expected `&`, `|` or end of input, found `#`"
        );
    }

    #[test]
    fn non_ascii_is_an_error_with_char_columns() {
        let e1 = parse_formula("On(Café,Table)").unwrap_err();
        assert_eq!((e1.offset, e1.column), (6, 7));
        assert_eq!(e1.found, "`é`");
        let e2 = parse_formula("é & a").unwrap_err();
        assert_eq!((e2.column, e2.found.as_str()), (1, "`é`"));
        let e3 = parse_formula("ü\u{a0}& 🦀").unwrap_err();
        assert_eq!(e3.column, 1);
        let e4 = parse_formula("a\u{a0}&\u{2003}🦀").unwrap_err();
        assert_eq!((e4.offset, e4.column, e4.found.as_str()), (7, 5, "`🦀`"));
    }

    #[test]
    fn nesting_limit() {
        let ok = format!("{}a{}", "(".repeat(MAX_NESTING), ")".repeat(MAX_NESTING));
        assert!(parse_formula(&ok).is_ok());
        let too_deep = format!(
            "{}a{}",
            "(".repeat(MAX_NESTING + 1),
            ")".repeat(MAX_NESTING + 1)
        );
        let e = parse_formula(&too_deep).unwrap_err();
        assert_eq!(e.column, MAX_NESTING + 1);
        assert_eq!(e.found, "nesting deeper than 256");
        for deep in [
            "(".repeat(100_000),
            "~".repeat(100_000),
            "~(".repeat(50_000),
        ] {
            assert!(parse_formula(&deep).is_err());
        }
        // The deepest accepted formula goes through every recursive pass.
        let mut text = String::new();
        for i in 0..MAX_NESTING / 2 {
            text += &format!("~(a{i} {} ", if i % 2 == 0 { '&' } else { '|' });
        }
        text += "z";
        text += &")".repeat(MAX_NESTING / 2);
        let f = parse_formula(&text).unwrap();
        assert_eq!(
            parse_formula(&f.to_string()).unwrap().to_string(),
            f.to_string()
        );
        assert_eq!(f.atoms().len(), MAX_NESTING / 2 + 1);
        let _ = f.eval(&mut |_| true);
        let d = f.dnf(crate::DEFAULT_MAX_DNF_TERMS).unwrap();
        assert_eq!(f.eval(&mut |_| false), d.eval(|_| false));
        // Width is not depth.
        let wide = vec!["(a)"; 10_000].join(" & ");
        assert!(matches!(parse_formula(&wide), Ok(Formula::And(v)) if v.len() == 10_000));
    }
}
