//! The resolved vocabulary of a domain + problem: the type hierarchy (with `either`), every
//! object (domain constants and problem objects) with the types it belongs to, and predicates
//! with their parameter types. Grounding and plan validation both start from it.

use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use std::collections::{BTreeMap, HashMap};

pub type ObjId = u32;

pub struct Objects {
    /// Object names, indexed by `ObjId`.
    pub names: Vec<String>,
    pub index: HashMap<String, ObjId>,
    /// Every known type (declared, named as a parent, or `object`) → its objects, subtypes' included.
    pub members: BTreeMap<String, Vec<ObjId>>,
    /// Predicate name → parameter types.
    pub predicates: HashMap<String, Vec<TypeRef>>,
}

impl Objects {
    /// Resolves types, objects and predicates; errors are located where the name was written.
    pub fn new(d: &Domain, pr: &Problem) -> Result<Objects, PddlError> {
        // Type → parents ("(either a b)" as a parent makes the type a subtype of each).
        let mut parents: BTreeMap<String, Vec<String>> = BTreeMap::new();
        parents.insert("object".into(), vec![]);
        for t in &d.types {
            for p in &t.ty {
                parents.entry(p.clone()).or_default();
            }
            if t.name != "object" {
                let ps = parents.entry(t.name.clone()).or_default();
                ps.extend(
                    t.ty.iter()
                        .filter(|p| !ps.contains(p))
                        .cloned()
                        .collect::<Vec<_>>(),
                );
            }
        }
        let ancestors = |t: &str, at: &Typed, file: &str| -> Result<Vec<String>, PddlError> {
            let mut seen = vec![t.to_string()];
            let mut stack = vec![t.to_string()];
            while let Some(cur) = stack.pop() {
                for p in parents.get(&cur).into_iter().flatten() {
                    if p == t {
                        return Err(PddlError::at(
                            K::Invalid,
                            file,
                            &at.loc,
                            format!("the type hierarchy has a cycle through `{t}`"),
                        ));
                    }
                    if !seen.contains(p) {
                        seen.push(p.clone());
                        stack.push(p.clone());
                    }
                }
            }
            if !seen.iter().any(|x| x == "object") {
                seen.push("object".into());
            }
            Ok(seen)
        };
        for t in &d.types {
            ancestors(&t.name, t, &d.file)?;
        }
        let mut o = Objects {
            names: vec![],
            index: HashMap::new(),
            members: parents.keys().map(|t| (t.clone(), vec![])).collect(),
            predicates: HashMap::new(),
        };
        let mut declared: Vec<(&Typed, &str)> = Vec::new();
        for (list, file) in [(&d.constants, &d.file), (&pr.objects, &pr.file)] {
            let first_of_list = declared.len();
            for x in list {
                for t in &x.ty {
                    if !parents.contains_key(t) {
                        return Err(PddlError::at(
                            K::Invalid,
                            file,
                            &x.loc,
                            format!("object `{}` has undeclared type `{t}`", x.name),
                        ));
                    }
                }
                if let Some(&id) = o.index.get(&x.name) {
                    let (prev, prev_file) = declared[id as usize];
                    // A problem may repeat a domain constant with the same type.
                    if id as usize >= first_of_list || prev.ty != x.ty {
                        return Err(PddlError::at(
                            K::Invalid,
                            file,
                            &x.loc,
                            format!(
                                "object `{}` declared twice (first at {prev_file}:{}:{})",
                                x.name, prev.loc.line, prev.loc.col
                            ),
                        ));
                    }
                    continue;
                }
                let id = o.names.len() as ObjId;
                o.index.insert(x.name.clone(), id);
                o.names.push(x.name.clone());
                declared.push((x, file));
                for t in &x.ty {
                    for a in ancestors(t, x, file)? {
                        let m = o.members.entry(a).or_default();
                        if m.last() != Some(&id) {
                            m.push(id);
                        }
                    }
                }
            }
        }
        for m in o.members.values_mut() {
            m.sort_unstable();
            m.dedup();
        }
        for p in &d.predicates {
            let mut tys = Vec::new();
            for x in &p.params {
                o.check_param(x, &p.name, &d.file)?;
                tys.push(x.ty.clone());
            }
            o.predicates.insert(p.name.clone(), tys);
        }
        Ok(o)
    }

    /// An error unless parameter `x` of `owner` (a predicate or action) has a known type.
    pub fn check_param(&self, x: &Typed, owner: &str, file: &str) -> Result<(), PddlError> {
        let what = format!("parameter `{}` of `{owner}`", x.name);
        self.check_type(&x.ty, file, &x.loc, &what)
    }

    /// An error unless every member of `ty` is a known type.
    pub fn check_type(
        &self,
        ty: &TypeRef,
        file: &str,
        loc: &crate::error::Loc,
        what: &str,
    ) -> Result<(), PddlError> {
        match ty.iter().find(|t| !self.members.contains_key(*t)) {
            Some(t) => Err(PddlError::at(
                K::Invalid,
                file,
                loc,
                format!("{what} has undeclared type `{t}`"),
            )),
            None => Ok(()),
        }
    }

    /// The objects of `ty` (the union for `either`), sorted.
    pub fn domain(&self, ty: &TypeRef) -> Vec<ObjId> {
        let mut v: Vec<ObjId> = ty
            .iter()
            .flat_map(|t| self.members.get(t).into_iter().flatten().copied())
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// Whether object `o` belongs to `ty`.
    pub fn has_type(&self, o: ObjId, ty: &TypeRef) -> bool {
        ty.iter().any(|t| {
            self.members
                .get(t)
                .is_some_and(|m| m.binary_search(&o).is_ok())
        })
    }

    /// The builder's name for a parameter type: the type itself, or `(either a b)`.
    pub fn type_name(ty: &TypeRef) -> String {
        match ty.as_slice() {
            [one] => one.clone(),
            many => format!("(either {})", many.join(" ")),
        }
    }

    /// Checks an atom's predicate, arity and constants (variables are not looked at); with
    /// `ground` also the objects' types. Returns the object ids of its constant arguments
    /// (`None` for variables).
    pub fn check_atom(&self, a: &AtomT, file: &str) -> Result<Vec<Option<ObjId>>, PddlError> {
        let err = |m: String| PddlError::at(K::Invalid, file, &a.loc, m);
        let Some(tys) = self.predicates.get(&a.predicate) else {
            return Err(err(format!("unknown predicate `{}`", a.predicate)));
        };
        if tys.len() != a.args.len() {
            return Err(err(format!(
                "`{}` takes {} argument(s), not {}",
                a.predicate,
                tys.len(),
                a.args.len()
            )));
        }
        a.args
            .iter()
            .map(|t| match t {
                Term::Var(_) => Ok(None),
                Term::Obj(o) => self
                    .index
                    .get(o)
                    .map(|&id| Some(id))
                    .ok_or_else(|| err(format!("unknown object or constant `{o}`"))),
            })
            .collect()
    }

    /// The first argument of a ground atom `pred(args)` that is not of the predicate's type,
    /// as a message.
    pub fn type_error(&self, pred: &str, args: &[ObjId]) -> Option<String> {
        let tys = self.predicates.get(pred)?;
        tys.iter().zip(args).enumerate().find_map(|(i, (ty, &o))| {
            (!self.has_type(o, ty)).then(|| {
                format!(
                    "argument {} of `{pred}` must be of type `{}`, and `{}` is not",
                    i + 1,
                    Self::type_name(ty),
                    self.names[o as usize]
                )
            })
        })
    }
}
