//! The small literal syntax of scenario files: `~On(x, *)`, `Holding(Nothing)`, `Turn(x: Appliance, On)`.
//! Offsets are byte offsets into the string, so diagnostics can point inside it.

/// One argument of a literal pattern or signature.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum PatternArg {
    /// A name: a variable of the action, or an object.
    Name { name: String, offset: usize },
    /// `name: Type` — only in signatures.
    Typed {
        name: String,
        ty: String,
        offset: usize,
        ty_offset: usize,
    },
    /// `*`: every object of the parameter's type (deletions only).
    Any { offset: usize },
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Pattern {
    pub positive: bool,
    pub predicate: String,
    pub predicate_offset: usize,
    pub args: Vec<PatternArg>,
}

/// Parses `~? Name ( '(' arg (',' arg)* ')' )?`. Errors carry the byte offset they refer to.
pub(crate) fn parse_pattern(text: &str) -> Result<Pattern, (usize, String)> {
    let mut p = Cursor { text, pos: 0 };
    p.ws();
    let positive = !(p.eat('~') || p.eat('!'));
    p.ws();
    let predicate_offset = p.pos;
    let predicate = p.ident().ok_or_else(|| {
        (
            p.pos,
            format!("expected a predicate name, found {}", p.found()),
        )
    })?;
    p.ws();
    let mut args = Vec::new();
    if p.eat('(') {
        p.ws();
        if !p.eat(')') {
            loop {
                p.ws();
                let offset = p.pos;
                if p.eat('*') {
                    args.push(PatternArg::Any { offset });
                } else {
                    let name = p.ident().ok_or_else(|| {
                        (
                            p.pos,
                            format!("expected an argument name or `*`, found {}", p.found()),
                        )
                    })?;
                    p.ws();
                    if p.eat(':') {
                        p.ws();
                        let ty_offset = p.pos;
                        let ty = p.ident().ok_or_else(|| {
                            (p.pos, format!("expected a type name, found {}", p.found()))
                        })?;
                        args.push(PatternArg::Typed {
                            name,
                            ty,
                            offset,
                            ty_offset,
                        });
                    } else {
                        args.push(PatternArg::Name { name, offset });
                    }
                }
                p.ws();
                if p.eat(')') {
                    break;
                }
                if !p.eat(',') {
                    return Err((p.pos, format!("expected `,` or `)`, found {}", p.found())));
                }
            }
        }
    }
    p.ws();
    if p.pos < text.len() {
        return Err((p.pos, format!("unexpected {} after the literal", p.found())));
    }
    Ok(Pattern {
        positive,
        predicate,
        predicate_offset,
        args,
    })
}

struct Cursor<'a> {
    text: &'a str,
    pos: usize,
}

impl Cursor<'_> {
    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }
    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(c) {
            self.pos += c.len_utf8();
            true
        } else {
            false
        }
    }
    fn ws(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += self.peek().map_or(0, char::len_utf8);
        }
    }
    fn ident(&mut self) -> Option<String> {
        let start = self.pos;
        match self.peek() {
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
            _ => return None,
        }
        while self
            .peek()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            self.pos += 1;
        }
        Some(self.text[start..self.pos].to_string())
    }
    fn found(&self) -> String {
        match self.peek() {
            None => "end of text".into(),
            Some(c) => format!("`{c}`"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_patterns_and_signatures() {
        let p = parse_pattern(" ~On(x, *) ").unwrap();
        assert!(!p.positive);
        assert_eq!(p.predicate, "On");
        assert_eq!(p.args.len(), 2);
        assert!(matches!(p.args[1], PatternArg::Any { offset: 8 }));
        let s = parse_pattern("Turn(x: Appliance, On)").unwrap();
        assert!(matches!(&s.args[0], PatternArg::Typed { ty, .. } if ty == "Appliance"));
        assert_eq!(parse_pattern("Wait").unwrap().args, vec![]);
        assert_eq!(parse_pattern("Wait()").unwrap().args, vec![]);
    }

    #[test]
    fn reports_offsets() {
        assert_eq!(parse_pattern("On(x,,y)").unwrap_err().0, 5);
        assert_eq!(parse_pattern("On(x").unwrap_err().0, 4);
        assert_eq!(parse_pattern("").unwrap_err().0, 0);
        assert!(parse_pattern("On(x) & B").is_err());
        assert!(parse_pattern("Ön").is_err());
    }
}
