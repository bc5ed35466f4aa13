//! The language of the grammar's `atom` rule is exactly the kept grounded atoms, each argument
//! written as its object's name or an alias: enumerated from the GBNF text by a small
//! evaluator and compared with the set computed from the scenario, for the whole café
//! scenario, restricted atom sets (predicates only partly kept) and a scenario with a
//! three-argument predicate, in both syntaxes.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use obtea_llm::{gbnf, gbnf_for_atoms, GrammarOptions, Syntax};
use obtea_scenario::{AtomId, Scenario};

/// One parsed GBNF expression (the subset the generator writes for atoms).
enum Expr {
    Lit(String),
    Ref(String),
    Seq(Vec<Expr>),
    Alt(Vec<Expr>),
}

fn parse_rules(text: &str) -> BTreeMap<String, Expr> {
    text.lines()
        .map(|l| {
            let (name, body) = l.split_once(" ::= ").expect("rule line");
            let mut p = Parser {
                s: body.as_bytes(),
                i: 0,
            };
            let e = p.alt();
            (name.to_string(), e)
        })
        .collect()
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn skip(&mut self) {
        while self.i < self.s.len() && self.s[self.i] == b' ' {
            self.i += 1;
        }
    }
    fn alt(&mut self) -> Expr {
        let mut alts = vec![self.seq()];
        self.skip();
        while self.i < self.s.len() && self.s[self.i] == b'|' {
            self.i += 1;
            alts.push(self.seq());
            self.skip();
        }
        Expr::Alt(alts)
    }
    fn seq(&mut self) -> Expr {
        let mut items = Vec::new();
        loop {
            self.skip();
            let Some(&c) = self.s.get(self.i) else { break };
            match c {
                b'"' => {
                    self.i += 1;
                    let mut lit = Vec::new();
                    while self.s[self.i] != b'"' {
                        if self.s[self.i] == b'\\' {
                            self.i += 1;
                        }
                        lit.push(self.s[self.i]);
                        self.i += 1;
                    }
                    self.i += 1;
                    items.push(Expr::Lit(String::from_utf8(lit).unwrap()));
                }
                b'(' => {
                    self.i += 1;
                    items.push(self.alt());
                    assert_eq!(self.s[self.i], b')');
                    self.i += 1;
                }
                b'|' | b')' => break,
                _ => {
                    let start = self.i;
                    while self.i < self.s.len()
                        && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'-')
                    {
                        self.i += 1;
                    }
                    assert!(self.i > start, "unexpected {:?}", c as char);
                    items.push(Expr::Ref(
                        String::from_utf8(self.s[start..self.i].to_vec()).unwrap(),
                    ));
                }
            }
        }
        Expr::Seq(items)
    }
}

fn strings(e: &Expr, rules: &BTreeMap<String, Expr>) -> BTreeSet<String> {
    match e {
        Expr::Lit(s) => BTreeSet::from([s.clone()]),
        Expr::Ref(r) => strings(&rules[r], rules),
        Expr::Alt(v) => v.iter().flat_map(|x| strings(x, rules)).collect(),
        Expr::Seq(v) => v.iter().fold(BTreeSet::from([String::new()]), |acc, x| {
            let next = strings(x, rules);
            acc.iter()
                .flat_map(|a| next.iter().map(move |b| format!("{a}{b}")))
                .collect()
        }),
    }
}

/// What `atom` accepts, enumerated from the grammar text.
fn accepted_atoms(text: &str) -> BTreeSet<String> {
    let atom_rules: String = text
        .lines()
        .skip_while(|l| !l.starts_with("atom ::="))
        .collect::<Vec<_>>()
        .join("\n");
    let rules = parse_rules(&atom_rules);
    strings(&rules["atom"], &rules)
}

