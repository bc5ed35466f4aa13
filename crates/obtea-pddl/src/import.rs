//! A domain + problem as an obtea [`Scenario`] and its goal: the vocabulary ([`Objects`]), the
//! reachable ground actions ([`crate::ground`]) and the PDDL goal, checked against the scenario
//! with errors located in the problem file. The scenario holds only the atoms that matter
//! (initial, of a reachable ground action, or the goal's; `ScenarioBuilder::hold_named_atoms`),
//! never every type-correct grounding of every predicate.
//!
//! This is the one place the goal of an imported problem is set: the scenario's `default_goal`
//! is the goal's text, and [`Imported::goal`] is that goal checked; the CLI and the Python
//! binding take both from here.

use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::ground::{ground, GroundStats};
use crate::objects::Objects;
use crate::parse::{parse_domain, parse_problem};
use crate::reach::GroundOptions;
use obtea_logic::{Atom, Formula, Span};
use obtea_scenario::{BuildIssue, Goal, GoalError, GroundingLimits, Scenario, ScenarioBuilder};
use std::path::Path;

/// A scenario imported from PDDL with the problem's goal, checked against it.
pub struct Imported {
    /// Its `default_goal` is `goal.text`.
    pub scenario: Scenario,
    pub goal: Goal,
    pub stats: GroundStats,
}

/// Grounds with [`GroundOptions::default`].
pub fn to_scenario(d: &Domain, pr: &Problem) -> Result<Imported, PddlError> {
    to_scenario_with(d, pr, &GroundOptions::default())
}

/// Grounds a domain and problem into a scenario whose default goal is the problem's goal.
pub fn to_scenario_with(
    d: &Domain,
    pr: &Problem,
    opt: &GroundOptions,
) -> Result<Imported, PddlError> {
    if pr.domain.is_empty() {
        return Err(PddlError::in_file(
            K::Invalid,
            &pr.file,
            format!(
                "the problem has no `(:domain …)`: name its domain (`(:domain {})`)",
                d.name
            ),
        ));
    }
    if pr.domain != d.name {
        return Err(PddlError::at(
            K::Invalid,
            &pr.file,
            &pr.domain_loc,
            format!(
                "the problem is for domain `{}`, not `{}`",
                pr.domain, d.name
            ),
        ));
    }
    let objs = Objects::new(d, pr)?;
    check_values(d, pr, &objs)?;
    let mut grounded = ground(d, pr, &objs, opt)?;
    let formula = match grounded.goal.take() {
        Some(f) => f,
        None => goal_formula(&pr.goal, &objs, &pr.file)?,
    };
    // A goal whose DNF is over the cap is planned as a formula at import (`native.rs`).
    let big_goal = opt.plan_at_import
        && matches!(
            formula.dnf(opt.max_dnf_terms),
            Err(obtea_logic::DnfError::TooManyTerms { .. })
        );
    if let (false, Some(n)) = (opt.plan_at_import, grounded.natives.first()) {
        return Err(PddlError::in_file(
            K::Unsupported,
            &pr.file,
            format!(
                "`{}` (and {} more ground actions) has too many cases of conditional effects to compile; such a task is planned at import, for the problem's goal from its initial state only",
                n.name,
                grounded.natives.len() - 1
            ),
        ));
    }
    let (actions, formula) = if grounded.natives.is_empty() && !big_goal {
        (std::mem::take(&mut grounded.specs), formula)
    } else {
        let (specs, reached) =
            crate::native::plan_steps(&mut grounded, &objs, &formula, big_goal, opt, &pr.file)?;
        (specs, reached.unwrap_or(formula))
    };
    let stats = grounded.stats;
    let mut b = ScenarioBuilder::new(&pr.name);
    // Only the atoms that matter are held: the initial ones, those of the reachable ground
    // actions, and the goal's. Any other type-correct atom is never true, which the goal
    // checker answers without an id for it; so the atom limit bounds these, not every
    // grounding of every predicate.
    let goal_atoms: Vec<String> = formula.atoms().iter().map(|a| a.key()).collect();
    b.hold_named_atoms(&refs(&goal_atoms));
    b.limits(GroundingLimits {
        max_atoms: opt.max_atoms,
        max_ground_actions: opt.max_ground_actions,
        deadline: opt.deadline,
        ..Default::default()
    });
    let mut description = format!("PDDL domain `{}`, problem `{}`", d.name, pr.name);
    if big_goal {
        description.push_str(&format!(
            "; the goal's DNF has more than {} terms, so it was planned as a formula at import and the goal here is the conjunction the optimal plan reaches, which implies it",
            opt.max_dnf_terms
        ));
    } else if stats.conditional_actions > 0 {
        description.push_str(&format!(
            "; {} ground actions kept with their conditional effects, so only the steps of the optimal plan for the problem's goal from its initial state (planned at import)",
            stats.conditional_actions
        ));
    }
    b.description(&description);
    for (t, members) in &objs.members {
        let names: Vec<&str> = members
            .iter()
            .map(|&o| objs.names[o as usize].as_str())
            .collect();
        b.add_type(t, &names);
    }
    // `(either …)` parameter types of predicates become types of their own.
    let mut either_types: Vec<String> = Vec::new();
    for p in &d.predicates {
        for x in p.params.iter().filter(|x| x.ty.len() > 1) {
            let name = Objects::type_name(&x.ty);
            if !either_types.contains(&name) {
                let names: Vec<&str> = objs
                    .domain(&x.ty)
                    .into_iter()
                    .map(|o| objs.names[o as usize].as_str())
                    .collect();
                b.add_type(&name, &names);
                either_types.push(name);
            }
        }
        let tys: Vec<String> = p.params.iter().map(|x| Objects::type_name(&x.ty)).collect();
        b.add_predicate(&p.name, &tys.iter().map(String::as_str).collect::<Vec<_>>());
    }
    for a in &actions {
        b.add_action(&a.name, &refs(&a.pre), &refs(&a.add), &refs(&a.del), a.cost);
    }
    let init: Vec<String> = pr
        .init
        .iter()
        .map(|a| {
            ground_name(
                &a.predicate,
                &a.args.iter().map(Term::name).collect::<Vec<_>>(),
            )
        })
        .collect();
    b.initial(&refs(&init));
    let mut scenario = b.finish().map_err(|e| {
        let limit = e.issues.iter().any(|i| matches!(i, BuildIssue::Limit(_)));
        let kind = if limit { K::Limit } else { K::Invalid };
        PddlError::in_file(kind, &pr.file, e.to_string())
    })?;
    let text = formula.to_string();
    let goal = scenario
        .goal_from_formula(&text, formula, opt.max_dnf_terms)
        .map_err(|e| {
            let kind = match e {
                // Too many DNF terms is a property of the goal (exit 3, as for `--goal`);
                // only running out of time or memory while expanding is a limit.
                GoalError::LimitReached(_) => K::Limit,
                _ => K::Invalid,
            };
            PddlError::at(kind, &pr.file, &pr.goal_loc, format!("the goal: {e}"))
        })?;
    if stats.planned_at_import {
        scenario.planned_only_for = Some(text.clone());
    }
    scenario.default_goal = Some(text);
    Ok(Imported {
        scenario,
        goal,
        stats,
    })
}

