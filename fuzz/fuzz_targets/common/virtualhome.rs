//! The VirtualHome scenario, loaded once per fuzzing process (targets that check input against
//! a second, larger real scenario with its own lexicon).

use obtea_scenario::Scenario;
use std::sync::OnceLock;

pub fn virtualhome() -> &'static Scenario {
    static SC: OnceLock<Scenario> = OnceLock::new();
    SC.get_or_init(|| {
        Scenario::from_toml(
            "virtualhome.toml",
            include_str!("../../../scenarios/virtualhome.toml"),
        )
        .expect("the VirtualHome scenario loads")
    })
}
