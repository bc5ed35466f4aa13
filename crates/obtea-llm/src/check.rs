//! The answer checker (cleaning, then the scenario's syntax and semantic checks) and the
//! feedback it produces: every error with the closest valid name, and cumulative blacklists.
//! Everything quoted from an answer is escaped (no raw control characters) and capped, and
//! the feedback lists a bounded number of errors and blacklist entries, so one huge or hostile
//! answer cannot make the conversation grow without bound.

use crate::clean::clean_answer;
use crate::safe_text::{escape_control, excerpt, MAX_EXCERPT_CHARS};
use obtea_logic::Atom;
use obtea_scenario::{Goal, GoalError, GoalIssue, GoalIssueKind, Scenario};
use serde::Serialize;

/// Most errors listed in one feedback message (the rest are counted).
pub const MAX_LISTED_ERRORS: usize = 20;
/// Most entries kept in each blacklist (the first seen).
pub const MAX_BLACKLIST_ENTRIES: usize = 40;
/// Longest blacklist entry, in characters.
const MAX_ENTRY_CHARS: usize = 120;

/// A checked answer.
#[derive(Clone, Debug)]
pub struct Checked {
    pub raw: String,
    pub cleaned: String,
    pub result: Result<Goal, GoalError>,
}

/// Cleans `raw` and checks it against the scenario.
pub fn check_answer(sc: &Scenario, raw: &str) -> Checked {
    let cleaned = clean_answer(raw);
    let result = sc.parse_goal(&cleaned);
    Checked {
        raw: raw.to_string(),
        cleaned,
        result,
    }
}

/// One error, for feedback and transcripts.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct AnswerError {
    /// `syntax`, `unknown_predicate`, `unknown_object`, `wrong_arity`, `wrong_type`,
    /// `contradiction`, `too_large`, `empty`.
    pub kind: String,
    pub message: String,
    pub suggestion: Option<String>,
}

/// The errors of a failed check, in source order.
/// Every semantic error carries a suggestion: the scenario's "did you mean" when it has one,
/// else the closest valid name of the right kind (containment first, then edit distance).
/// Messages are escaped and capped at [`MAX_EXCERPT_CHARS`].
pub fn answer_errors(sc: &Scenario, cleaned: &str, e: &GoalError) -> Vec<AnswerError> {
    let mut errors = raw_answer_errors(sc, cleaned, e);
    for x in &mut errors {
        x.message = excerpt(&x.message, MAX_EXCERPT_CHARS);
    }
    errors
}

fn raw_answer_errors(sc: &Scenario, cleaned: &str, e: &GoalError) -> Vec<AnswerError> {
    if cleaned.trim().is_empty() {
        return vec![AnswerError {
            kind: "empty".into(),
            message: "the answer contains no formula".into(),
            suggestion: None,
        }];
    }
    match e {
        GoalError::Syntax(p) => vec![AnswerError {
            kind: "syntax".into(),
            message: format!("syntax error at column {}: expected {}, found {}", p.column, p.expected, p.found),
            suggestion: None,
        }],
        GoalError::Semantic(issues) => {
            let atoms = Atoms::of(cleaned);
            issues.iter().map(|i| issue_error(sc, atoms.at(i.offset), i)).collect()
        }
        GoalError::Contradiction => vec![AnswerError {
            kind: "contradiction".into(),
            message: "the formula is contradictory: every alternative requires some literal and its negation".into(),
            suggestion: None,
        }],
        GoalError::NeverTrue(_) => vec![AnswerError { kind: "never_true".into(), message: e.to_string(), suggestion: None }],
        GoalError::TooManyTerms(m) => vec![AnswerError { kind: "too_large".into(), message: m.clone(), suggestion: None }],
        GoalError::LimitReached(l) => vec![AnswerError { kind: "too_large".into(), message: l.to_string(), suggestion: None }],
    }
}

