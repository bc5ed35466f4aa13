//! Prints the LM-cut estimate from a PDDL task's start state (to compare with Fast Downward's
//! "Initial heuristic value for lmcut"): `cargo run --release -p obtea-benches --example
//! lmcut_probe -- DOMAIN PROBLEM`.

use obtea_planner::LmCutHeuristic;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, domain, problem] = &args[..] else {
        eprintln!("usage: lmcut_probe DOMAIN PROBLEM");
        std::process::exit(2);
    };
    let imported =
        obtea_pddl::from_files(domain.as_ref(), problem.as_ref()).unwrap_or_else(|e| panic!("{e}"));
    let sc = imported.scenario;
    let subgoals = imported.goal.subgoals(sc.n_atoms());
    let mut h = LmCutHeuristic::new(&sc, &sc.initial_state, &subgoals[0]);
    println!("{:?}", h.estimate(&sc.initial_state));
}
