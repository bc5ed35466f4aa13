//! Instruction understanding for OBTEA: a natural-language instruction becomes a goal formula
//! over a scenario's atoms, or a question back to the user.
//!
//! - [`Lexicon`]: surface forms of the scenario's objects (derived from names, plus the
//!   scenario's `[lexicon]` synonyms) and phrase patterns for its predicates.
//! - [`parse`]: the deterministic compositional parser (mentions, coordination, negation,
//!   conditionals); its goal goes through the scenario's goal checker like any LLM answer.
//! - [`Parser`]: a scenario's lexicon built once, and the parser over it.
//! - [`candidate_atoms`]: the atoms a parse makes plausible (what obtea-llm's hybrid mode lets
//!   a constrained decoder choose among).
//! - [`Clarification`]: asked when the instruction names something the scenario lacks or
//!   stays ambiguous; no goal is produced then. [`continue_with_answer`] reads the answer.
//! - [`explain_parse`]: a parse with what each rewrite pass of the scan changed
//!   (`obtea interpret --explain`).
//! - [`knowledge`]: unknown words read through WordNet and an English word list (spelling,
//!   kinds and synonyms, described states, verb synonyms), each reading with its source.
//!
//! Offline and pure: no HTTP, no planner. Data flows one way: obtea-scenario → obtea-intent →
//! obtea-llm (the LLM and hybrid modes) → obtea-eval (scores) → CLI / Python.

mod adjuncts;
mod ambient;
mod candidates;
mod compounds;
mod declaratives;
mod dialogue;
mod elided;
mod explain;
mod formula;
mod frames;
mod glosses;
mod instruments;
mod interpreter;
mod items;
mod kind_senses;
mod kinds;
pub mod knowledge;
mod lexicon;
mod light_verbs;
mod marks;
mod parser;
mod participles;
mod particles;
mod parts;
#[cfg(test)]
mod pass_tests;
mod real_words;
mod reread;
mod resolve;
mod scan;
mod scope;
mod soiling;
mod spelling;
mod statements;
mod states;
mod steps;
mod template;
#[cfg(test)]
mod test_support;
mod trace;
mod unread;
mod uses;
mod vocab;
pub mod wordnet;
pub mod words;

pub use candidates::candidate_atoms;
pub use dialogue::{continue_with_answer, continue_with_answer_in, AnswerError, Answered};
pub use explain::{explain_parse, PassChange, ScanTrace};
pub use interpreter::Parser;
pub use lexicon::{check_lexicon, Lexicon, LexiconIssue};
pub use parser::{explain, parse, Clarification, ClarifyReason, Parse};
