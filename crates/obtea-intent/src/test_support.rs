//! What the rule modules' unit tests share: a parser of a repository scenario, its goal, and
//! whether WordNet is installed.

use crate::interpreter::Parser;
use obtea_scenario::Scenario;

/// A parser of `scenarios/{name}.toml` (leaked: tests hold it for their whole run).
pub(crate) fn parser(name: &str) -> Parser<'static> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/");
    let sc = Scenario::from_file(format!("{path}{name}.toml")).expect("scenario loads");
    Parser::new(Box::leak(Box::new(sc)))
}

/// The goal of `text`, or None when the parser asks back.
pub(crate) fn goal(p: &Parser, text: &str) -> Option<String> {
    let parse = p.parse(text);
    parse
        .clarification
        .is_none()
        .then_some(parse.goal_text)
        .flatten()
}

/// The installed WordNet, for tests of one rule's readings (scripts/test.sh installs it).
pub(crate) fn installed_wordnet() -> &'static crate::wordnet::WordNet {
    crate::knowledge::resources()
        .wordnet
        .as_ref()
        .expect("WordNet installed (scripts/test.sh)")
}

/// Whether WordNet is installed (tests of its readings are skipped without it).
pub(crate) fn wordnet() -> bool {
    crate::knowledge::resources().wordnet.is_some()
}
