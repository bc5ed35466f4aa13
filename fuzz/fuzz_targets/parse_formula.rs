//! Arbitrary text through the whole crate: parsing must not panic, and every formula that
//! parses must survive DNF conversion and a Display → parse round trip unchanged.

#![no_main]

use libfuzzer_sys::fuzz_target;
use obtea_logic::{parse_formula, Atom, DnfError, Formula, Span};

fn without_spans(f: Formula) -> Formula {
    f.map_atoms(&mut |a| Atom {
        span: Span::default(),
        ..a
    })
}

fn check(text: &str) {
    let Ok(f) = parse_formula(text) else { return };
    for a in f.atoms() {
        assert!(
            text.get(a.span.start..a.span.end).is_some(),
            "bad span {:?}",
            a.span
        );
    }
    match f.dnf(64) {
        Ok(d) => {
            let _ = d.to_string();
            // Spot-check equivalence on the all-false and all-true assignments.
            for v in [false, true] {
                assert_eq!(f.eval(&mut |_| v), d.eval(|_| v), "{text:?} vs {d}");
            }
        }
        Err(DnfError::TooManyTerms { .. } | DnfError::TooManyLiterals { .. } | DnfError::DeadlineReached) => {}
    }
    let shown = f.to_string();
    let again = parse_formula(&shown)
        .unwrap_or_else(|e| panic!("{text:?} displays as {shown:?}, which fails: {e}"));
    assert_eq!(again.to_string(), shown);
    assert_eq!(
        without_spans(again),
        without_spans(f),
        "{text:?} -> {shown:?}"
    );
}

fuzz_target!(|data: &[u8]| {
    match std::str::from_utf8(data) {
        Ok(text) => check(text),
        Err(_) => check(&String::from_utf8_lossy(data)),
    }
});
