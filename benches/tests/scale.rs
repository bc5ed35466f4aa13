//! The scale scenarios of issue 12 ground (their time and memory are measured by the
//! `grounding` bench and on `obtea check`, docs/performance.md, not here).

use obtea_benches::{repo_root, scale};
use obtea_scenario::{Scenario, ScenarioError};

#[test]
fn a_hundred_thousand_objects_with_one_unary_action_ground() {
    let n = 100_000;
    let sc = Scenario::from_toml("unary.toml", &scale::one_unary_action_toml(n))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (sc.objects.len(), sc.n_atoms(), sc.actions.len()),
        (n, n, n)
    );
    // Each ground action names its own atom only.
    let last = &sc.actions[n - 1];
    assert_eq!(sc.atom_names(&last.add), [format!("Done(O{n})")]);
    assert!(last.del.is_empty() && last.pre.is_empty());
    assert_eq!(sc.adders(last.add.as_slice()[0]), [(n - 1) as u32]);
}

fn cafe_text() -> String {
    std::fs::read_to_string(repo_root().join("scenarios/cafe.toml")).unwrap()
}

#[test]
fn the_cafe_with_more_items_grounds_like_the_cafe() {
    let base = Scenario::from_toml("cafe.toml", &cafe_text()).unwrap();
    let k = 1_000;
    let sc = Scenario::from_toml("cafe.toml", &scale::cafe_with_items_toml(&cafe_text(), k))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sc.objects.len(), base.objects.len() + k);
    // Per new item: PickUp, MoveTo and a PutDown per serving place (8).
    assert_eq!(sc.actions.len(), base.actions.len() + k * (1 + 1 + 8));
    let pick = &sc.actions[sc.action_by_name("PickUp(Item7)").unwrap() as usize];
    assert_eq!(sc.atom_names(&pick.add), ["Holding(Item7)"]);
    // `On(x, *)` deletes the item's 17 placements, `Exists(x)` and `Holding(Nothing)`.
    assert_eq!(pick.del.len(), 17 + 2);
}

#[test]
fn the_cafe_with_a_hundred_thousand_items_is_refused_at_a_limit_not_an_abort() {
    // Its ground task is itself too large (1.7 million `On` atoms; each of the 100 014 `MoveTo`
    // actions deletes every other `RobotNear` atom, 10^10 delete effects): the loader must say
    // so at once, located, without trying to allocate it.
    let err = Scenario::from_toml(
        "cafe.toml",
        &scale::cafe_with_items_toml(&cafe_text(), 100_000),
    )
    .unwrap_err();
    assert!(matches!(err, ScenarioError::Limit { .. }), "{err}");
}
