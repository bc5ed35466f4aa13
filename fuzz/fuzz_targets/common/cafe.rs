//! The café scenario, loaded once per fuzzing process (targets that check input against a
//! real scenario).

use obtea_scenario::Scenario;
use std::sync::OnceLock;

pub fn cafe() -> &'static Scenario {
    static SC: OnceLock<Scenario> = OnceLock::new();
    SC.get_or_init(|| {
        Scenario::from_toml("cafe.toml", include_str!("../../../scenarios/cafe.toml"))
            .expect("the café scenario loads")
    })
}
