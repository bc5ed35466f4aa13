//! Tests of `lmcut.rs`: known values on hand-made tasks, and admissibility of the fresh,
//! incremental and chained estimates against h* on random tasks.

use super::*;
use crate::bits::Words;
use rand::{Rng, SeedableRng};
use std::collections::{BinaryHeap, HashMap};

fn words(atoms: &[usize]) -> Words {
    let mut w = Words::from_elem(0, 1);
    for &p in atoms {
        w[0] |= 1 << p;
    }
    w
}

fn action(pre: &[usize], add: &[usize], del: &[usize], cost: u64) -> FastAction {
    FastAction {
        pre_pos: words(pre),
        pre_neg: words(&[]),
        add: words(add),
        del: words(del),
        cost,
    }
}

#[test]
fn known_values_on_tiny_tasks() {
    // 0 -a(2)-> 1 -b(3)-> 2, or 0 -c(10)-> 2: two cuts, {b, c} at 3 then {a, c} at 2.
    let acts = [
        action(&[0], &[1], &[], 2),
        action(&[1], &[2], &[], 3),
        action(&[0], &[2], &[], 10),
    ];
    let mut h = LmCut::new(&acts, 3, &words(&[2]), &[]);
    assert_eq!(h.estimate(&words(&[0])), Some(5));
    assert_eq!(h.estimate(&words(&[1])), Some(3));
    assert_eq!(h.estimate(&words(&[2])), Some(0));
    // Two independent goal atoms: the costs add (h_max would say 3).
    let acts = [action(&[], &[0], &[], 2), action(&[], &[1], &[], 3)];
    let mut h = LmCut::new(&acts, 2, &words(&[0, 1]), &[]);
    assert_eq!(h.estimate(&words(&[])), Some(5));
    // Incremental: after the 2-cost action, its landmark is dropped and the other kept.
    assert_eq!(h.evaluate(&words(&[]), None), Some(5));
    let (ops, ends) = (h.lm_ops.clone(), h.lm_ends.clone());
    let parent = Landmarks {
        ops: &ops,
        ends: &ends,
    };
    assert_eq!(parent.total(), 5);
    assert_eq!(h.evaluate(&words(&[0]), Some((parent, 0))), Some(3));
    assert_eq!(h.landmarks().total(), 3);
    // Unreachable goal.
    let mut h = LmCut::new(&acts, 3, &words(&[2]), &[]);
    assert_eq!(h.estimate(&words(&[])), None);
}

/// An estimate (`None`: a dead end) is at most h* (`None`: unreachable).
fn assert_admissible(est: Option<u64>, opt: Option<u64>, what: &str) {
    match (est, opt) {
        (Some(e), Some(o)) => assert!(e <= o, "{what} {e} above h* {o}"),
        (None, Some(o)) => panic!("{what} claims a dead end, h* {o}"),
        _ => {}
    }
}

/// Optimal cost from `s` to a state holding `goal` (bitmask states), by Dijkstra.
fn h_star(acts: &[FastAction], s: u64, goal: u64) -> Option<u64> {
    h_star_neg(acts, s, goal, 0)
}