fn issue_error(sc: &Scenario, atom: Option<&Atom>, i: &GoalIssue) -> AnswerError {
    let kind = match i.kind {
        GoalIssueKind::UnknownPredicate { .. } => "unknown_predicate",
        GoalIssueKind::UnknownObject { .. } => "unknown_object",
        GoalIssueKind::WrongArity { .. } => "wrong_arity",
        GoalIssueKind::WrongType { .. } => "wrong_type",
    };
    let mut message = format!("column {}: {}", i.column, i.message);
    let mut suggestion = i.suggestion.clone();
    if suggestion.is_none() {
        suggestion = fallback_suggestion(sc, atom, i);
        if let Some(s) = &suggestion {
            let what = if matches!(i.kind, GoalIssueKind::WrongArity { .. }) {
                "write it as"
            } else {
                "closest valid name"
            };
            message.push_str(&format!(" ({what}: `{s}`)"));
        }
    }
    AnswerError {
        kind: kind.into(),
        message,
        suggestion,
    }
}

/// `atom` is the atom the issue points at (to find which argument slot holds a name).
fn fallback_suggestion(sc: &Scenario, atom: Option<&Atom>, i: &GoalIssue) -> Option<String> {
    let syntax = crate::prompt::Syntax::for_scenario(sc);
    let type_names = |name: &str| -> Vec<String> {
        let slot = atom.and_then(|a| {
            let pid = sc.predicate_id(&a.predicate)?;
            let pos = a.args.iter().position(|x| x == name)?;
            sc.predicates[pid as usize].params.get(pos).copied()
        });
        let types: Vec<u32> = match slot {
            Some(t) => vec![t],
            None => crate::prompt::condition_types(sc),
        };
        let mut v: Vec<String> = Vec::new();
        for t in types {
            for &o in &sc.types[t as usize].objects {
                let n = &sc.objects[o as usize].name;
                if !v.contains(n) {
                    v.push(n.clone());
                }
            }
        }
        v
    };
    match &i.kind {
        GoalIssueKind::UnknownPredicate { name } => {
            nearest(name, sc.predicates.iter().map(|p| p.name.clone()).collect())
        }
        GoalIssueKind::UnknownObject { name } => nearest(name, type_names(name)),
        GoalIssueKind::WrongType { object, .. } => nearest(object, type_names(object)),
        GoalIssueKind::WrongArity { predicate, .. } => {
            let pid = sc.predicate_id(predicate)?;
            let p = &sc.predicates[pid as usize];
            let ph: Vec<String> = p
                .params
                .iter()
                .map(|&t| format!("<{}>", sc.types[t as usize].name))
                .collect();
            let ph: Vec<&str> = ph.iter().map(String::as_str).collect();
            Some(syntax.atom(&p.name, &ph))
        }
    }
}

/// The candidate that contains `name` or is contained in it (case-insensitive; the shortest
/// such), else the one at the smallest edit distance.
fn nearest(name: &str, candidates: Vec<String>) -> Option<String> {
    let l = name.to_ascii_lowercase();
    if l.is_empty() {
        return None;
    }
    let contained = candidates
        .iter()
        .filter(|c| {
            let c = c.to_ascii_lowercase();
            c.contains(&l) || l.contains(&c)
        })
        .min_by_key(|c| (c.len().abs_diff(name.len()), c.len()));
    if let Some(c) = contained {
        return Some(c.clone());
    }
    candidates.into_iter().min_by_key(|c| {
        (
            obtea_scenario::levenshtein(&l, &c.to_ascii_lowercase()),
            c.len(),
        )
    })
}

/// What the model must not write again. Entries accumulate over the rounds of one instruction,
/// without duplicates, in the order they were first seen.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Blacklists {
    /// Answers that did not parse (or were unusable as a whole).
    pub syntax: Vec<String>,
    /// Unknown predicates, and atoms with the wrong number of arguments.
    pub predicate: Vec<String>,
    /// Unknown objects, and atoms with an argument of the wrong type.
    pub object: Vec<String>,
}

impl Blacklists {
    pub fn is_empty(&self) -> bool {
        self.syntax.is_empty() && self.predicate.is_empty() && self.object.is_empty()
    }

