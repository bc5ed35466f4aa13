//! Scores of interpreter outcomes against reference goals: GA (a checked goal came out), IA as
//! the paper computes it, IA≡ (logical equivalence), E2E (the planned tree reaches the
//! reference), clarification rate and latency; the figures reuse obtea-llm's definitions.

use crate::{end_to_end, equivalent, ia_paper, EQUIVALENCE_BUDGET};
use obtea_llm::hybrid::{Outcome, Source};
use obtea_scenario::{Goal, Scenario};

/// The scores of one outcome.
#[derive(Clone, Debug, serde::Serialize)]
pub struct IntentScore {
    pub answer: Option<String>,
    pub accepted: bool,
    pub ia_paper: bool,
    pub ia_strict: bool,
    pub end_to_end: bool,
    pub clarified: bool,
    pub source: Source,
    pub seconds: f64,
}

/// Scores `o` against `reference` (`None`: the reference itself does not pass the checker).
pub fn score(sc: &Scenario, reference: Option<&Goal>, o: &Outcome) -> IntentScore {
    let goal = o.goal.as_ref();
    let (ia, eq, e2e) = match (goal, reference) {
        (Some(g), Some(r)) => (
            ia_paper(r, g),
            equivalent(&r.dnf, &g.dnf, EQUIVALENCE_BUDGET) == Some(true),
            end_to_end(sc, g, r).unwrap_or(false),
        ),
        _ => (false, false, false),
    };
    IntentScore {
        answer: goal.map(|g| g.formula.to_string()),
        accepted: goal.is_some(),
        ia_paper: ia,
        ia_strict: eq,
        end_to_end: e2e,
        clarified: o.clarification.is_some(),
        source: o.source,
        seconds: o.elapsed.as_secs_f64(),
    }
}

/// Aggregated figures in percent (latency in milliseconds).
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct IntentTable {
    pub runs: usize,
    pub ga: f64,
    pub ia_paper: f64,
    pub ia_strict: f64,
    pub end_to_end: f64,
    pub clarification: f64,
    pub mean_ms: f64,
    pub max_ms: f64,
    /// Runs answered by the LLM (hybrid and llm modes).
    pub by_llm: usize,
}

pub fn aggregate(scores: &[IntentScore]) -> IntentTable {
    let n = scores.len();
    let pct = |f: &dyn Fn(&IntentScore) -> bool| {
        if n == 0 {
            0.0
        } else {
            100.0 * scores.iter().filter(|s| f(s)).count() as f64 / n as f64
        }
    };
    IntentTable {
        runs: n,
        ga: pct(&|s| s.accepted),
        ia_paper: pct(&|s| s.ia_paper),
        ia_strict: pct(&|s| s.ia_strict),
        end_to_end: pct(&|s| s.end_to_end),
        clarification: pct(&|s| s.clarified),
        mean_ms: if n == 0 {
            0.0
        } else {
            1000.0 * scores.iter().map(|s| s.seconds).sum::<f64>() / n as f64
        },
        max_ms: 1000.0 * scores.iter().map(|s| s.seconds).fold(0.0, f64::max),
        by_llm: scores.iter().filter(|s| s.source == Source::Llm).count(),
    }
}
