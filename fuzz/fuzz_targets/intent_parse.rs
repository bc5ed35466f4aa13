//! Arbitrary text (up to 4 KiB, the size of a long typed instruction) as an instruction for
//! the offline parser (`obtea_intent::Parser`) on the café and VirtualHome
//! scenarios. Besides "no panic, no hang": a goal comes only without a question and its text
//! parses and checks against the scenario to the same formula; a complete parse has a goal;
//! every byte range the parse reports lies inside the instruction on character boundaries; the
//! confidence is a share; questions and options hold no raw control character.

#![no_main]

use libfuzzer_sys::fuzz_target;
use obtea_intent::Parser;
use obtea_scenario::Scenario;
use std::ops::Range;

#[path = "common/cafe.rs"]
mod cafe;
#[path = "common/virtualhome.rs"]
mod virtualhome;

/// Longer inputs are not instructions anyone types; the bound keeps each run short.
const MAX_LEN: usize = 4096;

thread_local! {
    // Per thread (libFuzzer runs one): each parser's lexicon is built once.
    static INTERPRETERS: [Parser<'static>; 2] = [
        Parser::new(cafe::cafe()),
        Parser::new(virtualhome::virtualhome()),
    ];
}

fn check_range(text: &str, r: &Range<usize>, what: &str) {
    assert!(
        r.start <= r.end
            && r.end <= text.len()
            && text.is_char_boundary(r.start)
            && text.is_char_boundary(r.end),
        "{what} {r:?} is not a range of the {}-byte instruction",
        text.len()
    );
}

fn check(sc: &Scenario, it: &Parser<'_>, text: &str) {
    let p = it.parse(text);
    let out = &p;
    assert!(
        (0.0..=1.0).contains(&p.confidence),
        "confidence {} is not a share",
        p.confidence
    );
    for r in &p.unaccounted {
        check_range(text, r, "unaccounted span");
    }
    if p.complete {
        assert!(p.goal.is_some(), "a complete parse has no goal");
    }
    if let Some(c) = &out.clarification {
        assert!(out.goal.is_none(), "a goal together with a question");
        if let Some(r) = &c.span {
            check_range(text, r, "clarification span");
        }
        for s in std::iter::once(&c.question).chain(&c.options) {
            assert!(
                !s.chars().any(char::is_control),
                "raw control character in a question: {s:?}"
            );
        }
    }
    if let Some(g) = &out.goal {
        let shown = p.goal_text.as_deref().expect("a goal without its text");
        let again = sc
            .parse_goal(shown)
            .unwrap_or_else(|e| panic!("the parser's goal `{shown}` does not check: {e}"));
        assert_eq!(again.formula, g.formula, "goal text and goal differ");
        sc.parse_goal(&g.text)
            .unwrap_or_else(|e| panic!("the goal's own text `{}` does not check: {e}", g.text));
    } else {
        assert!(
            out.clarification.is_some(),
            "the parser mode gave neither a goal nor a question"
        );
    }
}

fuzz_target!(|data: &[u8]| {
    if data.len() > MAX_LEN {
        return;
    }
    let text = String::from_utf8_lossy(data);
    INTERPRETERS.with(|its| {
        for it in its {
            check(it.scenario, it, &text);
        }
    });
});
