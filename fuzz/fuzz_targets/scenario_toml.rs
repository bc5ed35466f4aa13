//! Arbitrary text as a scenario file: loading must not panic, and a scenario that loads must
//! answer goal checks for its own examples and atoms without panicking.

#![no_main]

use libfuzzer_sys::fuzz_target;
use obtea_scenario::Scenario;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let sc = match Scenario::from_toml("fuzz.toml", &text) {
        Ok(sc) => sc,
        Err(e) => {
            let _ = (e.to_string(), e.diagnostics().len());
            return;
        }
    };
    for ex in &sc.examples {
        let _ = sc.parse_goal(&ex.goal);
    }
    for id in 0..sc.atoms.len().min(8) {
        let name = sc.atom_name(id as u32).to_string();
        let _ = sc.parse_goal(&name);
        let _ = sc.parse_goal(&format!("~{name} | {name}"));
    }
});
