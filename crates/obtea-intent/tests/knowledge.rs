//! Lexical knowledge (src/knowledge.rs) on the real WordNet 3.0 and word list (scripts/test.sh
//! installs them): each rule, and the limits that keep a reading from being a confident guess.

use obtea_intent::knowledge::{resources, Basis};
use obtea_intent::Parser;
use obtea_scenario::Scenario;

fn scenario(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(&path).expect("scenario")
}

fn with_resources() {
    let missing = &resources().missing;
    assert!(missing.is_empty(), "lexical resources missing: {missing:?}");
}

fn goal_and_basis(p: &Parser, text: &str) -> (Option<String>, Vec<Basis>) {
    let parse = p.parse(text);
    (
        parse.goal_text.filter(|_| parse.clarification.is_none()),
        parse.readings.iter().map(|r| r.basis).collect(),
    )
}

#[test]
fn a_kind_of_an_object_names_it_and_says_so() {
    with_resources();
    let sc = scenario("cafe.toml");
    let p = Parser::new(&sc);
    let parse = p.parse("A latte at table 2, please.");
    assert_eq!(parse.goal_text.as_deref(), Some("On(Coffee,Table2)"));
    let r = &parse.readings[0];
    assert_eq!((r.said.as_str(), r.basis), ("latte", Basis::Kind));
    assert!(r.to_string().contains("WordNet"), "{r}");
}

#[test]
fn a_misspelling_is_corrected_but_a_real_word_never() {
    with_resources();
    let sc = scenario("virtualhome.toml");
    let p = Parser::new(&sc);
    assert_eq!(
        goal_and_basis(&p, "Put the juice in the fride."),
        (Some("IsIn(juice,fridge)".into()), vec![Basis::Spelling])
    );
    // "desert" is English: asked back with the dessert first, not read as it.
    let cafe = scenario("cafe.toml");
    let c = Parser::new(&cafe).parse("deliver the desert to table 3");
    let q = c.clarification.expect("a question");
    assert_eq!(q.options.first().map(String::as_str), Some("Dessert"));
}

#[test]
fn a_described_state_becomes_the_goal_that_undoes_it() {
    with_resources();
    let sc = scenario("robothow_small.toml");
    let p = Parser::new(&sc);
    assert_eq!(
        goal_and_basis(&p, "The window is filthy."),
        (Some("IsClean(window)".into()), vec![Basis::Opposite])
    );
    let cafe = scenario("cafe.toml");
    assert_eq!(
        goal_and_basis(&Parser::new(&cafe), "The lights are still on."),
        (
            Some("~Active(HallLight) & ~Active(TubeLight)".into()),
            vec![Basis::Opposite]
        )
    );
    // Said with a noun: a mess is messy, the opposite of tidy.
    assert_eq!(
        goal_and_basis(&Parser::new(&cafe), "The chairs are a bit of a mess."),
        (Some("IsClean(Chairs)".into()), vec![Basis::Opposite])
    );
    // Denied, or not after a copula, it is no described state.
    assert!(p.parse("The window is not filthy.").goal.is_none());
}

#[test]
fn a_word_more_general_than_an_object_or_a_compound_asks() {
    with_resources();
    let sc = scenario("virtualhome.toml");
    let p = Parser::new(&sc);
    // Chicken is poultry too: "poultry" is not the cutlets the lexicon calls meat.
    assert!(p
        .parse("Stick the poultry in the fridge.")
        .clarification
        .is_some());
    // "washing machine" is one thing the home lacks, not laundry and a coffee machine.
    assert!(p
        .parse("Turn on the washing machine.")
        .clarification
        .is_some());
}

#[test]
fn a_verb_synonym_is_a_cue_only_in_a_verb_position() {
    with_resources();
    let sc = scenario("cafe.toml");
    let p = Parser::new(&sc);
    assert_eq!(
        goal_and_basis(&p, "Sanitize table one."),
        (Some("IsClean(Table1)".into()), vec![Basis::Verb])
    );
}

#[test]
fn what_a_cup_holds_is_the_object() {
    let sc = scenario("cafe.toml");
    let p = Parser::new(&sc);
    let c = p.parse("A cup of tea at table 3, please.");
    assert!(
        c.goal.is_none() && c.clarification.is_some(),
        "{:?}",
        c.goal_text
    );
    assert_eq!(
        p.parse("A cup of coffee at table 3, please.")
            .goal_text
            .as_deref(),
        Some("On(Coffee,Table3)")
    );
}

#[test]
fn the_nearest_kind_wins_over_a_shared_head_further_up() {
    with_resources();
    let sc = scenario("cafe.toml");
    let p = Parser::new(&sc);
    // espresso → coffee (one step) → beverage, drink (two): "drink" heads several names.
    for (text, goal) in [
        ("An espresso for table 2, please.", "On(Coffee,Table2)"),
        ("Could I get a cappuccino at table 1?", "On(Coffee,Table1)"),
        ("Serve a root beer at table 3.", "On(Softdrink,Table3)"),
    ] {
        assert_eq!(
            goal_and_basis(&p, text),
            (Some(goal.into()), vec![Basis::Kind]),
            "{text}"
        );
    }
    // A lemonade is a fruit drink: nothing nearer than the drinks, so a question, drinks first.
    let q = p.parse("Could table three have a lemonade?").clarification;
    let q = q.expect("a question");
    assert!(q.options[0].ends_with("Drink"), "{:?}", q.options);
}

