use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::{HashMap, VecDeque};

const UNBOUNDED: CondLimits = CondLimits {
    deadline: None,
    max_bytes: usize::MAX,
};

/// The successor as PDDL defines it, written apart from `CondTask::apply`: effect conditions
/// read before, adds win over deletes.
fn successor(a: &CondAction, s: &[bool]) -> Vec<bool> {
    let lit = |&(x, v): &Lit| s[x as usize] == v;
    let mut add = vec![false; s.len()];
    let mut del = vec![false; s.len()];
    for e in &a.effects {
        if e.cond.iter().any(|t| t.iter().all(lit)) {
            for &(x, v) in &e.lits {
                if v {
                    add[x as usize] = true;
                } else {
                    del[x as usize] = true;
                }
            }
        }
    }
    (0..s.len()).map(|i| add[i] || (s[i] && !del[i])).collect()
}

/// Uniform-cost search over boolean vectors: the optimal cost, if any.
fn reference_cost(t: &CondTask) -> Option<u64> {
    let mut init = vec![false; t.atoms];
    for &a in &t.init {
        init[a as usize] = true;
    }
    let mut best: HashMap<Vec<bool>, u64> = HashMap::from([(init.clone(), 0)]);
    let mut queue = VecDeque::from([init]);
    // Bellman-Ford style relaxation: small tasks only.
    while let Some(s) = queue.pop_front() {
        let g = best[&s];
        for a in &t.actions {
            if a.pre.iter().all(|&(x, v)| s[x as usize] == v) {
                let n = successor(a, &s);
                if best.get(&n).is_none_or(|&old| g + a.cost < old) {
                    best.insert(n.clone(), g + a.cost);
                    queue.push_back(n);
                }
            }
        }
    }
    best.iter()
        .filter(|(s, _)| {
            t.goal
                .iter()
                .any(|term| term.iter().all(|&(x, v)| s[x as usize] == v))
        })
        .map(|(_, &g)| g)
        .min()
}

fn random_task(rng: &mut ChaCha8Rng) -> CondTask {
    let atoms = rng.gen_range(3..8usize);
    let lit = |rng: &mut ChaCha8Rng| (rng.gen_range(0..atoms as u32), rng.gen_bool(0.6));
    let actions = (0..rng.gen_range(1..6))
        .map(|i| CondAction {
            name: format!("a{i}"),
            cost: rng.gen_range(0..4),
            pre: (0..rng.gen_range(0..2)).map(|_| lit(rng)).collect(),
            effects: (0..rng.gen_range(1..5))
                .map(|_| CondEffect {
                    cond: (0..rng.gen_range(1..3))
                        .map(|_| (0..rng.gen_range(0..3)).map(|_| lit(rng)).collect())
                        .collect(),
                    lits: (0..rng.gen_range(1..3)).map(|_| lit(rng)).collect(),
                })
                .collect(),
        })
        .collect();
    CondTask {
        atoms,
        init: (0..atoms as u32).filter(|_| rng.gen_bool(0.4)).collect(),
        goal: (0..rng.gen_range(1..3))
            .map(|_| (0..rng.gen_range(1..3)).map(|_| lit(rng)).collect())
            .collect(),
        actions,
        goal_formula: None,
    }
}

fn bools(s: &[u64], n: usize) -> Vec<bool> {
    (0..n).map(|i| holds(s, (i as u32, true))).collect()
}

#[test]
fn optimal_on_random_tasks_with_conditional_effects() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut solved, mut unsolvable) = (0, 0);
    for _ in 0..400 {
        let t = random_task(&mut rng);
        match search(&t, &UNBOUNDED).unwrap() {
            CondOutcome::Plan { plan, .. } => {
                solved += 1;
                assert_eq!(Some(plan.cost), reference_cost(&t), "{t:?}");
                let steps = specialise(&t, &plan.steps).expect("the plan applies");
                let cost: u64 = plan.steps.iter().map(|&i| t.actions[i].cost).sum();
                assert_eq!(cost, plan.cost);
                assert_eq!(steps.len(), plan.steps.len());
            }
            CondOutcome::Unsolvable { .. } => {
                unsolvable += 1;
                assert_eq!(reference_cost(&t), None, "{t:?}");
            }
        }
    }
    assert!(solved > 100 && unsolvable > 10, "{solved} / {unsolvable}");
}

