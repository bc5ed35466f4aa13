//! Parser latency per instruction (the ≤ 1 ms target): all 100 LLM-OBTEA café instructions,
//! and the 67 café newcomer and 33 lexical instructions of issue #22 (misspellings, kinds,
//! described states: most go through the lexical knowledge, whose resources are loaded before
//! timing); and the start-up cost of reading WordNet 3.0 (`/usr/share/wordnet`).
//! `cargo bench -p obtea-intent --bench parser`.

use criterion::{criterion_group, criterion_main, Criterion};
use obtea_intent::{parse, Lexicon};
use obtea_scenario::{datasets::parse_instruction_pairs, Scenario};

fn bench(c: &mut Criterion) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let sc = Scenario::from_file(format!("{root}/scenarios/cafe.toml")).expect("cafe");
    let lex = Lexicon::build(&sc).0;
    let mut items = Vec::new();
    for d in ["easy", "medium", "hard"] {
        let p = obtea_scenario::datasets::default_dir().join(format!("llm-obtea/{d}.txt"));
        // A missing dataset is an error with its path, not a silently smaller bench (or a
        // division by zero below when all three are missing).
        let t = std::fs::read_to_string(&p).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (set OBTEA_DATASETS to the shared datasets folder)",
                p.display()
            )
        });
        items.extend(
            parse_instruction_pairs(&t)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
                .into_iter()
                .map(|p| p.instruction),
        );
    }
    c.bench_function("parse one café instruction (mean over the dataset)", |b| {
        let mut i = 0;
        b.iter(|| {
            let r = parse(&sc, &lex, &items[i % items.len()]);
            i += 1;
            r
        })
    });
    let mut newcomers: Vec<String> = Vec::new();
    for set in ["cafe-newcomers", "cafe-lexical"] {
        let text =
            std::fs::read_to_string(format!("{root}/datasets/{set}.txt")).expect("newcomer set");
        newcomers.extend(
            parse_instruction_pairs(&text)
                .expect("newcomer set parses")
                .into_iter()
                .map(|p| p.instruction),
        );
    }
    // Start-up (WordNet and the word list) is not part of an instruction's time.
    let _ = obtea_intent::knowledge::resources();
    c.bench_function(
        "parse one café newcomer or lexical instruction (with lexical knowledge)",
        |b| {
            let mut i = 0;
            b.iter(|| {
                let r = parse(&sc, &lex, &newcomers[i % newcomers.len()]);
                i += 1;
                r
            })
        },
    );
    let wordnet = std::path::Path::new("/usr/share/wordnet");
    if wordnet.join("index.noun").exists() {
        c.bench_function("load WordNet 3.0 (start-up, once per process)", |b| {
            b.iter(|| obtea_intent::wordnet::WordNet::load(wordnet).expect("WordNet"))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
