//! The paper's evaluation of the LLM stage, and stricter figures.
//!
//! - GA-kF (grammatical accuracy): the share of runs whose answer passed the checker within k
//!   feedback rounds.
//! - IA-kF as the authors compute it ("paper"): accepted within k rounds and every literal of
//!   the reference DNF occurs among the answer's DNF literals — a weak test (`A | B` contains
//!   the literals of `A & B`).
//! - IA-kF strict: accepted within k rounds and logically equivalent to the reference
//!   (propositional equivalence over ground atoms, aliases resolved).
//! - End-to-end: the answer's planned tree, simulated from the scenario's initial state, ends
//!   in a state that satisfies the reference goal.

use crate::feedback::Interpretation;
use obtea_logic::Literal;
use obtea_scenario::{AtomId, Goal, Scenario};
use serde::Serialize;
use std::collections::BTreeSet;
use std::time::Duration;

type Dnf = obtea_logic::Dnf<AtomId>;

/// Reference literals ⊆ answer literals (the source repository's IA).
pub fn ia_paper(reference: &Goal, answer: &Goal) -> bool {
    let lits = |d: &Dnf| {
        d.terms
            .iter()
            .flatten()
            .copied()
            .collect::<BTreeSet<Literal<AtomId>>>()
    };
    lits(&reference.dnf).is_subset(&lits(&answer.dnf))
}

/// Logical equivalence of two DNFs, by Shannon expansion over their atoms. `None` when the
/// search exceeds `budget` recursive calls (never for goals of the dataset's size).
pub fn equivalent(a: &Dnf, b: &Dnf, budget: usize) -> Option<bool> {
    fn constant(d: &[Vec<Literal<AtomId>>]) -> Option<bool> {
        if d.is_empty() {
            Some(false)
        } else if d.iter().any(|t| t.is_empty()) {
            Some(true)
        } else {
            None
        }
    }
    fn restrict(
        d: &[Vec<Literal<AtomId>>],
        atom: AtomId,
        value: bool,
    ) -> Vec<Vec<Literal<AtomId>>> {
        d.iter()
            .filter(|t| !t.iter().any(|l| l.atom == atom && l.positive != value))
            .map(|t| t.iter().filter(|l| l.atom != atom).copied().collect())
            .collect()
    }
    fn first_atom(a: &[Vec<Literal<AtomId>>], b: &[Vec<Literal<AtomId>>]) -> Option<AtomId> {
        a.iter().chain(b).flatten().map(|l| l.atom).min()
    }
    fn go(
        a: &[Vec<Literal<AtomId>>],
        b: &[Vec<Literal<AtomId>>],
        budget: &mut usize,
    ) -> Option<bool> {
        if *budget == 0 {
            return None;
        }
        *budget -= 1;
        if let (Some(x), Some(y)) = (constant(a), constant(b)) {
            return Some(x == y);
        }
        let mut sa: Vec<Vec<Literal<AtomId>>> = a.to_vec();
        let mut sb: Vec<Vec<Literal<AtomId>>> = b.to_vec();
        sa.sort();
        sb.sort();
        if sa == sb {
            return Some(true);
        }
        let x = first_atom(a, b)?;
        for v in [false, true] {
            if !go(&restrict(a, x, v), &restrict(b, x, v), budget)? {
                return Some(false);
            }
        }
        Some(true)
    }
    let mut budget = budget;
    go(&a.terms, &b.terms, &mut budget)
}

/// Default budget of [`equivalent`].
pub const EQUIVALENCE_BUDGET: usize = 1 << 20;

/// Plans a tree for `answer`, simulates it from the initial state and tells whether the final
/// state satisfies `reference`. Planning failures (unreachable, limits) count as `false`.
pub fn end_to_end(sc: &Scenario, answer: &Goal, reference: &Goal) -> Result<bool, String> {
    let cfg = obtea_planner::PlannerConfig {
        max_expanded: Some(200_000),
        timeout: Some(Duration::from_secs(20)),
        ..Default::default()
    };
    let result = obtea_planner::plan(sc, &answer.subgoals(sc.n_atoms()), &sc.initial_state, &cfg)
        .map_err(|e| e.to_string())?;
    let sim = obtea_bt::simulate(&result.tree, sc, sc.initial_state.clone(), 1000);
    Ok(reference.dnf.eval(|&a| sim.final_state.contains(a)))
}

