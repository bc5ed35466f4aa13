//! Each rewrite pass of [`crate::scan::PASSES`] alone, called by its table entry on the items
//! the longest match makes of a short instruction of the café scenario (set by hand where a
//! pass reads a mark an earlier pass makes), with what it must make of them and a case it must
//! leave alone. Items are written as `interpret --explain` shows them.

use crate::explain::describe;
use crate::items::{It, Item};
use crate::lexicon::Lexicon;
use crate::light_verbs::plain_verbs;
use crate::scan::{longest_match, PASSES};
use crate::words::tokenize;
use obtea_scenario::Scenario;
use std::sync::OnceLock;

fn cafe() -> &'static (Scenario, Lexicon) {
    static CAFE: OnceLock<(Scenario, Lexicon)> = OnceLock::new();
    CAFE.get_or_init(|| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/cafe.toml");
        let sc = Scenario::from_file(path).expect("the café scenario loads");
        let lex = Lexicon::build(&sc).0;
        (sc, lex)
    })
}

/// The items of `text` before any pass.
fn matched(text: &str) -> Vec<Item> {
    let lex = &cafe().1;
    longest_match(lex, &plain_verbs(lex, &tokenize(text)))
}

fn shown(items: &[Item]) -> String {
    let (sc, lex) = cafe();
    let words: Vec<String> = items.iter().map(|x| describe(sc, lex, x)).collect();
    words.join(" ")
}

/// `items` after the pass named `pass` alone.
fn run(pass: &str, mut items: Vec<Item>) -> String {
    let (_, f) = PASSES
        .iter()
        .find(|(name, _)| *name == pass)
        .unwrap_or_else(|| panic!("no pass {pass} in PASSES"));
    f(&cafe().1, &mut items);
    shown(&items)
}

/// What the pass makes of `text`'s items.
fn after(pass: &str, text: &str) -> String {
    run(pass, matched(text))
}

/// Asserts that the pass leaves `text`'s items as they are.
fn untouched(pass: &str, text: &str) {
    let items = matched(text);
    assert_eq!(
        run(pass, items.clone()),
        shown(&items),
        "{pass} on {text:?}"
    );
}

/// `text`'s items with the unknown word at `k` marked as an earlier pass
/// (`classify_unknowns`) would: in an object position.
fn with_object_position(text: &str, k: usize) -> Vec<Item> {
    let mut items = matched(text);
    assert!(
        matches!(items[k].it, It::Unknown { .. }),
        "{}",
        shown(&items)
    );
    items[k].it = It::Unknown {
        object: true,
        action: false,
    };
    items
}

/// The passes this file tests; [`every_pass_is_tested`] keeps it equal to `PASSES`.
const TESTED: &[&str] = &[
    "name_part_places",
    "demote_bare_prepositions",
    "narrow_by_modifier",
    "compound_nouns",
    "drop_unwanted",
    "left_as_is",
    "light_verbs",
    "carry_with",
    "participle_requests",
    "stopping_is_negation",
    "not_yet_is_pending",
    "time_gerunds_ignored",
    "time_mentions_ignored",
    "copula_get_ignored",
    "mark_located",
    "instrument_adjuncts",
    "mark_measures",
    "verbs_spelled_like_names",
    "classify_unknowns",
    "failure_conditions",
    "negation_kept_in_clause",
    "time_clauses_ignored",
    "people_clauses_ignored",
    "ignore_beneficiaries",
    "name_part_mentions",
];

#[test]
fn every_pass_is_tested() {
    let names: Vec<&str> = PASSES.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names, TESTED,
        "a pass was added, renamed or moved: test it here"
    );
}

#[test]
fn name_part_places() {
    assert_eq!(
        after("name_part_places", "put the yogurt at the window"),
        "[put: cue On|Holding] [the: Det] [yogurt: Yogurt] [at: Prep] [the: Det] \
         [window: BrightTable6]"
    );
    // After a mention of several objects the word tells which one (narrow_by_modifier's job).
    untouched("name_part_places", "turn on the light in the hall");
}

