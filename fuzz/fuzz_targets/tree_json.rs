//! Arbitrary text as a tree document for the café scenario: import must not panic, and an
//! imported tree must export and re-import to the same tree.

#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common/cafe.rs"]
mod cafe;
use cafe::cafe;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let sc = cafe();
    let Ok(tree) = obtea_export::from_json("fuzz.json", &text, sc) else {
        return;
    };
    let shown = obtea_export::to_json_string(&tree, sc);
    let again = obtea_export::from_json("again.json", &shown, sc)
        .unwrap_or_else(|e| panic!("an imported tree re-exports as invalid JSON: {e}\n{shown}"));
    assert_eq!(again, tree, "export/import round trip changed the tree");
});
