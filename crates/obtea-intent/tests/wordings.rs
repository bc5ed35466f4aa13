//! Wordings the parser reads by general rules rather than by lexicon entries: a request with
//! no verb whose objects one relation links ("a coffee for table 3"), a shortened cue only with
//! its preposition ("head over to …", but not "would be great"), a modifier naming which of
//! several objects ("the lights in the hall"), a place said in its own sentence before the
//! request ("I'm at table 1. A coffee, please."), and a bare preposition cue that locates the
//! object after it ("… on the plate", the plate also being something to carry); what the
//! speaker takes back ("tea, I mean coffee", "instead of water", "Not the chips, …") is dropped;
//! a source ("out of the fridge") is not a destination; a verb pattern written with a
//! preposition ("heat {x} in {y}") keeps the object after it; a withdrawn request ("no need to
//! …") is dropped; a light verb lends its object to the action noun ("give the floor a mop");
//! alternatives under a denial are all denied; a request to the speaker goes where they say
//! they are; a name opening a clause before a determiner is a verb; everyday phrasal verbs
//! read as their plain form; a word after a preposition names the one object with it in its name;
//! a number before a name is a count; stopping an action negates it; what the speaker asks for
//! goes where they say they are; a definite plural of a shared name ("the lights") means all of them;
//! after a determiner a word that is also a verb is the name ("the bin"); a particle of the
//! clause's verb is no cue of its own ("drop the coffee off at …"); a bare gerund after a word of
//! time says when ("before opening"); a past participle after its object is the passive of a
//! verb pattern ("the chairs wiped down"); a verb in the past after a subject narrates ("I
//! dropped my cup"); "get" after "be" describes ("it's getting warm"); measures ("a sec", "a notch")
//! name nothing; a modifier picks one object across a particle ("lights off in the hall");
//! coordinated objects with a particle each are a request each ("the faucet off and the TV on");
//! a verb's preposition reaches past a pronoun ("put it back in the fridge"); what a statement
//! says is not so yet is still wanted ("table one hasn't got its dessert yet"); an alternative
//! takes its own object's place; a negation before a comma stays in its clause ("No TV tonight: …");
//! telegraphic requests ("AC on, curtains shut") and indirect ones ("any chance you could …").

use obtea_intent::Parser;
use obtea_scenario::Scenario;

fn scenario(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_file(&path).expect("scenario")
}

fn goal(it: &Parser, text: &str) -> String {
    let p = it.parse(text);
    assert!(p.clarification.is_none(), "{text}: {:?}", p.clarification);
    p.goal_text.unwrap_or_default()
}

#[test]
fn a_relation_links_the_objects_of_a_request_without_a_verb() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "A coffee for table 3, please."),
        "On(Coffee,Table3)"
    );
    assert_eq!(goal(&it, "Two coffees for table 2."), "On(Coffee,Table2)");
    // With a comma between them the two objects may be two requests: ask.
    assert!(it.parse("Coffee, table 2.").clarification.is_some());
}

#[test]
fn a_shortened_cue_needs_its_preposition_after_it() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // "be at {x}" must not read "would be great" as "be at table one".
    assert_eq!(
        goal(&it, "Either coffee or water at table one would be great."),
        "On(Coffee,Table1) | On(Water,Table1)"
    );
    assert_eq!(
        goal(&it, "Can you head over to the coffee station?"),
        "RobotNear(CoffeeStation)"
    );
}

#[test]
fn a_modifier_picks_one_of_several_objects() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Turn on the lights in the hall."),
        "Active(HallLight)"
    );
    // A modifier no candidate's name has stays a question.
    assert!(it
        .parse("Turn on the light in the kitchen.")
        .clarification
        .is_some());
}

#[test]
fn a_place_said_before_the_request_is_where_it_goes() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for text in [
        "I'm at table 1. Can I have a coffee?",
        "I'm at table 1. Coffee please.",
        "I'm at table 1, a coffee please.",
    ] {
        assert_eq!(goal(&it, text), "On(Coffee,Table1)", "{text}");
    }
    // Without the place, a bare object is still a question.
    assert!(it.parse("Coffee.").clarification.is_some());
}

