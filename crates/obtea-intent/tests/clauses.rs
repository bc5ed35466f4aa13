//! Clause structure (issue #22 item 3): a scene word outside every slot does not block the
//! request and is reported; an unknown word in an object slot asks; a clause that maps to
//! nothing (a negated one included) is in the "not understood" report; a condition on the
//! state is not a request. Wordings here are not in the datasets.

use obtea_intent::{ClarifyReason, Parse, Parser};
use obtea_scenario::Scenario;

fn scenario(file: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(path).expect("scenario")
}

fn not_understood<'a>(text: &'a str, p: &Parse) -> Vec<&'a str> {
    p.not_understood.iter().map(|r| &text[r.clone()]).collect()
}

#[test]
fn scene_words_are_reported_and_the_request_stands() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for (text, goal, unread) in [
        (
            "My cousin finally showed up at table 3, take him a yogurt.",
            "On(Yogurt,Table3)",
            "cousin finally showed",
        ),
        (
            "The neighbours are complaining again, so close the curtain.",
            "Closed(Curtain)",
            "neighbours are complaining",
        ),
    ] {
        let p = it.parse(text);
        assert!(p.clarification.is_none(), "{text}: {:?}", p.clarification);
        assert_eq!(p.goal_text.as_deref(), Some(goal), "{text}");
        assert_eq!(not_understood(text, &p), vec![unread], "{text}");
    }
}

#[test]
fn unknown_words_in_an_object_slot_ask() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for (text, word) in [
        ("Bring a bagel and a coffee to table 1.", "bagel"),
        ("Could you take a coffee to the terrace?", "terrace"),
        ("A bagel and a coffee for table 2.", "bagel"),
        ("Serve a coffee or a smoothie at table 3.", "smoothie"),
    ] {
        let p = it.parse(text);
        let c = p
            .clarification
            .unwrap_or_else(|| panic!("{text}: no question"));
        assert_eq!(c.reason, ClarifyReason::UnknownObject, "{text}");
        assert!(c.question.contains(word), "{text}: {}", c.question);
    }
}

#[test]
fn a_clause_that_maps_to_nothing_is_reported_not_dropped() {
    let sc = scenario("virtualhome.toml");
    let it = Parser::new(&sc);
    let text = "Switch on the computer, but don't make it too noisy.";
    let p = it.parse(text);
    assert_eq!(p.goal_text.as_deref(), Some("IsSwitchedOn(computer)"));
    assert_eq!(not_understood(text, &p), vec!["don't make it too noisy"]);
}

#[test]
fn a_condition_on_the_state_is_not_a_request() {
    let sc = scenario("virtualhome.toml");
    let it = Parser::new(&sc);
    for (text, goal) in [
        (
            "If the dishwasher is open, close it.",
            "IsClose(dishwasher)",
        ),
        (
            "If you are holding the book, put it on the desk.",
            "IsOn(book,desk)",
        ),
        (
            "Put the juice down if you're holding it.",
            "~IsLeftHolding(self,juice) & ~IsRightHolding(self,juice)",
        ),
    ] {
        let p = it.parse(text);
        assert!(p.clarification.is_none(), "{text}: {:?}", p.clarification);
        assert_eq!(p.goal_text.as_deref(), Some(goal), "{text}");
    }
}

#[test]
fn an_if_after_a_verb_or_in_a_polite_request_is_no_condition() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for (text, goal) in [
        (
            "Bring a coffee to table 2 and see if the hall light is on.",
            "On(Coffee,Table2) & Active(HallLight)",
        ),
        (
            "It would be lovely if you could bring a dessert to table 1.",
            "On(Dessert,Table1)",
        ),
    ] {
        let p = it.parse(text);
        assert!(p.clarification.is_none(), "{text}: {:?}", p.clarification);
        assert_eq!(p.goal_text.as_deref(), Some(goal), "{text}");
    }
}

