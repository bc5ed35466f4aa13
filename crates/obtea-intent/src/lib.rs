//! Instruction understanding for OBTEA: a natural-language instruction becomes a goal formula
//! over a scenario's atoms, or a question back to the user.
//!
//! - [`Lexicon`]: surface forms of the scenario's objects (derived from names, plus the
//!   scenario's `[lexicon]` synonyms) and phrase patterns for its predicates.
//! - [`parse`]: the deterministic compositional parser (mentions, coordination, negation,
//!   conditionals); its goal goes through the scenario's goal checker like any LLM answer.
//! - [`IntentInterpreter`]: the modes `parser`, `llm` and `hybrid`; the LLM path (obtea-llm,
//!   one backend of this crate) decodes with a grammar of the atoms the instruction's mentions
//!   make plausible, and lists them in the prompt.
//! - [`Clarification`]: asked when the instruction names something the scenario lacks or
//!   stays ambiguous; no goal is produced then.
//! - [`eval`]: scores of an outcome against a reference goal (GA, IA, IA≡, E2E, clarification).
//!
//! Data flows one way: obtea-scenario → obtea-llm → obtea-intent → CLI / Python.

pub mod eval;
mod formula;
mod frames;
mod hybrid;
pub mod knowledge;
mod lexicon;
mod parser;
mod resolve;
mod scan;
mod vocab;
pub mod wordnet;
pub mod words;

pub use hybrid::{candidate_atoms, IntentInterpreter, Mode, Outcome, Source};
pub use lexicon::{check_lexicon, Lexicon, LexiconIssue};
pub use parser::{explain, parse, Clarification, ClarifyReason, Parse};
