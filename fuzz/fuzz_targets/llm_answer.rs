//! Arbitrary text as a model's answer for the café scenario: cleaning, checking, error
//! reporting and feedback must not panic; cleaning must only ever return
//! text found in the answer; every message quoted back stays bounded and free of control
//! characters. The same text as a base URL must be shown without control characters, and
//! excerpts must respect their cap.

#![no_main]

use libfuzzer_sys::fuzz_target;
use obtea_llm::{
    answer_errors, check_answer, clean_answer, display_url, excerpt, feedback_message, Blacklists,
};

#[path = "common/cafe.rs"]
mod cafe;
use cafe::cafe;

fuzz_target!(|data: &[u8]| {
    let raw = String::from_utf8_lossy(data);
    let shown = display_url(&raw);
    assert!(!shown.chars().any(char::is_control), "{shown:?}");
    let cut = excerpt(&raw, 40);
    assert!(cut.chars().count() <= 41 && !cut.chars().any(char::is_control), "{cut:?}");
    let sc = cafe();
    let cleaned = clean_answer(&raw);
    assert!(raw.contains(cleaned.as_str()), "cleaning invented text");
    let checked = check_answer(sc, &raw);
    assert_eq!(checked.cleaned, cleaned);
    let Err(e) = &checked.result else { return };
    let errors = answer_errors(sc, &cleaned, e);
    assert!(!errors.is_empty(), "a rejected answer has no error");
    let mut bl = Blacklists::default();
    bl.add(&cleaned, e);
    let fb = feedback_message(&cleaned, &errors, &bl);
    assert!(
        !fb.chars().any(|c| c.is_control() && c != '\n'),
        "raw control character in feedback: {fb:?}"
    );
});
