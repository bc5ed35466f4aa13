//! The atoms an instruction makes plausible, from its parse: what a constrained decoder (the
//! LLM backend's grammar and prompt) may choose among.

use crate::parser::Parse;
use obtea_scenario::{AtomId, Scenario};

/// The atoms an instruction makes plausible: every atom whose arguments are all mentioned
/// objects or the only object of their type, with at least one argument mentioned, plus the
/// atoms of the parser's own reading (fixed-object phrases like "make it cooler").
pub fn candidate_atoms(sc: &Scenario, p: &Parse) -> Vec<AtomId> {
    let mut out: Vec<AtomId> = Vec::new();
    for (i, a) in sc.atoms.iter().enumerate() {
        let params = &sc.predicates[a.predicate as usize].params;
        let mut any = false;
        let ok = a.args.iter().zip(params).all(|(o, &t)| {
            let m = p.mentioned.contains(o);
            any |= m;
            m || sc.types[t as usize].objects.len() == 1
        });
        if ok && any {
            out.push(i as AtomId);
        }
    }
    for &a in &p.cued_atoms {
        if !out.contains(&a) {
            out.push(a);
        }
    }
    out.sort_unstable();
    out
}
