//! Random formulas: the DNF is logically equivalent to its formula and satisfies the documented
//! invariants, and `Display` output parses back to the same formula.

use obtea_logic::{parse_formula, to_dnf, Atom, Dnf, Formula, Span};
use proptest::prelude::*;

/// Twelve distinct facts in a mix of shapes (0-ary, unary, binary, `_` inside arguments).
const ATOMS: [(&str, &[&str]); 12] = [
    ("A", &[]),
    ("B", &[]),
    ("Active", &["AC"]),
    ("On", &["Coffee", "Table3"]),
    ("On", &["Yogurt", "Table3"]),
    ("On", &["Coffee", "Bar"]),
    ("IsNear", &["self", "kitchen_table"]),
    ("Is_On", &["x", "1"]),
    ("Exists", &["Coffee"]),
    ("Holding", &["Nothing"]),
    ("Closed", &["Curtain"]),
    ("Low", &["ACTemperature"]),
];

fn atom(i: usize) -> Formula {
    let (p, args) = ATOMS[i];
    Formula::Atom(Atom {
        predicate: p.to_owned(),
        args: args.iter().map(|s| s.to_string()).collect(),
        span: Span::default(),
    })
}

fn formula() -> impl Strategy<Value = Formula> {
    let leaf = (0..ATOMS.len()).prop_map(atom);
    leaf.prop_recursive(5, 64, 4, |inner| {
        prop_oneof![
            inner.clone().prop_map(|f| Formula::Not(Box::new(f))),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Formula::And),
            prop::collection::vec(inner, 2..4).prop_map(Formula::Or),
        ]
    })
}

/// The shape the parser produces: no one-child or same-kind nested `And`/`Or`, no spans.
fn normalise(f: Formula) -> Formula {
    fn flat(v: Vec<Formula>, and: bool) -> Formula {
        let mut out = Vec::new();
        for c in v.into_iter().map(normalise) {
            match c {
                Formula::And(w) if and => out.extend(w),
                Formula::Or(w) if !and => out.extend(w),
                c => out.push(c),
            }
        }
        match out.len() {
            1 => out.pop().unwrap(),
            _ if and => Formula::And(out),
            _ => Formula::Or(out),
        }
    }
    match f {
        Formula::Atom(a) => Formula::Atom(Atom {
            span: Span::default(),
            ..a
        }),
        Formula::Not(x) => Formula::Not(Box::new(normalise(*x))),
        Formula::And(v) => flat(v, true),
        Formula::Or(v) => flat(v, false),
    }
}

fn index(a: &Atom) -> usize {
    let args: Vec<&str> = a.args.iter().map(String::as_str).collect();
    ATOMS
        .iter()
        .position(|&(p, xs)| p == a.predicate && xs == args.as_slice())
        .expect("generated atom")
}

fn check_invariants(d: &Dnf<usize>) {
    for t in &d.terms {
        assert!(
            t.windows(2).all(|w| w[0] < w[1]),
            "unsorted or duplicate: {t:?}"
        );
        assert!(
            t.windows(2).all(|w| w[0].atom != w[1].atom),
            "p & ~p: {t:?}"
        );
    }
    for (i, s) in d.terms.iter().enumerate() {
        for (j, t) in d.terms.iter().enumerate() {
            if i != j {
                assert!(!s.iter().all(|l| t.contains(l)), "{s:?} absorbs {t:?}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn dnf_is_equivalent_to_formula(f in formula()) {
        let Ok(d) = to_dnf(&f, |a| Ok::<_, ()>(index(a)), 1 << 14).unwrap() else {
            return Err(TestCaseError::reject("DNF too large"));
        };
        check_invariants(&d);
        for bits in 0u32..1 << ATOMS.len() {
            let expected = f.eval(&mut |a| bits >> index(a) & 1 == 1);
            prop_assert_eq!(d.eval(|&i| bits >> i & 1 == 1), expected, "bits {:b} dnf {:?}", bits, d);
        }
        // Deterministic and independent of the key type.
        let again = to_dnf(&f, |a| Ok::<_, ()>(index(a)), 1 << 14).unwrap().unwrap();
        prop_assert_eq!(&again, &d);
    }

    #[test]
    fn display_round_trips(f in formula()) {
        let text = f.to_string();
        let parsed = parse_formula(&text).map_err(|e| TestCaseError::fail(format!("{text}: {e}")))?;
        prop_assert_eq!(normalise(parsed), normalise(f), "{}", text);
    }
}

/// Found by the fuzz smoke run: a 0-ary atom whose name has `_` (`On_Nin()`) displayed as
/// `On_Nin`, which reads back in the datasets' form as `On(Nin)`.
#[test]
fn zero_ary_atom_with_underscore_round_trips() {
    let f = parse_formula("(OTeO2u| Tu | On_Nin() &g) ").unwrap();
    let shown = f.to_string();
    assert_eq!(shown, "OTeO2u | Tu | On_Nin() & g");
    assert_eq!(parse_formula(&shown).unwrap().to_string(), shown);
}