#[test]
fn demote_bare_prepositions() {
    // "put {x} on {y}" is written with "on": here it is put's preposition, not "{x} on".
    assert_eq!(
        after("demote_bare_prepositions", "put the coffee on table 2"),
        "[put: cue On|Holding] [the: Det] [coffee: Coffee] [on: Prep] [table 2: Table2]"
    );
    // With no mention after it, "on" is the particle of "keep {x} on".
    assert_eq!(
        after("demote_bare_prepositions", "keep the coffee on"),
        "[keep: cue Active] [the: Det] [coffee: Coffee] [on: Prep]"
    );
    // Right after its object, with no verb that has the particle, "{x} on" is a request.
    untouched("demote_bare_prepositions", "the AC off, the hall light on");
}

#[test]
fn narrow_by_modifier() {
    assert_eq!(
        after("narrow_by_modifier", "turn on the light in the hall"),
        "[turn on: cue Active] [the: Det] [light: HallLight] [in: ignored] [the: ignored] \
         [hall: ignored]"
    );
    // No light has "kitchen" in its name: both stay.
    untouched("narrow_by_modifier", "turn on the light in the kitchen");
}

#[test]
fn compound_nouns() {
    // WordNet has "coffee cup": one thing, the cup; the coffee only says which kind.
    assert_eq!(
        after("compound_nouns", "bring the coffee cup to table 2"),
        "[bring: cue On] [the: Det] [coffee: ignored] [cup: VacuumCup] [to: Prep] \
         [table 2: Table2]"
    );
    // No such compound: two things, said without their "and".
    untouched("compound_nouns", "bring coffee milk to table 2");
}

#[test]
fn drop_unwanted() {
    assert_eq!(
        after("drop_unwanted", "tea, I mean coffee to table 3"),
        "[tea: ignored] [,: ignored] [i mean: ignored] [coffee: Coffee] [to: Prep] \
         [table 3: Table3]"
    );
    assert_eq!(
        after("drop_unwanted", "water instead of coffee"),
        "[water: Water] [instead of: ignored] [coffee: ignored]"
    );
    assert_eq!(
        after(
            "drop_unwanted",
            "no need to close the curtain, make a coffee"
        ),
        "[no need to: ignored] [close: ignored] [the: ignored] [curtain: ignored] [,] \
         [make: cue Exists] [a: Det] [coffee: Coffee]"
    );
    // A thing let go: nothing is asked of it.
    assert_eq!(
        after("drop_unwanted", "never mind the chairs, mop the floor"),
        "[never mind: ignored] [the: ignored] [chairs: ignored] [,] [mop: cue IsClean] \
         [the: Det] [floor: Floor]"
    );
    // A negation inside a request is no taking back.
    untouched("drop_unwanted", "do not close the curtain");
}

#[test]
fn left_as_is() {
    assert_eq!(
        after("left_as_is", "wipe the bar but leave the chairs alone"),
        "[wipe: cue IsClean] [the: Det] [bar: Bar] [but: And] [leave: ignored] [the: ignored] \
         [chairs: ignored] [alone: ignored]"
    );
    assert_eq!(
        after("left_as_is", "the AC is on, leave it"),
        "[the: Det] [ac: AC] [is on: cue On|Active] [,] [leave: ignored] [it: ignored]"
    );
    // Leaving a thing somewhere, or in a state, is a request.
    untouched("left_as_is", "leave it on the bar");
    untouched("left_as_is", "leave the AC on");
}

#[test]
fn light_verbs() {
    assert_eq!(
        after("light_verbs", "give the floor a good mop"),
        "[give: ignored] [mop: cue IsClean] [the: Det] [floor: Floor] [a: ignored] \
         [good: ignored]"
    );
    // A noun after "a" that is an object is a dative, not an action.
    untouched("light_verbs", "get table 3 a coffee");
}

