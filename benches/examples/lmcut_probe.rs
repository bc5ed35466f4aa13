//! Prints the LM-cut estimate from a PDDL task's start state (to compare with Fast Downward's
//! "Initial heuristic value for lmcut"), next to a from-scratch reference computation (h_max
//! recomputed every round, tied supports broken first-in-list or last-in-list), which shows
//! how far the planner's value depends on tie-breaking:
//! `cargo run --release -p obtea-benches --example lmcut_probe -- DOMAIN PROBLEM [SECONDS]`
//! (with SECONDS, also the default PDDL planner's search within that time: cost, expansions).
//! `OBTEA_PROBE_DUMP=1` lists the ground actions on stderr; `OBTEA_PROBE_OPS=FILE` restricts the
//! reference to the actions named in FILE, one a line (e.g. Fast Downward's `output.sas` operators).

use obtea_planner::LmCutHeuristic;
use obtea_scenario::Scenario;

const INF: u64 = u64::MAX;

/// Textbook LM-cut over the whole scenario (positive preconditions and add effects only).
fn reference(sc: &Scenario, goal: &[usize], last_tie: bool) -> Option<u64> {
    let n = sc.n_atoms();
    let (t, g) = (n, n + 1);
    let mut pre: Vec<Vec<usize>> = Vec::new();
    let mut add: Vec<Vec<usize>> = Vec::new();
    let mut cost: Vec<u64> = Vec::new();
    let keep: Option<std::collections::HashSet<String>> =
        std::env::var("OBTEA_PROBE_OPS").ok().map(|f| {
            std::fs::read_to_string(f)
                .unwrap()
                .lines()
                .map(str::to_string)
                .collect()
        });
    for a in &sc.actions {
        if keep.as_ref().is_some_and(|k| !k.contains(&a.name)) {
            continue;
        }
        let mut p: Vec<usize> = a.pre.pos.ones().collect();
        if p.is_empty() {
            p.push(t);
        }
        pre.push(p);
        add.push(a.add.ones().collect());
        cost.push(a.cost);
    }
    pre.push(if goal.is_empty() {
        vec![t]
    } else {
        goal.to_vec()
    });
    add.push(vec![g]);
    cost.push(0);
    let start: Vec<usize> = sc.initial_state.0.ones().chain([t]).collect();
    let mut h = 0u64;
    loop {
        let mut hm = vec![INF; n + 2];
        for &s in &start {
            hm[s] = 0;
        }
        loop {
            let mut changed = false;
            for o in 0..pre.len() {
                let b = pre[o].iter().map(|&p| hm[p]).max().unwrap_or(0);
                if b == INF {
                    continue;
                }
                for &r in &add[o] {
                    if b + cost[o] < hm[r] {
                        hm[r] = b + cost[o];
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        match hm[g] {
            INF => return None,
            0 => return Some(h),
            _ => {}
        }
        let pcf: Vec<Option<usize>> = pre
            .iter()
            .map(|p| {
                let m = p.iter().map(|&q| hm[q]).max().unwrap_or(0);
                if m == INF {
                    return None;
                }
                let mut it = p.iter().filter(|&&q| hm[q] == m);
                if last_tie { it.next_back() } else { it.next() }.copied()
            })
            .collect();
        let mut zone = vec![false; n + 2];
        zone[g] = true;
        let mut stack = vec![g];
        while let Some(q) = stack.pop() {
            for o in 0..pre.len() {
                if cost[o] == 0 && add[o].contains(&q) {
                    if let Some(p) = pcf[o] {
                        if !zone[p] {
                            zone[p] = true;
                            stack.push(p);
                        }
                    }
                }
            }
        }
        let mut reached = vec![false; n + 2];
        let mut stack = start.clone();
        for &s in &start {
            reached[s] = true;
        }
        let mut cut = vec![false; pre.len()];
        while let Some(q) = stack.pop() {
            for o in 0..pre.len() {
                if pcf[o] != Some(q) {
                    continue;
                }
                if add[o].iter().any(|&r| zone[r]) {
                    cut[o] = true;
                    continue;
                }
                for &r in &add[o] {
                    if !reached[r] {
                        reached[r] = true;
                        stack.push(r);
                    }
                }
            }
        }
        let m = (0..pre.len()).filter(|&o| cut[o]).map(|o| cost[o]).min()?;
        for o in 0..pre.len() {
            if cut[o] {
                cost[o] -= m;
            }
        }
        h += m;
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (domain, problem, search) = match &args[..] {
        [_, d, p] => (d, p, None),
        [_, d, p, s] => (d, p, Some(s.parse::<f64>().expect("SECONDS"))),
        _ => {
            eprintln!("usage: lmcut_probe DOMAIN PROBLEM [SECONDS]");
            std::process::exit(2);
        }
    };
    let imported =
        obtea_pddl::from_files(domain.as_ref(), problem.as_ref()).unwrap_or_else(|e| panic!("{e}"));
    let sc = imported.scenario;
    let subgoals = imported.goal.subgoals(sc.n_atoms());
    let mut h = LmCutHeuristic::new(&sc, &sc.initial_state, &subgoals[0]);
    let goal: Vec<usize> = subgoals[0].pos.ones().collect();
    eprintln!(
        "{} atoms, {} ground actions",
        sc.n_atoms(),
        sc.actions.len()
    );
    if std::env::var_os("OBTEA_PROBE_DUMP").is_some() {
        for a in &sc.actions {
            let names = |b: &obtea_scenario::AtomSet| sc.atom_names(b).join(" ");
            eprintln!(
                "{} c={} pre[{}] add[{}] del[{}]",
                a.name,
                a.cost,
                names(&a.pre.pos),
                names(&a.add),
                names(&a.del)
            );
        }
    }
    println!(
        "planner {:?}, reference first-tie {:?}, last-tie {:?}",
        h.estimate(&sc.initial_state),
        reference(&sc, &goal, false),
        reference(&sc, &goal, true)
    );
    // With SECONDS: also the default PDDL planner's search, bounded by that time.
    if let Some(secs) = search {
        let cfg = obtea_planner::PlannerConfig {
            algorithm: obtea_planner::Algorithm::PDDL_DEFAULT,
            max_expanded: None,
            timeout: Some(std::time::Duration::from_secs_f64(secs)),
            ..Default::default()
        };
        let t0 = std::time::Instant::now();
        match obtea_planner::plan(&sc, &subgoals, &sc.initial_state, &cfg) {
            Ok(r) => println!(
                "search: cost {} expanded {} in {:.3}s",
                r.cost,
                r.expanded,
                t0.elapsed().as_secs_f64()
            ),
            Err(e) => println!("search: {e} after {:.3}s", t0.elapsed().as_secs_f64()),
        }
    }
}
