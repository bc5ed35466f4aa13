use obtea_intent::{explain, parse, Lexicon};
use obtea_scenario::Scenario;
use std::io::BufRead;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sc = Scenario::from_file(&args[1]).unwrap();
    let (lex, _) = Lexicon::build(&sc);
    let verbose = args.len() > 2;
    for line in std::io::stdin().lock().lines() {
        let t = line.unwrap();
        if verbose {
            print!("{}", explain(&sc, &lex, &t));
        }
        let p = parse(&sc, &lex, &t);
        let un: Vec<&str> = p.unaccounted.iter().map(|r| &t[r.clone()]).collect();
        let nu: Vec<&str> = p.not_understood.iter().map(|r| &t[r.clone()]).collect();
        println!(
            "{t}\n  => {:?} {:?} unacc={:?} NU={:?}",
            p.goal_text,
            p.clarification.map(|c| c.question),
            un,
            nu
        );
    }
}
