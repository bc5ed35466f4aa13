//! Without WordNet and the word list (issue #22, item 7) the parser works as without lexical
//! knowledge and says once what it lacks. Its own test binary: the resources are loaded once
//! per process, so the variables must be set before anything parses.

use obtea_intent::knowledge::resources;
use obtea_intent::Parser;
use obtea_scenario::Scenario;

#[test]
fn without_the_resources_the_parser_reads_as_said_and_says_what_lacks() {
    let empty = std::env::temp_dir().join(format!("obtea-no-wordnet-{}", std::process::id()));
    std::fs::create_dir_all(&empty).unwrap();
    std::env::set_var("OBTEA_WORDNET", &empty);
    std::env::set_var("OBTEA_WORDLIST", empty.join("american-english"));
    let path = format!("{}/../../scenarios/cafe.toml", env!("CARGO_MANIFEST_DIR"));
    let sc = Scenario::from_file(&path).expect("scenario");
    let p = Parser::new(&sc);

    // What the lexicon says still works.
    let ok = p.parse("Bring a coffee to table 3 and switch off the hall light.");
    assert_eq!(
        ok.goal_text.as_deref(),
        Some("On(Coffee,Table3) & ~Active(HallLight)")
    );
    // Knowledge is not there: a kind and a misspelling are asked back, nothing is read.
    for text in ["An espresso for table 2, please.", "Clean the flor please"] {
        let q = p.parse(text);
        assert!(q.goal.is_none() && q.clarification.is_some(), "{text}");
        assert!(q.readings.is_empty(), "{text}: {:?}", q.readings);
    }
    // A described state needs WordNet's antonyms for "on" to be read as "off"; without them it
    // is still a statement, undone through the scenario's actions (no state word read).
    let state = p.parse("The hall light is still on.");
    assert_eq!(state.goal_text.as_deref(), Some("~Active(HallLight)"));
    assert!(state.readings.is_empty());
    // The negative prefix is English, not WordNet: it still undoes "unplugged".
    let rhs_path = format!(
        "{}/../../scenarios/robothow_small.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let rhs = Scenario::from_file(&rhs_path).expect("scenario");
    assert_eq!(
        Parser::new(&rhs)
            .parse("The fridge is unplugged.")
            .goal_text
            .as_deref(),
        Some("IsPlugged(fridge)")
    );

    // What lacks is said once, per resource, naming the package and the path.
    let missing = &resources().missing;
    assert_eq!(missing.len(), 2, "{missing:?}");
    assert!(missing[0].contains("wordnet-base") && missing[0].contains("index.noun"));
    assert!(missing[1].contains("wamerican") && missing[1].contains("american-english"));
    let _ = std::fs::remove_dir_all(&empty);
}
