//! Conditional alternatives in every common wording: "if there is no X, Y", "if X is sold
//! out / unavailable / gone, Y", "if it's out of stock …", "unless …, in which case Y", and the
//! condition written after its alternative ("…, coffee if there is no yogurt"); and what the
//! parser says when it cannot read a request: options for a bare object, unread cue words.

use obtea_intent::Parser;
use obtea_scenario::Scenario;

fn cafe() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/cafe.toml");
    Scenario::from_file(path).expect("cafe scenario")
}

fn goal(it: &Parser, text: &str) -> String {
    let p = it.parse(text);
    assert!(p.clarification.is_none(), "{text}: {:?}", p.clarification);
    p.goal_text.unwrap_or_default()
}

#[test]
fn unavailability_conditions_make_alternatives() {
    let sc = cafe();
    let it = Parser::new(&sc);
    let yogurt_or_coffee = "On(Yogurt,Table3) | On(Coffee,Table3)";
    for text in [
        "Bring yogurt to table 3. If there is no yogurt, coffee is fine.",
        "Bring yogurt to table 3. If you're out of yogurt, coffee works.",
        "Bring yogurt to table 3, and if it's sold out bring coffee instead",
        "Bring yogurt to table 3; if there's none left, coffee",
        "Bring yogurt to table 3 unless it's out of stock, in which case coffee",
        "Bring yogurt to table 3, or coffee if yogurt is not available",
        "Yogurt to table 3 please, coffee if there is no yogurt",
        "Bring me yogurt at table 3 and if you have no yogurt then bring coffee",
    ] {
        assert_eq!(goal(&it, text), yogurt_or_coffee, "{text}");
    }
    assert_eq!(
        goal(
            &it,
            "I'm at table three, could you bring me a dessert and some yogurt? If you're out of yogurt, coffee works."
        ),
        "On(Dessert,Table3) & (On(Yogurt,Table3) | On(Coffee,Table3))"
    );
}

#[test]
fn an_if_without_unavailability_is_not_a_condition() {
    let sc = cafe();
    let it = Parser::new(&sc);
    // "if" alone carries no goal: both requests stay.
    assert_eq!(
        goal(
            &it,
            "See if you can bring coffee to table 1 and water to the bar"
        ),
        "On(Coffee,Table1) & On(Water,Bar)"
    );
    // A trailing condition about something nobody asked for does not make an alternative.
    assert_eq!(
        goal(&it, "Bring coffee to table 1 if there is no yogurt"),
        "On(Coffee,Table1)"
    );
}

#[test]
fn a_bare_object_is_asked_back_with_goal_options() {
    let sc = cafe();
    let it = Parser::new(&sc);
    let p = it.parse("coffee");
    let c = p.clarification.expect("a bare object is a question");
    assert!(c.question.contains("Coffee"), "{}", c.question);
    assert!(c.options.len() > 1, "{:?}", c.options);
    assert!(
        c.options.iter().all(|o| o.contains("Coffee")),
        "{:?}",
        c.options
    );
    assert!(p.goal.is_none());
}

#[test]
fn a_request_its_objects_do_not_fit_is_reported_not_hidden() {
    let sc = cafe();
    let it = Parser::new(&sc);
    let text = "Put the yogurt on table 3 and clean it";
    let p = it.parse(text);
    assert_eq!(p.goal_text.as_deref(), Some("On(Yogurt,Table3)"));
    let unread: Vec<&str> = p.unaccounted.iter().map(|r| &text[r.clone()]).collect();
    assert_eq!(unread, ["clean"]);
}

#[test]
fn a_state_condition_the_goal_language_cannot_say_adds_no_request() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/virtualhome.toml"
    );
    let sc = Scenario::from_file(path).expect("virtualhome scenario");
    let it = Parser::new(&sc);
    let text = "Put the book on the desk if the nightstand is full";
    let p = it.parse(text);
    assert_eq!(p.goal_text.as_deref(), Some("IsOn(book,desk)"));
    let unread: Vec<&str> = p.unaccounted.iter().map(|r| &text[r.clone()]).collect();
    assert_eq!(unread, ["full"]);
}

#[test]
fn a_request_a_later_one_uses_up_is_a_step_not_a_goal() {
    let sc = cafe();
    let it = Parser::new(&sc);
    // Putting the coffee down needs holding it and ends holding it.
    assert_eq!(
        goal(&it, "pick up the coffee and bring it to table 2"),
        "On(Coffee,Table2)"
    );
    // Alone, holding is the goal.
    assert_eq!(goal(&it, "hold the yogurt"), "Holding(Yogurt)");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/virtualhome.toml"
    );
    let vh = Scenario::from_file(path).expect("virtualhome scenario");
    let it = Parser::new(&vh);
    assert_eq!(
        goal(&it, "grab the book and put it on the desk"),
        "IsOn(book,desk)"
    );
}

#[test]
fn all_or_both_of_a_shared_name_means_every_object_it_fits() {
    let sc = cafe();
    let it = Parser::new(&sc);
    for text in [
        "turn off both lights",
        "switch off all of the lights",
        "turn every light off",
    ] {
        assert_eq!(
            goal(&it, text),
            "~Active(HallLight) & ~Active(TubeLight)",
            "{text}"
        );
    }
    // Without a quantifier the name stays a question.
    assert!(it.parse("turn off the light").clarification.is_some());
}

#[test]
fn a_scenario_phrase_with_out_beats_the_unavailability_word() {
    let sc = Scenario::from_toml(
        "s.toml",
        r#"
[types]
Lamp = ["Light"]
[predicates]
Active = ["Lamp"]
[[action]]
signature = "TurnOff(x: Lamp)"
cost = 1
del = ["Active(x)"]
[[lexicon.phrase]]
means = "~Active({x})"
say = ["{x} out"]
"#,
    )
    .expect("valid scenario");
    let it = Parser::new(&sc);
    assert_eq!(goal(&it, "make sure the light is out"), "~Active(Light)");
}