#[test]
fn a_sibling_of_an_object_is_asked_about_with_it_first() {
    with_resources();
    let sc = scenario("virtualhome.toml");
    let p = Parser::new(&sc);
    // A saucepan is a pan; the frying pan is another kind of pan.
    let c = p.parse("Put the saucepan on the stove.");
    assert!(c.goal.is_none());
    assert_eq!(c.clarification.expect("a question").options[0], "fryingpan");
    // A bagel is bread; the bread slice is some bread, not every kind of it.
    let b = p.parse("Put the bagel on the plate.");
    assert!(b.goal.is_none());
    assert_eq!(
        b.clarification.expect("a question").options[0],
        "breadslice"
    );
    // A novel is a book, and the book's name is no more than "book".
    assert_eq!(
        goal_and_basis(&p, "Put the novel on the desk."),
        (Some("IsOn(book,desk)".into()), vec![Basis::Kind])
    );
}

#[test]
fn a_misspelling_close_to_several_words_is_settled_by_meaning() {
    with_resources();
    let (vh, cafe, rhs) = (
        scenario("virtualhome.toml"),
        scenario("cafe.toml"),
        scenario("robothow_small.toml"),
    );
    let (vh, cafe, rhs) = (Parser::new(&vh), Parser::new(&cafe), Parser::new(&rhs));
    // "toastr": toaster or toast; only the toaster can be switched on.
    assert_eq!(
        goal_and_basis(&vh, "Turn on the toastr."),
        (Some("IsSwitchedOn(toaster)".into()), vec![Basis::Spelling])
    );
    // "flor" is the floor before the function word "for".
    assert_eq!(
        goal_and_basis(&cafe, "Clean the flor please"),
        (Some("IsClean(Floor)".into()), vec![Basis::Spelling])
    );
    // "house" is English: asked back, never the mouse.
    let h = rhs.parse("Unplug the house.");
    assert!(
        h.goal.is_none() && h.readings.is_empty(),
        "{:?}",
        h.goal_text
    );
}

#[test]
fn a_state_said_as_it_is_becomes_the_goal_that_undoes_it() {
    with_resources();
    let (vh, rhs) = (
        scenario("virtualhome.toml"),
        scenario("robothow_small.toml"),
    );
    let (vh, rhs) = (Parser::new(&vh), Parser::new(&rhs));
    for (p, text, goal) in [
        (&vh, "The stove is still on.", "IsSwitchedOff(stove)"),
        (&vh, "The dishwasher is open.", "IsClose(dishwasher)"),
        // Several objects: a shared name, or joined by "and".
        (
            &vh,
            "The TV and the lamp are still on.",
            "IsSwitchedOff(tv) & IsSwitchedOff(tablelamp)",
        ),
        // A part of the object may be named.
        (&vh, "The fridge door is hanging open.", "IsClose(fridge)"),
        // "running" has no antonym; the phrase's "on" has: off.
        (&vh, "The faucet is still running.", "IsSwitchedOff(faucet)"),
        (
            &vh,
            "The lamp is off and I can't read.",
            "IsSwitchedOn(tablelamp)",
        ),
        // No antonym in WordNet: the negative prefix.
        (&rhs, "The fridge is unplugged.", "IsPlugged(fridge)"),
        (&rhs, "The candle is unlit.", "IsSwitchedOn(candle)"),
    ] {
        assert_eq!(
            goal_and_basis(p, text),
            (Some(goal.into()), vec![Basis::Opposite]),
            "{text}"
        );
    }
    // Asked for, the state is the goal itself.
    for (text, goal) in [
        ("Make sure the stove is on.", "IsSwitchedOn(stove)"),
        ("Leave the dishwasher open.", "IsOpen(dishwasher)"),
    ] {
        assert_eq!(
            goal_and_basis(&vh, text),
            (Some(goal.into()), vec![]),
            "{text}"
        );
    }
}

