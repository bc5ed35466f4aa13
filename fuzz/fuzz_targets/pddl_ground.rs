//! Arbitrary text as a PDDL domain and problem (split at the first line `;;PROBLEM`; without
//! it the whole input is tried as both): parsing and grounding must not panic, and a grounded
//! scenario must export back to PDDL.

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
    let text = imported.goal.to_string();
    if let Ok(goal) = sc.goal_from_formula(&text, imported.goal, 4096) {
        let _ = obtea_pddl::scenario_to_pddl(sc, &goal.dnf);
    }
});