/// Wherever a specialised step's precondition holds, the original action applies and has
/// exactly the step's effects.
#[test]
fn specialised_steps_are_exact_where_they_apply() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut checked = 0;
    for _ in 0..300 {
        let t = random_task(&mut rng);
        let Ok(CondOutcome::Plan { plan, .. }) = search(&t, &UNBOUNDED) else {
            continue;
        };
        for st in specialise(&t, &plan.steps).unwrap() {
            let a = &t.actions[st.action];
            for bits in 0u64..(1 << t.atoms) {
                let s: Vec<bool> = (0..t.atoms).map(|i| bits >> i & 1 == 1).collect();
                if !st.pre.iter().all(|&(x, v)| s[x as usize] == v) {
                    continue;
                }
                assert!(a.pre.iter().all(|&(x, v)| s[x as usize] == v));
                let mut strips = s.clone();
                for &x in &st.del {
                    strips[x as usize] = false;
                }
                for &x in &st.add {
                    strips[x as usize] = true;
                }
                assert_eq!(strips, successor(a, &s), "{a:?} {st:?}");
                checked += 1;
            }
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn apply_reads_conditions_before_and_adds_win() {
    // A rotation: each token moves one place on, all at once.
    let rot = CondAction {
        name: "rot".into(),
        cost: 1,
        pre: vec![],
        effects: (0..3)
            .map(|i| CondEffect {
                cond: vec![vec![(i, true)]],
                lits: vec![(i, false), ((i + 1) % 3, true)],
            })
            .collect(),
    };
    let t = CondTask {
        atoms: 3,
        init: vec![0, 1],
        goal: vec![vec![(0, true), (2, true), (1, false)]],
        actions: vec![rot],
        goal_formula: None,
    };
    let mut out = Vec::new();
    t.apply(&t.actions[0], &t.initial_state(), &mut out, &mut Vec::new());
    assert_eq!(bools(&out, 3), [false, true, true]);
    let CondOutcome::Plan { plan, .. } = search(&t, &UNBOUNDED).unwrap() else {
        panic!("solvable")
    };
    assert_eq!(plan.steps, [0, 0]);
}

#[test]
fn the_limits_stop_the_search() {
    // A counter of 12 bits with only +1: 4 095 steps to the goal.
    let n = 12u32;
    let inc = CondAction {
        name: "inc".into(),
        cost: 1,
        pre: vec![],
        effects: (0..n)
            .map(|i| CondEffect {
                // Bit i flips when all lower bits are set.
                cond: vec![(0..i).map(|j| (j, true)).chain([(i, false)]).collect()],
                lits: vec![(i, true)],
            })
            .chain((0..n).map(|i| CondEffect {
                cond: vec![(0..=i).map(|j| (j, true)).collect()],
                lits: vec![(i, false)],
            }))
            .collect(),
    };
    let t = CondTask {
        atoms: n as usize,
        init: vec![],
        goal: vec![(0..n).map(|j| (j, true)).collect()],
        actions: vec![inc],
        goal_formula: None,
    };
    let tight = CondLimits {
        deadline: None,
        max_bytes: 1 << 10,
    };
    assert!(matches!(search(&t, &tight), Err(CondError::Memory { .. })));
    let past = CondLimits {
        deadline: Some(std::time::Instant::now()),
        max_bytes: usize::MAX,
    };
    assert!(matches!(search(&t, &past), Err(CondError::Timeout { .. })));
    let CondOutcome::Plan { plan, .. } = search(&t, &UNBOUNDED).unwrap() else {
        panic!("solvable")
    };
    assert_eq!(plan.cost, (1 << n) - 1);
}
