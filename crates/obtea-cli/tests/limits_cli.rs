//! Limits that must bound the whole call: each case runs the binary as a child and checks its
//! exit code, that it did not panic or abort, that it ended within the stated limit + 0.5 s and
//! (where `--max-memory` is given) that its peak RSS stayed within it + 64 MiB. The bar is the
//! limit itself, so wall time and RSS are measured here rather than in a benchmark.

mod common;

use common::{fresh_dir as scratch, obtea_measured as run, repo_root};
use std::path::Path;
use std::process::Command;

fn scenario(name: &str) -> std::path::PathBuf {
    repo_root().join("scenarios").join(name)
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    common::write_file(dir, name, text).display().to_string()
}

fn objects(n: usize) -> String {
    (0..n).map(|i| format!("o{i} ")).collect()
}

/// 24 café atoms: 12 pairs make a goal of 4 096 DNF terms.
const ATOMS: [&str; 24] = [
    "On(ADMilk,Bar2)",
    "On(ADMilk,BrightTable6)",
    "On(ADMilk,Table3)",
    "On(Bernachon,Bar)",
    "On(Bernachon,Table1)",
    "On(Chips,Bar)",
    "On(Chips,BrightTable6)",
    "On(Chips,Table2)",
    "On(Coffee,Bar2)",
    "On(Coffee,CoffeeStation)",
    "On(Coffee,Table1)",
    "On(Coffee,Table2)",
    "On(Coffee,WaterStation)",
    "On(Dessert,Bar)",
    "On(Dessert,Table1)",
    "On(MilkDrink,BrightTable6)",
    "On(MilkDrink,CoffeeStation)",
    "On(Milk,BrightTable6)",
    "On(Milk,CoffeeStation)",
    "On(NFCJuice,Bar)",
    "On(NFCJuice,Bar2)",
    "On(NFCJuice,CoffeeStation)",
    "On(NFCJuice,WaterStation)",
    "On(Softdrink,Bar2)",
];

#[test]
fn twenty_free_parameters_exit_5_at_once_instead_of_aborting() {
    let dir = scratch("free20");
    let params: String = (0..20).map(|i| format!("?x{i} ")).collect();
    let d = write(
        &dir,
        "d.pddl",
        &format!("(define (domain d) (:predicates (p)) (:action a :parameters ({params}) :precondition () :effect (p)))"),
    );
    let p = write(
        &dir,
        "p.pddl",
        "(define (problem q) (:domain d) (:objects o1 o2 o3) (:init) (:goal (p)))",
    );
    let r = run(
        &dir,
        &[
            "plan",
            "--domain",
            &d,
            "--problem",
            &p,
            "--max-memory",
            "256",
        ],
    );
    assert_eq!(r.code, Some(5), "{}", r.stderr);
    assert!(r.stderr.contains("binding limit"), "{}", r.stderr);
    assert!(r.peak_rss_mib < 256.0 + 64.0, "{} MiB", r.peak_rss_mib);
}

#[test]
fn timeout_bounds_pddl_grounding_every_time() {
    // 999² ground actions: grounding alone takes longer than the limit (it once stopped in
    // 0.11 s in most runs and after 3.5–7 s in others).
    let dir = scratch("ground999");
    let d = write(
        &dir,
        "d.pddl",
        "(define (domain d) (:predicates (p ?a ?b)) (:action a :parameters (?x ?y) :precondition () :effect (p ?x ?y)))",
    );
    let p = write(
        &dir,
        "p.pddl",
        &format!(
            "(define (problem q) (:domain d) (:objects {}) (:init) (:goal (p o1 o2)))",
            objects(999)
        ),
    );
    for timeout in ["0.1", "1", "0.1", "1", "0.1"] {
        let r = run(
            &dir,
            &[
                "plan",
                "--domain",
                &d,
                "--problem",
                &p,
                "--timeout",
                timeout,
            ],
        );
        let limit: f64 = timeout.parse().unwrap();
        assert_eq!(r.code, Some(5), "{}", r.stderr);
        assert!(
            r.wall.as_secs_f64() < limit + 0.5,
            "{timeout} s: took {:?}",
            r.wall
        );
    }
}