#[test]
fn a_preposition_cue_locates_the_object_after_it() {
    let sc = scenario("virtualhome.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Put the cupcake and the poundcake on the plate."),
        "IsOn(cupcake,plate) & IsOn(poundcake,plate)"
    );
    assert_eq!(goal(&it, "Put the plate on the desk."), "IsOn(plate,desk)");
}

#[test]
fn a_bare_object_is_asked_about_only_with_meanings_that_involve_it() {
    let sc = scenario("robothow_small.toml");
    let it = Parser::new(&sc);
    let c = it.parse("the candle").clarification.expect("a question");
    assert!(!c.options.is_empty());
    assert!(
        c.options.iter().all(|o| o.contains("candle")),
        "{:?}",
        c.options
    );
    assert_eq!(goal(&it, "Light the candle."), "IsSwitchedOn(candle)");
}

#[test]
fn what_the_speaker_takes_back_is_not_requested() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for text in [
        "Bring tea, I mean coffee, to table 2.",
        "Bring tea, sorry, coffee to table 2.",
        "Instead of water, bring coffee to table 2.",
        "Bring coffee instead of water to table 2.",
        "Bring coffee to table 2 rather than water.",
        "Not the water, bring the coffee to table 2.",
        "Not on the bar, put the coffee on table 2.",
    ] {
        assert_eq!(goal(&it, text), "On(Coffee,Table2)", "{text}");
    }
    // A negation inside the request still negates.
    assert_eq!(
        goal(&it, "Bring coffee to table 1, not to table 2."),
        "On(Coffee,Table1) & ~On(Coffee,Table2)"
    );
    assert_eq!(
        goal(&it, "Do not bring coffee to table 1."),
        "~On(Coffee,Table1)"
    );
    // "sorry" that corrects nothing is politeness.
    assert_eq!(
        goal(
            &it,
            "Sorry to bother you, could you bring a coffee to table 2?"
        ),
        "On(Coffee,Table2)"
    );
}

#[test]
fn where_something_comes_from_is_not_where_it_goes() {
    let sc = scenario("virtualhome.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(
            &it,
            "Take the milk out of the fridge and put it on the kitchen table."
        ),
        "IsOn(milk,kitchentable)"
    );
    assert_eq!(
        goal(&it, "Bring the milk from the fridge to the desk."),
        "IsOn(milk,desk)"
    );
    // A pattern written with the source keeps it ("remove {x} from {y}").
    let cafe = scenario("cafe.toml");
    let it = Parser::new(&cafe);
    assert_eq!(
        goal(&it, "Remove the coffee from table 1."),
        "~On(Coffee,Table1)"
    );
    // In a condition, "out of" is still unavailability.
    assert_eq!(
        goal(&it, "Bring yogurt to table 2; if we're out of it, coffee."),
        "On(Yogurt,Table2) | On(Coffee,Table2)"
    );
}

#[test]
fn a_verb_written_with_a_preposition_keeps_its_object_after_it() {
    let sc = scenario("virtualhome.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Heat the chicken in the microwave."),
        "IsIn(chicken,microwave) & IsSwitchedOn(microwave)"
    );
    assert_eq!(
        goal(&it, "Put the milk in the fridge and the book on the desk"),
        "IsIn(milk,fridge) & IsOn(book,desk)"
    );
    // "wait by": a shortened cue with another motion preposition after it.
    let cafe = scenario("cafe.toml");
    let it = Parser::new(&cafe);
    assert_eq!(
        goal(&it, "Go wait by the water station."),
        "RobotNear(WaterStation)"
    );
}

#[test]
fn a_purpose_clause_does_not_take_the_objects_before_it() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    let p = it.parse("Please ensure there's no juice remaining on Table 2 to keep it tidy.");
    assert_eq!(p.goal_text.as_deref(), Some("~On(NFCJuice,Table2)"));
    assert_eq!(
        goal(&it, "There should be no juice on table 2."),
        "~On(NFCJuice,Table2)"
    );
}

