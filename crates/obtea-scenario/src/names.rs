//! The one rule for names of types, objects and predicates, shared by the TOML loader and by
//! builders that take names from code (Python's `Scenario.build`): a name that breaks it (empty,
//! a space, `*`, `,`, a control character) would be unreadable in a goal formula or an export.

/// What a name names; predicates have a stricter rule than the others.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameKind {
    Type,
    Object,
    Predicate,
}

impl NameKind {
    fn noun(self) -> &'static str {
        match self {
            NameKind::Type => "type",
            NameKind::Object => "object",
            NameKind::Predicate => "predicate",
        }
    }
}

/// Letters, digits, `_` and `-`, starting with a letter.
fn is_identifier(s: &str) -> bool {
    let mut cs = s.chars();
    cs.next().is_some_and(|c| c.is_ascii_alphabetic())
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// Why `name` is not a valid name of this kind (`None` when it is). The name is quoted
/// escaped, so a control character in it never reaches a terminal.
pub fn name_error(kind: NameKind, name: &str) -> Option<String> {
    let shown = obtea_logic::echo(name);
    match kind {
        NameKind::Predicate if !is_identifier(name) || name.contains('_') => Some(format!(
            "`{shown}` is not a valid predicate name (letters and digits, no `_`: the dataset form `On_Coffee_Table3` splits on `_`)"
        )),
        NameKind::Type | NameKind::Object if !is_identifier(name) => Some(format!(
            "`{shown}` is not a valid {} name (letters, digits, `_`, `-`; starting with a letter)",
            kind.noun()
        )),
        _ => None,
    }
}
