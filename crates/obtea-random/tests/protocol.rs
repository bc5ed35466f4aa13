//! The generator follows the protocol and is deterministic; a small setting run end to end
//! satisfies the paper's claims on every problem.

use obtea_planner::{optimal_forward, ForwardOutcome};
use obtea_random::experiment::{run_problem, ExperimentConfig};
use obtea_random::{generate, generate_many, problem_seed, RandomSetting};

fn small() -> RandomSetting {
    RandomSetting::new(10, 8, 14, 3)
}

#[test]
fn deterministic_per_setting_and_seed() {
    let s = small();
    let a = generate(&s, 42);
    let b = generate(&s, 42);
    assert_eq!(a.goal, b.goal);
    assert_eq!(a.start, b.start);
    assert_eq!(a.scenario.actions.len(), b.scenario.actions.len());
    for (x, y) in a.scenario.actions.iter().zip(&b.scenario.actions) {
        assert_eq!(
            (&x.name, &x.pre, &x.add, &x.del, x.cost),
            (&y.name, &y.pre, &y.add, &y.del, y.cost)
        );
    }
    assert_eq!(
        (a.literals, a.reached_states),
        (b.literals, b.reached_states)
    );
    let c = generate(&s, 43);
    assert!(
        c.goal != a.goal
            || c.start != a.start
            || c.scenario.actions.len() != a.scenario.actions.len()
    );
    let many = generate_many(&s, 3, 7);
    assert_eq!(many[2].goal, generate(&s, problem_seed(7, 2)).goal);
}

#[test]
fn protocol_shape() {
    for seed in 0..30 {
        let s = small();
        let p = generate(&s, seed);
        let sc = &p.scenario;
        assert_eq!(p.action_predicates, s.action_predicates);
        assert_eq!(p.actions, sc.actions.len());
        assert_eq!(sc.n_atoms(), s.objects * s.cond_predicates);
        let ostar = format!("(o{})", p.object);
        // Start and goal only at o*.
        for a in p.start.atoms().chain(p.goal.pos.ones().map(|x| x as u32)) {
            assert!(sc.atom_name(a).ends_with(&ostar), "{}", sc.atom_name(a));
        }
        assert!(p.goal.neg.is_clear());
        // Each main-path predicate A1..A10 is grounded at o*, on 1..|O| objects.
        for k in 1..=s.depth {
            let n = sc
                .actions
                .iter()
                .filter(|a| a.name.starts_with(&format!("A{k}(")))
                .count();
            assert!((1..=s.objects).contains(&n));
            assert!(sc.action_by_name(&format!("A{k}{ostar}")).is_some());
        }
        // Copies: at o*, 0..=MAC per main-path action, same pre/effects as the original.
        for k in 1..=s.depth {
            let orig = &sc.actions[sc.action_by_name(&format!("A{k}{ostar}")).unwrap() as usize];
            let copies: Vec<_> = sc
                .actions
                .iter()
                .filter(|a| a.name.starts_with(&format!("A{k}c")))
                .collect();
            assert!(copies.len() <= s.max_action_copies);
            for c in copies {
                assert!(c.name.ends_with(&ostar));
                assert_eq!((&c.pre, &c.add, &c.del), (&orig.pre, &orig.add, &orig.del));
                assert!((1..=100).contains(&c.cost));
            }
        }
        for a in &sc.actions {
            assert!((1..=100).contains(&a.cost));
            assert!(a.pre.neg.is_clear());
            assert!(!a.add.intersects(&a.del));
            assert!(
                !a.pre.pos.intersects(&a.add),
                "adds are drawn from predicates not in the preconditions"
            );
        }
        // The main path reaches the goal, so the exact search finds it.
        let f = optimal_forward(sc, std::slice::from_ref(&p.goal), &p.start, 1_000_000);
        assert!(
            matches!(f.outcome, ForwardOutcome::Optimal { .. }),
            "seed {seed}: {:?}",
            f.outcome
        );
    }
}

#[test]
fn propositional_case() {
    let s = RandomSetting::new(1, 10, 20, 0);
    let p = generate(&s, 5);
    assert_eq!(p.actions, 20);
    assert_eq!(p.scenario.n_atoms(), 10);
}

#[test]
fn paper_cases_are_the_ten_settings() {
    let c = RandomSetting::paper_cases();
    assert_eq!(c.len(), 10);
    assert_eq!(c[0], RandomSetting::new(100, 10, 10, 0));
    assert_eq!(c[9], RandomSetting::new(500, 50, 50, 5));
    assert!(c.iter().all(|s| s.validate().is_ok() && s.depth == 10));
}

/// The "must show", on 50 problems of each of two small settings.
#[test]
fn end_to_end_properties() {
    let cfg = ExperimentConfig::default();
    for s in [
        RandomSetting::new(20, 10, 20, 3),
        RandomSetting::new(30, 10, 10, 0),
    ] {
        let mut optimal_baseline = 0;
        for (i, p) in generate_many(&s, 50, 2024).iter().enumerate() {
            let r = run_problem(p, &cfg);
            assert!(
                r.violations.is_empty(),
                "setting {s}, problem {i}: {:?}",
                r.violations
            );
            let (b, o, nc) = (r.baseline.unwrap(), r.obtea.unwrap(), r.obtea_nc.unwrap());
            assert!(b.success && o.success && nc.success);
            let opt = r.optimum.expect("exact search finished");
            assert_eq!(o.cost, opt);
            assert!(o.cost <= b.cost);
            assert!(o.paper_condition_ticks <= nc.paper_condition_ticks);
            optimal_baseline += usize::from(b.cost == opt);
        }
        assert!(
            optimal_baseline < 50,
            "the baseline should miss the optimum sometimes"
        );
    }
}
