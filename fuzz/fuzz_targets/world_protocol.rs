//! Arbitrary text as what a world says over `obtea run --world stdio` (the café scenario): the
//! first line answers `hello`, every further line answers one `act`. Reading must not panic;
//! every error names the message it is about and quotes nothing raw (no control character, at
//! most a bounded excerpt); a new `goal` goes through the goal checker, whose report must not
//! panic either; the observed state only ever holds the scenario's atoms.

#![no_main]

use libfuzzer_sys::fuzz_target;
use obtea_exec::protocol::{ProtocolError, Session};

#[path = "common/cafe.rs"]
mod cafe;
use cafe::cafe;

fn check_error(e: &ProtocolError, line: usize) {
    let shown = e.to_string();
    assert!(
        !shown.chars().any(char::is_control),
        "raw control character in a protocol error: {shown:?}"
    );
    assert!(
        shown.starts_with(&format!("world message {line}:")),
        "error not located at message {line}: {shown}"
    );
    // Names are quoted as excerpts, serde's messages hold only short pieces of the input.
    assert!(shown.len() < 2048, "unbounded error message ({} bytes)", shown.len());
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let sc = cafe();
    let mut s = Session::new(sc);
    s.hello("On(Coffee,Table1)");
    let mut lines = text.lines();
    let Some(first) = lines.next() else { return };
    if let Err(e) = s.on_ready(first) {
        check_error(&e, 1);
        return;
    }
    for (k, line) in lines.enumerate() {
        let action = (k % sc.actions.len()) as u32;
        // Every third act also preempts another action (the protocol's optional `halt`).
        let halt = (k % 3 == 2).then(|| ((k + 1) % sc.actions.len()) as u32);
        s.act(action, halt);
        match s.on_result(line) {
            Ok(outcome) => {
                if let Some(g) = outcome.goal {
                    if let Err(e) = sc.parse_goal(&g) {
                        let report = e.report("goal", &g);
                        assert!(!report.is_empty());
                    }
                }
            }
            Err(e) => {
                check_error(&e, k + 2);
                return;
            }
        }
        assert!(s.state().0.len() <= sc.n_atoms(), "state beyond the scenario's atoms");
    }
});
