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
    // Small caps and a deadline: the fuzzer looks for panics and wrong round trips, and an
    // input that asks for a huge grounding must end in a limit error quickly, not in libFuzzer's
    // timeout or RSS limit (the limits themselves are tested in obtea-cli/tests/limits_cli.rs).
    let opt = obtea_pddl::GroundOptions {
        max_ground_actions: 20_000,
        max_atoms: 20_000,
        max_bindings: 2_000_000,
        deadline: std::time::Instant::now().checked_add(std::time::Duration::from_secs(2)),
        ..Default::default()
    };
    let Ok(imported) = obtea_pddl::to_scenario_with(&d, &p, &opt) else {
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
