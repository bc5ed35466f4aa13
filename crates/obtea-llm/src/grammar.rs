//! GBNF grammars (llama.cpp's format) generated from a scenario's vocabulary, for
//! grammar-constrained decoding: every string the grammar accepts is a formula whose every
//! literal is a grounded atom of the scenario, so it passes the checker (the one exception,
//! a contradiction such as `A & ~A`, is not expressible in a context-free way and stays the
//! checker's job).
//!
//! The shape is bounded so that a complete answer always fits the token budget: a conjunction
//! of up to `max_items` units, each a literal or a parenthesised disjunction of up to
//! `max_items` literals; or a disjunction of 2 to `max_items` units, each a conjunction of up to
//! `max_items` literals (bare or parenthesised). With the default 3 that is at most 9 literals,
//! three times the largest reference goal of the LLM-OBTEA dataset (3 literals). Operators are
//! written with single spaces: ` & `, ` | `.

use crate::prompt::{aliases_of, Syntax};
use obtea_scenario::Scenario;
use std::collections::BTreeSet;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GrammarOptions {
    /// Bound of every repetition (units per formula, literals per group); at least 2.
    pub max_items: usize,
    /// Whether `~` may precede a literal.
    pub negation: bool,
}

impl Default for GrammarOptions {
    fn default() -> Self {
        GrammarOptions {
            max_items: 3,
            negation: true,
        }
    }
}

/// A generated grammar and the longest answer it admits.
#[derive(Clone, Debug)]
pub struct Grammar {
    pub text: String,
    /// Length in bytes of the longest string the grammar accepts. Every token is at least one
    /// byte, so a `max_tokens` of at least this never cuts a grammar-conforming answer short.
    pub max_chars: usize,
}

fn rule_name(prefix: &str, name: &str, i: usize) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    format!("{prefix}-{i}-{s}")
}