#[test]
fn stopping_is_negation() {
    assert_eq!(
        after("stopping_is_negation", "stop holding the chips"),
        "[stop: Not] [holding: cue Holding] [the: Det] [chips: Chips]"
    );
    untouched("stopping_is_negation", "stop at the bar");
}

#[test]
fn not_yet_is_pending() {
    assert_eq!(
        after("not_yet_is_pending", "the floor is not clean yet"),
        "[the: Det] [floor: Floor] [is: Filler] [not: ignored] [clean: cue IsClean] \
         [yet: Filler]"
    );
    // A command, not a statement about something: the negation stands.
    untouched("not_yet_is_pending", "do not turn the AC on yet");
}

#[test]
fn time_gerunds_ignored() {
    assert_eq!(
        after("time_gerunds_ignored", "wipe the floor before opening"),
        "[wipe: cue IsClean] [the: Det] [floor: Floor] [before: ignored] [opening: ignored]"
    );
    untouched(
        "time_gerunds_ignored",
        "wipe the floor before opening the curtain",
    );
}

#[test]
fn time_mentions_ignored() {
    assert_eq!(
        after("time_mentions_ignored", "before coffee, wipe the floor"),
        "[before: ignored] [coffee: ignored] [,] [wipe: cue IsClean] [the: Det] [floor: Floor]"
    );
    untouched(
        "time_mentions_ignored",
        "put the coffee before the bar, then go",
    );
}

#[test]
fn copula_get_ignored() {
    assert_eq!(
        after("copula_get_ignored", "it is getting warm"),
        "[it is: Filler] [getting: ignored] [warm: ignored]"
    );
    untouched("copula_get_ignored", "getting the coffee would be nice");
}

#[test]
fn participle_requests() {
    if crate::knowledge::resources().wordnet.is_none() {
        return;
    }
    assert_eq!(
        after("participle_requests", "the chips taken over to the bar"),
        "[the: Det] [chips: Chips] [taken: cue On] [over: Prep] [to: Prep] [the: Det] [bar: Bar]"
    );
    untouched("participle_requests", "the chips taken");
}

#[test]
fn instrument_adjuncts() {
    let mut items = matched("wipe the floor with the chips");
    crate::marks::mark_located(&mut items);
    assert_eq!(
        run("instrument_adjuncts", items),
        "[wipe: cue IsClean] [the: Det] [floor: Floor] [with: Filler] [the: Det] [chips: Chips, located]"
    );
    untouched("instrument_adjuncts", "a coffee with milk");
}

#[test]
fn mark_located() {
    assert_eq!(
        after("mark_located", "leave the dessert at the coffee station"),
        "[leave: cue On|RobotNear|Active] [the: Det] [dessert: Dessert] [at: Prep] [the: Det] \
         [coffee station: CoffeeStation, located]"
    );
    untouched("mark_located", "make a coffee");
}

#[test]
fn mark_measures() {
    assert_eq!(
        after("mark_measures", "a cup of coffee to table 2"),
        "[a: Det] [cup: ignored] [of: Filler] [coffee: Coffee] [to: Prep] [table 2: Table2]"
    );
    // The scenario lacks what the cup holds: "of" stands where a determiner would, so the
    // unknown word is where the object goes.
    assert_eq!(
        after("mark_measures", "a cup of tea"),
        "[a: Det] [cup: ignored] [of: Det] [tea: unknown]"
    );
    // So when the measure is a word the lexicon lacks too and what it holds no English noun
    // (with WordNet); an English noun is left to the name parts and to knowledge.
    if crate::test_support::wordnet() {
        assert_eq!(
            after("mark_measures", "a jug of OJ"),
            "[a: Det] [jug: ignored] [of: Det] [oj: unknown]"
        );
        untouched("mark_measures", "a jug of tea");
    }
    untouched("mark_measures", "a coffee to table 2");
}

