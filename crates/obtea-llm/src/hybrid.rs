//! The interpreter modes. `parser`: the deterministic parser alone. `llm`: the LLM through
//! obtea-llm's reflective feedback loop, with the grammar and the prompt restricted to the
//! candidate atoms (mentioned objects × predicates whose types fit). `hybrid` (default): the
//! parser answers when it accounts for the whole instruction; otherwise the constrained LLM
//! decides, an answer naming none of the mentioned objects — or leaving out an atom of the
//! parser's partial reading, which explicit lexicon matches back — is sent back as feedback;
//! when the LLM gives no acceptable answer or no server is reachable, the parser's reading is
//! used with a warning. In every mode, an
//! instruction naming something the scenario lacks gets a clarification and no goal.

use crate::{ChatBackend, GrammarOptions, Interpretation, LlmError, LoopOptions, Syntax};
use obtea_intent::{candidate_atoms, parse, Clarification, ClarifyReason, Lexicon, Parse};
use obtea_scenario::{AtomId, Example, Goal, ObjectId, Scenario};
use std::time::{Duration, Instant};

/// Which interpreter answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    Parser,
    Llm,
    #[default]
    Hybrid,
}

impl std::str::FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Mode, String> {
        match s {
            "parser" => Ok(Mode::Parser),
            "llm" => Ok(Mode::Llm),
            "hybrid" => Ok(Mode::Hybrid),
            _ => Err(format!(
                "unknown interpreter `{s}` (expected parser, llm or hybrid)"
            )),
        }
    }
}

/// Who produced the outcome.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    Parser,
    Llm,
    /// Hybrid fell back to the parser (server unreachable, or no valid LLM answer).
    ParserFallback,
}

/// The result of interpreting one instruction.
#[derive(Debug)]
pub struct Outcome {
    /// A checked goal, when one was found and no question is pending.
    pub goal: Option<Goal>,
    pub clarification: Option<Clarification>,
    pub source: Source,
    pub parse: Parse,
    /// The LLM conversation, when the LLM was asked.
    pub llm: Option<Interpretation>,
    /// The LLM's failure (llm mode), kept for exit codes.
    pub llm_error: Option<LlmError>,
    /// Something the user should know (e.g. hybrid degraded to the parser).
    pub warning: Option<String>,
    pub elapsed: Duration,
}

impl Outcome {
    /// Feedback rounds the LLM needed (0 for the parser).
    pub fn rounds(&self) -> usize {
        self.llm
            .as_ref()
            .and_then(|i| i.result.as_ref().ok())
            .map_or(0, |a| a.rounds)
    }
}

/// Interprets instructions for one scenario.
pub struct IntentInterpreter<'a> {
    pub scenario: &'a Scenario,
    pub lexicon: Lexicon,
    pub mode: Mode,
    pub backend: Option<&'a dyn ChatBackend>,
    pub examples: Vec<Example>,
    pub shots: usize,
    pub max_feedback: usize,
    /// Constrain decoding with the candidate grammar (llama.cpp servers).
    pub grammar: bool,
    /// Overall deadline of the LLM part ([`LoopOptions::deadline`]).
    pub deadline: Option<std::time::Duration>,
}

impl<'a> IntentInterpreter<'a> {
    pub fn new(scenario: &'a Scenario, mode: Mode, backend: Option<&'a dyn ChatBackend>) -> Self {
        IntentInterpreter {
            scenario,
            lexicon: Lexicon::build(scenario).0,
            mode,
            backend,
            examples: scenario.examples.clone(),
            shots: 5,
            max_feedback: crate::DEFAULT_MAX_FEEDBACK,
            grammar: true,
            deadline: Some(crate::DEFAULT_DEADLINE),
        }
    }

    pub fn parse(&self, instruction: &str) -> Parse {
        parse(self.scenario, &self.lexicon, instruction)
    }