#[test]
fn admissible_fresh_and_incremental_on_random_tasks() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    for _ in 0..300 {
        let n = rng.gen_range(3..9usize);
        let k = rng.gen_range(2..12usize);
        let pick = |rng: &mut rand_chacha::ChaCha8Rng, p: f64| -> Vec<usize> {
            (0..n).filter(|_| rng.gen_bool(p)).collect()
        };
        let acts: Vec<FastAction> = (0..k)
            .map(|_| {
                let (pre, add, del) = (
                    pick(&mut rng, 0.25),
                    pick(&mut rng, 0.3),
                    pick(&mut rng, 0.3),
                );
                action(&pre, &add, &del, rng.gen_range(0..6))
            })
            .collect();
        let goal = pick(&mut rng, 0.3);
        let gw = words(&goal);
        let mut h = LmCut::new(&acts, n, &gw, &[]);
        let hs: Vec<Option<u64>> = (0..(1u64 << n)).map(|s| h_star(&acts, s, gw[0])).collect();
        for s in 0..(1u64 << n) {
            let sw = Words::from_elem(s, 1);
            let opt = hs[s as usize];
            let est = h.estimate(&sw);
            assert_admissible(est, opt, "LM-cut");
            if est.is_none() {
                continue;
            }
            assert_eq!(h.evaluate(&sw, None), est, "recording changes nothing");
            let (ops, ends) = (h.lm_ops.clone(), h.lm_ends.clone());
            let parent = Landmarks {
                ops: &ops,
                ends: &ends,
            };
            assert_eq!(
                Some(parent.total()),
                est,
                "the landmarks sum to the estimate"
            );
            for (i, a) in acts.iter().enumerate() {
                if a.pre_pos[0] & !s != 0 {
                    continue;
                }
                let t = (s & !a.del[0]) | a.add[0];
                let tw = Words::from_elem(t, 1);
                let opt = hs[t as usize];
                let child = h.evaluate(&tw, Some((parent, i as u32)));
                assert_admissible(child, opt, "incremental");
                if child.is_none() {
                    continue;
                }
                assert_eq!(Some(h.landmarks().total()), child);
                // A chain of incremental estimates (the lazy search's): the child's
                // landmarks, kept along each of its successors, stay admissible.
                let (cops, cends) = (h.lm_ops.clone(), h.lm_ends.clone());
                let kept = Landmarks {
                    ops: &cops,
                    ends: &cends,
                };
                for (j, b) in acts.iter().enumerate() {
                    if b.pre_pos[0] & !t != 0 {
                        continue;
                    }
                    let u = (t & !b.del[0]) | b.add[0];
                    let e = h.evaluate(&Words::from_elem(u, 1), Some((kept, j as u32)));
                    assert_admissible(e, hs[u as usize], "chained");
                }
            }
        }
    }
}

/// Optimal cost from `s` to a state holding `pos` and none of `neg`, with negative
/// preconditions, by Dijkstra.
fn h_star_neg(acts: &[FastAction], s: u64, pos: u64, neg: u64) -> Option<u64> {
    let mut best: HashMap<u64, u64> = HashMap::new();
    let mut queue = BinaryHeap::new();
    best.insert(s, 0);
    queue.push(std::cmp::Reverse((0u64, s)));
    while let Some(std::cmp::Reverse((c, x))) = queue.pop() {
        if best[&x] < c {
            continue;
        }
        if x & pos == pos && x & neg == 0 {
            return Some(c);
        }
        for a in acts {
            if a.pre_pos[0] & !x == 0 && a.pre_neg[0] & x == 0 {
                let y = (x & !a.del[0]) | a.add[0];
                let c2 = c + a.cost;
                if best.get(&y).is_none_or(|&b| c2 < b) {
                    best.insert(y, c2);
                    queue.push(std::cmp::Reverse((c2, y)));
                }
            }
        }
    }
    None
}

#[test]
fn negative_conditions_are_facts_of_their_own() {
    // Atom 0 (a cell blocked) must be freed (cost 5) before the move (cost 1) reaches 1:
    // ignoring the negative precondition gave 1, h* is 6.
    let mut mv = action(&[], &[1], &[], 1);
    mv.pre_neg = words(&[0]);
    let acts = [mv, action(&[], &[], &[0], 5)];
    let mut h = LmCut::new(&acts, 2, &words(&[1]), &words(&[]));
    assert_eq!(h.estimate(&words(&[0])), Some(6));
    assert_eq!(h.estimate(&words(&[])), Some(1));
    // A negative goal: 0 false, from a state with 0.
    let mut h = LmCut::new(&acts, 2, &words(&[]), &words(&[0]));
    assert_eq!(h.estimate(&words(&[0])), Some(5));
    assert_eq!(h.estimate(&words(&[])), Some(0));
    // An action that deletes and adds 0 does not free it.
    let acts = [acts[0].clone(), action(&[], &[0], &[0], 1)];
    let mut h = LmCut::new(&acts, 2, &words(&[1]), &words(&[]));
    assert_eq!(h.estimate(&words(&[0])), None);
}