fn lit(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// The grammar for `sc` in `syntax`.
pub fn gbnf(sc: &Scenario, syntax: Syntax, opts: GrammarOptions) -> Grammar {
    gbnf_where(sc, syntax, opts, &|_| true)
}

/// The grammar restricted to `atoms` (the candidates an instruction makes plausible): every
/// string it accepts is a formula over those atoms only.
pub fn gbnf_for_atoms(
    sc: &Scenario,
    syntax: Syntax,
    opts: GrammarOptions,
    atoms: &[obtea_scenario::AtomId],
) -> Grammar {
    gbnf_where(sc, syntax, opts, &|a| atoms.contains(&a))
}

fn gbnf_where(
    sc: &Scenario,
    syntax: Syntax,
    opts: GrammarOptions,
    keep: &dyn Fn(obtea_scenario::AtomId) -> bool,
) -> Grammar {
    let n = opts.max_items.max(2);
    let mut rules: Vec<String> = Vec::new();
    let mut type_rules: Vec<(u32, String, usize)> = Vec::new(); // (type, rule, longest name)
    let mut atom_alts: Vec<(String, usize)> = Vec::new(); // (rule body, longest length)

    // Names an object can be written as: its name and its aliases.
    let names_of = |o: u32| -> Vec<String> {
        let mut v = vec![sc.objects[o as usize].name.clone()];
        v.extend(aliases_of(sc, o).into_iter().map(String::from));
        v
    };

    for (pi, p) in sc.predicates.iter().enumerate() {
        let atoms: Vec<&obtea_scenario::AtomInfo> = sc
            .atoms
            .iter()
            .enumerate()
            .filter(|&(i, a)| a.predicate as usize == pi && keep(i as obtea_scenario::AtomId))
            .map(|(_, a)| a)
            .collect();
        if atoms.is_empty() {
            continue;
        }
        let product: usize = p
            .params
            .iter()
            .map(|&t| sc.types[t as usize].objects.len())
            .product();
        let (open, sep, close) = match syntax {
            Syntax::Underscore => ("_", "_", ""),
            Syntax::Call => ("(", ",", ")"),
        };
        let prule = rule_name("p", &p.name, pi);
        if p.params.is_empty() {
            rules.push(format!("{prule} ::= {}", lit(&p.name)));
            atom_alts.push((prule, p.name.len()));
        } else if atoms.len() == product {
            // Every typed combination is an atom: one rule per parameter type.
            let mut body = vec![lit(&format!("{}{open}", p.name))];
            let mut longest = p.name.len() + open.len() + close.len();
            for (i, &t) in p.params.iter().enumerate() {
                if i > 0 {
                    body.push(lit(sep));
                    longest += sep.len();
                }
                let (trule, tlen) = match type_rules.iter().find(|(tt, _, _)| *tt == t) {
                    Some((_, r, l)) => (r.clone(), *l),
                    None => {
                        let names: BTreeSet<String> = sc.types[t as usize]
                            .objects
                            .iter()
                            .flat_map(|&o| names_of(o))
                            .collect();
                        let r = rule_name("t", &sc.types[t as usize].name, t as usize);
                        let l = names.iter().map(String::len).max().unwrap_or(0);
                        rules.push(format!(
                            "{r} ::= {}",
                            names.iter().map(|s| lit(s)).collect::<Vec<_>>().join(" | ")
                        ));
                        type_rules.push((t, r.clone(), l));
                        (r, l)
                    }
                };
                body.push(trule);
                longest += tlen;
            }
            if !close.is_empty() {
                body.push(lit(close));
            }
            rules.push(format!("{prule} ::= {}", body.join(" ")));
            atom_alts.push((prule, longest));
        } else {
            // Only some combinations are grounded: list them (each argument with its aliases).
            let mut alts: BTreeSet<String> = BTreeSet::new();
            let mut longest = 0;
            for a in atoms {
                let mut texts = vec![String::new()];
                for &o in &a.args {
                    texts = texts
                        .iter()
                        .flat_map(|t| names_of(o).into_iter().map(move |nm| (t.clone(), nm)))
                        .map(|(t, nm)| {
                            if t.is_empty() {
                                nm
                            } else {
                                format!("{t}{sep}{nm}")
                            }
                        })
                        .collect();
                }
                for t in texts {
                    let s = format!("{}{open}{t}{close}", p.name);
                    longest = longest.max(s.len());
                    alts.insert(lit(&s));
                }
            }
            rules.push(format!(
                "{prule} ::= {}",
                alts.into_iter().collect::<Vec<_>>().join(" | ")
            ));
            atom_alts.push((prule, longest));
        }
    }

    let atom_max = atom_alts.iter().map(|(_, l)| *l).max().unwrap_or(0);
    let lit_max = atom_max + usize::from(opts.negation);
    let rep = n - 1;
    let neg = if opts.negation { "\"~\"? " } else { "" };
    let mut head = vec![
        "root ::= conj | disj".to_string(),
        format!("conj ::= cunit (\" & \" cunit){{0,{rep}}}"),
        format!("cunit ::= lit | {neg}\"(\" lit (\" | \" lit){{1,{rep}}} \")\""),
        format!("disj ::= dunit (\" | \" dunit){{1,{rep}}}"),
        format!("dunit ::= lit (\" & \" lit){{0,{rep}}} | {neg}\"(\" lit (\" & \" lit){{1,{rep}}} \")\""),
        if opts.negation { "lit ::= \"~\"? atom".to_string() } else { "lit ::= atom".to_string() },
        format!("atom ::= {}", atom_alts.iter().map(|(r, _)| r.as_str()).collect::<Vec<_>>().join(" | ")),
    ];
    if atom_alts.is_empty() {
        // A scenario without atoms: nothing can be said; make that explicit rather than invalid.
        head.pop();
        head.push("atom ::= \"False\"".into());
    }
    head.extend(rules);
    // Longest: n groups of n literals, operators of 3 bytes between, parentheses per group.
    let group = n * lit_max + (n - 1) * 3 + 3;
    let max_chars = n * group + (n - 1) * 3;
    Grammar {
        text: head.join("\n") + "\n",
        max_chars,
    }
}

/// Does `f` have a shape the grammar admits (ignoring the vocabulary)? For tests and reports.
pub fn shape_fits(f: &obtea_logic::Formula, opts: GrammarOptions) -> bool {
    use obtea_logic::Formula as F;
    let n = opts.max_items.max(2);
    let is_lit = |x: &F| match x {
        F::Atom(_) => true,
        F::Not(y) => opts.negation && matches!(**y, F::Atom(_)),
        _ => false,
    };
    let flat = |v: &[F]| v.len() <= n && v.iter().all(is_lit);
    // A parenthesised group, possibly negated.
    let group_or = |u: &F| match u {
        F::Or(w) => flat(w),
        F::Not(x) => opts.negation && matches!(&**x, F::Or(w) if flat(w)),
        _ => false,
    };
    let group_and = |u: &F| match u {
        F::And(w) => flat(w),
        F::Not(x) => opts.negation && matches!(&**x, F::And(w) if flat(w)),
        _ => false,
    };
    match f {
        x if is_lit(x) => true,
        F::And(v) => v.len() <= n && v.iter().all(|u| is_lit(u) || group_or(u)),
        F::Or(v) => v.len() <= n && v.iter().all(|u| is_lit(u) || group_and(u)),
        _ => false,
    }
}
