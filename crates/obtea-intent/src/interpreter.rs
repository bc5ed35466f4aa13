//! The offline interpreter: one scenario's lexicon, built once, and the parser over it.

use crate::lexicon::Lexicon;
use crate::parser::{parse, Parse};
use obtea_scenario::Scenario;

/// Parses instructions for one scenario (the lexicon is derived once, in [`Parser::new`]).
pub struct Parser<'a> {
    pub scenario: &'a Scenario,
    pub lexicon: Lexicon,
}

impl<'a> Parser<'a> {
    pub fn new(scenario: &'a Scenario) -> Self {
        Parser {
            scenario,
            lexicon: Lexicon::build(scenario).0,
        }
    }

    /// The parse of `instruction`: a checked goal, or a clarification, and what was used.
    pub fn parse(&self, instruction: &str) -> Parse {
        parse(self.scenario, &self.lexicon, instruction)
    }
}
