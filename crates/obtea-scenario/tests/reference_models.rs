//! The scenario files ground to exactly the reference models BTPG dumped (same action names,
//! preconditions, effects, costs and initial state).

use obtea_scenario::{datasets, Scenario};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

type Sig = (BTreeSet<String>, BTreeSet<String>, BTreeSet<String>, u64);

fn reference(name: &str) -> (BTreeMap<String, Sig>, BTreeSet<String>) {
    let path = datasets::default_dir().join("btpg").join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reference model {} missing: {e}", path.display()));
    let v: Value = serde_json::from_str(&text).unwrap();
    let set = |x: &Value| -> BTreeSet<String> {
        x.as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap().to_string())
            .collect()
    };
    let mut actions = BTreeMap::new();
    for a in v["actions"].as_array().unwrap() {
        let sig = (
            set(&a["pre"]),
            set(&a["add"]),
            set(&a["del"]),
            a["cost"].as_u64().unwrap(),
        );
        assert!(actions
            .insert(a["name"].as_str().unwrap().to_string(), sig)
            .is_none());
    }
    (actions, set(&v["initial_state"]))
}

fn ours(file: &str) -> (BTreeMap<String, Sig>, BTreeSet<String>, Scenario) {
    let sc =
        Scenario::from_file(root().join("scenarios").join(file)).unwrap_or_else(|e| panic!("{e}"));
    let mut actions = BTreeMap::new();
    for a in &sc.actions {
        let names = |b: &obtea_scenario::AtomSet| -> BTreeSet<String> {
            sc.atom_names(b).into_iter().collect()
        };
        let mut pre = names(&a.pre.pos);
        pre.extend(a.pre.neg.ones().map(|i| format!("~{}", sc.atoms[i].name)));
        actions.insert(a.name.clone(), (pre, names(&a.add), names(&a.del), a.cost));
    }
    let init = sc.state_names(&sc.initial_state).into_iter().collect();
    (actions, init, sc)
}

fn assert_same(mut want: BTreeMap<String, Sig>, got: BTreeMap<String, Sig>) {
    let missing: Vec<_> = want
        .keys()
        .filter(|k| !got.contains_key(*k))
        .cloned()
        .collect();
    let extra: Vec<_> = got
        .keys()
        .filter(|k| !want.contains_key(*k))
        .cloned()
        .collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "missing actions {missing:?}, extra actions {extra:?}"
    );
    for (name, g) in got {
        let w = want.remove(&name).unwrap();
        assert_eq!(g, w, "action {name} differs (pre, add, del, cost)");
    }
}

#[test]
fn cafe_grounds_to_the_reference_model() {
    let (want, want_init) = reference("RW_grounded.json");
    let (got, got_init, sc) = ours("cafe.toml");
    assert_eq!(sc.actions.len(), 174);
    assert_eq!(sc.n_atoms(), 306);
    assert_eq!(got_init, want_init);
    assert_same(want, got);
}

/// `Pred(a,b)` → (`Pred`, [`a`, `b`]); a leading `~` stays on the predicate.
fn split_atom(lit: &str) -> (String, Vec<String>) {
    match lit.split_once('(') {
        Some((p, rest)) => {
            let args = rest.strip_suffix(')').unwrap();
            (
                p.to_string(),
                args.split(',')
                    .filter(|s| !s.is_empty())
                    .map(String::from)
                    .collect(),
            )
        }
        None => (lit.to_string(), vec![]),
    }
}

/// Renames object `from` to `to` in every argument position of the literals.
fn rename_object(lits: &BTreeSet<String>, from: &str, to: &str) -> BTreeSet<String> {
    lits.iter()
        .map(|l| {
            let (p, args) = split_atom(l);
            let args: Vec<&str> = args
                .iter()
                .map(|a| if a == from { to } else { a.as_str() })
                .collect();
            if args.is_empty() {
                p
            } else {
                format!("{p}({})", args.join(","))
            }
        })
        .collect()
}

const SWITCHON_FIXED: [&str; 3] = ["microwave", "stove", "dishwasher"];