#[test]
fn numbers_and_people_that_are_not_objects() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // "five" is a duration, not table 5; a bare number continues a list only.
    assert_eq!(
        goal(&it, "Bring a coffee to table 2 in five minutes."),
        "On(Coffee,Table2)"
    );
    assert_eq!(
        goal(&it, "Bring coffee to table 1 and to 3"),
        "On(Coffee,Table1) & On(Coffee,Table3)"
    );
    // Who it is for is not something to fetch; a thing the café lacks still asks.
    assert_eq!(
        goal(&it, "Bring a coffee to table 2 for the lady"),
        "On(Coffee,Table2)"
    );
    assert!(it
        .parse("I need a pizza for my friend")
        .clarification
        .is_some());
    assert_eq!(
        goal(&it, "Bring a coffee to table 2 when you get a chance"),
        "On(Coffee,Table2)"
    );
}

#[test]
fn a_place_that_fits_no_slot_is_not_a_second_request() {
    let sc = scenario("virtualhome.toml");
    let it = Parser::new(&sc);
    // The sofa is a seat, not a surface: "on the sofa" is not understood, not "leave the sofa".
    let p = it.parse("Leave the magazine on the sofa.");
    assert!(!p.complete);
    assert!(!p.goal_text.unwrap_or_default().contains("sofa"));
    // "off the stove" says where from; it does not switch the stove off.
    assert_eq!(
        goal(
            &it,
            "Could you get the frying pan off the stove and put it in the sink?"
        ),
        "IsIn(fryingpan,sink)"
    );
}

/// Found by the `intent_parse` fuzz target: a question quoting the instruction must not carry
/// its control characters raw.
#[test]
fn questions_quote_the_instruction_escaped() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    let text = "Bring`\u{8c}\u{97}\u{0}\u{14}t\u{9a}kie bar.";
    let p = it.parse(text);
    let c = p.clarification.expect("a question");
    assert!(
        !c.question.chars().any(char::is_control),
        "{:?}",
        c.question
    );
}

#[test]
fn a_withdrawn_request_is_dropped_not_negated() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(
            &it,
            "No need to close the curtain, just turn on the hall light."
        ),
        "Active(HallLight)"
    );
    assert_eq!(
        goal(
            &it,
            "You don't need to turn off the AC and bring chips to table 2."
        ),
        "On(Chips,Table2)"
    );
    // A plain negation still negates.
    assert_eq!(goal(&it, "Don't close the curtain."), "~Closed(Curtain)");
}

#[test]
fn a_light_verb_lends_its_object_to_the_action_noun() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(goal(&it, "Give the floor a good mop."), "IsClean(Floor)");
    assert_eq!(goal(&it, "The chairs could use a wipe."), "IsClean(Chairs)");
    assert_eq!(
        goal(&it, "The floor is filthy, give it a thorough sweep."),
        "IsClean(Floor)"
    );
    // An object after the article is a dative, not an action noun.
    assert_eq!(goal(&it, "Give table 2 a yogurt."), "On(Yogurt,Table2)");
}

#[test]
fn alternatives_under_a_denial_are_all_denied() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "I won't be needing the thermos or the juice."),
        "~Holding(VacuumCup) & ~Holding(NFCJuice)"
    );
    // A negative meaning said without a denial keeps its alternatives.
    assert_eq!(
        goal(&it, "Turn off the AC or the hall light."),
        "~Active(AC) | ~Active(HallLight)"
    );
}

#[test]
fn a_request_to_the_speaker_goes_where_they_later_say_they_are() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Could you fetch me a coffee? I'm at table 3."),
        "On(Coffee,Table3)"
    );
    assert_eq!(
        goal(&it, "Hand me the milk. I'm at the bar."),
        "On(Milk,Bar)"
    );
    // Without a place said anywhere, the robot asks where.
    assert!(it.parse("Bring me a coffee.").clarification.is_some());
}

#[test]
fn a_name_opening_a_clause_before_a_determiner_is_a_verb() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // "pop" also names the soft drink.
    assert_eq!(
        goal(&it, "Pop a dessert over to table 2."),
        "On(Dessert,Table2)"
    );
    assert_eq!(
        goal(&it, "Soda and a dessert to table 2."),
        "On(Softdrink,Table2) & On(Dessert,Table2)"
    );
}

