//! A scenario as PDDL: one parameterless action per ground action.

use obtea_logic::Dnf;
use obtea_scenario::{AtomId, Literal, Scenario};
use std::collections::HashSet;
use std::fmt::Write as _;

/// Valid, case-insensitively unique PDDL names for a scenario's predicates, objects and ground
/// actions: characters outside `[A-Za-z0-9_-]` become `_`, a leading non-letter gets an `x`, and
/// a later name equal to an earlier one of any kind (ignoring case) gets `_2`, `_3`, … Returned as
/// (predicates, objects, actions), indexed like the scenario's vectors.
pub fn pddl_names(sc: &Scenario) -> (Vec<String>, Vec<String>, Vec<String>) {
    // Trailing characters that would become `_` are dropped (unless that leaves nothing).
    fn mangle(s: &str) -> String {
        let t = s.trim_end_matches(|c: char| !(c.is_ascii_alphanumeric() || c == '-'));
        identifier(if t.is_empty() { s } else { t })
    }
    let uniq = |names: Vec<String>, used: &mut HashSet<String>| -> Vec<String> {
        names
            .into_iter()
            .map(|n| {
                let base = mangle(&n);
                let mut id = base.clone();
                let mut k = 2;
                while used.contains(&id.to_ascii_lowercase()) {
                    id = format!("{base}_{k}");
                    k += 1;
                }
                used.insert(id.to_ascii_lowercase());
                id
            })
            .collect()
    };
    let reserved = [
        "and",
        "or",
        "not",
        "imply",
        "exists",
        "forall",
        "when",
        "preference",
        "either",
        "object",
        "number",
        "total-cost",
        "increase",
        "decrease",
        "assign",
        "scale-up",
        "scale-down",
        "minimize",
        "maximize",
        "define",
        "domain",
        "problem",
    ];
    // One name space for all three: PDDL allows a predicate and an object of the same name, but
    // some readers (unified-planning) do not.
    let mut used: HashSet<String> = reserved.iter().map(|s| s.to_string()).collect();
    let preds = uniq(
        sc.predicates.iter().map(|p| p.name.clone()).collect(),
        &mut used,
    );
    let objs = uniq(
        sc.objects.iter().map(|o| o.name.clone()).collect(),
        &mut used,
    );
    let acts = uniq(
        sc.actions.iter().map(|a| a.name.clone()).collect(),
        &mut used,
    );
    (preds, objs, acts)
}

/// The scenario and a goal (in DNF over its atoms) as PDDL (domain, problem) text.
///
/// The domain has the scenario's predicates (untyped: grounding already resolved types), one
/// parameterless action per ground action with its preconditions, add and delete effects and
/// `(increase (total-cost) cost)`; the problem has the initial state (every object is a domain constant), the goal
/// (an `or` of `and`s when the DNF has several terms) and `(:metric minimize (total-cost))`.
pub fn scenario_to_pddl(sc: &Scenario, goal: &Dnf<AtomId>) -> (String, String) {
    let (preds, objs, acts) = pddl_names(sc);
    let dname = identifier(&sc.name);
    let atom = |a: AtomId| -> String {
        let info = &sc.atoms[a as usize];
        let mut s = format!("({}", preds[info.predicate as usize]);
        for &o in &info.args {
            s.push(' ');
            s.push_str(&objs[o as usize]);
        }
        s.push(')');
        s
    };
    let lit = |l: Literal| {
        if l.positive {
            atom(l.atom)
        } else {
            format!("(not {})", atom(l.atom))
        }
    };
    let neg = sc.actions.iter().any(|a| !a.pre.neg.is_clear())
        || goal.terms.iter().flatten().any(|l| !l.positive);
    let disj = goal.terms.len() > 1;
    let mut d = String::new();
    let _ = writeln!(
        d,
        "; Exported by obtea from scenario `{}`: one parameterless action per ground action.",
        comment_text(&sc.name)
    );
    let _ = writeln!(d, "(define (domain {dname})");
    let _ = writeln!(
        d,
        "  (:requirements :strips{}{} :action-costs)",
        if neg { " :negative-preconditions" } else { "" },
        if disj {
            " :disjunctive-preconditions"
        } else {
            ""
        }
    );
    // Ground actions name objects, so every object is a domain constant (before :predicates,
    // the order PDDL's grammar prescribes).
    let _ = writeln!(d, "  (:constants {})", objs.join(" "));
    d.push_str("  (:predicates");
    for (i, p) in sc.predicates.iter().enumerate() {
        let _ = write!(d, "\n    ({}", preds[i]);
        for k in 0..p.params.len() {
            let _ = write!(d, " ?x{k}");
        }
        d.push(')');
    }
    d.push_str(")\n  (:functions (total-cost) - number)\n");
    for (i, a) in sc.actions.iter().enumerate() {
        let _ = writeln!(d, "  ; {}", comment_text(&a.name));
        let _ = writeln!(d, "  (:action {}\n    :parameters ()", acts[i]);
        let pre: Vec<String> = a.pre.literals().into_iter().map(lit).collect();
        let _ = writeln!(d, "    :precondition (and {})", pre.join(" "));
        let mut eff: Vec<String> = a.add.iter().map(&atom).collect();
        eff.extend(a.del.iter().map(|x| format!("(not {})", atom(x))));
        eff.push(format!("(increase (total-cost) {})", a.cost));
        let _ = writeln!(d, "    :effect (and {}))", eff.join(" "));
    }
    d.push_str(")\n");

    let mut p = String::new();
    let _ = writeln!(
        p,
        "; Exported by obtea from scenario `{}`.",
        comment_text(&sc.name)
    );
    let _ = writeln!(p, "(define (problem {dname}-problem)\n  (:domain {dname})");
    p.push_str("  (:init (= (total-cost) 0)");
    for a in sc.initial_state.atoms() {
        let _ = write!(p, "\n    {}", atom(a));
    }
    p.push_str(")\n");
    let term = |t: &Vec<Literal>| {
        format!(
            "(and {})",
            t.iter().map(|&l| lit(l)).collect::<Vec<_>>().join(" ")
        )
    };
    let g = if disj {
        format!(
            "(or {})",
            goal.terms.iter().map(term).collect::<Vec<_>>().join(" ")
        )
    } else {
        goal.terms.first().map_or("(and)".into(), term)
    };
    let _ = writeln!(p, "  (:goal {g})\n  (:metric minimize (total-cost)))");
    (d, p)
}

/// `s` for a `;` comment: one line (a line break in a name would end the comment and let the
/// rest be read as PDDL), control and bidi characters escaped.
fn comment_text(s: &str) -> String {
    obtea_logic::visible(s)
}

/// `s` as a PDDL name: characters other than letters, digits, `-` and `_` become `_`, and a
/// name that does not start with a letter gets an `x` in front.
fn identifier(s: &str) -> String {
    let o: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if o.starts_with(|c: char| c.is_ascii_alphabetic()) {
        o
    } else {
        format!("x{o}")
    }
}
