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

use crate::{end_to_end, equivalent, ia_paper, EQUIVALENCE_BUDGET};
use obtea_llm::Interpretation;
use obtea_scenario::{Goal, Scenario};
use serde::Serialize;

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
                Err(e) => (false, Some(e.to_string())),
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
