//! `obtea bench pddl`: instance discovery (`domain.pddl`, `domain-NAME.pddl` and `dN.pddl` pairs), the child
//! run per instance, the plan's validation on the PDDL task, and the JSON/CSV outputs.

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn bench_pddl_plans_validates_and_writes_tables() {
    let dir = std::env::temp_dir().join(format!("obtea-bench-pddl-test-{}", std::process::id()));
    let inst = dir.join("set");
    std::fs::create_dir_all(&inst).unwrap();
    let pddl = root().join("tests/pddl");
    // One shared domain with two problems, and one problem with its own domain file.
    std::fs::copy(pddl.join("travel-domain.pddl"), inst.join("domain.pddl")).unwrap();
    std::fs::copy(pddl.join("travel-p1.pddl"), inst.join("p1.pddl")).unwrap();
    std::fs::copy(pddl.join("travel-p1.pddl"), inst.join("p10.pddl")).unwrap();
    std::fs::copy(pddl.join("lights-domain.pddl"), inst.join("domain-p2.pddl")).unwrap();
    std::fs::copy(pddl.join("lights-p1.pddl"), inst.join("p2.pddl")).unwrap();
    // The ipc-adl layout: `dN.pddl` is the domain of `pN.pddl`, not a problem.
    std::fs::copy(pddl.join("lights-domain.pddl"), inst.join("d3.pddl")).unwrap();
    std::fs::copy(pddl.join("lights-p1.pddl"), inst.join("p3.pddl")).unwrap();
    let (json, csv) = (dir.join("out.json"), dir.join("out.csv"));
    let out = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args(["bench", "pddl", "--no-fd", "--quiet", "--timeout", "30"])
        .arg(&inst)
        .arg("--out")
        .arg(&json)
        .arg("--out")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = v["instances"].as_array().unwrap();
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["instance"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["set/p1", "set/p2", "set/p3", "set/p10"]);
    for (r, cost) in rows.iter().zip([8, 6, 6, 8]) {
        assert_eq!(
            (r["status"].as_str(), r["valid"].as_str()),
            (Some("solved"), Some("ok")),
            "{r}"
        );
        assert_eq!(r["cost"], cost);
        assert!(r["peak_mib"].as_f64().unwrap() > 0.0 && r["fd_cost"].is_null());
        // The search's bytes over the states it stored: some, and not a whole MiB each.
        let per_state = r["bytes_per_state"].as_f64().unwrap();
        assert!(per_state > 0.0 && per_state < 1e6, "{r}");
    }
    let table = std::fs::read_to_string(&csv).unwrap();
    assert!(table.starts_with("instance,status,cost,valid,") && table.lines().count() == 5);
    let _ = std::fs::remove_dir_all(&dir);
}
