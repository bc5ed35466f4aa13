//! Settings are checked against the grounding caps before anything is generated: a setting
//! that once aborted at 5.8 GB is refused at once with what is too large.

use obtea_random::{generate, RandomSetting, SettingError};

#[test]
fn a_setting_too_large_to_ground_is_refused_before_generation() {
    let huge = RandomSetting {
        objects: 100_000,
        cond_predicates: 1000,
        action_predicates: 1000,
        max_action_copies: 0,
        depth: 1000,
    };
    let e = huge.validate().unwrap_err();
    assert!(matches!(e, SettingError::TooLarge { .. }), "{e}");
    assert!(e.to_string().contains("atoms"), "{e}");
}

#[test]
fn products_that_overflow_are_too_large_not_wrapped() {
    let s = RandomSetting {
        objects: usize::MAX,
        cond_predicates: 2,
        action_predicates: 10,
        max_action_copies: usize::MAX,
        depth: 10,
    };
    assert!(matches!(s.validate(), Err(SettingError::TooLarge { .. })));
    let s = RandomSetting {
        objects: 2,
        cond_predicates: 1,
        action_predicates: 1 << 17,
        max_action_copies: 0,
        depth: 10,
    };
    assert!(matches!(s.validate(), Err(SettingError::TooLarge { .. })));
}

#[test]
fn the_paper_settings_and_one_at_the_caps_still_generate() {
    for s in RandomSetting::paper_cases() {
        s.validate().unwrap();
    }
    // 2^20 atoms exactly: at the cap, accepted.
    let at_cap = RandomSetting::new(1 << 14, 64, 10, 0);
    at_cap.validate().unwrap();
    let small = RandomSetting::new(20, 5, 12, 2);
    let p = generate(&small, 7);
    assert!(!p.scenario.actions.is_empty());
}
