//! The two ways an answer matches a reference goal, and end-to-end success.

#[path = "../../obtea-llm/tests/common/mod.rs"]
mod common;

use common::cafe;
use obtea_eval::{end_to_end, equivalent, ia_paper, EQUIVALENCE_BUDGET};

#[test]
fn intent_accuracy_two_ways() {
    let sc = cafe();
    let g = |s: &str| sc.parse_goal(s).unwrap();
    let reference = g("On_Coffee_Table3 & Active_AC");
    // Paper: reference literals ⊆ answer literals, so a disjunction of them counts as correct.
    assert!(ia_paper(&reference, &g("Active_AC & On_Coffee_Table3")));
    assert!(ia_paper(&reference, &g("On_Coffee_Table3 | Active_AC")));
    assert!(!ia_paper(&reference, &g("On_Coffee_Table3")));
    // Strict: logical equivalence.
    let eq = |a: &str, b: &str| equivalent(&g(a).dnf, &g(b).dnf, EQUIVALENCE_BUDGET);
    assert_eq!(
        eq(
            "On_Coffee_Table3 & Active_AC",
            "Active_AC & On_Coffee_Table3"
        ),
        Some(true)
    );
    assert_eq!(
        eq(
            "On_Coffee_Table3 & Active_AC",
            "On_Coffee_Table3 | Active_AC"
        ),
        Some(false)
    );
    assert_eq!(
        eq(
            "~(Active_AC | Closed_Curtain)",
            "~Active_AC & ~Closed_Curtain"
        ),
        Some(true)
    );
    assert_eq!(
        eq("Active_AC | Active_AC & Closed_Curtain", "Active_AC"),
        Some(true)
    );
    assert_eq!(
        eq(
            "(Active_AC | ~Active_TubeLight) & Closed_Curtain",
            "Active_AC & Closed_Curtain | ~Active_TubeLight & Closed_Curtain"
        ),
        Some(true)
    );
    assert_eq!(
        eq("On_Bernachon_WindowTable6", "On_Bernachon_BrightTable6"),
        Some(true),
        "aliases resolve"
    );
    assert_eq!(eq("Active_AC", "Active_HallLight"), Some(false));
}

#[test]
fn end_to_end_success_is_judged_on_the_reference_goal() {
    let sc = cafe();
    let g = |s: &str| sc.parse_goal(s).unwrap();
    let reference = g("On_Coffee_Table3");
    assert_eq!(
        end_to_end(&sc, &g("On_Coffee_Table3 & Active_AC"), &reference).ok(),
        Some(true)
    );
    assert_eq!(
        end_to_end(&sc, &g("Active_AC"), &reference).ok(),
        Some(false)
    );
}
