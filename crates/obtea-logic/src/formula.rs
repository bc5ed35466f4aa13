//! The goal-formula syntax tree (`Formula`, `Atom`, `Span`) as written, with evaluation,
//! traversal and display.

use std::fmt::{self, Display, Formatter, Write as _};

/// Byte range into the source text.
///
/// Kept on every atom so that later stages (unknown predicate, unreachable atom, …) can point
/// at the exact place in the goal text the user wrote.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    /// 1-based character column of `start`, for messages meant for humans (editors count
    /// characters, not bytes). Never panics: offsets past the end or inside a multi-byte
    /// character count the characters that start before `start`.
    pub fn column(&self, src: &str) -> usize {
        src.char_indices()
            .take_while(|&(i, _)| i < self.start)
            .count()
            + 1
    }
}

/// A ground atom such as `On(Coffee,Table3)`.
///
/// `span` is where the atom was written and takes part in equality (two occurrences of the same
/// fact compare unequal), so compare [`Atom::key`]s when the identity of the fact is meant.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Atom {
    pub predicate: String,
    pub args: Vec<String>,
    pub span: Span,
}

impl Atom {
    /// Canonical text of the fact, independent of which surface syntax was used
    /// (`On_Coffee_Table3` and `On( Coffee , Table3 )` both give `On(Coffee,Table3)`), so it can
    /// be used to look the atom up in a scenario's atom table. A 0-ary atom is just `Foo`.
    pub fn key(&self) -> String {
        self.to_string()
    }
}

impl Display for Atom {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(&self.predicate)?;
        if !self.args.is_empty() {
            f.write_char('(')?;
            for (i, a) in self.args.iter().enumerate() {
                if i > 0 {
                    f.write_char(',')?;
                }
                f.write_str(a)?;
            }
            f.write_char(')')?;
        } else if self.predicate.contains('_') {
            // A bare `On_Nin` reads back in the datasets' form as `On(Nin)`: a 0-ary atom whose
            // name has `_` keeps its parentheses so that it reads back as itself.
            f.write_str("()")?;
        }
        Ok(())
    }
}

/// A goal formula as written (not normalised), so that messages and round trips stay close to
/// the user's text. Use [`crate::to_dnf`] for the planner's view.
///
/// The parser always produces `And`/`Or` with at least two children and never nests an `And`
/// directly in an `And` (or `Or` in `Or`); hand-built formulas may do either. An empty `And` is
/// true and an empty `Or` is false.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Formula {
    Atom(Atom),
    Not(Box<Formula>),
    And(Vec<Formula>),
    Or(Vec<Formula>),
}

impl Formula {
    /// All atom occurrences in source order, duplicates included, so callers can report every
    /// unknown atom with its own span.
    pub fn atoms(&self) -> Vec<&Atom> {
        fn walk<'a>(f: &'a Formula, out: &mut Vec<&'a Atom>) {
            match f {
                Formula::Atom(a) => out.push(a),
                Formula::Not(x) => walk(x, out),
                Formula::And(v) | Formula::Or(v) => v.iter().for_each(|x| walk(x, out)),
            }
        }
        let mut out = Vec::new();
        walk(self, &mut out);
        out
    }

    /// Truth value under an assignment given as a callback, so any state representation
    /// (sets of keys, bitsets of atom indices, …) can be used. Short-circuits: `value` is not
    /// necessarily called for every atom.
    pub fn eval(&self, value: &mut impl FnMut(&Atom) -> bool) -> bool {
        match self {
            Formula::Atom(a) => value(a),
            Formula::Not(x) => !x.eval(value),
            Formula::And(v) => v.iter().all(|x| x.eval(value)),
            Formula::Or(v) => v.iter().any(|x| x.eval(value)),
        }
    }

    /// Rewrites every atom (in source order) keeping the formula's shape, e.g. to resolve
    /// object aliases before planning.
    pub fn map_atoms(self, f: &mut impl FnMut(Atom) -> Atom) -> Formula {
        match self {
            Formula::Atom(a) => Formula::Atom(f(a)),
            Formula::Not(x) => Formula::Not(Box::new(x.map_atoms(f))),
            Formula::And(v) => Formula::And(v.into_iter().map(|x| x.map_atoms(f)).collect()),
            Formula::Or(v) => Formula::Or(v.into_iter().map(|x| x.map_atoms(f)).collect()),
        }
    }

    /// Binding strength used by `Display` to decide on parentheses: `|` 0, `&` 1, others 2.
    /// A one-child `And`/`Or` prints as its child, so it takes the child's precedence.
    fn precedence(&self) -> u8 {
        match self {
            Formula::Or(v) if v.len() == 1 => v[0].precedence(),
            Formula::And(v) if v.len() == 1 => v[0].precedence(),
            Formula::Or(v) if !v.is_empty() => 0,
            Formula::And(v) if !v.is_empty() => 1,
            _ => 2,
        }
    }

    fn fmt_prec(&self, f: &mut Formatter<'_>, min: u8) -> fmt::Result {
        let (children, op, child_min) = match self {
            Formula::Atom(a) => return Display::fmt(a, f),
            Formula::Not(x) => {
                f.write_char('~')?;
                return x.fmt_prec(f, 2);
            }
            Formula::And(v) => (v, " & ", 1),
            Formula::Or(v) => (v, " | ", 0),
        };
        match children.as_slice() {
            // No textual form exists for true/false; `()` at least makes the oddity visible.
            [] => f.write_str("()"),
            [only] => only.fmt_prec(f, min),
            _ => {
                let parens = self.precedence() < min;
                if parens {
                    f.write_char('(')?;
                }
                for (i, c) in children.iter().enumerate() {
                    if i > 0 {
                        f.write_str(op)?;
                    }
                    c.fmt_prec(f, child_min)?;
                }
                if parens {
                    f.write_char(')')?;
                }
                Ok(())
            }
        }
    }
}

/// Canonical text: atoms as `Pred(a,b)`, operators `~`, `&`, `|` and only the parentheses that
/// precedence requires. Parsing the output gives back an equal formula (modulo spans) for every
/// formula the parser produces; one-child and empty `And`/`Or` have no exact textual form.
impl Display for Formula {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        self.fmt_prec(f, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atom(p: &str) -> Formula {
        Formula::Atom(Atom {
            predicate: p.into(),
            args: vec![],
            span: Span::default(),
        })
    }

    #[test]
    fn column_counts_chars_and_never_panics() {
        let s = "aé b";
        assert_eq!(Span { start: 0, end: 0 }.column(s), 1);
        assert_eq!(Span { start: 3, end: 3 }.column(s), 3);
        assert_eq!(Span { start: 2, end: 2 }.column(s), 3); // inside `é`
        assert_eq!(Span { start: 99, end: 99 }.column(s), 5);
        assert_eq!(Span::default().column(""), 1);
    }

    #[test]
    fn display_of_hand_built_shapes() {
        let f = Formula::And(vec![
            Formula::And(vec![atom("a"), atom("b")]),
            Formula::Or(vec![atom("c")]),
            Formula::Not(Box::new(Formula::Or(vec![atom("d"), atom("e")]))),
            Formula::Or(vec![]),
        ]);
        assert_eq!(f.to_string(), "a & b & c & ~(d | e) & ()");
        assert!(Formula::And(vec![]).eval(&mut |_| false));
        assert!(!Formula::Or(vec![]).eval(&mut |_| true));
    }
}