#[test]
fn timeout_bounds_a_whole_goal_file() {
    // 1 000 goals of 4 096 DNF terms: each alone may use the limit; together they must not.
    let dir = scratch("dnf1000");
    let pairs = ATOMS;
    let goal: Vec<String> = pairs
        .chunks(2)
        .map(|p| format!("({} | {})", p[0], p[1]))
        .collect();
    let line = goal.join(" & ") + "\n";
    let goals = write(&dir, "goals.txt", &line.repeat(1000));
    let cafe = scenario("cafe.toml").display().to_string();
    let r = run(&dir, &["plan", &cafe, "--goals", &goals, "--timeout", "2"]);
    assert_eq!(r.code, Some(5), "{}", r.stderr);
    assert!(r.wall.as_secs_f64() < 2.5, "took {:?}", r.wall);
    // Either the remaining goals were reported as not planned or, on a loaded machine, the
    // watchdog ended a search that was slow to notice the deadline.
    let stopped = [
        "not planned: the call reached its --timeout",
        "did not end within --timeout",
    ];
    assert!(stopped.iter().any(|m| r.stderr.contains(m)), "{}", r.stderr);
}

#[test]
fn max_memory_bounds_a_long_goal_file() {
    // Every goal, tree and output line used to be held at once (1.5 GB for a million lines).
    let dir = scratch("goals100k");
    let goals = write(
        &dir,
        "goals.txt",
        &"Active(AC) & Closed(Curtain)\n".repeat(100_000),
    );
    let cafe = scenario("cafe.toml").display().to_string();
    let r = run(
        &dir,
        &["plan", &cafe, "--goals", &goals, "--max-memory", "64"],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(r.peak_rss_mib < 64.0 + 64.0, "{} MiB", r.peak_rss_mib);
    let out = std::fs::read_to_string(dir.join("stdout.txt")).unwrap();
    assert_eq!(out.lines().count(), 100_000);
}

#[test]
fn a_goal_line_stopped_by_a_dnf_limit_counts_as_a_limit_not_invalid() {
    // 4 096 terms of 12 literals exceed the literal bound --max-memory 1 gives the expansion.
    let dir = scratch("dnfmem");
    let pairs: Vec<String> = ATOMS
        .chunks(2)
        .map(|p| format!("({} | {})", p[0], p[1]))
        .collect();
    let goals = write(&dir, "goals.txt", &(pairs.join(" & ") + "\n"));
    let cafe = scenario("cafe.toml").display().to_string();
    let r = run(
        &dir,
        &["plan", &cafe, "--goals", &goals, "--max-memory", "1"],
    );
    assert_eq!(r.code, Some(5), "{}", r.stderr);
}

#[test]
fn a_pddl_goal_over_the_dnf_term_cap_is_planned_as_a_formula_and_with_goal_exits_3() {
    let dir = scratch("pddldnf");
    let d = write(
        &dir,
        "d.pddl",
        "(define (domain d) (:predicates (p ?a) (q ?a)) (:action a :parameters (?x) :precondition () :effect (p ?x)))",
    );
    let ors: String = (0..13)
        .map(|i| format!("(or (p o{i}) (q o{i})) "))
        .collect();
    let p = write(
        &dir,
        "p.pddl",
        &format!(
            "(define (problem q) (:domain d) (:objects {}) (:init) (:goal (and {ors})))",
            objects(13)
        ),
    );
    let r = run(&dir, &["plan", "--domain", &d, "--problem", &p]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let goal: Vec<String> = (0..13).map(|i| format!("(p(o{i}) | q(o{i}))")).collect();
    let r = run(
        &dir,
        &[
            "plan",
            "--domain",
            &d,
            "--problem",
            &p,
            "--goal",
            &goal.join(" & "),
        ],
    );
    assert_eq!(r.code, Some(3), "{}", r.stderr);
}

#[test]
fn help_and_version_to_a_full_device_fail() {
    for args in [&["--version"][..], &["--help"], &["plan", "--help"]] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let status = Command::new(env!("CARGO_BIN_EXE_obtea"))
            .args(args)
            .stdout(full)
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(1), "{args:?}");
    }
}