    pub fn interpret(&self, instruction: &str) -> Outcome {
        let t0 = Instant::now();
        let p = self.parse(instruction);
        let from_parser = |p: Parse,
                           source: Source,
                           warning: Option<String>,
                           llm: Option<Interpretation>| Outcome {
            goal: p.goal.clone(),
            clarification: p.clarification.clone(),
            source,
            parse: p,
            llm,
            llm_error: None,
            warning,
            elapsed: t0.elapsed(),
        };
        let unknown = p
            .clarification
            .as_ref()
            .is_some_and(|c| c.reason == ClarifyReason::UnknownObject);
        let asks = p.clarification.as_ref().is_some_and(|c| {
            matches!(
                c.reason,
                ClarifyReason::Ambiguous | ClarifyReason::MissingArgument
            )
        });
        match self.mode {
            Mode::Parser => return from_parser(p, Source::Parser, None, None),
            Mode::Hybrid if p.complete || unknown || asks => {
                return from_parser(p, Source::Parser, None, None)
            }
            Mode::Llm if unknown => return from_parser(p, Source::Parser, None, None),
            _ => {}
        }
        let Some(backend) = self.backend else {
            if self.mode == Mode::Hybrid {
                return from_parser(
                    p,
                    Source::ParserFallback,
                    Some("no LLM server available: the parser's reading is used".into()),
                    None,
                );
            }
            let mut o = from_parser(p, Source::Llm, None, None);
            o.goal = None;
            o.llm_error = Some(LlmError::Config("llm mode needs an LLM backend".into()));
            return o;
        };
        let candidates = candidate_atoms(self.scenario, &p);
        if candidates.is_empty() {
            let mut o = from_parser(p, Source::Parser, None, None);
            if o.goal.is_none() && o.clarification.is_none() {
                o.clarification = Some(Clarification { reason: ClarifyReason::NoGoal, question: "I could not find a goal in this instruction. What should the robot achieve?".into(), options: vec![], span: None });
            }
            return o;
        }
        let mut keep = Vec::new();
        // Only hybrid holds the LLM to the parser's reading; llm mode lets the model decide.
        if let (Some(g), Mode::Hybrid) = (&p.goal, self.mode) {
            keep = g.dnf.terms.iter().flatten().map(|l| l.atom).collect();
            keep.sort_unstable();
            keep.dedup();
        }
        let it = self.ask_llm(backend, instruction, &candidates, &p.mentioned, keep);
        match (&it.result, self.mode) {
            (Ok(acc), _) => Outcome {
                goal: Some(acc.goal.clone()),
                clarification: None,
                source: Source::Llm,
                parse: p,
                llm: Some(it),
                llm_error: None,
                warning: None,
                elapsed: t0.elapsed(),
            },
            (Err(e), Mode::Hybrid) => {
                let w = if e.is_transport() {
                    format!("LLM unavailable ({e}); the parser's reading is used")
                } else {
                    format!("the LLM gave no valid goal ({e}); the parser's reading is used")
                };
                from_parser(p, Source::ParserFallback, Some(w), Some(it))
            }
            (Err(_), _) => {
                let mut o = from_parser(p, Source::Llm, None, None);
                o.goal = None;
                o.clarification = None;
                let mut it = it;
                o.llm_error =
                    std::mem::replace(&mut it.result, Err(LlmError::Config(String::new()))).err();
                o.llm = Some(it);
                o
            }
        }
    }

    fn ask_llm(
        &self,
        backend: &dyn ChatBackend,
        instruction: &str,
        candidates: &[AtomId],
        mentioned: &[ObjectId],
        keep: Vec<AtomId>,
    ) -> Interpretation {
        let sc = self.scenario;
        let syntax = Syntax::for_scenario(sc);
        let ex = crate::select_examples(&self.examples, self.shots, Some(instruction));
        let mut system = crate::system_prompt(sc, &ex, syntax);
        system.push_str(&crate::candidates_block(sc, candidates, syntax));
        let grammar = self
            .grammar
            .then(|| crate::gbnf_for_atoms(sc, syntax, GrammarOptions::default(), candidates).text);
        let opts = LoopOptions {
            max_feedback: self.max_feedback,
            grammar,
            must_mention: mentioned.to_vec(),
            must_keep: keep,
            deadline: self.deadline,
            ..Default::default()
        };
        crate::interpret(backend, sc, &system, instruction, &opts)
    }
}