#[test]
fn everyday_phrasal_verbs_read_as_their_plain_form() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(goal(&it, "Swing by the bar."), "RobotNear(Bar)");
    assert_eq!(goal(&it, "Make your way to table 3."), "RobotNear(Table3)");
    assert_eq!(goal(&it, "Flick on the hall light."), "Active(HallLight)");
    // A phrase the lexicon gives a meaning of its own keeps it.
    assert_eq!(
        goal(&it, "Swing by with a coffee to table 2."),
        "On(Coffee,Table2)"
    );
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    assert_eq!(goal(&it, "Flick on the TV."), "IsSwitchedOn(tv)");
}

#[test]
fn a_word_after_a_preposition_names_the_one_object_with_it_in_its_name() {
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    // "counter": only the bathroom counter has the word.
    assert_eq!(
        goal(&it, "Put the chicken in the fridge, not on the counter."),
        "IsIn(chicken,fridge) & ~IsOn(chicken,bathroomcounter)"
    );
    assert_eq!(
        goal(&it, "Put the knife in the sink or on the counter."),
        "IsIn(cutleryknife,sink) | IsOn(cutleryknife,bathroomcounter)"
    );
    // After several objects it says which of them.
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Turn on the lights in the hall."),
        "Active(HallLight)"
    );
}

#[test]
fn a_reading_that_ignores_every_named_object_is_not_taken() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // "close {x}" fits only the curtain; the tables named are not it.
    let p = it.parse("Could you move close the water table or coffee table?");
    assert!(p.goal_text.is_none(), "{:?}", p.goal_text);
    // Unless the one fitting object is named after the one said (the AC's temperature).
    assert_eq!(
        goal(&it, "Crank the air conditioning down a bit."),
        "Low(ACTemperature)"
    );
}

#[test]
fn a_number_before_a_name_is_a_count() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "We're at table 3: two coffees and a dessert, please."),
        "On(Coffee,Table3) & On(Dessert,Table3)"
    );
    // In a list of places it is still a place.
    assert_eq!(
        goal(&it, "Bring coffee to table 1, 2 or 3."),
        "On(Coffee,Table1) | On(Coffee,Table2) | On(Coffee,Table3)"
    );
}

#[test]
fn stopping_an_action_negates_it() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(goal(&it, "Stop holding the chips."), "~Holding(Chips)");
    // "stop {x}" of the lexicon is untouched.
    assert_eq!(goal(&it, "Stop the AC."), "~Active(AC)");
}

#[test]
fn what_the_speaker_asks_for_goes_where_they_are() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "I'm at table two. Could I get a milk drink?"),
        "On(MilkDrink,Table2)"
    );
    assert_eq!(
        goal(&it, "Could I get a coffee? I'm at table 3."),
        "On(Coffee,Table3)"
    );
    // Asked for the robot, it is the robot's.
    assert_eq!(
        goal(&it, "I'm at table 2. Could you get the chips?"),
        "Holding(Chips)"
    );
}

#[test]
fn a_preposition_after_an_object_it_cannot_take_says_where_that_object_is() {
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    // The lamp cannot be put on anything: "on the desk" says which lamp, not a request.
    assert_eq!(
        goal(&it, "Switch on the lamp on the desk."),
        "IsSwitchedOn(tablelamp)"
    );
    // A book can: there it is a request.
    assert_eq!(
        goal(&it, "Turn on the TV and the book on the desk."),
        "IsSwitchedOn(tv) & IsOn(book,desk)"
    );
}

#[test]
fn a_definite_plural_of_a_shared_name_means_all_of_them() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Turn off the lights."),
        "~Active(HallLight) & ~Active(TubeLight)"
    );
    // The singular still asks which one.
    assert!(it.parse("Turn on the light.").clarification.is_some());
    // A modifier still picks one.
    assert_eq!(
        goal(&it, "Turn on the lights in the hall."),
        "Active(HallLight)"
    );
}