/// The scores of one run (one item, one repeat).
#[derive(Clone, Debug, Serialize)]
pub struct RunScore {
    /// Feedback rounds until an answer passed the checker; `None` if none did.
    pub accepted_round: Option<usize>,
    pub answer: Option<String>,
    pub ia_paper: bool,
    /// `None` when undecided (budget) or when there is no accepted answer.
    pub ia_strict: Option<bool>,
    pub end_to_end: bool,
    /// Why the end-to-end run failed, if it did.
    pub end_to_end_note: Option<String>,
    pub transport_error: Option<String>,
}

/// Scores an interpretation against a checked reference goal.
pub fn score(sc: &Scenario, reference: &Goal, it: &Interpretation) -> RunScore {
    match &it.result {
        Ok(acc) => {
            let (e2e, note) = match end_to_end(sc, &acc.goal, reference) {
                Ok(true) => (true, None),
                Ok(false) => (
                    false,
                    Some("the planned tree does not reach the reference goal".to_string()),
                ),
                Err(e) => (false, Some(e)),
            };
            RunScore {
                accepted_round: Some(acc.rounds),
                answer: Some(acc.goal.formula.to_string()),
                ia_paper: ia_paper(reference, &acc.goal),
                ia_strict: equivalent(&reference.dnf, &acc.goal.dnf, EQUIVALENCE_BUDGET),
                end_to_end: e2e,
                end_to_end_note: note,
                transport_error: None,
            }
        }
        Err(e) => RunScore {
            accepted_round: None,
            answer: None,
            ia_paper: false,
            ia_strict: None,
            end_to_end: false,
            end_to_end_note: None,
            transport_error: e.is_transport().then(|| e.to_string()),
        },
    }
}

/// Aggregated figures, in percent, for feedback budgets `ks`.
#[derive(Clone, Debug, Serialize)]
pub struct Table {
    pub runs: usize,
    pub ks: Vec<usize>,
    pub ga: Vec<f64>,
    pub ia_paper: Vec<f64>,
    pub ia_strict: Vec<f64>,
    pub end_to_end: f64,
    /// Runs that ended on a transport error (counted as failures above).
    pub transport_errors: usize,
    /// Mean feedback rounds of the accepted runs.
    pub mean_rounds: f64,
}

pub fn aggregate(scores: &[RunScore], ks: &[usize]) -> Table {
    let n = scores.len();
    let pct = |c: usize| {
        if n == 0 {
            0.0
        } else {
            100.0 * c as f64 / n as f64
        }
    };
    let within = |s: &RunScore, k: usize| s.accepted_round.is_some_and(|r| r <= k);
    let ga = ks
        .iter()
        .map(|&k| pct(scores.iter().filter(|s| within(s, k)).count()))
        .collect();
    let ia_paper = ks
        .iter()
        .map(|&k| pct(scores.iter().filter(|s| within(s, k) && s.ia_paper).count()))
        .collect();
    let ia_strict = ks
        .iter()
        .map(|&k| {
            pct(scores
                .iter()
                .filter(|s| within(s, k) && s.ia_strict == Some(true))
                .count())
        })
        .collect();
    let accepted: Vec<usize> = scores.iter().filter_map(|s| s.accepted_round).collect();
    Table {
        runs: n,
        ks: ks.to_vec(),
        ga,
        ia_paper,
        ia_strict,
        end_to_end: pct(scores.iter().filter(|s| s.end_to_end).count()),
        transport_errors: scores
            .iter()
            .filter(|s| s.transport_error.is_some())
            .count(),
        mean_rounds: if accepted.is_empty() {
            0.0
        } else {
            accepted.iter().sum::<usize>() as f64 / accepted.len() as f64
        },
    }
}