#[test]
fn a_request_opening_verb_may_be_phrasal_or_two_kinds_up() {
    with_resources();
    let rhs = scenario("robothow_small.toml");
    let p = Parser::new(&rhs);
    for (text, goal) in [
        // A noun too ("dust"), but a request opens with its verb.
        ("Dust the TV.", "IsClean(tv)"),
        // Phrasal verbs WordNet knows.
        ("Snuff out the candle.", "IsSwitchedOff(candle)"),
        ("Hook up the TV.", "IsPlugged(tv)"),
        // snatch → seize → take.
        (
            "Snatch the apple.",
            "IsLeftHolding(self,apple) | IsRightHolding(self,apple)",
        ),
    ] {
        assert_eq!(
            goal_and_basis(&p, text),
            (Some(goal.into()), vec![Basis::Verb]),
            "{text}"
        );
    }
    // A phrasal cue WordNet has as one lemma: kill (the engine) is a kind of "switch off".
    let vh = scenario("virtualhome.toml");
    assert_eq!(
        goal_and_basis(&Parser::new(&vh), "Kill the stove."),
        (Some("IsSwitchedOff(stove)".into()), vec![Basis::Verb])
    );
    // A synonym in a later sense before a kind of an earlier one: fix (a meal) is make.
    let cafe = scenario("cafe.toml");
    assert_eq!(
        goal_and_basis(&Parser::new(&cafe), "Fix me a coffee."),
        (Some("Exists(Coffee)".into()), vec![Basis::Verb])
    );
    // A verb in the past narrates: "ordered" is not read as a cue.
    let c =
        Parser::new(&cafe).parse("The customer at table three ordered a dessert; please serve it.");
    assert_eq!(c.goal_text.as_deref(), Some("On(Dessert,Table3)"));
    assert!(c.readings.is_empty(), "{:?}", c.readings);
}

#[test]
fn a_compound_noun_names_one_thing_and_an_order_without_a_verb_keeps_its_thing() {
    with_resources();
    let vh = scenario("virtualhome.toml");
    let p = Parser::new(&vh);
    // "soup bowl" is one noun in WordNet: the bowl, with an adjective before it.
    assert_eq!(
        goal_and_basis(&p, "Put the greasy soup bowl in the dishwasher.")
            .0
            .as_deref(),
        Some("IsIn(dishbowl,dishwasher)")
    );
    let cafe = scenario("cafe.toml");
    let p = Parser::new(&cafe);
    // An order with no verb: the kind is read, not dropped for "go to table 1".
    assert_eq!(
        goal_and_basis(&p, "One cheesecake to table 1.")
            .0
            .as_deref(),
        Some("On(Dessert,Table1)")
    );
    // A thing WordNet does not know, in the same place: asked, not left out.
    let q = p.parse("Zorblax for table 2.");
    assert!(q.clarification.is_some(), "{:?}", q.goal_text);
}

#[test]
fn a_kind_is_read_inside_a_light_verb_phrase() {
    with_resources();
    let rhs = scenario("robothow_small.toml");
    let p = Parser::new(&rhs);
    // "give" is the light verb the scan read; "icebox" is still read with knowledge.
    assert_eq!(
        goal_and_basis(&p, "Could you give the icebox a quick wipe?")
            .0
            .as_deref(),
        Some("IsClean(fridge)")
    );
}

#[test]
fn a_word_inside_a_noun_phrase_is_no_verb() {
    with_resources();
    // "sandwich" is also a verb in WordNet; after "a tuna" it is the phrase's head, so the
    // scenario lacking it is asked about, not read as the verb (it was "get up").
    let rhs = scenario("robothow_small.toml");
    let q = Parser::new(&rhs).parse("Would you make me a tuna sandwich?");
    assert!(q.clarification.is_some(), "{:?}", q.goal_text);
    // A plural noun ends the phrase: the next word may be its verb ("the guests arrive").
    let cafe = scenario("cafe.toml");
    let p = Parser::new(&cafe).parse("When the guests arrive, wipe table one.");
    assert_eq!(p.goal_text.as_deref(), Some("IsClean(Table1)"));
}

#[test]
fn a_word_seen_only_as_a_living_being_is_no_kind_of_food() {
    with_resources();
    // WordNet's tagged texts saw "dog" only as the animal; its fifth sense (a hot dog, a kind
    // of meat) is no reason to read the cutlets.
    let home = scenario("virtualhome.toml");
    let q = Parser::new(&home).parse("Pick up the dog.");
    assert!(q.clarification.is_some(), "{:?}", q.goal_text);
    // "brownie" has no tagged sense (an elf, a Girl Scout, a cake): the cake reading stands.
    let cafe = scenario("cafe.toml");
    let p = Parser::new(&cafe).parse("A brownie for table 3, please.");
    assert_eq!(p.goal_text.as_deref(), Some("On(Dessert,Table3)"));
}

#[test]
fn a_verb_with_a_particle_wordnet_lacks_is_not_its_bare_verb() {
    with_resources();
    let sc = scenario("cafe.toml");
    let p = Parser::new(&sc);
    // "rustle up" (make quickly) is no phrasal verb of WordNet's; "rustle" alone (cattle) is
    // "take": not Holding(Coffee), a question.
    assert_eq!(goal_and_basis(&p, "Rustle up a coffee, please.").0, None);
    // A phrasal verb WordNet has is read ("snuff out" the candle).
    let small = scenario("robothow_small.toml");
    let home = Parser::new(&small);
    assert_eq!(
        goal_and_basis(&home, "Snuff out the candle.").0.as_deref(),
        Some("IsSwitchedOff(candle)")
    );
}
