//! Arbitrary text as a PDDL domain and problem (split at the first line `;;PROBLEM`; without
//! it the whole input is tried as both): parsing and grounding must not panic, and a grounded
//! scenario's goal must re-parse from its text and the scenario must export back to PDDL.

#![no_main]

use libfuzzer_sys::fuzz_target;

const SEPARATOR: &str = "\n;;PROBLEM\n";

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (domain, problem) = text.split_once(SEPARATOR).unwrap_or((&text, &text));
    let (Ok(d), Ok(p)) = (
        obtea_pddl::parse_domain("d.pddl", domain),
        obtea_pddl::parse_problem("p.pddl", problem),
    ) else {
        return;
    };
    let Ok(imported) = obtea_pddl::to_scenario(&d, &p) else {
        return;
    };
    let sc = &imported.scenario;
    // The imported goal is already checked; its text is the scenario's default goal and must
    // read back as the same goal.
    let reparsed = sc.parse_goal(&imported.goal.text);
    assert!(
        reparsed.as_ref().is_ok_and(|g| g.dnf == imported.goal.dnf),
        "the imported goal `{}` does not re-parse to itself: {reparsed:?}",
        imported.goal.text
    );
    let _ = obtea_pddl::scenario_to_pddl(sc, &imported.goal.dnf);
});
