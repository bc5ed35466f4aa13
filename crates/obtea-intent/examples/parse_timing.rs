//! Mean parse time per instruction after start-up, for side-by-side comparisons of two builds
//! (criterion's bench is `benches/parser.rs`): the instructions, one a line, on stdin.
//! `cargo run --release -p obtea-intent --example parse_timing -- scenarios/cafe.toml 20 < FILE`
//! With 0 rounds it only starts up (the lexicon, WordNet and the word list): run it under
//! `/usr/bin/time` for the resources' load time and memory.

use obtea_intent::{parse, Lexicon};
use obtea_scenario::Scenario;
use std::io::BufRead;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let (Some(path), Some(Ok(rounds))) = (args.get(1), args.get(2).map(|r| r.parse::<usize>()))
    else {
        eprintln!("usage: parse_timing SCENARIO ROUNDS < INSTRUCTIONS");
        return ExitCode::from(2);
    };
    let sc = match Scenario::from_file(path) {
        Ok(sc) => sc,
        Err(e) => {
            eprintln!("{path}: {e}");
            return ExitCode::from(2);
        }
    };
    let (lex, _) = Lexicon::build(&sc);
    let _ = obtea_intent::knowledge::resources();
    let items: Vec<String> = std::io::stdin()
        .lock()
        .lines()
        .map_while(Result::ok)
        .collect();
    let started = std::time::Instant::now();
    let mut n = 0usize;
    for _ in 0..rounds {
        for text in &items {
            std::hint::black_box(parse(&sc, &lex, text));
            n += 1;
        }
    }
    if n > 0 {
        let mean = started.elapsed().as_secs_f64() * 1e6 / n as f64;
        println!("{mean:.1} us per instruction over {n}");
    }
    ExitCode::SUCCESS
}