/// Every `(= (f a …) N)` of `:init` names a declared function with its number of arguments,
/// over declared objects: a misspelt one would otherwise be silently unused.
fn check_values(d: &Domain, pr: &Problem, objs: &Objects) -> Result<(), PddlError> {
    let mut values: Vec<_> = pr.values.iter().collect();
    // The first offending line is reported, whatever the map's order.
    values.sort_by_key(|(_, v)| (v.loc.line, v.loc.col));
    for ((f, args), v) in values {
        let message = match d.functions.get(f) {
            None => format!("`{f}` is not a declared function (see the domain's :functions)"),
            Some(&n) if n != args.len() => {
                format!("`{f}` takes {n} argument(s), not {}", args.len())
            }
            Some(_) => match args.iter().find(|a| !objs.index.contains_key(*a)) {
                Some(a) => format!("unknown object `{a}` in a value of `{f}`"),
                None => continue,
            },
        };
        return Err(PddlError::at(K::Invalid, &pr.file, &v.loc, message));
    }
    Ok(())
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// The PDDL goal as an obtea formula; each atom is checked (predicate, arity, objects, types)
/// where the problem file writes it.
fn goal_formula(c: &Cond, objs: &Objects, file: &str) -> Result<Formula, PddlError> {
    let all = |v: &[Cond]| -> Result<Vec<Formula>, PddlError> {
        v.iter().map(|x| goal_formula(x, objs, file)).collect()
    };
    Ok(match c {
        Cond::Atom(a) => {
            let ids = objs.check_atom(a, file)?;
            if let Some(Term::Var(x)) = a.args.iter().find(|t| matches!(t, Term::Var(_))) {
                return Err(PddlError::at(
                    K::Invalid,
                    file,
                    &a.loc,
                    format!("variable `{x}` in the goal"),
                ));
            }
            let ids: Vec<_> = ids.into_iter().flatten().collect();
            if let Some(m) = objs.type_error(&a.predicate, &ids) {
                return Err(PddlError::at(K::Invalid, file, &a.loc, m));
            }
            Formula::Atom(Atom {
                predicate: a.predicate.clone(),
                args: a.args.iter().map(|t| t.name().to_string()).collect(),
                span: Span::default(),
            })
        }
        Cond::Not(x) => Formula::Not(Box::new(goal_formula(x, objs, file)?)),
        Cond::And(v) => Formula::And(all(v)?),
        Cond::Or(v) => Formula::Or(all(v)?),
        Cond::Eq(_, _, loc) => {
            return Err(PddlError::at(
                K::Unsupported,
                file,
                loc,
                "`=` in the goal is not supported",
            ))
        }
        // Grounded before (`ground::needs_grounding`).
        Cond::Imply(..) | Cond::Forall(..) | Cond::Exists(..) => {
            return Err(PddlError::in_file(
                K::Invalid,
                file,
                "internal: a quantified goal reached the literal goal conversion",
            ))
        }
    })
}

/// Reads both files and grounds them with `opt`.
pub fn from_files_with(
    domain: &Path,
    problem: &Path,
    opt: &GroundOptions,
) -> Result<Imported, PddlError> {
    let read = |p: &Path| std::fs::read_to_string(p).map_err(|e| PddlError::io(p, &e));
    let d = parse_domain(&domain.display().to_string(), &read(domain)?)?;
    let p = parse_problem(&problem.display().to_string(), &read(problem)?)?;
    to_scenario_with(&d, &p, opt)
}

/// Reads both files and grounds them with the default limits.
pub fn from_files(domain: &Path, problem: &Path) -> Result<Imported, PddlError> {
    from_files_with(domain, problem, &GroundOptions::default())
}
