//! A phrase's meaning: the `means` formula of a `[[lexicon.phrase]]` entry as a template over
//! its slots and fixed objects, checked against the scenario's predicates and types.

use obtea_scenario::{ObjectId, PredicateId, Scenario};
use std::collections::BTreeSet;

/// How slots are written while `means` goes through the formula parser.
pub(crate) const SLOT_PREFIX: &str = "ZzSlot";

/// An argument of a template atom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Arg {
    Slot(usize),
    Object(ObjectId),
}

/// A phrase's meaning: a formula over atoms whose arguments are slots or fixed objects.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Template {
    Atom(PredicateId, Vec<Arg>),
    Not(Box<Template>),
    And(Vec<Template>),
    Or(Vec<Template>),
}

impl Template {
    /// The predicates of the template's atoms.
    pub(crate) fn predicates(&self, out: &mut Vec<PredicateId>) {
        match self {
            Template::Atom(p, _) => out.push(*p),
            Template::Not(t) => t.predicates(out),
            Template::And(v) | Template::Or(v) => v.iter().for_each(|t| t.predicates(out)),
        }
    }
}

/// Why a `means` formula does not fit the scenario (reported at the `means` string).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub(crate) enum MeansError {
    #[error("unknown predicate `{0}` in `means`")]
    UnknownPredicate(String),
    #[error("`{predicate}` takes {takes} argument(s), `means` gives {given}")]
    Arity {
        predicate: String,
        takes: usize,
        given: usize,
    },
    #[error("unknown slot `{{{0}}}`")]
    UnknownSlot(String),
    #[error("unknown object `{0}` in `means`")]
    UnknownObject(String),
    #[error("`{object}` is not a `{expected}` (argument of `{predicate}`)")]
    WrongType {
        object: String,
        expected: String,
        predicate: String,
    },
}

pub(crate) fn build_template(
    sc: &Scenario,
    f: &obtea_logic::Formula,
    slots: &[String],
    objs: &mut [Option<BTreeSet<ObjectId>>],
) -> Result<Template, MeansError> {
    use obtea_logic::Formula as F;
    Ok(match f {
        F::Atom(a) => {
            let p = sc
                .predicate_id(&a.predicate)
                .ok_or_else(|| MeansError::UnknownPredicate(a.predicate.clone()))?;
            let params = &sc.predicates[p as usize].params;
            if params.len() != a.args.len() {
                return Err(MeansError::Arity {
                    predicate: a.predicate.clone(),
                    takes: params.len(),
                    given: a.args.len(),
                });
            }
            let mut args = Vec::new();
            for (arg, &t) in a.args.iter().zip(params) {
                let fits: BTreeSet<ObjectId> =
                    sc.types[t as usize].objects.iter().copied().collect();
                if let Some(name) = arg.strip_prefix(SLOT_PREFIX) {
                    let i = slots
                        .iter()
                        .position(|s| s == name)
                        .ok_or_else(|| MeansError::UnknownSlot(name.to_string()))?;
                    objs[i] = Some(match objs[i].take() {
                        None => fits,
                        Some(prev) => prev.intersection(&fits).copied().collect(),
                    });
                    args.push(Arg::Slot(i));
                } else {
                    let o = sc
                        .object_id(arg)
                        .ok_or_else(|| MeansError::UnknownObject(arg.clone()))?;
                    if !fits.contains(&o) {
                        return Err(MeansError::WrongType {
                            object: arg.clone(),
                            expected: sc.types[t as usize].name.clone(),
                            predicate: a.predicate.clone(),
                        });
                    }
                    args.push(Arg::Object(o));
                }
            }
            Template::Atom(p, args)
        }
        F::Not(x) => Template::Not(Box::new(build_template(sc, x, slots, objs)?)),
        F::And(v) => Template::And(
            v.iter()
                .map(|x| build_template(sc, x, slots, objs))
                .collect::<Result<_, _>>()?,
        ),
        F::Or(v) => Template::Or(
            v.iter()
                .map(|x| build_template(sc, x, slots, objs))
                .collect::<Result<_, _>>()?,
        ),
    })
}