#[test]
fn verbs_spelled_like_names() {
    assert_eq!(
        after(
            "verbs_spelled_like_names",
            "water the plants then make a coffee"
        ),
        "[water: unknown, action position] [the: Det] [plants: unknown] [then: Then] \
         [make: cue Exists] [a: Det] [coffee: Coffee]"
    );
    untouched("verbs_spelled_like_names", "bring water to table 2");
}

#[test]
fn classify_unknowns() {
    assert_eq!(
        after("classify_unknowns", "bring a pizza to table 2"),
        "[bring: cue On] [a: Det] [pizza: unknown, object position] [to: Prep] \
         [table 2: Table2]"
    );
    assert_eq!(
        after("classify_unknowns", "zap the coffee"),
        "[zap: unknown, action position] [the: Det] [coffee: Coffee]"
    );
    assert_eq!(after("classify_unknowns", "hmm"), "[hmm: unknown]");
    // A quantity "one" before a noun is its determiner.
    assert_eq!(
        after("classify_unknowns", "one tiramisu to table 3"),
        "[one: Pronoun] [tiramisu: unknown, object position] [to: Prep] [table 3: Table3]"
    );
}

#[test]
fn classify_unknowns_verbless_delivery() {
    // A request said without its verb, as on an order pad: the unknown word is its thing.
    assert_eq!(
        after("classify_unknowns", "pizza for table 2"),
        "[pizza: unknown, object position] [for: Filler] [table 2: Table2]"
    );
    // A verb in the next clause is another request's.
    assert_eq!(
        after("classify_unknowns", "pizza for table 2, then mop the floor"),
        "[pizza: unknown, object position] [for: Filler] [table 2: Table2] [,] [then: Then] \
         [mop: cue IsClean] [the: Det] [floor: Floor]"
    );
    // Not when a verb is there, and not for a word English uses as a verb (it may be the verb).
    assert_eq!(
        after("classify_unknowns", "quick, hurry to table 2"),
        "[quick: Filler] [,] [hurry: unknown] [to: Prep] [table 2: Table2]"
    );
}

#[test]
fn failure_conditions() {
    // A condition that the request fails offers what follows as its alternative.
    assert_eq!(
        after(
            "failure_conditions",
            "put the coffee on table 2, and if it does not fit, table 3 will do"
        ),
        "[put: cue On|Holding] [the: Det] [coffee: Coffee] [on: cue Active] [table 2: Table2] \
         [,] [and: And] [if: Otherwise] [it: ignored] [does: ignored] [not: ignored] \
         [fit: ignored] [,] [table 3: Table3] [will: Filler] [do: Filler]"
    );
    // A condition on a thing, or one of courtesy, is left to the clause rules.
    untouched(
        "failure_conditions",
        "put the coffee on table 2, and if the bar is not clean, wipe it",
    );
    untouched(
        "failure_conditions",
        "if it is not too much trouble, put the coffee on table 2",
    );
}

#[test]
fn negation_kept_in_clause() {
    // The negation says the unknown verb of its own clause; the request after it is not negated.
    assert_eq!(
        after(
            "negation_kept_in_clause",
            "the radio is not responding, switch the AC on"
        ),
        "[the: Det] [radio: unknown] [is: Filler] [not: ignored] [responding: unknown] [,] \
         [switch: cue Active] [the: Det] [ac: AC] [on: cue Active]"
    );
    // So when its clause has no word of content at all.
    assert_eq!(
        after("negation_kept_in_clause", "I can not see, switch the AC on"),
        "[i: Filler] [can: Filler] [not: ignored] [see: Filler] [,] [switch: cue Active] \
         [the: Det] [ac: AC] [on: cue Active]"
    );
    // A negation of the request's own cue, or of a mention, stands.
    untouched("negation_kept_in_clause", "do not switch the AC on");
    untouched("negation_kept_in_clause", "not the coffee, the juice");
}

#[test]
fn time_clauses_ignored() {
    assert_eq!(
        after(
            "time_clauses_ignored",
            "wipe the floor before you go to the bar"
        ),
        "[wipe: cue IsClean] [the: Det] [floor: Floor] [before: unknown] [you: Filler] \
         [go to: unknown] [the: Det] [bar: unknown]"
    );
    // A word of time before a thing, no subject after it, is left to the other rules.
    untouched("time_clauses_ignored", "put the coffee before the bar");
}