    /// Adds what is wrong in one answer (escaped, capped; at most [`MAX_BLACKLIST_ENTRIES`]
    /// per list).
    pub fn add(&mut self, cleaned: &str, e: &GoalError) {
        fn push(v: &mut Vec<String>, s: String) {
            let s = excerpt(&s, MAX_ENTRY_CHARS);
            if !s.is_empty() && v.len() < MAX_BLACKLIST_ENTRIES && !v.contains(&s) {
                v.push(s);
            }
        }
        match e {
            GoalError::Syntax(_)
            | GoalError::Contradiction
            | GoalError::NeverTrue(_)
            | GoalError::TooManyTerms(_)
            | GoalError::LimitReached(_) => {
                let shown = if cleaned.trim().is_empty() {
                    "(empty answer)".to_string()
                } else {
                    cleaned.to_string()
                };
                push(&mut self.syntax, shown)
            }
            GoalError::Semantic(issues) => {
                let atoms = Atoms::of(cleaned);
                for i in issues {
                    let atom = atoms
                        .at(i.offset)
                        .and_then(|a| {
                            cleaned
                                .get(a.span.start..a.span.end)
                                .map(|t| t.trim().to_string())
                        })
                        .unwrap_or_else(|| atom_text_at(cleaned, i.offset));
                    match &i.kind {
                        GoalIssueKind::UnknownPredicate { name } => {
                            push(&mut self.predicate, name.clone())
                        }
                        GoalIssueKind::WrongArity { .. } => push(&mut self.predicate, atom),
                        GoalIssueKind::UnknownObject { name } => {
                            push(&mut self.object, name.clone())
                        }
                        GoalIssueKind::WrongType { .. } => push(&mut self.object, atom),
                    }
                }
            }
        }
    }
}

/// The atoms of an answer by source position (the answer is parsed once per check).
struct Atoms(Vec<Atom>);

impl Atoms {
    fn of(text: &str) -> Atoms {
        let mut atoms: Vec<Atom> = obtea_logic::parse_formula(text)
            .map(|f| f.atoms().into_iter().cloned().collect())
            .unwrap_or_default();
        atoms.sort_by_key(|a| a.span.start);
        Atoms(atoms)
    }

    /// The atom whose source span contains `offset` (issues may point at the atom or at one
    /// of its arguments).
    fn at(&self, offset: usize) -> Option<&Atom> {
        let after = self.0.partition_point(|a| a.span.start <= offset);
        let a = self.0.get(after.checked_sub(1)?)?;
        (offset < a.span.end.max(a.span.start + 1)).then_some(a)
    }
}

/// The literal written at `offset` (up to the next operator or space).
fn atom_text_at(text: &str, offset: usize) -> String {
    let rest = text.get(offset..).unwrap_or("");
    let mut depth = 0i32;
    let mut end = rest.len();
    for (i, c) in rest.char_indices() {
        match c {
            '(' => depth += 1,
            ')' if depth > 0 => {
                depth -= 1;
                if depth == 0 {
                    end = i + 1;
                    break;
                }
            }
            ')' | '&' | '|' | '~' | ' ' | '\t' if depth == 0 => {
                end = i;
                break;
            }
            _ => {}
        }
    }
    rest[..end].trim().to_string()
}

/// The feedback message for a rejected answer: each error (at most [`MAX_LISTED_ERRORS`]),
/// then the cumulative blacklists. The answer is quoted escaped and capped.
pub fn feedback_message(cleaned: &str, errors: &[AnswerError], bl: &Blacklists) -> String {
    let mut m = if cleaned.trim().is_empty() {
        "Your answer contained no goal formula.\n".to_string()
    } else {
        format!(
            "Your answer `{}` is not a valid goal formula.\n",
            excerpt(cleaned, MAX_EXCERPT_CHARS)
        )
    };
    m.push_str("[Errors]\n");
    for e in errors.iter().take(MAX_LISTED_ERRORS) {
        m.push_str(&format!("- {}\n", excerpt(&e.message, MAX_EXCERPT_CHARS)));
    }
    if errors.len() > MAX_LISTED_ERRORS {
        m.push_str(&format!(
            "- … and {} more error(s)\n",
            errors.len() - MAX_LISTED_ERRORS
        ));
    }
    let list = |v: &[String]| {
        if v.is_empty() {
            "(none)".to_string()
        } else {
            escape_control(&v.join(", "))
        }
    };
    m.push_str(&format!("[Syntax Blacklist] {}\n", list(&bl.syntax)));
    m.push_str(&format!("[Predicate Blacklist] {}\n", list(&bl.predicate)));
    m.push_str(&format!("[Object Blacklist] {}\n", list(&bl.object)));
    m.push_str(
        "Do not write anything on the blacklists again. Use only the predicates and objects of the \
         system message, with arguments of the types shown, and the operators &, |, ~. \
         Answer with the corrected goal formula only, on one line.",
    );
    m
}
