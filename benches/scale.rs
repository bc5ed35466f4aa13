//! Generated scenarios at scale (issue 12's representation bar): `n` objects of one type with
//! one unary action, and the café of `scenarios/cafe.toml` with `n` more items. Shared by the
//! `grounding` bench, the `scale_scenarios` example (which writes them out for `obtea check`)
//! and the test that grounds them.

use std::fmt::Write;

/// `n` objects `O1`…`On` of type `Thing`, one predicate `Done(Thing)` and one unary action
/// `Do(x: Thing)` that adds `Done(x)`: `n` atoms and `n` ground actions.
pub fn one_unary_action_toml(n: usize) -> String {
    let mut s = String::from(
        "[scenario]\nname = \"unary\"\ndescription = \"Many objects of one type, one unary action.\"\n\n[types]\nThing = [",
    );
    push_names(&mut s, "O", n);
    s.push_str(
        "]\n\n[predicates]\nDone = [\"Thing\"]\n\n[[action]]\nsignature = \"Do(x: Thing)\"\ncost = 1\nadd = [\"Done(x)\"]\n\n[initial]\nstate = []\n",
    );
    s
}

/// `cafe_text` (the text of `scenarios/cafe.toml`) with `n` more items `Item1`…`Itemn` in its
/// `Item` type: every item-indexed predicate and action schema grows with them.
pub fn cafe_with_items_toml(cafe_text: &str, n: usize) -> String {
    let key = "Item = [";
    let at = cafe_text
        .find(key)
        .expect("the café declares `Item = [` in [types]")
        + key.len();
    let mut extra = String::new();
    push_names(&mut extra, "Item", n);
    extra.push_str(", ");
    let mut s = String::with_capacity(cafe_text.len() + extra.len());
    s.push_str(&cafe_text[..at]);
    s.push_str(&extra);
    s.push_str(&cafe_text[at..]);
    s
}

/// `"P1", "P2", …` (no trailing comma).
fn push_names(s: &mut String, prefix: &str, n: usize) {
    for i in 1..=n {
        if i > 1 {
            s.push_str(", ");
        }
        let _ = write!(s, "\"{prefix}{i}\"");
    }
}
