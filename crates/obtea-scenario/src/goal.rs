//! Goal formulas checked against a scenario: syntax (obtea-logic's parser), then semantics (known
//! predicate and objects, arity, argument types), then DNF over atom ids. This is the checker the
//! LLM loop uses, so every issue names what is wrong and the closest valid name.

use crate::model::*;
use crate::suggest::closest;
use obtea_logic::{
    echo, excerpt, Atom, Dnf, DnfError, DnfLimits, Formula, ParseError, MAX_ECHO_CHARS,
};

/// What is wrong with one atom of a goal.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GoalIssueKind {
    UnknownPredicate {
        name: String,
    },
    UnknownObject {
        name: String,
    },
    WrongArity {
        predicate: String,
        expected: usize,
        found: usize,
    },
    WrongType {
        predicate: String,
        position: usize,
        object: String,
        expected_type: String,
    },
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct GoalIssue {
    /// Byte offset into the goal text.
    pub offset: usize,
    /// 1-based character column in the goal text.
    pub column: usize,
    pub kind: GoalIssueKind,
    pub message: String,
    pub suggestion: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GoalError {
    #[error("goal syntax error at {0}")]
    Syntax(ParseError),
    #[error("{}", .0.iter().map(|i| format!("column {}: {}", i.column, i.message)).collect::<Vec<_>>().join("; "))]
    Semantic(Vec<GoalIssue>),
    #[error("the goal is contradictory: every disjunct requires some p and ~p")]
    Contradiction,
    /// Every disjunct needs an atom the scenario does not hold, which no state it can reach
    /// has: the atom is type-correct, but not in the initial state and no action adds it
    /// ([`Scenario::is_never_true`]). Carries the first few of those atoms' names.
    #[error("the goal can never be true: every disjunct needs an atom that is never true (it is not in the initial state and no action adds it): {}", .0.iter().map(|a| format!("`{}`", echo(a))).collect::<Vec<_>>().join(", "))]
    NeverTrue(Vec<String>),
    /// The DNF has more terms than the term cap (the goal is too large to plan for).
    #[error("{0}")]
    TooManyTerms(String),
    /// The DNF expansion ran out of time or memory ([`DnfError::DeadlineReached`],
    /// [`DnfError::TooManyLiterals`]): a resource limit, not a defect of the goal.
    #[error("{0}")]
    LimitReached(DnfError),
}

/// Where a goal error points in the goal text, and what it says there.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Located {
    /// Byte offset into the goal text.
    pub offset: usize,
    /// 1-based character column.
    pub column: usize,
    pub message: String,
}

impl GoalError {
    /// True when a resource limit (deadline, memory) stopped the DNF expansion.
    pub fn is_limit(&self) -> bool {
        matches!(self, GoalError::LimitReached(_))
    }

    /// Every problem with its position; a contradictory or too large goal points at column 1.
    pub fn located(&self) -> Vec<Located> {
        match self {
            GoalError::Semantic(v) => v
                .iter()
                .map(|i| Located {
                    offset: i.offset,
                    column: i.column,
                    message: i.message.clone(),
                })
                .collect(),
            GoalError::Syntax(p) => vec![Located {
                offset: p.offset,
                column: p.column,
                message: format!("syntax error: expected {}, found {}", p.expected, p.found),
            }],
            other => vec![Located {
                offset: 0,
                column: 1,
                message: other.to_string(),
            }],
        }
    }