#[test]
fn a_word_that_is_both_verb_and_name_is_the_name_after_a_determiner() {
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    // "bin" is a verb ("bin the paper") and a name of the garbage can.
    assert_eq!(goal(&it, "Bin the paper."), "IsIn(paper,garbagecan)");
    assert_eq!(
        goal(&it, "Put the paper in the bin."),
        "IsIn(paper,garbagecan)"
    );
    assert_eq!(
        goal(&it, "Trash the notes and close the bin."),
        "IsIn(notes,garbagecan) & IsClose(garbagecan)"
    );
}

#[test]
fn a_particle_of_the_clause_verb_is_not_a_cue_of_its_own() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // "off" is also "{x} off" (switched off); here it belongs to "drop {x} off at {y}".
    assert_eq!(
        goal(&it, "Drop the coffee off at table 2."),
        "On(Coffee,Table2)"
    );
    assert_eq!(goal(&it, "Drop the coffee."), "~Holding(Coffee)");
    assert_eq!(goal(&it, "Turn the AC off."), "~Active(AC)");
}

#[test]
fn a_gerund_with_no_object_after_a_word_of_time_says_when() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // Opening time, not the curtain.
    assert_eq!(
        goal(&it, "Wipe the chairs before opening."),
        "IsClean(Chairs)"
    );
    assert_eq!(
        goal(&it, "Clean the floor before closing, and turn off the AC."),
        "IsClean(Floor) & ~Active(AC)"
    );
    // With an object it is a request.
    assert_eq!(
        goal(
            &it,
            "Before opening the curtain, turn off the light in the hall."
        ),
        "~Closed(Curtain) & ~Active(HallLight)"
    );
}

#[test]
fn a_past_participle_after_its_object_is_the_passive_of_a_verb_pattern() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // The lexicon says "wipe down {x}" and "turn off {x}"; the passives are derived.
    assert_eq!(
        goal(&it, "We need the chairs wiped down."),
        "IsClean(Chairs)"
    );
    assert_eq!(
        goal(
            &it,
            "I need the tube light switched on and the chairs wiped down."
        ),
        "Active(TubeLight) & IsClean(Chairs)"
    );
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    assert_eq!(
        goal(&it, "I'd like the milk put in the fridge."),
        "IsIn(milk,fridge)"
    );
    // Only a participle makes a passive: the base form is the verb of the next request.
    assert_eq!(
        goal(&it, "Grab the milk and turn on the TV."),
        "(IsLeftHolding(self,milk) | IsRightHolding(self,milk)) & IsSwitchedOn(tv)"
    );
}

#[test]
fn emptying_the_hands_holds_nothing() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    for text in [
        "Empty your hands.",
        "Drop whatever you are holding.",
        "Put everything down, please.",
    ] {
        assert_eq!(goal(&it, text), "Holding(Nothing)", "{text}");
    }
}

#[test]
fn a_verb_in_the_past_after_a_subject_tells_what_happened() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(
            &it,
            "I turned off the AC, now please turn on the hall light."
        ),
        "Active(HallLight)"
    );
    // Its object is still what a pronoun after it means.
    assert_eq!(
        goal(&it, "I dropped my vacuum cup, could you pick it up?"),
        "Holding(VacuumCup)"
    );
    // Said to the robot, the same verb asks; "need" is no past.
    assert_eq!(goal(&it, "Drop the coffee."), "~Holding(Coffee)");
    assert_eq!(
        goal(&it, "I need ADMilk at the coffee station."),
        "On(ADMilk,CoffeeStation)"
    );
}

#[test]
fn get_after_a_form_of_be_describes() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    // "warm" is no object to get.
    assert_eq!(
        goal(&it, "It's getting warm; switch on the AC."),
        "Active(AC)"
    );
    assert_eq!(
        goal(&it, "The coffee is getting cold, bring it to table 2 now."),
        "On(Coffee,Table2)"
    );
    assert_eq!(
        goal(&it, "Could you get the coffee to table 2?"),
        "On(Coffee,Table2)"
    );
}

#[test]
fn measures_of_time_and_degree_name_nothing() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(
            &it,
            "Could you bring a coffee over to table two when you have a sec?"
        ),
        "On(Coffee,Table2)"
    );
    assert_eq!(
        goal(&it, "Would you mind turning the air con down a notch?"),
        "Low(ACTemperature)"
    );
}

