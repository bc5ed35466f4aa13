//! Name resolution in an action's literals (`On(x, *)`, `~Holding(Nothing)`): predicate,
//! arity, variables and objects, argument types, with a located diagnostic for each problem.
//! Used by the TOML validator for preconditions, effects and the initial state.

use crate::ground::{CompiledLiteral, Slot};
use crate::model::*;
use crate::pattern::{parse_pattern, Pattern, PatternArg};
use crate::raw::Name;
use crate::source::Reporter;
use crate::suggest::suggest;
use std::collections::HashSet;

/// What names mean where a literal is resolved.
pub(crate) struct Scope<'s> {
    pub sc: &'s Scenario,
    /// The action's variables and their types (none in the initial state).
    pub vars: &'s [(String, TypeId)],
    /// Predicates whose declaration was rejected: literals using them are not reported again.
    pub broken_predicates: &'s HashSet<String>,
    /// Variables whose type was rejected (likewise not reported again).
    pub broken_vars: &'s [String],
}

/// Resolves names in an action's literal list. `*` only where `allow_any`.
pub(crate) fn compile_list(
    rep: &mut Reporter,
    scope: &Scope,
    list: &[Name],
    what: &str,
    allow_any: bool,
) -> Option<Vec<CompiledLiteral>> {
    let before = rep.diags.len();
    let mut out = Vec::new();
    for s in list {
        let p = match parse_pattern(s.get_ref()) {
            Ok(p) => p,
            Err((off, msg)) => {
                let o = rep.inner_offset(s, off);
                rep.error(o, format!("{what}: {msg}"));
                continue;
            }
        };
        if !p.positive && what != "precondition" {
            rep.error(
                s.span().start,
                format!("{what}: effects list atoms; write deletions under `del` without `~`"),
            );
            continue;
        }
        if let Some(l) = compile_literal(rep, scope, s, &p, what, allow_any) {
            out.push(l);
        }
    }
    (rep.diags.len() == before).then_some(out)
}

pub(crate) fn compile_literal(
    rep: &mut Reporter,
    scope: &Scope,
    s: &Name,
    p: &Pattern,
    what: &str,
    allow_any: bool,
) -> Option<CompiledLiteral> {
    let (sc, vars) = (scope.sc, scope.vars);
    let Some(&pid) = sc.index.predicates.get(&p.predicate) else {
        if scope.broken_predicates.contains(&p.predicate) {
            return None; // its declaration is already reported
        }
        let hint = suggest(&p.predicate, sc.index.predicates.keys());
        let o = rep.inner_offset(s, p.predicate_offset);
        rep.error(
            o,
            format!("{what}: unknown predicate `{}`{hint}", p.predicate),
        );
        return None;
    };
    let pred = &sc.predicates[pid as usize];
    if pred.params.len() != p.args.len() {
        let o = rep.inner_offset(s, p.predicate_offset);
        rep.error(
            o,
            format!(
                "{what}: `{}` takes {} argument(s), found {}",
                pred.name,
                pred.params.len(),
                p.args.len()
            ),
        );
        return None;
    }
    let mut args = Vec::new();
    let mut ok = true;
    for (i, a) in p.args.iter().enumerate() {
        let want = pred.params[i];
        let want_name = &sc.types[want as usize].name;
        match a {
            PatternArg::Any { offset } => {
                if !allow_any {
                    let o = rep.inner_offset(s, *offset);
                    rep.error(o, format!("{what}: `*` is only allowed in delete effects"));
                    ok = false;
                }
                args.push(Slot::Any);
            }
            PatternArg::Typed { offset, .. } => {
                let o = rep.inner_offset(s, *offset);
                rep.error(o, format!("{what}: `name: Type` belongs in the signature"));
                ok = false;
            }
            PatternArg::Name { name, offset } => {
                if let Some(v) = vars.iter().position(|(n, _)| n == name) {
                    let vt = vars[v].1;
                    // Every value the variable can take must be a valid argument here (an
                    // object's own few types say so; searching the type's objects would be n²).
                    let bad = sc.types[vt as usize]
                        .objects
                        .iter()
                        .find(|&&o| !sc.objects[o as usize].types.contains(&want));
                    if let Some(&bad) = bad {
                        let o = rep.inner_offset(s, *offset);
                        rep.error(o, format!(
                            "{what}: argument {} of `{}` must be of type `{want_name}`, but `{name}: {}` can be `{}`, which is not",
                            i + 1, pred.name, sc.types[vt as usize].name, sc.objects[bad as usize].name
                        ));
                        ok = false;
                    }
                    args.push(Slot::Var(v));
                } else if scope.broken_vars.contains(name) {
                    ok = false; // its type is already reported
                } else if let Some(&obj) = sc.index.objects.get(name) {
                    if !sc.objects[obj as usize].types.contains(&want) {
                        let o = rep.inner_offset(s, *offset);
                        rep.error(o, format!("{what}: argument {} of `{}` must be of type `{want_name}`; `{name}` is not", i + 1, pred.name));
                        ok = false;
                    }
                    args.push(Slot::Object(obj));
                } else {
                    let hint = suggest(
                        name,
                        vars.iter().map(|(n, _)| n).chain(sc.index.objects.keys()),
                    );
                    let o = rep.inner_offset(s, *offset);
                    rep.error(
                        o,
                        format!("{what}: unknown variable or object `{name}`{hint}"),
                    );
                    ok = false;
                }
            }
        }
    }
    ok.then_some(CompiledLiteral {
        positive: p.positive,
        predicate: pid,
        args,
    })
}