    /// The report the CLI prints and the Python module raises: a headline naming `source`,
    /// then each syntax or semantic problem as `source:1:COL: message` over the goal text
    /// with a caret under the column. The goal text is quoted as an [`excerpt`] around the
    /// column (control characters escaped, at most [`MAX_ECHO_CHARS`] characters), so a
    /// hostile or huge goal cannot drive the terminal or flood the output.
    pub fn report(&self, source: &str, text: &str) -> String {
        let source = echo(source);
        let mut m = match self {
            GoalError::Syntax(_) => format!("invalid goal formula ({source})"),
            GoalError::Semantic(_) => {
                format!("goal names things the scenario does not have ({source})")
            }
            other => return format!("unusable goal ({source}): {other}"),
        };
        for l in self.located() {
            let quoted = excerpt(text, l.column, MAX_ECHO_CHARS);
            let pad = " ".repeat(quoted.caret.saturating_sub(1));
            m.push_str(&format!(
                "\n  {source}:1:{}: {}\n    {}\n    {pad}^",
                l.column, l.message, quoted.text
            ));
        }
        m
    }
}

/// A checked goal: its formula (aliases resolved) and its DNF over atom ids. Each DNF term is a
/// sub-goal.
#[derive(Clone, Debug)]
pub struct Goal {
    pub text: String,
    pub formula: Formula,
    pub dnf: Dnf<AtomId>,
}

impl Goal {
    /// The sub-goals as conditions.
    pub fn subgoals(&self, n_atoms: usize) -> Vec<Condition> {
        self.dnf
            .terms
            .iter()
            .map(|t| Condition::from_literals(n_atoms, t))
            .collect()
    }
}

impl Scenario {
    /// Parses and checks a goal within the default [`DnfLimits`].
    pub fn parse_goal(&self, text: &str) -> Result<Goal, GoalError> {
        self.parse_goal_with_limits(text, &DnfLimits::default())
    }

    /// Parses and checks a goal with a DNF term cap (default literal bound, no deadline).
    pub fn parse_goal_with_cap(&self, text: &str, max_terms: usize) -> Result<Goal, GoalError> {
        self.parse_goal_with_limits(text, &DnfLimits::terms(max_terms))
    }

    /// Parses and checks a goal, expanding its DNF within `limits`.
    pub fn parse_goal_with_limits(
        &self,
        text: &str,
        limits: &DnfLimits,
    ) -> Result<Goal, GoalError> {
        let formula = obtea_logic::parse_formula(text).map_err(GoalError::Syntax)?;
        self.goal_from_formula_with_limits(text, formula, limits)
    }

    /// Checks an already parsed goal (e.g. a PDDL goal) with a DNF term cap.
    pub fn goal_from_formula(
        &self,
        text: &str,
        formula: Formula,
        max_terms: usize,
    ) -> Result<Goal, GoalError> {
        self.goal_from_formula_with_limits(text, formula, &DnfLimits::terms(max_terms))
    }

    /// Checks an already parsed goal, expanding its DNF within `limits`.
    pub fn goal_from_formula_with_limits(
        &self,
        text: &str,
        formula: Formula,
        limits: &DnfLimits,
    ) -> Result<Goal, GoalError> {
        let issues = self.check_formula(text, &formula);
        if !issues.is_empty() {
            return Err(GoalError::Semantic(issues));
        }
        let formula = formula.map_atoms(&mut |a| self.resolve_aliases(a));
        let dnf = to_atom_dnf(self, &formula, limits)?;
        Ok(Goal {
            text: text.to_string(),
            formula,
            dnf,
        })
    }

    fn resolve_aliases(&self, mut a: Atom) -> Atom {
        for arg in &mut a.args {
            if let Some(id) = self.object_id(arg) {
                *arg = self.objects[id as usize].name.clone();
            }
        }
        a
    }

    /// Every semantic issue of a parsed formula, in source order.
    pub fn check_formula(&self, text: &str, formula: &Formula) -> Vec<GoalIssue> {
        let mut issues = Vec::new();
        for atom in formula.atoms() {
            self.check_atom(text, atom, &mut issues);
        }
        issues
    }