#[test]
fn virtualhome_grounds_to_the_reference_model_with_the_switchon_fix() {
    let (reference, want_init) = reference("VH_grounded.json");
    let (got, got_init, sc) = ours("virtualhome.toml");
    assert_eq!(sc.actions.len(), 1032);
    assert_eq!(sc.n_atoms(), 588);
    assert_eq!(got_init, want_init);
    assert_eq!(got_init.len(), 20);

    // The correction: the three SwitchOn actions get the preconditions of an ordinary SwitchOn
    // (derived from SwitchOn(coffeemaker) by renaming its object) plus IsClose(x).
    let normal = &reference["SwitchOn(coffeemaker)"].0;
    assert!(
        normal.contains("IsNear(self,coffeemaker)"),
        "SwitchOn(coffeemaker) is not the ordinary pattern: {normal:?}"
    );
    let mut want = reference.clone();
    for x in SWITCHON_FIXED {
        let name = format!("SwitchOn({x})");
        let entry = want.get_mut(&name).unwrap();
        assert_eq!(
            entry.0,
            BTreeSet::from([format!("IsClose({x})")]),
            "the reference quirk of {name} changed"
        );
        let mut pre = rename_object(normal, "coffeemaker", x);
        pre.insert(format!("IsClose({x})"));
        entry.0 = pre;
    }
    // Without the correction, exactly those three actions differ (and only in `pre`).
    let differing: BTreeSet<String> = got
        .iter()
        .filter(|(k, v)| reference.get(*k) != Some(*v))
        .map(|(k, _)| k.clone())
        .collect();
    let expected: BTreeSet<String> = SWITCHON_FIXED
        .iter()
        .map(|x| format!("SwitchOn({x})"))
        .collect();
    assert_eq!(differing, expected);
    for name in &expected {
        let (g, r) = (&got[name], &reference[name]);
        assert_eq!(
            (&g.1, &g.2, g.3),
            (&r.1, &r.2, r.3),
            "{name}: only the preconditions may differ"
        );
    }
    assert_same(want, got);
    assert_atoms_are_the_references(&sc, "VH_grounded.json");
}

#[test]
fn robothow_small_grounds_to_the_reference_model() {
    let (want, want_init) = reference("RHS_grounded.json");
    let (got, got_init, sc) = ours("robothow_small.toml");
    assert_eq!(sc.actions.len(), 155);
    assert_eq!(sc.n_atoms(), 122);
    assert_eq!(got_init, want_init);
    assert_eq!(got_init.len(), 15);
    assert_same(want, got);
    assert_atoms_are_the_references(&sc, "RHS_grounded.json");
}

/// Our atoms (all type-correct groundings) are exactly the literals the reference mentions.
fn assert_atoms_are_the_references(sc: &Scenario, file: &str) {
    let path = datasets::default_dir().join("btpg").join(file);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut want = BTreeSet::new();
    for a in v["actions"].as_array().unwrap() {
        for k in ["pre", "add", "del"] {
            for l in a[k].as_array().unwrap() {
                want.insert(l.as_str().unwrap().trim_start_matches('~').to_string());
            }
        }
    }
    for l in v["initial_state"].as_array().unwrap() {
        want.insert(l.as_str().unwrap().to_string());
    }
    let got: BTreeSet<String> = sc.atoms.iter().map(|a| a.name.clone()).collect();
    let extra: Vec<_> = got.difference(&want).collect();
    let missing: Vec<_> = want.difference(&got).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{file}: extra atoms {extra:?}, missing atoms {missing:?}"
    );
}

#[test]
fn dataset_goals_check_against_their_scenarios() {
    let dir = datasets::default_dir().join("btpg");
    for (prefix, file) in [
        ("RW", "cafe.toml"),
        ("VH", "virtualhome.toml"),
        ("RHS", "robothow_small.toml"),
    ] {
        let (_, _, sc) = ours(file);
        // The dataset form `IsIn_milk_fridge` splits on `_`: no object name may contain one.
        for o in &sc.objects {
            assert!(
                !o.name.contains('_'),
                "{file}: object `{}` would break the dataset form",
                o.name
            );
        }
        let mut n = 0;
        for kind in ["single", "multi", "mix"] {
            let name = format!("{prefix}_{kind}_100_processed_data.txt");
            let text =
                std::fs::read_to_string(dir.join(&name)).unwrap_or_else(|e| panic!("{name}: {e}"));
            let goals = datasets::parse_btpg_goals(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!goals.is_empty(), "{name}: no goals");
            for g in goals {
                if let Err(e) = sc.parse_goal(&g.goal) {
                    panic!(
                        "{name}:{}: goal `{}` rejected by {file}: {e}",
                        g.line, g.goal
                    );
                }
                n += 1;
            }
        }
        assert!(n >= 100, "{prefix}: only {n} goals");
    }
}
