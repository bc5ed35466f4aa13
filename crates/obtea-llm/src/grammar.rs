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
//!
//! An atom is its predicate's name, then per argument position an alternation over groups of
//! the objects that may stand there (objects grouped by what may follow them; a group that is
//! a whole type is that type's one shared rule), never one alternative per grounded literal
//! ([`AtomRules`]): a grammar sampler keeps one path per group, and the grammar of a scenario
//! whose predicates are only partly grounded (a candidate atom set, a PDDL import) stays about
//! as small as its object lists instead of growing with its atoms.

use crate::prompt::{aliases_of, Syntax};
use obtea_scenario::Scenario;
use obtea_scenario::{ObjectId, TypeId};
use std::collections::{BTreeMap, BTreeSet};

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

/// Builds the atom rules of a grammar: one rule per predicate, its name then, per argument
/// position, the objects that can stand there. Objects are grouped by what may follow them, so
/// each position is an alternation over object groups (a group that is a whole type is that
/// type's shared rule), never one alternative per grounded literal: a grammar sampler matching
/// a prefix keeps one path per group instead of one per literal. The language is exactly the
/// grounded atoms kept, each argument written as its object's name or an alias.
/// The arguments from some position on: the parameter types there and the argument suffixes.
type Rest = (Vec<TypeId>, BTreeSet<Vec<ObjectId>>);

struct AtomRules<'a> {
    sc: &'a Scenario,
    rules: Vec<String>,
    /// Type → (rule, longest name).
    types: BTreeMap<TypeId, (String, usize)>,
    /// Object set → (expression, longest name).
    objects: BTreeMap<BTreeSet<ObjectId>, (String, usize)>,
    /// Arguments from a position on → (expression, longest text).
    rests: BTreeMap<Rest, (String, usize)>,
}

impl<'a> AtomRules<'a> {
    fn names_of(&self, o: ObjectId) -> Vec<String> {
        let mut v = vec![self.sc.objects[o as usize].name.clone()];
        v.extend(aliases_of(self.sc, o).into_iter().map(String::from));
        v
    }

    /// An alternation of the names of `objs` as a rule (inline when it is one literal).
    fn names_rule(&mut self, rule: String, objs: &BTreeSet<ObjectId>) -> (String, usize) {
        let names: BTreeSet<String> = objs.iter().flat_map(|&o| self.names_of(o)).collect();
        let longest = names.iter().map(String::len).max().unwrap_or(0);
        if names.len() == 1 {
            return (names.iter().map(|n| lit(n)).collect(), longest);
        }
        let alts: Vec<String> = names.iter().map(|n| lit(n)).collect();
        self.rules.push(format!("{rule} ::= {}", alts.join(" | ")));
        (rule, longest)
    }

    /// The objects `objs` at a position of type `t`: the type's rule when they are all of it.
    fn objects_expr(&mut self, t: TypeId, objs: &BTreeSet<ObjectId>) -> (String, usize) {
        let of_type = &self.sc.types[t as usize].objects;
        if objs.len() == of_type.len() && of_type.iter().all(|o| objs.contains(o)) {
            if let Some(r) = self.types.get(&t) {
                return r.clone();
            }
            let name = rule_name("t", &self.sc.types[t as usize].name, t as usize);
            let r = self.names_rule(name, objs);
            self.types.insert(t, r.clone());
            return r;
        }
        if let Some(r) = self.objects.get(objs) {
            return r.clone();
        }
        let r = self.names_rule(format!("o-{}", self.objects.len()), objs);
        self.objects.insert(objs.clone(), r.clone());
        r
    }

    /// The arguments from a position on, for parameter types `params` and the argument
    /// `suffixes` grounded there (all of one length, at least 1): an expression, inline when it
    /// is one object group, else a rule of its own (shared by every position with the same
    /// types and suffixes).
    fn rest(
        &mut self,
        params: &[TypeId],
        suffixes: &BTreeSet<Vec<ObjectId>>,
        sep: &str,
    ) -> (String, usize) {
        let key = (params.to_vec(), suffixes.clone());
        if let Some(r) = self.rests.get(&key) {
            return r.clone();
        }
        // Objects at this position with what follows each, then objects grouped by that.
        let mut follow: BTreeMap<ObjectId, BTreeSet<Vec<ObjectId>>> = BTreeMap::new();
        for s in suffixes {
            follow.entry(s[0]).or_default().insert(s[1..].to_vec());
        }
        let mut groups: BTreeMap<BTreeSet<Vec<ObjectId>>, BTreeSet<ObjectId>> = BTreeMap::new();
        for (o, f) in follow {
            groups.entry(f).or_default().insert(o);
        }
        let mut alts = Vec::new();
        let mut longest = 0;
        for (after, objs) in groups {
            let (head, hl) = self.objects_expr(params[0], &objs);
            if params.len() == 1 {
                alts.push(head);
                longest = longest.max(hl);
            } else {
                let (tail, tl) = self.rest(&params[1..], &after, sep);
                alts.push(format!("{head} {} {tail}", lit(sep)));
                longest = longest.max(hl + sep.len() + tl);
            }
        }
        let expr = if alts.len() == 1 {
            alts.pop().unwrap_or_default()
        } else {
            let rule = format!("a-{}", self.rests.len());
            self.rules.push(format!("{rule} ::= {}", alts.join(" | ")));
            rule
        };
        self.rests.insert(key, (expr.clone(), longest));
        (expr, longest)
    }
}

fn gbnf_where(
    sc: &Scenario,
    syntax: Syntax,
    opts: GrammarOptions,
    keep: &dyn Fn(obtea_scenario::AtomId) -> bool,
) -> Grammar {
    let n = opts.max_items.max(2);
    let mut atom_alts: Vec<(String, usize)> = Vec::new(); // (rule, longest length)
    let mut built = AtomRules {
        sc,
        rules: Vec::new(),
        types: BTreeMap::new(),
        objects: BTreeMap::new(),
        rests: BTreeMap::new(),
    };
    let (open, sep, close) = match syntax {
        Syntax::Underscore => ("_", "_", ""),
        Syntax::Call => ("(", ",", ")"),
    };
    for (pi, p) in sc.predicates.iter().enumerate() {
        let args: BTreeSet<Vec<ObjectId>> = sc
            .atoms
            .iter()
            .enumerate()
            .filter(|&(i, a)| a.predicate as usize == pi && keep(i as obtea_scenario::AtomId))
            .map(|(_, a)| a.args.clone())
            .collect();
        if args.is_empty() {
            continue;
        }
        let prule = rule_name("p", &p.name, pi);
        if p.params.is_empty() {
            built.rules.push(format!("{prule} ::= {}", lit(&p.name)));
            atom_alts.push((prule, p.name.len()));
            continue;
        }
        let (rest, longest) = built.rest(&p.params, &args, sep);
        let mut body = vec![lit(&format!("{}{open}", p.name)), rest];
        if !close.is_empty() {
            body.push(lit(close));
        }
        built.rules.push(format!("{prule} ::= {}", body.join(" ")));
        atom_alts.push((prule, p.name.len() + open.len() + longest + close.len()));
    }
    let rules = built.rules;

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
