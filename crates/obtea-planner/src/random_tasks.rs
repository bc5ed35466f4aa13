//! Random small scenarios for tests that compare two ways of planning the same goal: one
//! object `x`, unary predicates `P0…`, actions with positive and negative preconditions and
//! add and delete effects, a few initial atoms, and a goal conjunction that may negate atoms.

use obtea_scenario::{Goal, Scenario, ScenarioBuilder};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::ops::Range;

/// How many of each part a random task has (each drawn from its range), and how often a
/// precondition or goal literal is positive. Counts are `i32` as the tests were first written
/// with, so that the draws, and so the cases, stay the same.
pub(crate) struct Shape {
    pub actions: Range<i32>,
    pub pre: Range<i32>,
    pub pre_positive: f64,
    pub add: Range<i32>,
    pub del: Range<i32>,
    pub init: Range<i32>,
    pub goal: Range<i32>,
    pub goal_positive: f64,
}

/// A random task over `atoms` predicates, or `None` when the draw makes no valid scenario or
/// goal (the caller moves on to the next draw).
pub(crate) fn random_task(
    rng: &mut ChaCha8Rng,
    atoms: i32,
    shape: &Shape,
) -> Option<(Scenario, Goal)> {
    let mut b = ScenarioBuilder::new("random");
    b.add_type("T", &["x"]);
    for i in 0..atoms {
        b.add_predicate(&format!("P{i}"), &["T"]);
    }
    let lit = |rng: &mut ChaCha8Rng, pos: f64| {
        let p = rng.gen_range(0..atoms);
        format!("{}P{p}(x)", if rng.gen_bool(pos) { "" } else { "~" })
    };
    let atom = |rng: &mut ChaCha8Rng| format!("P{}(x)", rng.gen_range(0..atoms));
    for k in 0..rng.gen_range(shape.actions.clone()) {
        let pre: Vec<String> = (0..rng.gen_range(shape.pre.clone()))
            .map(|_| lit(rng, shape.pre_positive))
            .collect();
        let add: Vec<String> = (0..rng.gen_range(shape.add.clone()))
            .map(|_| atom(rng))
            .collect();
        let del: Vec<String> = (0..rng.gen_range(shape.del.clone()))
            .map(|_| atom(rng))
            .collect();
        b.add_action(
            &format!("A{k}(x)"),
            &strs(&pre),
            &strs(&add),
            &strs(&del),
            rng.gen_range(0..6),
        );
    }
    let init: Vec<String> = (0..rng.gen_range(shape.init.clone()))
        .map(|_| atom(rng))
        .collect();
    b.initial(&strs(&init));
    let sc = b.finish().ok()?;
    let text: Vec<String> = (0..rng.gen_range(shape.goal.clone()))
        .map(|_| lit(rng, shape.goal_positive))
        .collect();
    let goal = sc.parse_goal(&text.join(" & ")).ok()?;
    Some((sc, goal))
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}
