//! Writes the scale scenarios of issue 12 for `obtea check` (docs/performance.md, "Memory"):
//! `cargo run --release -p obtea-benches --example scale_scenarios -- DIR [N]` writes
//! `DIR/unary-N.toml` and `DIR/cafe-N.toml` (N defaults to 100 000).

use obtea_benches::{repo_root, scale};

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| {
        eprintln!("usage: scale_scenarios DIR [N]");
        std::process::exit(2)
    }));
    let n: usize = match args.next().map(|a| a.parse()) {
        None => 100_000,
        Some(Ok(n)) => n,
        Some(Err(e)) => {
            eprintln!("N: {e}");
            std::process::exit(2)
        }
    };
    let cafe = std::fs::read_to_string(repo_root().join("scenarios/cafe.toml"))
        .unwrap_or_else(|e| panic!("scenarios/cafe.toml: {e}"));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for (name, text) in [
        (format!("unary-{n}.toml"), scale::one_unary_action_toml(n)),
        (
            format!("cafe-{n}.toml"),
            scale::cafe_with_items_toml(&cafe, n),
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        println!("{}", path.display());
    }
}