#[test]
fn people_clauses_ignored() {
    assert_eq!(
        after(
            "people_clauses_ignored",
            "we open soon, so switch the AC on"
        ),
        "[we: Filler] [open: unknown] [soon: Filler] [,] [so: Filler] [switch: cue Active] \
         [the: Det] [ac: AC] [on: cue Active]"
    );
    // Alone it is what there is to read; a want has no verb after its subject.
    untouched("people_clauses_ignored", "we open the curtains");
    untouched("people_clauses_ignored", "I need the AC on, switch it on");
    untouched("people_clauses_ignored", "I dropped the coffee, pick it up");
    untouched(
        "people_clauses_ignored",
        "I am at table 1, can I get a coffee",
    );
}

#[test]
fn ignore_beneficiaries() {
    let items = with_object_position("bring a coffee for my friend", 5);
    assert_eq!(
        run("ignore_beneficiaries", items),
        "[bring: cue On] [a: Det] [coffee: Coffee] [for: Filler] [my: Det] [friend: ignored]"
    );
    let items = with_object_position("bring a pizza to table 2", 2);
    let before = shown(&items);
    assert_eq!(run("ignore_beneficiaries", items), before);
}

#[test]
fn name_part_mentions() {
    let items = with_object_position("light up the hall", 2);
    assert_eq!(
        run("name_part_mentions", items),
        "[light up: cue Active] [the: Det] [hall: HallLight]"
    );
    // No appliance has "kitchen" in its name.
    let items = with_object_position("light up the kitchen", 2);
    let before = shown(&items);
    assert_eq!(run("name_part_mentions", items), before);
}

#[test]
fn carry_with() {
    assert_eq!(
        after("carry_with", "walk to the bar with the chips"),
        "[bring: cue On] [the: Det] [chips: Chips] [to: Prep] [the: Det] [bar: Bar]"
    );
    assert_eq!(
        after("carry_with", "head over to table 1 with a water"),
        "[bring: cue On] [a: Det] [water: Water] [to: Prep] [table 1: Table1]"
    );
    // A thing the scenario lacks, after its determiner, is carried too (and asked about).
    assert_eq!(
        after("carry_with", "go to table 2 with a slice of pizza"),
        "[bring: cue On] [a: Det] [slice: unknown] [of: Filler] [pizza: unknown] [to: Prep] \
         [table 2: Table2]"
    );
    // Not at the end of the clause: "with" may say how, or start something else.
    untouched("carry_with", "walk to the bar with the chips and wait");
    untouched("carry_with", "walk to the bar with care");
    untouched("carry_with", "walk to the bar with");
    untouched("carry_with", "bring the chips to the bar");
}

#[test]
fn plain_verbs_with_the_particle_after_the_object() {
    // Read before the longest match: "flick off" is "switch off", its particle after the object.
    assert_eq!(
        shown(&matched("flick the hall light off a bit")),
        "[switch: cue Active] [the: Det] [hall light: HallLight] [off: cue Active] [a: Det] \
         [bit: Filler]"
    );
    // "off the bar" is a place: no particle.
    assert_eq!(
        shown(&matched("knock the chips off the bar")),
        "[knock: unknown] [the: Det] [chips: Chips] [off: cue Active] [the: Det] [bar: Bar]"
    );
}

#[test]
fn plain_verbs_read_what_is_held() {
    // "whatever you've got in your hand" is the lexicon's "whatever you are holding".
    let p = crate::test_support::parser("cafe");
    for t in [
        "Put down whatever you've got in your hand.",
        "Put down what you are carrying.",
    ] {
        assert_eq!(
            crate::test_support::goal(&p, t).as_deref(),
            Some("Holding(Nothing)"),
            "{t}"
        );
    }
}