#[test]
fn admissible_with_negative_preconditions_and_goals_on_random_tasks() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let mut stronger = 0;
    for _ in 0..300 {
        let n = rng.gen_range(3..8usize);
        let k = rng.gen_range(2..12usize);
        let pick = |rng: &mut rand_chacha::ChaCha8Rng, p: f64| -> Vec<usize> {
            (0..n).filter(|_| rng.gen_bool(p)).collect()
        };
        let acts: Vec<FastAction> = (0..k)
            .map(|_| {
                let mut a = action(
                    &pick(&mut rng, 0.2),
                    &pick(&mut rng, 0.3),
                    &pick(&mut rng, 0.3),
                    rng.gen_range(0..6),
                );
                a.pre_neg = words(&pick(&mut rng, 0.2));
                a.pre_neg[0] &= !a.pre_pos[0];
                a
            })
            .collect();
        let (pos, neg) = (words(&pick(&mut rng, 0.3)), words(&pick(&mut rng, 0.2)));
        let neg = Words::from_elem(neg[0] & !pos[0], 1);
        let mut h = LmCut::new(&acts, n, &pos, &neg);
        let mut weak = LmCut::new(&acts, n, &pos, &[]);
        for s in 0..(1u64 << n) {
            let sw = Words::from_elem(s, 1);
            let opt = h_star_neg(&acts, s, pos[0], neg[0]);
            let est = h.estimate(&sw);
            assert_admissible(est, opt, "LM-cut with negative conditions");
            let Some(e) = est else { continue };
            // The positive-only relaxation is weaker or equal (it relaxes more).
            let w = weak.estimate(&sw).unwrap_or(u64::MAX);
            stronger += usize::from(e > w);
            assert_eq!(h.evaluate(&sw, None), est, "recording changes nothing");
            let (ops, ends) = (h.lm_ops.clone(), h.lm_ends.clone());
            let parent = Landmarks {
                ops: &ops,
                ends: &ends,
            };
            for (i, a) in acts.iter().enumerate() {
                if a.pre_pos[0] & !s != 0 || a.pre_neg[0] & s != 0 {
                    continue;
                }
                let t = (s & !a.del[0]) | a.add[0];
                let child = h.evaluate(&Words::from_elem(t, 1), Some((parent, i as u32)));
                assert_admissible(child, h_star_neg(&acts, t, pos[0], neg[0]), "incremental");
            }
        }
    }
    assert!(stronger > 100, "only {stronger} estimates rose");
}

/// Cuts, each sorted, with their costs.
type Cuts = Vec<(Vec<u32>, u64)>;

/// LM-cut the plain way on the relaxed task `h` holds (its actions, facts and costs), from the
/// facts `start` with costs `left`: h_max by a fixpoint each round, the costliest
/// preconditions (the last of the tied ones), zone, reached facts and cut as fixpoints. The
/// estimate and its cuts (each sorted, in the order found).
#[allow(clippy::needless_range_loop)] // actions index several arrays, as in the definition
fn plain_lmcut(h: &LmCut, start: &[u32], mut left: Vec<u64>) -> Option<(u64, Cuts)> {
    let (k, goal) = (left.len(), h.goal());
    let mut cuts = Vec::new();
    let mut total = 0u64;
    loop {
        let mut hm = vec![INF; h.n];
        for &q in start {
            hm[q as usize] = 0;
        }
        let mut changed = true;
        while changed {
            changed = false;
            for a in 0..k {
                let v = h
                    .pre
                    .get(a)
                    .iter()
                    .map(|&p| hm[p as usize])
                    .max()
                    .unwrap_or(0);
                if v == INF {
                    continue;
                }
                for &r in h.add.get(a) {
                    if v + left[a] < hm[r as usize] {
                        hm[r as usize] = v + left[a];
                        changed = true;
                    }
                }
            }
        }
        match hm[goal] {
            INF => return None,
            0 => return Some((total, cuts)),
            _ => {}
        }
        let pcf: Vec<Option<u32>> = (0..k)
            .map(|a| {
                let pre = h.pre.get(a);
                let v = pre.iter().map(|&p| hm[p as usize]).max().unwrap_or(0);
                (v != INF).then(|| *pre.iter().rev().find(|&&p| hm[p as usize] == v).unwrap())
            })
            .collect();
        let mut zone = vec![false; h.n];
        zone[goal] = true;
        let mut changed = true;
        while changed {
            changed = false;
            for a in 0..k {
                if let Some(p) = pcf[a] {
                    let into = h.add.get(a).iter().any(|&r| zone[r as usize]);
                    if left[a] == 0 && into && !zone[p as usize] {
                        zone[p as usize] = true;
                        changed = true;
                    }
                }
            }
        }
        let mut reached = vec![false; h.n];
        for &q in start {
            reached[q as usize] = true;
        }
        let mut changed = true;
        while changed {
            changed = false;
            for a in 0..k {
                let from_reached = pcf[a].is_some_and(|p| reached[p as usize]);
                if from_reached && !h.add.get(a).iter().any(|&r| zone[r as usize]) {
                    for &r in h.add.get(a) {
                        changed |= !reached[r as usize];
                        reached[r as usize] = true;
                    }
                }
            }
        }
        let cut: Vec<u32> = (0..k as u32)
            .filter(|&a| {
                pcf[a as usize].is_some_and(|p| reached[p as usize])
                    && h.add.get(a as usize).iter().any(|&r| zone[r as usize])
            })
            .collect();
        let m = cut.iter().map(|&a| left[a as usize]).min().expect("a cut");
        assert!(m > 0, "a cut action with no cost left");
        for &a in &cut {
            left[a as usize] -= m;
        }
        total += m;
        cuts.push((cut, m));
    }
}