#[test]
fn a_modifier_picks_one_object_across_a_particle() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Lights off in the hall, please."),
        "~Active(HallLight)"
    );
}

#[test]
fn coordinated_objects_each_with_a_particle_are_one_request_each() {
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    assert_eq!(
        goal(&it, "Turn the faucet off and the tv on."),
        "IsSwitchedOff(faucet) & IsSwitchedOn(tv)"
    );
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(
            &it,
            "Switch the tube light on and the AC off, then bring a coffee to table 1."
        ),
        "Active(TubeLight) & ~Active(AC) & On(Coffee,Table1)"
    );
    // One particle after both: both.
    assert_eq!(
        goal(&it, "Turn the AC and the hall light off."),
        "~Active(AC) & ~Active(HallLight)"
    );
}

#[test]
fn the_verbs_preposition_reaches_past_a_pronoun_and_words_of_time_name_nothing() {
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    assert_eq!(
        goal(
            &it,
            "The milk has been out all day, put it back in the fridge."
        ),
        "IsIn(milk,fridge)"
    );
    assert_eq!(
        goal(&it, "I'm done with the computer, turn it off."),
        "IsSwitchedOff(computer)"
    );
}

#[test]
fn what_is_not_so_yet_is_still_wanted() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "Table one hasn't got its dessert yet."),
        "On(Dessert,Table1)"
    );
    assert_eq!(goal(&it, "The floor isn't clean yet."), "IsClean(Floor)");
    // A command keeps its negation.
    assert_eq!(goal(&it, "Don't turn the AC on yet."), "~Active(AC)");
}

#[test]
fn an_alternative_takes_its_own_object_where_the_first_atom_is_the_robot() {
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    // The bare "the milk" reads as holding it, `IsLeftHolding(self,milk)`: the milk, not the
    // robot, takes the juice's place.
    assert_eq!(
        goal(
            &it,
            "Bring the juice to the kitchen table, or the milk if there's no juice."
        ),
        "IsOn(juice,kitchentable) | IsOn(milk,kitchentable)"
    );
}

#[test]
fn a_negation_before_a_comma_stays_in_its_clause() {
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    assert_eq!(
        goal(&it, "No TV tonight: make sure it's off."),
        "IsSwitchedOff(tv)"
    );
    assert_eq!(
        goal(&it, "Don't turn on the TV, just switch on the table lamp."),
        "~IsSwitchedOn(tv) & IsSwitchedOn(tablelamp)"
    );
}

#[test]
fn telegraphic_requests_and_indirect_ones() {
    let sc = scenario("cafe.toml");
    let it = Parser::new(&sc);
    assert_eq!(
        goal(&it, "AC on, curtains shut."),
        "Active(AC) & Closed(Curtain)"
    );
    assert_eq!(
        goal(&it, "Keep the curtains open and the AC on."),
        "~Closed(Curtain) & Active(AC)"
    );
    // A shortened cue ("be … at") needs its preposition close: this asks for water there.
    assert_eq!(
        goal(
            &it,
            "Would it be too much trouble to ask for a glass of water at table one?"
        ),
        "On(Water,Table1)"
    );
    assert_eq!(
        goal(
            &it,
            "Is there any chance you could lower the AC temperature?"
        ),
        "Low(ACTemperature)"
    );
    // Said of its subject, "doesn't need to" negates; said to the robot, it withdraws.
    assert_eq!(
        goal(&it, "The hall light doesn't need to be on."),
        "~Active(HallLight)"
    );
    assert_eq!(
        goal(
            &it,
            "No need to close the curtain, just turn on the hall light."
        ),
        "Active(HallLight)"
    );
    let vh = scenario("virtualhome.toml");
    let it = Parser::new(&vh);
    assert_eq!(
        goal(&it, "TV off, lamp on."),
        "IsSwitchedOff(tv) & IsSwitchedOn(tablelamp)"
    );
    assert_eq!(
        goal(&it, "Turn the faucet off and the tv on."),
        "IsSwitchedOff(faucet) & IsSwitchedOn(tv)"
    );
}