    fn check_atom(&self, text: &str, atom: &Atom, issues: &mut Vec<GoalIssue>) {
        let arg_offsets = argument_offsets(text, atom);
        let mut push_at =
            |offset: usize, kind: GoalIssueKind, message: String, suggestion: Option<String>| {
                let message = match &suggestion {
                    Some(s) => format!("{message} (did you mean `{s}`?)"),
                    None => message,
                };
                // Names in a formula built in code (PDDL import) may hold anything.
                let message = excerpt(&message, 1, 2 * MAX_ECHO_CHARS).text;
                let column = text.get(..offset).map_or(1, |p| p.chars().count() + 1);
                issues.push(GoalIssue {
                    offset,
                    column,
                    kind,
                    message,
                    suggestion,
                });
            };
        let offset = atom.span.start;
        let mut push = |kind, message, suggestion| push_at(offset, kind, message, suggestion);
        let Some(pid) = self.predicate_id(&atom.predicate) else {
            let names: Vec<&String> = self.predicates.iter().map(|p| &p.name).collect();
            let s = closest(&atom.predicate, names).cloned();
            push(
                GoalIssueKind::UnknownPredicate {
                    name: atom.predicate.clone(),
                },
                format!("unknown predicate `{}` in `{}`", atom.predicate, atom.key()),
                s,
            );
            return;
        };
        let pred = &self.predicates[pid as usize];
        if pred.params.len() != atom.args.len() {
            let sig = format!(
                "{}({})",
                pred.name,
                pred.params
                    .iter()
                    .map(|&t| self.types[t as usize].name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            push(
                GoalIssueKind::WrongArity {
                    predicate: pred.name.clone(),
                    expected: pred.params.len(),
                    found: atom.args.len(),
                },
                format!(
                    "`{}` takes {} argument(s) ({sig}), found {} in `{}`",
                    pred.name,
                    pred.params.len(),
                    atom.args.len(),
                    atom.key()
                ),
                None,
            );
            return;
        }
        for (i, arg) in atom.args.iter().enumerate() {
            let ty = &self.types[pred.params[i] as usize];
            let at = arg_offsets.get(i).copied().unwrap_or(atom.span.start);
            // The suggestion for a bad argument: the closest object of the right type.
            let nearest_of_type = || {
                closest(
                    arg,
                    ty.objects.iter().map(|&o| &self.objects[o as usize].name),
                )
                .cloned()
            };
            match self.object_id(arg) {
                None => {
                    let s = nearest_of_type();
                    push_at(
                        at,
                        GoalIssueKind::UnknownObject { name: arg.clone() },
                        format!("unknown object `{arg}` in `{}`", atom.key()),
                        s,
                    );
                }
                Some(o) if !ty.objects.contains(&o) => {
                    let s = nearest_of_type();
                    push_at(
                        at,
                        GoalIssueKind::WrongType {
                            predicate: pred.name.clone(),
                            position: i + 1,
                            object: arg.clone(),
                            expected_type: ty.name.clone(),
                        },
                        format!(
                            "argument {} of `{}` must be of type `{}`; `{arg}` is not (in `{}`)",
                            i + 1,
                            pred.name,
                            ty.name,
                            atom.key()
                        ),
                        s,
                    );
                }
                Some(_) => {}
            }
        }
    }
}

/// Byte offsets of an atom's arguments in the goal text, for both literal forms; empty if the
/// text does not match the atom (e.g. a formula built in code).
fn argument_offsets(text: &str, atom: &Atom) -> Vec<usize> {
    let Some(src) = text.get(atom.span.start..atom.span.end) else {
        return vec![];
    };
    let base = atom.span.start;
    let mut out = Vec::new();
    if let Some(open) = src.find('(') {
        let mut pos = open + 1;
        for part in src[open + 1..].trim_end_matches(')').split(',') {
            let lead = part.len() - part.trim_start().len();
            out.push(base + pos + lead);
            pos += part.len() + 1;
        }
    } else {
        let mut pos = 0;
        for (k, part) in src.split('_').enumerate() {
            if k > 0 {
                out.push(base + pos);
            }
            pos += part.len() + 1;
        }
    }
    out
}

/// A goal atom as the DNF sees it: a held atom, or one the scenario does not hold. Every
/// unheld (never-true) atom is the same key: replacing several always-false atoms by one
/// variable and then setting it false gives the same truth function as setting each false.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Key {
    Held(AtomId),
    NeverTrue,
}

/// Most never-true atoms a [`GoalError::NeverTrue`] names.
const MAX_NEVER_NAMED: usize = 8;

/// DNF over atom ids. The formula is already checked, so every atom resolves to a held atom or
/// a never-true one (only in a scenario that does not hold every atom); an atom that does
/// neither is reported as a semantic issue rather than trusted. Never-true atoms are then set
/// false: a term needing one is dropped, a negated one is dropped from its term.
fn to_atom_dnf(sc: &Scenario, f: &Formula, limits: &DnfLimits) -> Result<Dnf<AtomId>, GoalError> {
    let mut never: Vec<String> = Vec::new();
    let lookup = |a: &Atom| -> Result<Key, GoalError> {
        let resolved = sc.predicate_id(&a.predicate).and_then(|p| {
            let args: Option<Vec<ObjectId>> = a.args.iter().map(|x| sc.object_id(x)).collect();
            args.map(|args| (p, args))
        });
        if let Some((p, args)) = resolved {
            if let Some(id) = sc.atom_id(p, &args) {
                return Ok(Key::Held(id));
            }
            if sc.is_never_true(p, &args) {
                let key = a.key();
                // A few names say why; a huge goal must not make a huge message.
                if never.len() < MAX_NEVER_NAMED && !never.contains(&key) {
                    never.push(key);
                }
                return Ok(Key::NeverTrue);
            }
        }
        Err(GoalError::Semantic(
            sc.check_formula("", &Formula::Atom(a.clone())),
        ))
    };
    let dnf = obtea_logic::to_dnf_limited(f, lookup, limits)?.map_err(|e| match e {
        DnfError::TooManyTerms { .. } => GoalError::TooManyTerms(e.to_string()),
        other => GoalError::LimitReached(other),
    })?;
    if dnf.is_contradiction() {
        return Err(GoalError::Contradiction);
    }
    let dnf = drop_never_true(dnf);
    if dnf.is_contradiction() {
        return Err(GoalError::NeverTrue(never));
    }
    Ok(dnf)
}

/// Sets the never-true key false in a simplified DNF and keeps it simplified. Only a term that
/// lost a `~NeverTrue` can now equal or be contained in another term (an unchanged term inside
/// a shortened one was inside it before), so only those are tested for absorption; order is kept.
fn drop_never_true(dnf: Dnf<Key>) -> Dnf<AtomId> {
    let mut shortened: Vec<bool> = Vec::new();
    let mut terms: Vec<Vec<Literal>> = Vec::new();
    for term in dnf.terms {
        if term.iter().any(|l| l.atom == Key::NeverTrue && l.positive) {
            continue;
        }
        let before = term.len();
        let kept: Vec<Literal> = term
            .into_iter()
            .filter_map(|l| match l.atom {
                Key::Held(atom) => Some(Literal {
                    atom,
                    positive: l.positive,
                }),
                Key::NeverTrue => None,
            })
            .collect();
        shortened.push(kept.len() < before);
        terms.push(kept);
    }
    let contains = |big: &[Literal], small: &[Literal]| small.iter().all(|l| big.contains(l));
    let mut alive = vec![true; terms.len()];
    for i in (0..terms.len()).filter(|&i| shortened[i]) {
        if !alive[i] {
            continue;
        }
        for j in 0..terms.len() {
            if j != i && alive[j] && contains(&terms[j], &terms[i]) {
                // Equal terms: the first one stays.
                if terms[j].len() == terms[i].len() && j < i {
                    alive[i] = false;
                    break;
                }
                alive[j] = false;
            }
        }
    }
    let terms = terms
        .into_iter()
        .zip(alive)
        .filter_map(|(t, keep)| keep.then_some(t))
        .collect();
    Dnf { terms }
}