#[test]
fn an_unknown_modifier_of_a_shared_name_asks_which_one() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    let p = it.parse("Take the yogurt to the zqx bar.");
    let c = p.clarification.expect("a question");
    assert_eq!(c.reason, ClarifyReason::Ambiguous);
    assert!(c.options.contains(&"Bar2".to_string()), "{:?}", c.options);
    // A name only one object has: the modifier does not choose, the request stands.
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    let p = it.parse("Put the zqx pillow on the bed.");
    assert_eq!(p.goal_text.as_deref(), Some("IsOn(pillow,bed)"));
}

#[test]
fn a_condition_of_courtesy_does_not_negate_the_request() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for (text, goal) in [
        (
            "Bring a coffee to table 2, and if you don't mind, switch the tube light on.",
            "On(Coffee,Table2) & Active(TubeLight)",
        ),
        (
            "If it's not too much trouble, could you mop the floor?",
            "IsClean(Floor)",
        ),
    ] {
        let p = it.parse(text);
        assert!(p.clarification.is_none(), "{text}: {:?}", p.clarification);
        assert_eq!(p.goal_text.as_deref(), Some(goal), "{text}");
    }
}

#[test]
fn on_before_a_determiner_says_where_not_on() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for (text, goal) in [
        (
            "Turn off the tube light on your way out.",
            "~Active(TubeLight)",
        ),
        // Right after its object and before nothing, "on" is still a request of its own.
        (
            "Switch the AC off and the tube light on, please.",
            "~Active(AC) & Active(TubeLight)",
        ),
    ] {
        let p = it.parse(text);
        assert!(p.clarification.is_none(), "{text}: {:?}", p.clarification);
        assert_eq!(p.goal_text.as_deref(), Some(goal), "{text}");
    }
}

#[test]
fn a_cue_that_opens_its_clause_is_an_imperative() {
    // "{x} waiting at {y}" would take the chips of the clause before as its subject.
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for (text, goal) in [
        (
            "Bring the chips to table 2, then wait by the bar.",
            "On(Chips,Table2) & RobotNear(Bar)",
        ),
        (
            "Make a coffee, then go wait by the bar.",
            "Exists(Coffee) & RobotNear(Bar)",
        ),
    ] {
        assert_eq!(it.parse(text).goal_text.as_deref(), Some(goal), "{text}");
    }
}

#[test]
fn what_a_thing_does_not_do_is_no_request() {
    // "doesn't turn on" says what the TV does, a complaint: not ~IsSwitchedOn(tv).
    let sc = scenario("robothow_small.toml");
    let it = Parser::new(&sc);
    for (text, goal) in [
        ("The TV doesn't turn on, plug it in.", "IsPlugged(tv)"),
        (
            "The microwave won't switch on, can you plug it in?",
            "IsPlugged(microwave)",
        ),
        ("Don't turn on the TV.", "~IsSwitchedOn(tv)"),
    ] {
        assert_eq!(it.parse(text).goal_text.as_deref(), Some(goal), "{text}");
    }
}

#[test]
fn where_a_thing_got_to_is_no_request() {
    // "{x} on {y}" after a verb in the past says where the thing is now, not where it goes.
    let sc = scenario("robothow_small.toml");
    let it = Parser::new(&sc);
    let text = "The apple rolled onto the bed, put it in the fridge.";
    assert_eq!(
        it.parse(text).goal_text.as_deref(),
        Some("IsIn(apple,fridge)"),
        "{text}"
    );
}

#[test]
fn a_thing_a_request_names_but_the_goal_does_not_use_asks() {
    // "need" has no reading with the chairs alone: not IsClean(Floor) with the chairs dropped.
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    let p = it.parse("Mop the floor, and the chairs need doing too.");
    assert!(p.goal.is_none(), "{:?}", p.goal_text);
    assert_eq!(
        p.clarification.map(|c| c.reason),
        Some(ClarifyReason::NoGoal)
    );
    // A setting named after the thing is its use: "the air con" of Low(ACTemperature).
    assert_eq!(
        it.parse("Would you mind turning the air con down a notch?")
            .goal_text
            .as_deref(),
        Some("Low(ACTemperature)")
    );
}