/// The atoms `keep` selects, each written every way its arguments' names and aliases allow.
fn expected_atoms(
    sc: &Scenario,
    syntax: Syntax,
    keep: &dyn Fn(AtomId) -> bool,
) -> BTreeSet<String> {
    let names = |o: u32| -> Vec<String> {
        let mut v = vec![sc.objects[o as usize].name.clone()];
        v.extend(
            sc.aliases
                .iter()
                .filter(|(_, id)| *id == o)
                .map(|(a, _)| a.clone()),
        );
        v
    };
    let mut out = BTreeSet::new();
    for (i, a) in sc.atoms.iter().enumerate() {
        if !keep(i as AtomId) {
            continue;
        }
        let mut args = vec![Vec::<String>::new()];
        for &o in &a.args {
            args = args
                .iter()
                .flat_map(|t| {
                    names(o)
                        .into_iter()
                        .map(move |n| [t.clone(), vec![n]].concat())
                })
                .collect();
        }
        let pred = &sc.predicates[a.predicate as usize].name;
        for t in args {
            let refs: Vec<&str> = t.iter().map(String::as_str).collect();
            out.insert(syntax.atom(pred, &refs));
        }
    }
    out
}

/// A deterministic pseudo-random subset of the atoms (about `percent` of them).
fn subset(n: usize, seed: u64, percent: u64) -> Vec<AtomId> {
    let mut x = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n as AtomId)
        .filter(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 33) % 100 < percent
        })
        .collect()
}

#[test]
fn the_whole_cafe_grammar_accepts_exactly_its_atoms() {
    let sc = common::cafe();
    for syntax in [Syntax::Underscore, Syntax::Call] {
        let g = gbnf(&sc, syntax, GrammarOptions::default());
        let want = expected_atoms(&sc, syntax, &|_| true);
        assert!(want.len() > 300, "{}", want.len());
        assert_eq!(accepted_atoms(&g.text), want);
    }
}

#[test]
fn a_restricted_grammar_accepts_exactly_the_kept_atoms_and_shares_prefixes() {
    let sc = common::cafe();
    for syntax in [Syntax::Underscore, Syntax::Call] {
        for (seed, percent) in [(1, 50), (2, 10), (3, 90), (4, 3)] {
            let keep = subset(sc.n_atoms(), seed, percent);
            let g = gbnf_for_atoms(&sc, syntax, GrammarOptions::default(), &keep);
            let want = expected_atoms(&sc, syntax, &|a| keep.contains(&a));
            assert_eq!(accepted_atoms(&g.text), want, "seed {seed}, {percent}%");
            // One alternative per group of objects, never one per grounded literal: no quoted
            // string of the grammar is a whole two-argument atom.
            let two_args = |w: &&String| w.starts_with("On_") || w.starts_with("On(");
            for w in want.iter().filter(two_args) {
                assert!(!g.text.contains(&format!("\"{w}\"")), "{w} listed whole");
            }
            let longest = want.iter().map(String::len).max().unwrap_or(0);
            assert!(
                g.max_chars >= 9 * longest,
                "{} < 9 × {longest}",
                g.max_chars
            );
        }
    }
}

#[test]
fn three_argument_atoms_with_aliases_factor_exactly() {
    let toml = r#"
[scenario]
name = "three"
[types]
A = ["a1", "a2", "a3"]
B = ["b1", "b2"]
C = ["c1", "c2", "c3"]
[aliases]
alpha = "a1"
[predicates]
R = ["A", "B", "C"]
S = []
[[action]]
signature = "Do(x: A)"
cost = 1
pre = []
add = ["S()"]
del = []
"#;
    let sc = Scenario::from_toml("three.toml", toml).expect("scenario");
    for syntax in [Syntax::Underscore, Syntax::Call] {
        for seed in 0..12 {
            let keep = subset(sc.n_atoms(), seed, 40 + 5 * seed);
            let g = gbnf_for_atoms(&sc, syntax, GrammarOptions::default(), &keep);
            assert_eq!(
                accepted_atoms(&g.text),
                expected_atoms(&sc, syntax, &|a| keep.contains(&a)),
                "seed {seed}"
            );
        }
    }
}
