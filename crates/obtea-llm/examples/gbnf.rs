//! Prints the GBNF grammar `eval-llm --grammar` sends for a TOML scenario, or with
//! `--keep-every N` the grammar restricted to every N-th atom (as the candidate grammar of
//! hybrid mode restricts it), for measuring a grammar sampler (scripts/llm-grammar-speed.py).
//!
//!     cargo run --release -p obtea-llm --example gbnf -- scenarios/cafe.toml [--keep-every 3]

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: gbnf SCENARIO.toml [--keep-every N]");
        std::process::exit(2);
    };
    let every: Option<u32> = match args.get(1).map(String::as_str) {
        Some("--keep-every") => args.get(2).and_then(|n| n.parse().ok()).filter(|&n| n > 0),
        _ => None,
    };
    let sc = match obtea_scenario::Scenario::from_file(path) {
        Ok(sc) => sc,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let syntax = obtea_llm::Syntax::for_scenario(&sc);
    let opts = obtea_llm::GrammarOptions::default();
    let g = match every {
        None => obtea_llm::gbnf(&sc, syntax, opts),
        Some(n) => {
            let keep: Vec<u32> = (0..sc.n_atoms() as u32).filter(|a| a % n == 0).collect();
            obtea_llm::gbnf_for_atoms(&sc, syntax, opts, &keep)
        }
    };
    print!("{}", g.text);
}