/// The cuts of the last `evaluate`, each sorted.
fn found_cuts(h: &LmCut) -> Cuts {
    h.landmarks()
        .iter()
        .map(|(ops, c)| {
            let mut ops = ops.to_vec();
            ops.sort_unstable();
            (ops, c)
        })
        .collect()
}

#[test]
fn same_cuts_as_plain_lmcut_on_random_tasks() {
    // The incremental h_max, the support lists, the zero-cost lists and the walks give the
    // values and cuts of the definition, fresh and from a parent's landmarks.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
    let (mut compared, mut rounds) = (0, 0);
    for _ in 0..250 {
        let n = rng.gen_range(3..10usize);
        let k = rng.gen_range(2..24usize);
        let pick = |rng: &mut rand_chacha::ChaCha8Rng, p: f64| -> Vec<usize> {
            (0..n).filter(|_| rng.gen_bool(p)).collect()
        };
        let acts: Vec<FastAction> = (0..k)
            .map(|_| {
                let mut a = action(
                    &pick(&mut rng, 0.25),
                    &pick(&mut rng, 0.3),
                    &pick(&mut rng, 0.3),
                    rng.gen_range(0..4),
                );
                a.pre_neg = words(&pick(&mut rng, 0.1));
                a.pre_neg[0] &= !a.pre_pos[0];
                a.del[0] &= !a.add[0];
                a
            })
            .collect();
        let (pos, neg) = (words(&pick(&mut rng, 0.3)), words(&pick(&mut rng, 0.1)));
        let neg = Words::from_elem(neg[0] & !pos[0], 1);
        let mut h = LmCut::new(&acts, n, &pos, &neg);
        for s in 0..(1u64 << n) {
            let sw = Words::from_elem(s, 1);
            let est = h.evaluate(&sw, None);
            let start = h.facts.clone();
            let want = plain_lmcut(&h, &start, h.cost.clone());
            assert_eq!(est, want.as_ref().map(|w| w.0), "fresh estimate");
            let Some((_, cuts)) = want else { continue };
            assert_eq!(found_cuts(&h), cuts, "fresh cuts");
            compared += 1;
            rounds += cuts.len();
            let (ops, ends) = (h.lm_ops.clone(), h.lm_ends.clone());
            let parent = Landmarks {
                ops: &ops,
                ends: &ends,
            };
            for via in 0..k as u32 {
                let t = rng.gen_range(0..(1u64 << n));
                let child = h.evaluate(&Words::from_elem(t, 1), Some((parent, via)));
                let mut left = h.cost.clone();
                let mut kept = Vec::new();
                for (ops, c) in parent.iter().filter(|(ops, _)| !ops.contains(&via)) {
                    for &o in ops {
                        left[o as usize] -= c;
                    }
                    let mut ops = ops.to_vec();
                    ops.sort_unstable();
                    kept.push((ops, c));
                }
                let h0: u64 = kept.iter().map(|x| x.1).sum();
                let start = h.facts.clone();
                let want = plain_lmcut(&h, &start, left);
                assert_eq!(
                    child,
                    want.as_ref().map(|w| h0 + w.0),
                    "incremental estimate"
                );
                if let Some((_, cuts)) = want {
                    kept.extend(cuts);
                    assert_eq!(found_cuts(&h), kept, "incremental cuts");
                }
            }
        }
    }
    assert!(
        compared > 2000 && rounds > 2000,
        "{compared} states, {rounds} cuts"
    );
}
